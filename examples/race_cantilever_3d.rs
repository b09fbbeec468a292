//! The equal-accuracy race of issue #12 in 3D, BE24 against Beam3D3Q: the cantilever L = 2, b = h = 0.1,
//! E = 2.07e11, ν = 0, tip force 3EI/L² along −y (|δ| ≈ 0.6 L), 20 load steps, one thread. For each element count
//! it prints the free coordinates, the relative error of the tip deflection against the element's own converged
//! value (BE24 at 384 elements, Beam3D3Q at 32), the Newton iterations and the solve wall time (the report's
//! `wall_time_s`, best of `REPEATS`). The errors are asserted by `tests/beam3d3q.rs`; docs/validation.md holds
//! them.
//!
//! `cargo run --release --example race_cantilever_3d`

mod race;

use laminate_ancf::{Boundary, Load, Material, Problem};

const REPEATS: usize = 5;

fn problem(quadratic: bool, n: usize) -> Problem {
    let (l, b, h, e) = (2.0, 0.1, 0.1, 2.07e11);
    let force = 3.0 * e * (b * h * h * h / 12.0) / (l * l);
    let steel = Material::svk("steel", e, 0.0, 7800.0);
    let beam = if quadratic { Problem::beam3d3q(l, b, n) } else { Problem::beam3d(l, b, n) };
    let mut p = beam.layer(h, steel).clamp(Boundary::XStart).probe("tip", [l, 0.0, 0.0]).load_steps(20).threads(1);
    p.loads = vec![Load::Point { at: vec![l, 0.0, 0.0], force: vec![0.0, -force, 0.0] }];
    p
}

fn main() -> Result<(), laminate_ancf::Error> {
    race::table(
        "coordinates",
        REPEATS,
        &[(false, "BE24", &[6, 12, 24, 48, 96][..], 384), (true, "Beam3D3Q", &[2, 4, 8, 16][..], 32)],
        problem,
    )
}
