//! A two-layer (aluminium under steel) cantilever with a small tip load, built through the library API and
//! checked against transformed-section beam theory (Gere & Timoshenko, *Mechanics of Materials*, §6.2):
//! δ = P L³ / (3 E I_eq), E I_eq = Σ E_k (I_k + A_k (y_k − ȳ)²) about the neutral axis ȳ = Σ E_k A_k y_k / Σ E_k A_k.
//! L/H = 100, ν = 0, δ/L ≈ 1e-4: shear (≈ 1e-4 relative) and geometric nonlinearity are negligible. Tolerance 1%.
//!
//! Run with `cargo run --release --example two_layer_cantilever`.

use laminate_ancf::{Boundary, Error, Material, Problem, solve};

fn main() -> Result<(), Error> {
    let (length, width): (f64, f64) = (1.0, 0.01);
    let (h_alu, e_alu, h_steel, e_steel) = (0.006, 7.0e10, 0.004, 2.1e11);

    // Transformed section: layer centres measured from the bottom face.
    let parts = [(h_alu, e_alu, 0.5 * h_alu), (h_steel, e_steel, h_alu + 0.5 * h_steel)];
    let ea: f64 = parts.iter().map(|&(h, e, _)| e * h * width).sum();
    let ybar = parts.iter().map(|&(h, e, y)| e * h * width * y).sum::<f64>() / ea;
    let ei: f64 = parts.iter().map(|&(h, e, y)| e * (width * h.powi(3) / 12.0 + width * h * (y - ybar).powi(2))).sum();
    let p = 3.0 * ei * 1e-4 / length.powi(3);
    let reference = p * length.powi(3) / (3.0 * ei);

    let problem = Problem::beam2d(length, width, 32)
        .layer(h_alu, Material::svk("aluminium", e_alu, 0.0, 2700.0))
        .layer(h_steel, Material::svk("steel", e_steel, 0.0, 7800.0))
        .clamp(Boundary::XStart)
        .point_load([length, 0.0], [0.0, -p])
        .probe("tip", [length, 0.0])
        .load_steps(1);
    let solution = solve(&problem)?;
    let tip = -solution.probe("tip").map_or(f64::NAN, |t| t.displacement[1]);
    let error = (tip - reference).abs() / reference;
    println!("two-layer cantilever: EI_eq = {ei:.6e} N m², neutral axis {ybar:.6e} m above the bottom face");
    println!("tip deflection {tip:.6e} m, transformed-section theory {reference:.6e} m, error {:.3}%", 100.0 * error);
    println!(
        "{} elements, {} dofs, {} Newton iterations, {:.3} s",
        solution.report().elements,
        solution.report().dofs,
        solution.report().newton_iterations,
        solution.report().wall_time_s
    );
    assert!(error < 0.01, "tip deflection differs from beam theory by {:.3}% (tolerance 1%)", 100.0 * error);
    Ok(())
}
