//! Beam3D3Q, the three-node quadratic spatial beam (ARCHITECTURE.md §5.6), against beam theory, Saint-Venant
//! torsion, the elastica, Castigliano's curved cantilever and BE24. Each test states its reference, source and
//! tolerance; the measured numbers are printed (`--nocapture`).

mod common;

use common::{
    BEAM_LAYOUTS, convergence, convergence_order, curved_cantilever_tip, elastica_tip, rectangle_torsion_constant, rel,
    timoshenko_tip_deflection, transformed_section_ei,
};
use laminate_ancf::report::Report;
use laminate_ancf::{Boundary, Continuity, Integration, Load, Material, Problem, run_scene, scene, solve};

const E: f64 = 2.0e11;

fn run(problem: &Problem) -> Report {
    solve(problem).unwrap_or_else(|e| panic!("{e}")).into_report()
}

/// Cowper's shear correction of a rectangle, κ = 10(1 + ν)/(12 + 11ν) (Cowper 1966), the factor the Poisson
/// split applies to the transverse shear moduli (as for BE24).
fn cowper(nu: f64) -> f64 {
    10.0 * (1.0 + nu) / (12.0 + 11.0 * nu)
}

/// A clamped cantilever (length `l`, width `b` along z, `layers` bottom to top along y) with `loads` and a
/// probe at (l, 0, 0), meshed with Beam3D3Q (`quadratic`) or BE24.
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

fn tip_torque(t: f64) -> Vec<Load> {
    vec![Load::Moment { at: Boundary::XEnd, moment: vec![t, 0.0, 0.0] }]
}

fn tip_rotation(report: &Report) -> [f64; 3] {
    let r = report.probes[0].rotation.as_ref().expect("beam3d3q probes report rotations");
    [r[0], r[1], r[2]]
}

/// Tip force along y and along z, one layer, L = 1, h = 0.02 (y), b = 0.03 (z), δ/L ≈ 1e-4, ν = 0 and 0.3.
/// Reference: Timoshenko δ = PL³/3EI + PL/(κGA) with Cowper's κ (Timoshenko & Gere; Cowper 1966), I = b h³/12
/// resp. h b³/12. The element's curvature is linear, so the tip-loaded cantilever's linear moment is exact and
/// 2 elements suffice: tolerance 1e-5 at 2 and 8 elements; the tip rotation against PL²/2EI (Euler–Bernoulli,
/// shear adds none) to 1e-5. With ν = 0.3 `full` locks (r_y, r_z are constant over the section): measured
/// 25.7% too stiff (BE24: 25.8%, tests/beam3d_validation.rs); asserted more than 20% too stiff.
#[test]
fn cantilever_matches_timoshenko_in_both_planes_at_nu_0_and_0_3() {
    let (l, h, b): (f64, f64, f64) = (1.0, 0.02, 0.03);
    for nu in [0.0, 0.3] {
        let g = E / (2.0 * (1.0 + nu));
        let steel = [(h, Material::svk("steel", E, nu, 7800.0))];
        for (dir, inertia) in [(1usize, b * h.powi(3) / 12.0), (2usize, h * b.powi(3) / 12.0)] {
            let p = 3.0 * E * inertia * 1e-4 / l.powi(3);
            let reference = timoshenko_tip_deflection(p, l, E, inertia, cowper(nu), g, b * h);
            let mut f = [0.0; 3];
            f[dir] = -p;
            for n in [2, 8] {
                let report = run(&cantilever(true, l, b, n, &steel, tip_force(l, f)));
                assert_eq!(report.kernel_name, "beam3d3q-svk_aniso-poisson_split-L1-prismatic");
                let got = -report.probes[0].displacement[dir];
                let theta = tip_rotation(&report);
                let (axis, sign) = if dir == 1 { (2, -1.0) } else { (1, 1.0) };
                let theta_ref = sign * p * l * l / (2.0 * E * inertia);
                let full = run(&cantilever(true, l, b, n, &steel, tip_force(l, f)).integration(Integration::Full));
                let locked = -full.probes[0].displacement[dir];
                println!(
                    "ν = {nu}, force along {}, {n} elements: split {:.8} of Timoshenko (rotation {:.8}), full {:.6}",
                    ["x", "y", "z"][dir],
                    got / reference,
                    theta[axis] / theta_ref,
                    locked / reference
                );
                assert!(rel(got, reference) < 1e-5, "ν = {nu}, dir {dir}, {n}: {got:e} vs {reference:e}");
                assert!(rel(theta[axis], theta_ref) < 1e-5, "rotation {theta:?} vs {theta_ref:e}");
                if nu > 0.0 {
                    assert!(locked < 0.8 * reference, "full does not lock: {locked:e} vs {reference:e}");
                }
            }
        }
    }
}

/// Axial pull P at the tip centroid, L = 1, h = 0.02, b = 0.03. ν = 0: every coordinate moves homogeneously,
/// so the element reproduces the St. Venant–Kirchhoff bar exactly: λ solves E λ(λ² − 1)/2 = P/A (the first
/// Piola stress of uniaxial SVK with ν = 0); tolerance 1e-10 at 1, 2 and 10 elements. ν = 0.3: the clamp holds
/// r_y, r_z at x = 0, so the section cannot contract there; the quadratic element resolves that boundary layer
/// (of length ~h, as in the continuum) instead of smearing it over one element as BE24 does, so the error does
/// not vanish with refinement but converges to the boundary layer's share: measured 3.8e-5, 1.5e-4, 8.8e-4,
/// 9.2e-4 (1, 2, 10, 20 elements) against the bar's PL/EA-type SVK value; asserted below 2e-3 and settling
/// (10 → 20 elements changes it by less than 10%).
#[test]
fn axial_pull_is_exact_at_nu_0_and_shows_the_clamp_boundary_layer_at_nu_0_3() {
    let (l, h, b): (f64, f64, f64) = (1.0, 0.02, 0.03);
    let p = E * h * b * 1e-3;
    let s = p / (h * b) / E;
    let mut lam: f64 = 1.0 + s;
    for _ in 0..50 {
        lam -= (0.5 * lam * (lam * lam - 1.0) - s) / (1.5 * lam * lam - 0.5);
    }
    let reference = (lam - 1.0) * l;
    for nu in [0.0, 0.3] {
        let steel = [(h, Material::svk("steel", E, nu, 7800.0))];
        let mut errors = Vec::new();
        for n in [1, 2, 10, 20] {
            let report = run(&cantilever(true, l, b, n, &steel, tip_force(l, [p, 0.0, 0.0])).tolerance(1e-13));
            let d = &report.probes[0].displacement;
            let err = rel(d[0], reference);
            println!(
                "axial pull, ν = {nu}, {n} elements: u = {:.12e}, SVK bar {reference:.12e}, error {err:.2e}",
                d[0]
            );
            assert!(d[1].abs() < 1e-12 * reference && d[2].abs() < 1e-12 * reference, "{d:?}");
            errors.push(err);
        }
        if nu == 0.0 {
            assert!(errors.iter().all(|&e| e < 1e-10), "{errors:?}");
        } else {
            assert!(errors.iter().all(|&e| e < 2e-3), "{errors:?}");
            assert!((errors[3] - errors[2]).abs() < 0.1 * errors[2], "not settling: {errors:?}");
        }
    }
}

/// Large deflection: a slender square cantilever (L/h = 100, ν = 0) under a tip force of fixed direction along
/// −y, α = PL²/EI = 3 and 10, 16 elements, 20 load steps, against the inextensible elastica ([`elastica_tip`],
/// Bisshopp & Drucker 1945: α = 10 gives u/L = 0.5550, v/L = 0.8106). Measured errors ≤ 6e-5 L; axial extension
/// and shear are O((h/L)²) = 1e-4 here. Tolerance 3e-4 of L on both components; no displacement along z.
#[test]
fn large_deflection_matches_the_elastica() {
    let (l, h): (f64, f64) = (1.0, 0.01);
    let i = h.powi(4) / 12.0;
    let steel = [(h, Material::svk("steel", E, 0.0, 7800.0))];
    for alpha in [3.0, 10.0] {
        let (u, v) = elastica_tip(alpha);
        let report =
            run(&cantilever(true, l, h, 16, &steel, tip_force(l, [0.0, -alpha * E * i / (l * l), 0.0])).load_steps(20));
        let d = &report.probes[0].displacement;
        println!("α = {alpha}: tip/L ({:.6}, {:.6}), elastica ({u:.6}, {v:.6})", -d[0] / l, -d[1] / l);
        assert!((-d[0] / l - u).abs() < 3e-4 && (-d[1] / l - v).abs() < 3e-4, "{d:?} vs ({u}, {v})");
        assert!(d[2].abs() < 1e-12 * l, "{d:?}");
    }
}

/// Convergence against BE24 at equal coordinates, on the race cantilever of issue #12 in 3D (L = 2, b = h = 0.1,
/// E = 2.07e11, ν = 0, tip force 3EI/L² along −y, 20 load steps, |δ| ≈ 0.6 L). Error of the tip deflection
/// against each element's own converged value (Beam3D3Q 32 elements; BE24 192). Measured (free coordinates:
/// error): Beam3D3Q 72: 2.4e-3, 144: 7.3e-5, 288: 8e-8; BE24 72: 2.9e-2, 144: 2.9e-3, 288: 5.1e-4, 576: 1.2e-4.
/// Asserted: Beam3D3Q's order from 4 to 8 elements ≥ 3.5 (measured 5.0), BE24's from 24 to 48 ≤ 2.6 (measured
/// 2.1); at equal coordinates Beam3D3Q more accurate by ≥ 10× at 72 and ≥ 1000× at 288; Beam3D3Q at 144
/// coordinates more accurate than BE24 at 576.
#[test]
fn converges_faster_than_be24_at_equal_coordinates() {
    let (l, b, h, e) = (2.0, 0.1, 0.1, 2.07e11);
    let f = 3.0 * e * (b * h * h * h / 12.0) / (l * l);
    let steel = [(h, Material::svk("steel", e, 0.0, 7800.0))];
    let tip = |quadratic: bool, n: usize| {
        let problem = cantilever(quadratic, l, b, n, &steel, tip_force(l, [0.0, -f, 0.0]));
        let r = run(&problem.load_steps(20).tolerance(1e-12));
        (r.probes[0].displacement[1], r.dofs)
    };
    let quadratic = convergence(|n| tip(true, n), &[4, 8, 16], 32);
    let be24 = convergence(|n| tip(false, n), &[6, 12, 24, 48], 192);
    println!("Beam3D3Q (elements, free coordinates, error): {quadratic:?}\nBE24: {be24:?}");
    for (q, c) in quadratic.iter().zip(&be24) {
        assert_eq!(q.1, c.1, "equal coordinates: {q:?} {c:?}");
    }
    let (oq, oc) = (convergence_order(quadratic[0], quadratic[1]), convergence_order(be24[2], be24[3]));
    println!("orders: Beam3D3Q 4→8 {oq:.2}, BE24 24→48 {oc:.2}");
    assert!(oq >= 3.5, "Beam3D3Q order {oq}");
    assert!(oc <= 2.6, "BE24 order {oc}");
    assert!(quadratic[0].2 * 10.0 < be24[0].2, "72 coordinates: {quadratic:?} vs {be24:?}");
    assert!(quadratic[2].2 * 1000.0 < be24[2].2, "288 coordinates: {quadratic:?} vs {be24:?}");
    assert!(quadratic[1].2 < be24[3].2, "Beam3D3Q at 144 vs BE24 at 576: {quadratic:?} vs {be24:?}");
}

/// Two layers (aluminium 5 mm under steel 5 mm, b = 0.01), L = 1, 8 elements, tip force along −y (δ/L ≈ 1e-4),
/// through every layout: connection type 1 (the combined element — 3 kernel regions with the neutral-axis
/// Poisson region; separate layer elements tied C1; C0, which runs separate layers: no C0 column kernel) and type
/// 2 (C1, C0). Reference: the transformed section (composite beam: Gere & Timoshenko §6.2, each layer's E)
/// PL³/3EI plus PL/Σ κ_k G_k A_k (Cowper's κ per layer).
///
/// * ν = 0: every layout within 1e-4 (measured ≤ 8e-6); the C1 routes have one layer's coordinates.
/// * ν = 0.3 / 0.33: the combined element within 1e-4 (measured 2e-7). Separate layer elements sample their
///   Poisson coupling on their own centre lines, off the neutral axis, and lock partly — C1 (shared r_y)
///   measured 0.765 of the reference, C0 0.925 — exactly as BE24's separate layers do (0.763, 0.918 at 32
///   elements): asserted below 0.98 and within 1% of BE24's ratio on the same route, so a change shows.
#[test]
fn two_layer_laminate_matches_the_composite_beam_in_every_layout() {
    let (l, w): (f64, f64) = (1.0, 0.01);
    for (nu_steel, nu_alu) in [(0.0, 0.0), (0.3, 0.33)] {
        let steel = Material::svk("steel", E, nu_steel, 7800.0);
        let alu = Material::svk("alu", 7.0e10, nu_alu, 2700.0);
        let layers = [(0.005, alu), (0.005, steel)];
        let (ei, _) = transformed_section_ei(&[(0.005, 7.0e10), (0.005, E)], w);
        let shear = |e: f64, nu: f64| cowper(nu) * e / (2.0 * (1.0 + nu));
        let kga = w * 0.005 * (shear(7.0e10, nu_alu) + shear(E, nu_steel));
        let p = 3.0 * ei * 1e-4 / l.powi(3);
        let reference = p * l.powi(3) / (3.0 * ei) + p * l / kga;
        let quadratic = cantilever(true, l, w, 8, &layers, tip_force(l, [0.0, -p, 0.0]));
        let be24 = cantilever(false, l, w, 32, &layers, tip_force(l, [0.0, -p, 0.0]));
        for (name, route) in BEAM_LAYOUTS {
            let report = run(&route.apply(quadratic.clone()));
            let ratio = -report.probes[0].displacement[1] / reference;
            let be24_ratio = -run(&route.apply(be24.clone())).probes[0].displacement[1] / reference;
            println!(
                "ν = {nu_steel}/{nu_alu}, {name}: {ratio:.6} of the composite beam (BE24 {be24_ratio:.6}), {} \
                 coordinates, {}",
                report.dofs, report.kernel_name
            );
            if route.continuity == Continuity::C1 {
                assert_eq!(report.dofs, 9 * (2 * 8 + 1) - 9, "one layer's coordinates: 17 nodes × 9 minus the clamp");
            }
            if nu_steel > 0.0 && name != "type1 C1 combined" {
                assert!(ratio < 0.98, "{name}: separate layers no longer lock partly: {ratio}");
                assert!((ratio - be24_ratio).abs() < 0.01, "{name}: {ratio} vs BE24 {be24_ratio}");
            } else {
                assert!((ratio - 1.0).abs() < 1e-4, "ν = {nu_steel}, {name}: {ratio}");
            }
        }
    }
}

/// Torsion — a known limitation, measured and kept visible. Tip torque T, L = 1, ν = 0.3, 2 and 8 elements,
/// against Saint-Venant θ = TL/GJ (J of the rectangle from the series of Timoshenko & Goodier §109: 0.1406 a⁴
/// for a square, 0.2287 b h³ at 2:1). The section field r_y, r_z is linear, so the section cannot warp: the
/// element's torsion stiffness is κ G I_p (I_p = b h (b² + h²)/12, κ = Cowper's shear correction that the
/// Poisson split puts on the transverse shears) — coincidentally within 1% of G J for the square, 35% too stiff
/// at 2:1, and with `full` (no κ) G I_p: 18.5% / 81% too stiff. Measured twist / Saint-Venant: square 0.9927
/// (split), 0.8435 (full); 2:1 0.650 (split), 0.553 (full), independent of the mesh (the same as BE24's). Asserted:
/// the twist equals the no-warping value θ = TL/(κ G I_p) (resp. TL/(G I_p)) to 1% — so the error against
/// Saint-Venant is exactly the missing warping — and the 2:1 twist is more than 30% short of Saint-Venant's; the
/// torque causes no bending rotation and no transverse displacement.
#[test]
fn torsion_lacks_warping_measured_against_saint_venant() {
    let (l, a, nu): (f64, f64, f64) = (1.0, 0.05, 0.3);
    let g = E / (2.0 * (1.0 + nu));
    for (h, b) in [(a, a), (a, 2.0 * a)] {
        let j = rectangle_torsion_constant(b, h);
        let ip = b * h * (b * b + h * h) / 12.0;
        let t = g * j * 1e-4 / l;
        let saint_venant = t * l / (g * j);
        let steel = [(h, Material::svk("steel", E, nu, 7800.0))];
        for (integration, kappa) in [(Integration::PoissonSplit, cowper(nu)), (Integration::Full, 1.0)] {
            let no_warping = t * l / (kappa * g * ip);
            for n in [2, 8] {
                let problem = cantilever(true, l, b, n, &steel, tip_torque(t)).integration(integration);
                let report = run(&problem);
                let (th, d) = (tip_rotation(&report), &report.probes[0].displacement);
                println!(
                    "torque, {h} × {b}, {integration:?}, {n} elements: twist {:.4} of Saint-Venant, {:.4} of \
                     T L/(κ G I_p)",
                    th[0] / saint_venant,
                    th[0] / no_warping
                );
                assert!(rel(th[0], no_warping) < 1e-2, "{th:?} vs {no_warping:e}");
                assert!(th[1].abs() < 1e-9 * th[0] && th[2].abs() < 1e-9 * th[0], "{th:?}");
                assert!(d[1].abs() < 1e-9 * l * th[0] && d[2].abs() < 1e-9 * l * th[0], "{d:?}");
                if b > h {
                    assert!(th[0] < 0.7 * saint_venant, "2:1 twist {th:?} vs Saint-Venant {saint_venant:e}");
                }
            }
        }
    }
}

/// Curved reference: a quarter-circle cantilever in the x–y plane (R = 0.5, h = 0.01, b = 0.01, ν = 0) under a
/// small in-plane tip force, on the general-geometry kernel, against Castigliano's theorem
/// ([`curved_cantilever_tip`]: bending, axial and shear flexibility, κ = 5/6). Tolerance 1% of |δ| at 16
/// elements; the unloaded curved body stays put (1e-12 R).
#[test]
fn quarter_circle_matches_castigliano() {
    use std::f64::consts::PI;
    let (r, h, w): (f64, f64, f64) = (0.5, 0.01, 0.01);
    let e = 2.07e11;
    let steel = Material::svk("steel", e, 0.0, 7800.0);
    let (ei, ea, kga) = (e * w * h.powi(3) / 12.0, e * w * h, 5.0 / 6.0 * 0.5 * e * w * h);
    let p = 1e-4 * ei / (r * r);
    let arc = 0.5 * PI * r;
    for force in [[p, 0.0], [0.0, p], [0.0, 0.0]] {
        let reference = curved_cantilever_tip(r, 0.5 * PI, ei, ea, kga, force);
        let mut problem = Problem::beam3d3q(arc, w, 16)
            .curved(r)
            .layer(h, steel.clone())
            .clamp(Boundary::XStart)
            .probe("tip", [arc, 0.0, 0.0]);
        problem.loads = vec![Load::Point { at: vec![arc, 0.0, 0.0], force: vec![force[0], force[1], 0.0] }];
        let report = run(&problem);
        assert_eq!(report.kernel_name, "beam3d3q-svk_aniso-poisson_split-L1-general");
        let d = &report.probes[0].displacement;
        let size = reference[0].hypot(reference[1]);
        if size == 0.0 {
            assert!(d.iter().all(|v| v.abs() < 1e-12 * r), "unloaded: {d:?}");
            continue;
        }
        let err = (d[0] - reference[0]).hypot(d[1] - reference[1]) / size;
        println!("F = {force:?}: tip {d:?}, Castigliano {reference:?}, error {err:.2e}");
        assert!(err < 1e-2, "F = {force:?}: error {err}");
        assert!(d[2].abs() < 1e-9 * size, "out of plane: {d:?}");
    }
}

/// The scene of `scenes/spatial_cantilever_3q.toml` (the contract `element = "beam3d3q"`) runs on the generated
/// default kernel; its tip deflection in both planes is the cantilever of the first test (Timoshenko, tolerance
/// 1e-3: δ/L ≈ 3e-3 in both planes plus the twist, so geometric nonlinearity enters at that level: measured 1e-4
/// along y, 4e-4 along z), and its twist is the no-warping value T L/(κ G I_p) to 5% (measured +2.6%: the tip
/// section also turns by 4.6e-3 rad in bending, which the small-rotation measure and the coupling of twist and
/// bending shift at that level) — 35% short of Saint-Venant's.
#[test]
fn the_scene_runs_and_matches_beam_theory() {
    let text = include_str!("../scenes/spatial_cantilever_3q.toml");
    let problem = scene::load_str(text, "spatial_cantilever_3q.toml").expect("the scene loads");
    let report = run_scene(&problem, "spatial_cantilever_3q.toml").expect("the scene runs");
    assert_eq!(report.kernel_name, "beam3d3q-svk_aniso-poisson_split-L1-prismatic");
    let (l, h, b, e, nu) = (2.0, 0.1, 0.05, 2.07e11, 0.3);
    let g = e / (2.0 * (1.0 + nu));
    let d = &report.probes[0].displacement;
    let dy = timoshenko_tip_deflection(2000.0, l, e, b * h * h * h / 12.0, cowper(nu), g, b * h);
    let dz = timoshenko_tip_deflection(500.0, l, e, h * b * b * b / 12.0, cowper(nu), g, b * h);
    let twist = 100.0 * l / (cowper(nu) * g * b * h * (b * b + h * h) / 12.0);
    let th = tip_rotation(&report);
    println!("scene: tip {d:?} vs (−{dy:e}, {dz:e}); twist {:.4} of the no-warping value", th[0] / twist);
    assert!(rel(-d[1], dy) < 1e-3 && rel(d[2], dz) < 1e-3, "{d:?}");
    assert!(rel(th[0], twist) < 5e-2, "{th:?}");
    let saint_venant = 100.0 * l / (g * rectangle_torsion_constant(b, h));
    assert!(th[0] < 0.7 * saint_venant, "{th:?} vs Saint-Venant {saint_venant:e}");
}

/// Bad input names its place: the unknown element lists `beam3d3q`; `plane` is refused on a spatial beam; the
/// C0 combined element (a column kernel) does not exist for it; `sri` needs a hyperelastic law; a probe outside
/// the width is refused.
#[test]
fn bad_input_names_the_key() {
    let base = include_str!("../scenes/spatial_cantilever_3q.toml");
    let fails = |from: &str, to: &str| -> String {
        assert!(base.contains(from), "the scene lacks {from:?}");
        let text = base.replacen(from, to, 1);
        let outcome = scene::load_str(&text, "bad.toml").and_then(|p| run_scene(&p, "bad.toml").map(|_| ()));
        match outcome {
            Err(e) => e.to_string(),
            Ok(()) => panic!("{from:?} → {to:?} was accepted"),
        }
    };
    let err = fails("element = \"beam3d3q\"", "element = \"beam3d3\"");
    assert!(err.contains("bad.toml: line 12") && err.contains("beam3d3q"), "{err}");
    let err = fails("density = 7800.0", "density = 7800.0\nplane = \"stress\"");
    assert!(err.contains("materials.steel.plane") && err.contains("bad.toml"), "{err}");
    let one_layer = "thickness = 0.1\nmaterial = \"steel\"";
    let c0_combined = "thickness = 0.05\nmaterial = \"steel\"\n[[body.layers]]\nthickness = 0.05\nmaterial = \"steel\"";
    let base_c0 = base.replacen("elements = 4", "elements = 4\ncontinuity = \"C0\"\nlayer_elements = \"combined\"", 1);
    let text = base_c0.replacen(one_layer, c0_combined, 1);
    let err = match scene::load_str(&text, "bad.toml").and_then(|p| run_scene(&p, "bad.toml").map(|_| ())) {
        Err(e) => e.to_string(),
        Ok(()) => panic!("C0 combined was accepted"),
    };
    assert!(err.contains("body.layer_elements") && err.contains("beam2d only"), "{err}");
    let err = fails("integration = \"poisson_split\"", "integration = \"sri\"");
    assert!(err.contains("body.integration"), "{err}");
    let err = fails("at = [2.0, 0.0, 0.0]\nquantities", "at = [2.0, 0.0, 0.04]\nquantities");
    assert!(err.contains("probes[0].at") && err.contains("outside"), "{err}");
}

/// Modes of a slender cantilever (L = 1, h = 0.01 along y, b = 0.02 along z, L/h = 100, ν = 0, 16 elements, the
/// exact consistent mass): the lowest bending frequencies in both planes against Euler–Bernoulli
/// f = (β L)²/(2π L²) √(EI/ρA), β L = 1.8751, 4.6941 (Timoshenko & Young; the shear and rotary-inertia
/// corrections at L/h = 100 are < 0.1%). b = 2h, so the first mode bends along y (I = b h³/12), the second along
/// z (I = h b³/12, twice the frequency). Measured −0.007%, −0.026%, −0.044%. Tolerance 0.5%; no zero-energy mode
/// (the 2-point axial rule leaves none).
#[test]
fn cantilever_modes_match_euler_bernoulli_in_both_planes() {
    let (l, h, b, rho): (f64, f64, f64, f64) = (1.0, 0.01, 0.02, 7800.0);
    let problem = Problem::beam3d3q(l, b, 16)
        .layer(h, Material::svk("steel", E, 0.0, rho))
        .clamp(Boundary::XStart)
        .probe("tip", [l, 0.0, 0.0])
        .modal(6);
    let solution = solve(&problem).unwrap_or_else(|e| panic!("{e}"));
    let modal = solution.modal().expect("a modal result");
    assert_eq!(modal.zero_modes, 0);
    let f = solution.frequencies_hz();
    let hz = |beta: f64, i: f64| beta * beta / (2.0 * std::f64::consts::PI * l * l) * (E * i / (rho * b * h)).sqrt();
    let (iz, iy) = (b * h.powi(3) / 12.0, h * b.powi(3) / 12.0);
    // ascending: y-bending 1, z-bending 1 (2× stiffer: b = 2h), y-bending 2, …
    let want = [hz(1.875_104_069, iz), hz(1.875_104_069, iy), hz(4.694_091_133, iz)];
    for (n, reference) in want.iter().enumerate() {
        println!(
            "mode {}: {:.4} Hz, Euler–Bernoulli {reference:.4} Hz, {:+.3}%",
            n + 1,
            f[n],
            100.0 * (f[n] / reference - 1.0)
        );
        assert!(rel(f[n], *reference) < 5e-3, "mode {}: {} vs {reference}", n + 1, f[n]);
    }
}
