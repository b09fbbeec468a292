//! A quarter-circle cantilever (radius R, clamped at the arc's start, tip force along y) built through the
//! library API and checked against Castigliano's theorem for a thin curved bar, bending only (Timoshenko,
//! *Strength of Materials* I, deflection of curved bars): with M(θ) = F R (1 − sin θ) and M = −F R cos θ per unit
//! Fx, δ_y = F R³ (3π/4 − 2) / (E I) and δ_x = −F R³ / (2 E I). R/h = 50, ν = 0, δ ≈ 1e-4 R (linear range);
//! the axial and shear flexibilities add ~1e-4 relative. Tolerance 1% of |δ| at 32 elements (membrane locking
//! of the curved elements sets the mesh: 16 elements are already within ~2%).
//!
//! Run with `cargo run --release --example curved_beam`.

use std::f64::consts::PI;

use laminate_ancf::{Boundary, Error, Material, Problem, solve};

fn main() -> Result<(), Error> {
    let (radius, h, width, e): (f64, f64, f64, f64) = (0.5, 0.01, 0.01, 2.07e11);
    let arc = 0.5 * PI * radius;
    let ei = e * width * h.powi(3) / 12.0;
    let f = 1e-4 * ei / (radius * radius);
    let reference = [-f * radius.powi(3) / (2.0 * ei), f * radius.powi(3) * (0.75 * PI - 2.0) / ei];

    let problem = Problem::beam2d(arc, width, 32)
        .curved(radius)
        .layer(h, Material::svk("steel", e, 0.0, 7800.0))
        .clamp(Boundary::XStart)
        .point_load([arc, 0.0], [0.0, f])
        .probe("tip", [arc, 0.0])
        .load_steps(1);
    let solution = solve(&problem)?;
    let tip = solution.probe("tip").map_or(vec![f64::NAN; 2], |t| t.displacement.clone());
    let size = reference[0].hypot(reference[1]);
    let error = (tip[0] - reference[0]).hypot(tip[1] - reference[1]) / size;
    let start = solution.reference_position_at(&[arc, 0.0])?;
    println!("quarter circle R = {radius} m: tip starts at ({:.6}, {:.6}) m", start[0], start[1]);
    println!(
        "tip displacement [{:.6e}, {:.6e}] m, Castigliano [{:.6e}, {:.6e}] m, error {:.3}% of |δ|",
        tip[0],
        tip[1],
        reference[0],
        reference[1],
        100.0 * error
    );
    assert!(error < 0.01, "tip displacement differs from Castigliano by {:.3}% (tolerance 1%)", 100.0 * error);
    Ok(())
}
