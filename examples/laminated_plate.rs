//! A simply supported square cross-ply plate [0/90/90/0] (carbon/epoxy) under a uniform load (its self-weight),
//! built through the library API and checked against the Navier solution of a specially orthotropic laminate
//! (Reddy, *Mechanics of Laminated Composite Plates and Shells*, §5.2; Jones, *Mechanics of Composite
//! Materials*, §5.3): with D from classical laminate theory (D16 = D26 = 0 for a symmetric cross-ply),
//! w(x, y) = Σ_{m,n odd} 16 q / (π² m n d_mn) sin(mπx/a) sin(nπy/b),
//! d_mn = π⁴ [D11 (m/a)⁴ + 2 (D12 + 2 D66) (m/a)² (n/b)² + D22 (n/b)⁴].
//! a/t = 100, w/t ≈ 0.01 (linear range), 16 × 16 elements with `poisson_split`. Tolerance 3% on the centre
//! deflection (the transverse shear flexibility the Kirchhoff series leaves out is ~0.1% at a/t = 100; the rest
//! is discretisation).
//!
//! Run with `cargo run --release --example laminated_plate`.

use std::f64::consts::PI;

use laminate_ancf::{Boundary, Error, Integration, Material, Problem, solve};

/// Reduced (σ3 = 0) stiffness of a ply at `theta` degrees, Voigt [x, y, xy] (Jones eqs. 2.63, 2.84).
fn qbar(e1: f64, e2: f64, nu12: f64, g12: f64, theta: f64) -> [[f64; 3]; 3] {
    let nu21 = nu12 * e2 / e1;
    let d = 1.0 - nu12 * nu21;
    let (q11, q12, q22, q66) = (e1 / d, nu12 * e2 / d, e2 / d, g12);
    let (s, c) = theta.to_radians().sin_cos();
    let (c2, s2) = (c * c, s * s);
    let b11 = q11 * c2 * c2 + 2.0 * (q12 + 2.0 * q66) * s2 * c2 + q22 * s2 * s2;
    let b12 = (q11 + q22 - 4.0 * q66) * s2 * c2 + q12 * (s2 * s2 + c2 * c2);
    let b22 = q11 * s2 * s2 + 2.0 * (q12 + 2.0 * q66) * s2 * c2 + q22 * c2 * c2;
    let b66 = (q11 + q22 - 2.0 * q12 - 2.0 * q66) * s2 * c2 + q66 * (s2 * s2 + c2 * c2);
    [[b11, b12, 0.0], [b12, b22, 0.0], [0.0, 0.0, b66]]
}

fn main() -> Result<(), Error> {
    let (a, t, rho) = (1.0, 0.01, 1600.0);
    let angles = [0.0, 90.0, 90.0, 0.0];
    let ply = t / angles.len() as f64;
    let (e, nu, g) = ([140e9, 10e9, 10e9], [0.3, 0.3, 0.45], [5e9, 5e9, 10e9 / 2.9]);

    // CLT bending stiffness D = ⅓ Σ Q̄ (z_k³ − z_{k−1}³).
    let mut d = [[0.0; 3]; 3];
    let mut z0 = -0.5 * t;
    for &theta in &angles {
        let q = qbar(e[0], e[1], nu[0], g[0], theta);
        let z1 = z0 + ply;
        for i in 0..3 {
            for j in 0..3 {
                d[i][j] += q[i][j] * (z1.powi(3) - z0.powi(3)) / 3.0;
            }
        }
        z0 = z1;
    }
    let navier = |q: f64, x: f64, y: f64| {
        let mut w = 0.0;
        for i in 0..100 {
            let m = (2 * i + 1) as f64;
            for j in 0..100 {
                let n = (2 * j + 1) as f64;
                let (p, r) = (m / a, n / a);
                let dmn = PI.powi(4)
                    * (d[0][0] * p.powi(4) + 2.0 * (d[0][1] + 2.0 * d[2][2]) * p * p * r * r + d[1][1] * r.powi(4));
                w += 16.0 * q / (PI * PI * m * n * dmn) * (m * PI * x / a).sin() * (n * PI * y / a).sin();
            }
        }
        w
    };
    let unit = navier(1.0, 0.5 * a, 0.5 * a);
    let q = 0.01 * t / unit;
    let gravity = q / (rho * t);
    let reference = navier(q, 0.5 * a, 0.5 * a);

    let carbon = Material::orthotropic("carbon", e, nu, g, rho);
    let mut problem = Problem::plate(a, a, [16, 16]).integration(Integration::PoissonSplit);
    for &theta in &angles {
        problem = problem.ply(ply, carbon.clone(), theta);
    }
    let problem = [Boundary::XStart, Boundary::XEnd, Boundary::YStart, Boundary::YEnd]
        .into_iter()
        .fold(problem, |p, edge| p.simply_support(edge))
        .gravity([0.0, 0.0, -gravity])
        .probe("centre", [0.5 * a, 0.5 * a, 0.0])
        .load_steps(1);
    let solution = solve(&problem)?;
    let w = -solution.probe("centre").map_or(f64::NAN, |c| c.displacement[2]);
    let error = (w - reference).abs() / reference;
    println!(
        "cross-ply [0/90/90/0] plate: D11 = {:.4e}, D22 = {:.4e}, D12 + 2 D66 = {:.4e} N m",
        d[0][0],
        d[1][1],
        d[0][1] + 2.0 * d[2][2]
    );
    println!("centre deflection {w:.6e} m, Navier {reference:.6e} m, error {:.3}%", 100.0 * error);
    println!(
        "{} dofs, {} Newton iterations, {:.3} s",
        solution.report().dofs,
        solution.report().newton_iterations,
        solution.report().wall_time_s
    );
    assert!(error < 0.03, "centre deflection differs from Navier by {:.3}% (tolerance 3%)", 100.0 * error);
    Ok(())
}
