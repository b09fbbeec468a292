//! Beam2D12 with ν ≠ 0: the Poisson split (`integration = "poisson_split"`, the beam2d default) against beam
//! theory, and the Poisson locking of `full` (issue #10). Each test states its reference and tolerance.
//!
//! Beam theory has σ22 = 0 in bending: the axial modulus is E in plane stress and E/(1 − ν²) in plane strain
//! (ε33 = 0). The element's r_y is constant through the thickness, so with `full` its thickness strain cannot
//! follow the linear-in-y contraction of bending and a bent section is as stiff as C11 of the planar law
//! (E/(1 − ν²), resp. E(1 − ν)/((1 + ν)(1 − 2ν))): Poisson locking.

mod common;

use common::{rel, timoshenko_tip_deflection, transformed_section_ei};
use laminate_ancf::report::Report;
use laminate_ancf::{
    Boundary, Connection, Continuity, Integration, LayerElements, Load, Material, Plane, Problem, solve,
};

const E: f64 = 2.0e11;
const NU: f64 = 0.3;
const L: f64 = 1.0;
const W: f64 = 0.01;
const ELEMENTS: usize = 32;

fn solve_tip(problem: &Problem) -> [f64; 2] {
    let report: Report = solve(problem).expect("solves").into_report();
    let d = &report.probes[0].displacement;
    [d[0], d[1]]
}

/// A clamped cantilever of `layers` (thickness, material) bottom to top, `integration`, tip force `force` at
/// (L, 0) with a probe there.
fn cantilever(layers: &[(f64, Material)], integration: Integration, force: [f64; 2]) -> Problem {
    let mut p = Problem::beam2d(L, W, ELEMENTS).integration(integration);
    for (h, m) in layers {
        p = p.layer(*h, m.clone());
    }
    let mut p = p.clamp(Boundary::XStart).probe("tip", [L, 0.0]);
    p.loads = vec![Load::Point { at: vec![L, 0.0], force: force.to_vec() }];
    p
}

/// The beam-theory modulus of an isotropic layer: E (plane stress), E/(1 − ν²) (plane strain).
fn beam_modulus(e: f64, nu: f64, plane: Plane) -> f64 {
    match plane {
        Plane::Stress => e,
        Plane::Strain => e / (1.0 - nu * nu),
    }
}

/// One steel-like layer, ν = 0.3, plane stress and plane strain, thin (L/h = 100) and moderately thick
/// (L/h = 10), 32 elements, small tip force (δ/L ≈ 1e-4, linear range).
/// Reference: Timoshenko δ = PL³/3E'I + PL/(κGA), E' the beam modulus above, G = E/(2(1 + ν)), κ = 5/6; the shear
/// term is 8e-5 of the bending one at L/h = 100 and 0.8% at L/h = 10, where the element's own shear and
/// thickness-stretch modes also differ from Timoshenko's κ: tolerance 0.5% (thin, as the ν = 0 test of
/// tests/beam2d_validation.rs) and 1.5% (thick). `full` must be off by more than 5% (it locks: 0.910 and 0.816
/// of the reference), so the test can fail.
#[test]
fn bending_at_nu_03_matches_beam_theory_in_plane_stress_and_strain() {
    for plane in [Plane::Stress, Plane::Strain] {
        for (h, tolerance) in [(0.01, 5e-3), (0.1, 1.5e-2)] {
            let e_beam = beam_modulus(E, NU, plane);
            let i = W * h * h * h / 12.0;
            let p = 3.0 * e_beam * i * 1e-4 / L.powi(3);
            let g = E / (2.0 * (1.0 + NU));
            let reference = timoshenko_tip_deflection(p, L, e_beam, i, 5.0 / 6.0, g, W * h);
            let steel = [(h, Material::svk("steel", E, NU, 7800.0).with_plane(plane))];
            let split = -solve_tip(&cantilever(&steel, Integration::PoissonSplit, [0.0, -p]))[1];
            let full = -solve_tip(&cantilever(&steel, Integration::Full, [0.0, -p]))[1];
            println!(
                "{plane:?}, L/h = {}: poisson_split {:.5} of Timoshenko, full {:.5} (PL³/3E'I: {:.5}, {:.5})",
                L / h,
                split / reference,
                full / reference,
                split / (p * L.powi(3) / (3.0 * e_beam * i)),
                full / (p * L.powi(3) / (3.0 * e_beam * i)),
            );
            assert!(rel(split, reference) < tolerance, "{plane:?} h {h}: split {split:e} vs {reference:e}");
            assert!(full < 0.95 * reference, "{plane:?} h {h}: full {full:e} does not lock (reference {reference:e})");
        }
    }
}

/// With ν = 0 the split is `full` (Dv = 0, D0 = C): the kernels agree to round-off (the generic kernel's unit
/// test `poisson_split_against_full` asserts force and energy to 1e-12), and a solve to 1e-10 relative — the
/// Newton increment test stops at 1e-10 of the update (ARCHITECTURE.md §12), so two runs whose iterates differ
/// by round-off converge that close (measured 8e-12). So the ν = 0 results of the other tests are unchanged by
/// the default beyond the solver's convergence tolerance.
#[test]
fn split_equals_full_at_nu_zero() {
    let steel = [(0.01, Material::svk("steel", E, 0.0, 7800.0))];
    let p = 3.0 * E * W * 1e-6 / 12.0 * 1e-4;
    let a = solve_tip(&cantilever(&steel, Integration::PoissonSplit, [0.0, -p]).tolerance(1e-12));
    let b = solve_tip(&cantilever(&steel, Integration::Full, [0.0, -p]).tolerance(1e-12));
    assert!(rel(a[1], b[1]) < 1e-10 && (a[0] - b[0]).abs() <= 1e-10 * b[1].abs(), "{a:?} vs {b:?}");
}

/// Pure tension, ν = 0.3: N L / (E' A) with E' = E (plane stress) and E/(1 − ν²) (plane strain, σ22 = 0, ε33 = 0):
/// a strain uniform through the thickness sees D0 + Dv = C, whose free thickness strain condenses to E'. Strain
/// 1e-6. The clamp holds r_y at x = 0, so the end section cannot contract and the bar is slightly stiff near it
/// (measured 0.42–0.47% over the whole bar at 32 elements, the same on both rules): tolerance 1% against NL/E'A, and
/// the split equals `full` to 1e-9 (the state is uniform through the thickness).
#[test]
fn tension_matches_ea() {
    for plane in [Plane::Stress, Plane::Strain] {
        let h = 0.01;
        let e_beam = beam_modulus(E, NU, plane);
        let n = 1e-6 * e_beam * W * h;
        let steel = [(h, Material::svk("steel", E, NU, 7800.0).with_plane(plane))];
        let reference = n * L / (e_beam * W * h);
        let tension = |integration| solve_tip(&cantilever(&steel, integration, [n, 0.0]).tolerance(1e-12))[0];
        let (split, full) = (tension(Integration::PoissonSplit), tension(Integration::Full));
        println!("{plane:?} tension: poisson_split {:.8}, full {:.8} of NL/E'A", split / reference, full / reference);
        assert!(rel(split, reference) < 1e-2, "{plane:?}: {split:e} vs {reference:e}");
        assert!(rel(split, full) < 1e-9, "{plane:?}: split {split:e} vs full {full:e}");
    }
}

/// Layers with different E and ν: symmetric [steel ν = 0.3 / core ν = 0.45 / steel ν = 0.3] (3 + 4 + 3 mm, core
/// E = 7e10) in plane stress and plane strain. Reference: the transformed section (Gere & Timoshenko §6.2) with each
/// layer's beam modulus E_k resp. E_k/(1 − ν_k²) (σ22 = 0 in every layer), PL³/3EI plus the Timoshenko shear term
/// with the thickness-averaged G, κ = 5/6 (0.03% at L/h = 100). Every layout whose layers can contract on their
/// own or share one sampling line is close: type 1 C1 (the combined element: all layers' Dv on the laminate
/// mid-line, where bending strain vanishes for a symmetric section; tolerance 0.5%, measured 0.03%), type 1 C0 (the
/// C0 column: each layer has its own r_y) and type 2 C0 (separate layers, own r_y): tolerance 1%, measured 0.25–0.52%
/// too stiff — the zig-zag C0 kinematics is not the transformed section's (not investigated further). Type 2 C1 ties the layers'
/// r_y, so they share one thickness stretch while each samples its Poisson part on its own centre line, off the
/// neutral axis: it locks partly (between the split and `full`, asserted), as separate layers do for BE24 and
/// Plate48. `full` on the combined element locks (more than 5% off).
#[test]
fn laminate_with_different_poisson_ratios_matches_the_transformed_section() {
    let layup = |plane: Plane| {
        let steel = Material::svk("steel", E, 0.3, 7800.0).with_plane(plane);
        let core = Material::svk("core", 7.0e10, 0.45, 2700.0).with_plane(plane);
        vec![(0.003, steel.clone()), (0.004, core), (0.003, steel)]
    };
    for plane in [Plane::Stress, Plane::Strain] {
        let layers = layup(plane);
        let moduli: Vec<(f64, f64)> = [(0.003, E, 0.3), (0.004, 7.0e10, 0.45), (0.003, E, 0.3)]
            .iter()
            .map(|&(h, e, nu)| (h, beam_modulus(e, nu, plane)))
            .collect();
        let (ei, _) = transformed_section_ei(&moduli, W);
        let ga: f64 = [(0.003, E, 0.3), (0.004, 7.0e10, 0.45), (0.003, E, 0.3)]
            .iter()
            .map(|&(t, e, nu)| t * e / (2.0 * (1.0 + nu)))
            .sum::<f64>()
            * W;
        let p = 3.0 * ei * 1e-4 / L.powi(3);
        let reference = p * L.powi(3) / (3.0 * ei) + p * L / (5.0 / 6.0 * ga);
        let base = cantilever(&layers, Integration::PoissonSplit, [0.0, -p]);
        let layouts = [
            ("type 1 C1 combined", Connection::Type1, Continuity::C1, LayerElements::Auto, Some(5e-3)),
            ("type 1 C0 column", Connection::Type1, Continuity::C0, LayerElements::Auto, Some(1e-2)),
            ("type 2 C0", Connection::Type2, Continuity::C0, LayerElements::Auto, Some(1e-2)),
            ("type 2 C1", Connection::Type2, Continuity::C1, LayerElements::Auto, None),
        ];
        let full = -solve_tip(&cantilever(&layers, Integration::Full, [0.0, -p]))[1];
        println!("{plane:?} laminate: full (type 1 C1) {:.5} of the transformed section", full / reference);
        assert!(full < 0.95 * reference, "{plane:?}: full {full:e} does not lock");
        for (name, connection, continuity, layer_elements, exact) in layouts {
            let problem = base.clone().connection(connection).continuity(continuity).layer_elements(layer_elements);
            let d = -solve_tip(&problem)[1];
            println!("{plane:?} laminate, {name}: poisson_split {:.5} of the transformed section", d / reference);
            if let Some(tolerance) = exact {
                assert!(rel(d, reference) < tolerance, "{plane:?} {name}: {d:e} vs {reference:e}");
            } else {
                assert!(
                    d < reference && d > full,
                    "{plane:?} {name}: {d:e} not between full {full:e} and {reference:e}"
                );
            }
        }
    }
}

/// An unsymmetric laminate [steel ν = 0.3 / soft E = 7e10, ν = 0.45] (5 + 5 mm) on the combined
/// element, plane stress: the neutral axis is off the mid-line where the split samples the Poisson part, and the
/// layers share one thickness stretch, so the element's tension–bending coupling differs from laminate theory by
/// (Σ h C12)²/Σ h C22 against Σ h C12²/C22 (ARCHITECTURE.md §9.3). Reference: the transformed section as above
/// (shear term included). Tolerance 1% (measured below 0.3%); `full` locks (more than 5% off).
#[test]
fn unsymmetric_laminate_is_close_to_the_transformed_section() {
    let steel = Material::svk("steel", E, 0.3, 7800.0);
    let soft = Material::svk("soft", 7.0e10, 0.45, 2700.0);
    let layers = vec![(0.005, steel), (0.005, soft)];
    let (ei, _) = transformed_section_ei(&[(0.005, E), (0.005, 7.0e10)], W);
    let ga = (0.005 * E / 2.6 + 0.005 * 7.0e10 / 2.9) * W;
    let p = 3.0 * ei * 1e-4 / L.powi(3);
    let reference = p * L.powi(3) / (3.0 * ei) + p * L / (5.0 / 6.0 * ga);
    let split = -solve_tip(&cantilever(&layers, Integration::PoissonSplit, [0.0, -p]))[1];
    let full = -solve_tip(&cantilever(&layers, Integration::Full, [0.0, -p]))[1];
    println!(
        "unsymmetric laminate: poisson_split {:.5}, full {:.5} of the transformed section",
        split / reference,
        full / reference
    );
    assert!(rel(split, reference) < 1e-2, "split {split:e} vs {reference:e}");
    assert!(full < 0.95 * reference, "full {full:e}");
}
