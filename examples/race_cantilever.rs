//! The equal-accuracy race of issue #12, Beam2D12 against Beam2D3Q: the cantilever L = 2, b = h = 0.1,
//! E = 2.07e11, ν = 0, tip force 3EI/L² (|δ| ≈ 0.6 L), 20 load steps, one thread. For each element count it
//! prints the free DOFs, the relative error of the tip deflection against the element's own converged value
//! (Beam2D12 at 512 elements, Beam2D3Q at 128), the Newton iterations and the solve wall time (the report's
//! `wall_time_s`, best of `REPEATS`). docs/performance.md ("Accuracy per cost") holds a run's table.
//!
//! `cargo run --release --example race_cantilever`

mod race;

use laminate_ancf::{Boundary, Load, Material, Plane, Problem};

const REPEATS: usize = 7;

fn problem(quadratic: bool, n: usize) -> Problem {
    let (l, b, h, e) = (2.0, 0.1, 0.1, 2.07e11);
    let force = 3.0 * e * (b * h * h * h / 12.0) / (l * l);
    let steel = Material::svk("steel", e, 0.0, 7800.0).with_plane(Plane::Stress);
    let beam = if quadratic { Problem::beam2d3q(l, b, n) } else { Problem::beam2d(l, b, n) };
    let mut p = beam.layer(h, steel).clamp(Boundary::XStart).probe("tip", [l, 0.0]).load_steps(20).threads(1);
    p.loads = vec![Load::Point { at: vec![l, 0.0], force: vec![0.0, -force] }];
    p
}

fn main() -> Result<(), laminate_ancf::Error> {
    race::table(
        "DOFs",
        REPEATS,
        &[
            (false, "Beam2D12", &[4, 8, 16, 32, 64, 128][..], 512),
            (true, "Beam2D3Q", &[1, 2, 4, 8, 12, 16, 32][..], 128),
        ],
        problem,
    )
}
