//! Beam2D3Q, the three-node quadratic planar beam (ARCHITECTURE.md §5.5), against beam theory and against
//! Beam2D12. Each test states its reference and tolerance; the measured numbers are printed (`--nocapture`).

mod common;

use common::{
    BEAM_LAYOUTS, convergence, convergence_order, curved_cantilever_tip, elastica_tip, rel, timoshenko_tip_deflection,
    transformed_section_ei,
};
use laminate_ancf::report::Report;
use laminate_ancf::{Boundary, Continuity, Integration, Load, Material, Plane, Problem, solve};

const E: f64 = 2.0e11;

fn run(problem: &Problem) -> Report {
    solve(problem).expect("solves").into_report()
}

/// A clamped cantilever (length `l`, width `w`, `layers` bottom to top) with a tip force at (l, 0) and a probe
/// there, meshed with Beam2D3Q (`quadratic`) or Beam2D12.
fn cantilever(quadratic: bool, l: f64, w: f64, n: usize, layers: &[(f64, Material)], force: [f64; 2]) -> Problem {
    let mut p = if quadratic { Problem::beam2d3q(l, w, n) } else { Problem::beam2d(l, w, n) };
    for (h, m) in layers {
        p = p.layer(*h, m.clone());
    }
    let mut p = p.clamp(Boundary::XStart).probe("tip", [l, 0.0]);
    p.loads = vec![Load::Point { at: vec![l, 0.0], force: force.to_vec() }];
    p
}

/// One layer, L/h = 20, small tip force (δ/L ≈ 1e-4), 8 elements, ν = 0 and ν = 0.3 in plane stress (the
/// default Poisson split). Reference: Timoshenko δ = PL³/3EI + PL/(κGA), κ = 5/6, G = E/2(1 + ν) (the shear
/// term is 0.15% / 0.2% of the bending one here; the element's shear is uniform over the section, κ = 1, which
/// differs from κ = 5/6 by 3e-4 of δ). Tolerance 1e-3. With ν = 0.3 `full` locks (r_y is constant through the
/// thickness, as in Beam2D12): it must be more than 5% too stiff, so the test can fail.
#[test]
fn cantilever_matches_timoshenko_at_nu_0_and_0_3() {
    let (l, h, w): (f64, f64, f64) = (1.0, 0.05, 0.01);
    for nu in [0.0, 0.3] {
        let i = w * h * h * h / 12.0;
        let p = 3.0 * E * i * 1e-4 / l.powi(3);
        let reference = timoshenko_tip_deflection(p, l, E, i, 5.0 / 6.0, E / (2.0 * (1.0 + nu)), w * h);
        let steel = [(h, Material::svk("steel", E, nu, 7800.0).with_plane(Plane::Stress))];
        let split = run(&cantilever(true, l, w, 8, &steel, [0.0, -p]));
        assert_eq!(split.kernel_name, "beam2d3q-svk_aniso-poisson_split-L1-prismatic");
        let got = -split.probes[0].displacement[1];
        let full = run(&cantilever(true, l, w, 8, &steel, [0.0, -p]).integration(Integration::Full));
        let locked = -full.probes[0].displacement[1];
        println!("ν = {nu}: split {:.6} of Timoshenko, full {:.6}", got / reference, locked / reference);
        assert!(rel(got, reference) < 1e-3, "ν = {nu}: {got:e} vs {reference:e}");
        if nu > 0.0 {
            assert!(locked < 0.95 * reference, "full does not lock: {locked:e} vs {reference:e}");
        }
    }
}

/// The cantilever of the equal-accuracy race (issue #12: L = 2, b = h = 0.1, E = 2.07e11, ν = 0, tip force
/// 3EI/L², 20 load steps, |δ| ≈ 0.6 L). Error of the tip deflection against each element's own converged value
/// (64 elements for Beam2D3Q, 256 for Beam2D12). Measured: Beam2D12 converges like h² (16 → 32 elements: order
/// 2.2); Beam2D3Q at order > 4 (4 → 8: measured 5.1). Asserted: Beam2D3Q's order from 4 to 8 elements ≥ 3.5,
/// Beam2D12's from 16 to 32 ≤ 2.6, and Beam2D3Q at 8 elements (32 DOFs + 4 held per node… 64 free coordinates)
/// more accurate than Beam2D12 at 64 elements (384 free coordinates).
#[test]
fn converges_faster_than_beam2d12_in_the_race_cantilever() {
    let (l, b, h, e) = (2.0, 0.1, 0.1, 2.07e11);
    let f = 3.0 * e * (b * h * h * h / 12.0) / (l * l);
    let steel = [(h, Material::svk("steel", e, 0.0, 7800.0).with_plane(Plane::Stress))];
    let tip = |quadratic: bool, n: usize| {
        let r = run(&cantilever(quadratic, l, b, n, &steel, [0.0, -f]).load_steps(20).tolerance(1e-12));
        (r.probes[0].displacement[1], r.dofs)
    };
    let quadratic = convergence(|n| tip(true, n), &[2, 4, 8], 64);
    let cubic = convergence(|n| tip(false, n), &[16, 32, 64], 256);
    println!("Beam2D3Q (elements, DOFs, error): {quadratic:?}\nBeam2D12: {cubic:?}");
    let (oq, oc) = (convergence_order(quadratic[1], quadratic[2]), convergence_order(cubic[0], cubic[1]));
    println!("orders: Beam2D3Q 4→8 {oq:.2}, Beam2D12 16→32 {oc:.2}");
    assert!(oq >= 3.5, "Beam2D3Q order {oq}");
    assert!(oc <= 2.6, "Beam2D12 order {oc}");
    assert!(quadratic[2].2 < cubic[2].2, "Beam2D3Q at 8 elements {quadratic:?} vs Beam2D12 at 64 {cubic:?}");
    assert!(quadratic[2].1 < cubic[2].1);
}

/// Two layers (steel 5 mm on aluminium 5 mm, plane stress), L = 1, 8 elements, small tip force, through every
/// layout: connection type 1 (the combined two-layer element; separate layer elements tied C1; C0, which runs
/// separate layers — Beam2D3Q has no C0 column kernel) and type 2 (C1, C0). Reference: the transformed section
/// (composite beam: Gere & Timoshenko §6.2, each layer's E) PL³/3EI plus the Timoshenko shear term with the
/// thickness-summed G h, κ = 5/6.
///
/// * ν = 0 (both layers): every layout within 1% (C0 zig-zag layers are not the transformed section's
///   kinematics, as for Beam2D12 in tests/beam2d_poisson.rs); type 1 combined and separate C1 are the same
///   kinematics and agree to 1e-6, with one layer's DOFs (17 nodes × 4 − the clamp).
/// * ν = 0.3 / 0.33: the combined element (both layers' Poisson points on the laminate mid-line) and the C0
///   routes (each layer its own r_y) within 1%. Separate layers tied C1 share r_y while each samples its
///   Poisson part on its own centre line, off the neutral axis: they lock partly (measured 7.5% too stiff),
///   as Beam2D12's separate C1 layers do — asserted between 2% and 15% so a change shows.
#[test]
fn two_layer_laminate_matches_the_composite_beam_in_every_layout() {
    let (l, w): (f64, f64) = (1.0, 0.01);
    for (nu_steel, nu_alu) in [(0.0, 0.0), (0.3, 0.33)] {
        let steel = Material::svk("steel", E, nu_steel, 7800.0).with_plane(Plane::Stress);
        let alu = Material::svk("alu", 7.0e10, nu_alu, 2700.0).with_plane(Plane::Stress);
        let layers = [(0.005, alu), (0.005, steel)];
        let (ei, _) = transformed_section_ei(&[(0.005, 7.0e10), (0.005, E)], w);
        let ga = w * 0.005 * (7.0e10 / (2.0 * (1.0 + nu_alu)) + E / (2.0 * (1.0 + nu_steel)));
        let p = 3.0 * ei * 1e-4 / l.powi(3);
        let reference = p * l.powi(3) / (3.0 * ei) + p * l / (5.0 / 6.0 * ga);
        let base = cantilever(true, l, w, 8, &layers, [0.0, -p]);
        let mut type1_c1 = Vec::new();
        for (name, route) in BEAM_LAYOUTS {
            let report = run(&route.apply(base.clone()));
            let got = -report.probes[0].displacement[1];
            let ratio = got / reference;
            println!(
                "ν = {nu_steel}/{nu_alu}, {name}: {ratio:.6} of the composite beam, {} DOFs, {}",
                report.dofs, report.kernel_name
            );
            let shared_r_y = route.continuity == Continuity::C1 && name != "type1 C1 combined";
            if nu_steel > 0.0 && shared_r_y {
                assert!(ratio > 0.85 && ratio < 0.98, "{name}: partial Poisson locking changed: {ratio}");
            } else {
                assert!(rel(got, reference) < 1e-2, "ν = {nu_steel}, {name}: {got:e} vs {reference:e}");
            }
            if name.starts_with("type1 C1") {
                type1_c1.push((got, report.dofs));
            }
        }
        assert_eq!(type1_c1[0].1, 4 * (2 * 8 + 1) - 4, "one layer's DOFs: 17 nodes × 4 minus the clamp");
        assert_eq!(type1_c1[1].1, type1_c1[0].1);
        if nu_steel == 0.0 {
            assert!(rel(type1_c1[1].0, type1_c1[0].0) < 1e-6, "{type1_c1:?}");
        }
    }
}

/// Large deflection: a slender cantilever (L/h = 100, ν = 0) under a tip force of fixed direction, α = PL²/EI = 3,
/// 16 elements, 20 load steps, against the inextensible elastica ([`elastica_tip`]: u/L = 0.2545, v/L = 0.6032);
/// axial extension and shear are O((h/L)²) = 1e-4 here. Tolerance 5e-4 of L on both components.
#[test]
fn large_deflection_matches_the_elastica() {
    let (l, h, w): (f64, f64, f64) = (1.0, 0.01, 0.01);
    let ei = E * w * h * h * h / 12.0;
    let steel = [(h, Material::svk("steel", E, 0.0, 7800.0).with_plane(Plane::Stress))];
    let report = run(&cantilever(true, l, w, 16, &steel, [0.0, -3.0 * ei / (l * l)]).load_steps(20));
    let (u, v) = elastica_tip(3.0);
    let d = &report.probes[0].displacement;
    println!("tip/L ({:.6}, {:.6}), elastica ({:.6}, {:.6})", -d[0] / l, -d[1] / l, u, v);
    assert!((-d[0] / l - u).abs() < 5e-4 && (-d[1] / l - v).abs() < 5e-4, "{d:?} vs ({u}, {v})");
}

/// Curved reference: a quarter-circle cantilever (R = 0.5, h = 0.01, R/h = 50, ν = 0) under a small tip force,
/// on the general-geometry kernel, against Castigliano's theorem ([`curved_cantilever_tip`], bending, axial and
/// shear flexibility, κ = 5/6). Tolerance 1% of |δ| at 16 elements; the unloaded curved body stays put (1e-12 R).
#[test]
fn quarter_circle_matches_castigliano() {
    use std::f64::consts::PI;
    let (r, h, w): (f64, f64, f64) = (0.5, 0.01, 0.01);
    let steel = Material::svk("steel", 2.07e11, 0.0, 7800.0).with_plane(Plane::Stress);
    let (ei, ea, kga) = (2.07e11 * w * h.powi(3) / 12.0, 2.07e11 * w * h, 5.0 / 6.0 * 0.5 * 2.07e11 * w * h);
    let p = 1e-4 * ei / (r * r);
    let arc = 0.5 * PI * r;
    for force in [[p, 0.0], [0.0, p], [0.0, 0.0]] {
        let reference = curved_cantilever_tip(r, 0.5 * PI, ei, ea, kga, force);
        let mut problem = Problem::beam2d3q(arc, w, 16)
            .curved(r)
            .layer(h, steel.clone())
            .clamp(Boundary::XStart)
            .probe("tip", [arc, 0.0]);
        problem.loads = vec![Load::Point { at: vec![arc, 0.0], force: force.to_vec() }];
        let report = run(&problem);
        assert_eq!(report.kernel_name, "beam2d3q-svk_aniso-poisson_split-L1-general");
        let d = &report.probes[0].displacement;
        let size = reference[0].hypot(reference[1]);
        if size == 0.0 {
            assert!(d[0].hypot(d[1]) < 1e-12 * r, "unloaded: {d:?}");
            continue;
        }
        let err = (d[0] - reference[0]).hypot(d[1] - reference[1]) / size;
        println!("F = {force:?}: tip {d:?}, Castigliano {reference:?}, error {err:.2e}");
        assert!(err < 1e-2, "F = {force:?}: error {err}");
    }
}
