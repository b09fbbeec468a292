//! Beam3D3Q, the three-node quadratic spatial beam (ARCHITECTURE.md §5.6), against beam theory, Saint-Venant
//! torsion, the elastica and BE24. Each test states its reference, source and tolerance; the measured numbers
//! are printed (`--nocapture`).

mod common;

use common::{Route, elastica_tip, rectangle_torsion_constant, rel, timoshenko_tip_deflection, transformed_section_ei};
use laminate_ancf::report::Report;
use laminate_ancf::{Boundary, Connection, Continuity, Integration, LayerElements, Load, Material, Problem, solve};

const E: f64 = 2.0e11;

fn run(problem: &Problem) -> Report {
    solve(problem).unwrap_or_else(|e| panic!("{e}")).into_report()
}

/// Cowper's shear correction of a rectangle, κ = 10(1 + ν)/(12 + 11ν) (Cowper 1966).
fn cowper(nu: f64) -> f64 {
    10.0 * (1.0 + nu) / (12.0 + 11.0 * nu)
}

/// A clamped cantilever (length `l`, width `b` along z, `layers` bottom to top along y) with a tip load
/// `loads` and a probe at (l, 0, 0), meshed with Beam3D3Q (`quadratic`) or BE24.
fn cantilever(quadratic: bool, l: f64, b: f64, n: usize, layers: &[(f64, Material)], loads: Vec<Load>) -> Problem {
    let mut p = if quadratic { Problem::beam3d3q(l, b, n) } else { Problem::beam3d(l, b, n) };
    for (h, m) in layers {
        p = p.layer(*h, m.clone());
    }
    let mut p = p.clamp(Boundary::XStart).probe("tip", [l, 0.0, 0.0]);
    p.loads = loads;
    p
}

fn tip_force(l: f64, f: [f64; 3]) -> Vec<Load> {
    vec![Load::Point { at: vec![l, 0.0, 0.0], force: f.to_vec() }]
}

fn tip_rotation(report: &Report) -> [f64; 3] {
    let r = report.probes[0].rotation.as_ref().expect("beam3d3q probes report rotations");
    [r[0], r[1], r[2]]
}

#[test]
fn explore() {
    let (l, h, b): (f64, f64, f64) = (1.0, 0.02, 0.03);
    for nu in [0.0, 0.3] {
        let g = E / (2.0 * (1.0 + nu));
        let steel = [(h, Material::svk("steel", E, nu, 7800.0))];
        for (dir, inertia) in [(1usize, b * h.powi(3) / 12.0), (2usize, h * b.powi(3) / 12.0)] {
            let p = 3.0 * E * inertia * 1e-4 / l.powi(3);
            let reference = timoshenko_tip_deflection(p, l, E, inertia, cowper(nu), g, b * h);
            let mut f = [0.0; 3];
            f[dir] = -p;
            for n in [2, 4, 8] {
                let r = run(&cantilever(true, l, b, n, &steel, tip_force(l, f)));
                let rf = run(&cantilever(true, l, b, n, &steel, tip_force(l, f)).integration(Integration::Full));
                println!("nu {nu} dir {dir} n {n}: split {:.6} full {:.6} {} dofs {}", -r.probes[0].displacement[dir] / reference,
                    -rf.probes[0].displacement[dir] / reference, r.kernel_name, r.dofs);
            }
        }
    }
}
