//! Where the models of a nearly incompressible laminate fail, each asserting that the failure is detected and
//! reported in words rather than returned as a plausible number:
//!
//! - C1 continuity with a nearly incompressible material (the paper's warning): a converged, locked answer,
//!   announced by an UNRELIABLE notice naming `body.continuity`;
//! - Newton failure at a very large load on a soft material: an error naming the load factor of the failed
//!   increment and the last converged one;
//! - hourglass modes of `reduced` with a hyperelastic law: counted (`zero_energy_modes` > 0) and flagged.
//!
//! The beam is the paper's study of `tests/hyperelastic.rs` (BE24 rubber cantilever, L = 1 m, h = w = 0.1 m,
//! clamped at x = 0, self-weight ρ = 1100 kg/m³, g = 9.81 m/s², Neo-Hookean μ = 9.0e5 Pa, κ = 4.5e8 Pa, 16
//! elements). Reference: its plane-strain elastica, 0.39317 m (computed and asserted in `tests/hyperelastic.rs`,
//! `paper_cantilever_locking_and_remedies`, where C0 / `fbar` with 4 layers is within 3% of it).

use laminate_ancf::runtime::kernel::Integration;
use laminate_ancf::{Boundary, Connection, Continuity, Error, Material, Problem, Solution, solve};

/// The plane-strain elastica tip deflection of the paper's cantilever (`tests/hyperelastic.rs`, `reference`).
const REFERENCE_TIP: f64 = 0.39317;

/// The paper's cantilever with `layers` equal Neo-Hookean layers (μ, κ), gravity `g` (m/s²), connection type 2.
fn cantilever(continuity: Continuity, integration: Integration, layers: usize, elements: usize, g: f64) -> Problem {
    let rubber = Material::neo_hookean("rubber", 9.0e5, 4.5e8, 1100.0);
    let mut p = Problem::beam3d(1.0, 0.1, elements)
        .connection(Connection::Type2)
        .continuity(continuity)
        .integration(integration);
    for _ in 0..layers {
        p = p.layer(0.1 / layers as f64, rubber.clone());
    }
    p.clamp(Boundary::XStart).gravity([0.0, -g, 0.0]).probe("tip", [1.0, 0.0, 0.0]).load_steps(10)
}

fn tip(s: &Solution) -> f64 {
    -s.probe("tip").expect("tip probe").displacement[1]
}

/// C1 ties every layer's normal gradient, so the section has one thickness stretch per element: with κ/μ = 500
/// the laminate locks whatever the integration. Measured (4 layers): `full`, `sri`, `fbar` all 2.4% of the
/// reference (−97.5%), where C0 / `fbar` is −0.1%. Newton converges (40 iterations, tangent condition ≈ 1e9 —
/// below 1/ε, so the diagnostics see nothing): the failure is a wrong number, so the run must say so. Asserted:
/// C1 below 10% of the reference with an UNRELIABLE notice naming `body.continuity` for every scheme; the C0 /
/// `fbar` laminate within 3% of it and without any such notice.
#[test]
fn c1_continuity_with_a_nearly_incompressible_material_locks_and_says_so() {
    for integration in [Integration::Full, Integration::Sri, Integration::Fbar] {
        let s = solve(&cantilever(Continuity::C1, integration, 4, 16, 9.81)).unwrap_or_else(|e| panic!("{e}"));
        let d = tip(&s);
        assert!(d < 0.1 * REFERENCE_TIP, "C1 {integration}: {d} did not lock (reference {REFERENCE_TIP})");
        let notice = s.notices().iter().find(|n| n.contains("body.continuity"));
        let notice = notice.unwrap_or_else(|| panic!("C1 {integration}: no notice in {:?}", s.notices()));
        assert!(notice.starts_with("UNRELIABLE") && notice.contains("locks"), "{notice}");
        assert!(notice.contains("rubber") && notice.contains("κ/μ = 500"), "{notice}");
    }
    let s = solve(&cantilever(Continuity::C0, Integration::Fbar, 4, 16, 9.81)).unwrap_or_else(|e| panic!("{e}"));
    let d = tip(&s);
    assert!((d / REFERENCE_TIP - 1.0).abs() < 0.03, "C0 fbar: {d} vs {REFERENCE_TIP}");
    assert!(!s.notices().iter().any(|n| n.contains("κ/μ")), "C0 fbar: {:?}", s.notices());
}

/// The other nearly-incompressible models that return a converged wrong number carry a notice too (the same
/// study, measured in `tests/hyperelastic.rs`): one layer (`full` −97.6%, `fbar` +84.5%), `full` on C0 layers
/// (−87% with 4), `sri` on C0 layers (−31% with 4). The notices are decided from the problem, before the solve;
/// checked through `Problem::notices` (no solve needed).
#[test]
fn other_locking_models_are_announced() {
    let cases = [
        (Continuity::C0, Integration::Full, 1, "body.layers", true),
        (Continuity::C0, Integration::Fbar, 1, "body.layers", true),
        (Continuity::C0, Integration::Full, 4, "body.integration", true),
        (Continuity::C0, Integration::Sri, 4, "body.integration", false),
    ];
    for (continuity, integration, layers, key, unreliable) in cases {
        let notices = cantilever(continuity, integration, layers, 16, 9.81).notices();
        let notice = notices.iter().find(|n| n.contains("κ/μ = 500"));
        let notice = notice.unwrap_or_else(|| panic!("{integration} L{layers}: no notice in {notices:?}"));
        assert!(notice.contains(key) && notice.contains("fbar"), "{notice}");
        assert_eq!(notice.starts_with("UNRELIABLE"), unreliable, "{notice}");
    }
    // A compressible rubber (κ/μ = 10, ν ≈ 0.45) locks little: no notice.
    let soft = Problem::beam3d(1.0, 0.1, 16)
        .continuity(Continuity::C1)
        .layer(0.05, Material::neo_hookean("foam", 9.0e5, 9.0e6, 100.0))
        .layer(0.05, Material::neo_hookean("foam", 9.0e5, 9.0e6, 100.0))
        .clamp(Boundary::XStart);
    assert!(!soft.notices().iter().any(|n| n.contains("κ/μ")), "{:?}", soft.notices());
}

/// The paper's rubber beam under 1000 g (self-weight × 1000: the beam would hang nearly straight down; the
/// simple load-stepped Newton without arc length cannot follow it): the solve stops with an error naming the
/// load factor of the failed increment and the last converged load factor, never with a number. Asserted: the
/// error is `NoConvergence` at a load factor below 1 (or an inverted element at an accepted load factor below
/// 1), its message names "load factor", and the last converged load factor it names lies in [0, failed).
#[test]
fn newton_failure_at_a_very_large_load_names_the_load_factor() {
    let p = cantilever(Continuity::C0, Integration::Fbar, 2, 8, 9.81e3);
    match solve(&p) {
        Err(e @ Error::NoConvergence { .. }) => {
            let message = e.to_string();
            let Error::NoConvergence { load_factor, reason } = e else { unreachable!() };
            assert!(load_factor < 1.0, "{message}");
            assert!(message.contains(&format!("static solve failed at load factor {load_factor:.6}")), "{message}");
            let marker = "the last converged load factor is ";
            let at = reason.find(marker).unwrap_or_else(|| panic!("no last converged load factor: {message}"));
            let reached: f64 = reason[at + marker.len()..]
                .split_whitespace()
                .next()
                .and_then(|v| v.parse().ok())
                .unwrap_or_else(|| panic!("unparsable load factor: {message}"));
            assert!((0.0..load_factor).contains(&reached), "{message}");
            println!("{message}");
        }
        Err(e @ Error::Inverted { .. }) => {
            let message = e.to_string();
            let Error::Inverted { load_factor, .. } = e else { unreachable!() };
            assert!(load_factor < 1.0 && message.contains("load factor"), "{message}");
            println!("{message}");
        }
        Err(other) => panic!("unexpected error: {other}"),
        Ok(s) => panic!("1000 g converged: tip {:?}", s.probe("tip").map(|p| p.displacement.clone())),
    }
}

/// `reduced` with a hyperelastic law (BE24 2 × 1 × 1 points per layer): the clamped rubber cantilever, 1 and 2
/// C0 layers. At the reference state (a modal analysis: no solve needed) its hourglass modes are counted,
/// `zero_energy_modes` > 0 beyond the free rigid-body modes (the clamp leaves none), with an UNRELIABLE notice;
/// the inertia count equals the count of the computed eigenvalues of every mode.
/// The static solve that depends on them either returns flagged the same way, or fails with an error in words
/// (measured for 1 layer: "the first Newton correction … is 9.4e9 times the model's size … not fully
/// supported"; also accepted: a singular tangent, Newton stalling or diverging, an element folded inside out).
/// Either way no unflagged number comes out.
#[test]
fn hourglass_modes_of_reduced_hyperelastic_elements_are_detected_and_flagged() {
    for layers in [1, 2] {
        let modal = solve(&cantilever(Continuity::C0, Integration::Reduced, layers, 16, 9.81).modal(3))
            .unwrap_or_else(|e| panic!("reduced L{layers} modal: {e}"));
        let z = modal.diagnostics().zero_energy_modes.expect("zero-energy modes computed");
        assert!(z.count > 0 && z.free_rigid_modes == 0, "reduced L{layers}: {z:?}");
        let flagged = modal.notices().iter().any(|n| n.starts_with("UNRELIABLE") && n.contains("zero-energy"));
        assert!(flagged, "reduced L{layers}: {:?}", modal.notices());
        // Three modes do not reach past the hourglass modes, so the diagnostics count them by the inertia of
        // K − τM; the computed eigenvalues of every mode (dense for one layer, the subspace iteration for two)
        // must count the same.
        assert_eq!(z.method.name(), "inertia", "reduced L{layers}: {z:?}");
        let every = solve(&cantilever(Continuity::C0, Integration::Reduced, layers, 16, 9.81).modal(1000))
            .unwrap_or_else(|e| panic!("reduced L{layers} modal, every mode: {e}"));
        let counted = every.diagnostics().zero_energy_modes.expect("zero-energy modes computed");
        assert_ne!(counted.method.name(), "inertia", "reduced L{layers}: {counted:?}");
        assert_eq!(counted.count, z.count, "reduced L{layers}: {counted:?} against {z:?}");
        println!("reduced L{layers}: {} zero-energy modes by inertia and by {}", z.count, counted.method.name());
        match solve(&cantilever(Continuity::C0, Integration::Reduced, layers, 16, 9.81)) {
            Ok(s) => {
                let z = s.diagnostics().zero_energy_modes.expect("zero-energy modes computed");
                assert!(z.count > 0, "reduced L{layers}: {z:?}");
                assert_eq!(z.free_rigid_modes, 0, "the clamp holds every rigid-body mode");
                let flagged = s.notices().iter().any(|n| n.starts_with("UNRELIABLE") && n.contains("zero-energy"));
                assert!(flagged, "reduced L{layers}: {:?}", s.notices());
                println!("reduced L{layers}: {} zero-energy modes, tip {:.4} m (flagged)", z.count, tip(&s));
            }
            Err(e) => {
                let err = e.to_string();
                let words = ["singular", "did not converge", "diverged", "inside out", "not fully supported"];
                assert!(words.iter().any(|w| err.contains(w)), "reduced L{layers}: {err}");
                println!("reduced L{layers}: fails: {err}");
            }
        }
    }
}
