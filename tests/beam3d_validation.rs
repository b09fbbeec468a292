//! Beam3D24 (BE24) cantilevers against beam theory, the elastica and the planar Beam2D12, built through the
//! Problem API (the scene contract `element = "beam3d"` in `beam3d_scene_contract`). Each test states its reference, source and tolerance.
//!
//! Poisson locking: with ν = 0.3 the plain continuum (`integration = "full"`) is too stiff in bending because the
//! cross-section vectors r_y, r_z cannot vary over the section; `"poisson_split"` (ν = 0 part on the full rule,
//! Poisson coupling at each layer's centre line, Cowper's shear correction on the transverse shears — Chrono's
//! ChMaterialBeamANCF) removes it. Every small-deformation test asserts ≤ 2% with the remedy and prints (and
//! bounds from below) the error without it.

mod common;

use common::{elastica_tip, rectangle_torsion_constant, rel, timoshenko_tip_deflection};
use laminate_ancf::report::Report;
use laminate_ancf::{Boundary, Integration, Load, Material, Plane, Problem, run_scene, scene};

const E: f64 = 2.0e11;
const NU: f64 = 0.3;
const RHO: f64 = 7800.0;

/// Cowper's shear correction of a rectangle, κ = 10(1 + ν)/(12 + 11ν) (Cowper 1966).
fn cowper(nu: f64) -> f64 {
    10.0 * (1.0 + nu) / (12.0 + 11.0 * nu)
}

/// A clamped beam3d cantilever of length `l`, thickness `h` (y), width `b` (z), one isotropic layer, with the given
/// loads and a probe "tip" at (l, 0, 0).
#[allow(clippy::too_many_arguments)]
fn cantilever(
    l: f64,
    h: f64,
    b: f64,
    elements: usize,
    steps: usize,
    integration: &str,
    nu: f64,
    loads: &[Load],
) -> Report {
    let mut problem = Problem::beam3d(l, b, elements)
        .integration(rule(integration))
        .layer(h, Material::svk("steel", E, nu, RHO))
        .clamp(Boundary::XStart)
        .probe("tip", [l, 0.0, 0.0])
        .load_steps(steps);
    problem.loads.extend_from_slice(loads);
    run_scene(&problem, "beam3d.toml").expect("solves")
}

/// The integration rule named as in a scene (`"full"`, `"poisson_split"`).
fn rule(name: &str) -> Integration {
    match name {
        "full" => Integration::Full,
        "poisson_split" => Integration::PoissonSplit,
        _ => panic!("no integration rule {name:?} in these tests"),
    }
}

fn tip(report: &Report) -> [f64; 3] {
    let d = &report.probes[0].displacement;
    [d[0], d[1], d[2]]
}

fn tip_rotation(report: &Report) -> [f64; 3] {
    let r = report.probes[0].rotation.as_ref().expect("beam probes report rotations");
    [r[0], r[1], r[2]]
}

fn point_load(l: f64, f: [f64; 3]) -> [Load; 1] {
    [Load::Point { at: vec![l, 0.0, 0.0], force: f.to_vec() }]
}

/// (error with the remedy, error without it) of `measure` against `reference`.
fn both(reference: f64, measure: impl Fn(&str) -> f64, what: &str) -> (f64, f64) {
    let split = measure("poisson_split");
    let full = measure("full");
    let (es, ef) = ((split - reference) / reference, (full - reference) / reference);
    println!(
        "{what}: reference {reference:.6e}; poisson_split {split:.6e} ({:+.3}%), full {full:.6e} ({:+.3}%)",
        100.0 * es,
        100.0 * ef
    );
    (es, ef)
}

/// Axial pull P at the tip centroid, ν = 0.3. Reference: u = PL/(EA) (bar theory). L = 1, h = 0.02, b = 0.03.
/// Tolerance 2% with the remedy at 10 elements. The clamp holds r_y, r_z at x = 0, so the first element cannot
/// contract laterally and is stiffer (E(1 − ν)/((1 + ν)(1 − 2ν)) at the root, fading linearly over one element):
/// the error is proportional to the element length, the same with and without the remedy (printed for 10, 20, 40
/// elements; it must halve with each refinement).
#[test]
fn axial_pull_matches_bar_theory() {
    let (l, h, b): (f64, f64, f64) = (1.0, 0.02, 0.03);
    let p = E * h * b * 1e-5;
    let reference = p * l / (E * h * b);
    let loads = point_load(l, [p, 0.0, 0.0]);
    let mut errors = Vec::new();
    for n in [10, 20, 40] {
        let (es, ef) = both(
            reference,
            |integ| tip(&cantilever(l, h, b, n, 1, integ, NU, &loads))[0],
            &format!("axial pull, {n} elements"),
        );
        assert!(es.abs() < 0.02 && ef.abs() < 0.02, "{n} elements: errors {es:.3e} (split), {ef:.3e} (full)");
        errors.push(es.abs());
    }
    for pair in errors.windows(2) {
        assert!(pair[1] < 0.6 * pair[0], "the clamp error should fall like the element length: {errors:?}");
    }
}

/// Tip force in both bending planes, ν = 0.3, L/h = 50 (y) and L/b = 33 (z), 16 elements. Reference: Timoshenko
/// δ = PL³/3EI + PL/κGA with Cowper's κ (Timoshenko & Gere; Cowper 1966): I_z = b h³/12 for the force along y,
/// I_y = h b³/12 along z. Tolerance 2% with the remedy; without it the element locks (error below −20%).
#[test]
fn tip_force_in_both_bending_planes_matches_timoshenko() {
    let (l, h, b): (f64, f64, f64) = (1.0, 0.02, 0.03);
    let g = E / (2.0 * (1.0 + NU));
    let kappa = cowper(NU);
    for (dir, inertia) in [(1usize, b * h.powi(3) / 12.0), (2usize, h * b.powi(3) / 12.0)] {
        let p = 3.0 * E * inertia * 1e-4 / l.powi(3); // δ/L ≈ 1e-4
        let reference = timoshenko_tip_deflection(p, l, E, inertia, kappa, g, b * h);
        let mut f = [0.0; 3];
        f[dir] = -p;
        let loads = point_load(l, f);
        let name = if dir == 1 { "tip force along y" } else { "tip force along z" };
        let (es, ef) = both(reference, |integ| -tip(&cantilever(l, h, b, 16, 1, integ, NU, &loads))[dir], name);
        assert!(es.abs() < 0.02, "{name}: poisson_split error {es:.3e}");
        assert!(ef < -0.2, "{name}: expected Poisson locking without the remedy, error {ef:.3e}");
        // the tip rotation about the other axis: θ = PL²/2EI (Euler–Bernoulli, shear adds no rotation)
        let report = cantilever(l, h, b, 16, 1, "poisson_split", NU, &loads);
        let theta = tip_rotation(&report);
        let (axis, sign) = if dir == 1 { (2, -1.0) } else { (1, 1.0) };
        let theta_ref = sign * p * l * l / (2.0 * E * inertia);
        println!("{name}: tip rotation {:.6e}, reference {theta_ref:.6e}", theta[axis]);
        assert!(rel(theta[axis], theta_ref) < 0.02, "{name}: rotation {:?} vs {theta_ref}", theta);
    }
}

/// Self-weight along −y, ν = 0.3, L/h = 50, 16 elements. Reference: δ = qL⁴/8EI + qL²/2κGA, q = ρgA
/// (Timoshenko beam under a uniform load). Tolerance 2% with the remedy; without it the error is below −20%.
#[test]
fn gravity_matches_beam_theory() {
    let (l, h, b): (f64, f64, f64) = (1.0, 0.02, 0.03);
    let i = b * h.powi(3) / 12.0;
    let g_acc = 8.0 * E * i * 1e-4 / (RHO * b * h * l.powi(3));
    let q = RHO * g_acc * b * h;
    let gmod = E / (2.0 * (1.0 + NU));
    let reference = q * l.powi(4) / (8.0 * E * i) + q * l * l / (2.0 * cowper(NU) * gmod * b * h);
    let loads = [Load::Gravity { acceleration: vec![0.0, -g_acc, 0.0] }];
    let (es, ef) = both(reference, |integ| -tip(&cantilever(l, h, b, 16, 1, integ, NU, &loads))[1], "gravity");
    assert!(es.abs() < 0.02, "poisson_split error {es:.3e}");
    assert!(ef < -0.2, "expected Poisson locking without the remedy, error {ef:.3e}");
}

/// Tip torque T on a square section a × a, ν = 0.3, L = 1, a = 0.05, 16 elements. Reference: Saint-Venant,
/// θ = TL/GJ with J = 0.1406 a⁴ from the series (Timoshenko & Goodier §109; the value Chrono's BE24 test uses).
/// Tolerance 2% with the remedy. BE24 has no warping mode: its torsion stiffness is κ G I_p with I_p = a⁴/6, which
/// the shear correction κ = 0.8497 brings to 1.007 G J for a square only; without the remedy (no κ) the element is
/// 18.5% too stiff. A 2:1 rectangle is printed to show the limitation (not asserted against the 2% bound).
#[test]
fn torque_matches_saint_venant_torsion_of_a_square() {
    let (l, a): (f64, f64) = (1.0, 0.05);
    let g = E / (2.0 * (1.0 + NU));
    let j = rectangle_torsion_constant(a, a);
    assert!(rel(j / a.powi(4), 0.1406) < 1e-3, "torsion constant {}", j / a.powi(4));
    let t = g * j * 1e-4 / l;
    let reference = t * l / (g * j);
    let loads = [Load::Moment { at: Boundary::XEnd, moment: vec![t, 0.0, 0.0] }];
    let (es, ef) =
        both(reference, |integ| tip_rotation(&cantilever(l, a, a, 16, 1, integ, NU, &loads))[0], "torque, square");
    assert!(es.abs() < 0.02, "poisson_split error {es:.3e}");
    assert!(ef < -0.1, "expected the no-warping stiffening without the shear correction, error {ef:.3e}");
    // the torque only twists: no bending rotation, no transverse tip displacement
    let report = cantilever(l, a, a, 16, 1, "poisson_split", NU, &loads);
    let (th, d) = (tip_rotation(&report), tip(&report));
    assert!(th[1].abs() < 1e-9 * th[0] && th[2].abs() < 1e-9 * th[0], "{th:?}");
    assert!(d[1].abs() < 1e-9 * l * th[0] && d[2].abs() < 1e-9 * l * th[0], "{d:?}");
    assert!(d[0].abs() < 1e-3 * a * th[0], "axial shortening is second order in the twist: {d:?}");
    // limitation: a 2:1 rectangle (h = a, b = 2a)
    let (h, b) = (a, 2.0 * a);
    let j2 = rectangle_torsion_constant(b, h);
    let t2 = g * j2 * 1e-4 / l;
    let loads2 = [Load::Moment { at: Boundary::XEnd, moment: vec![t2, 0.0, 0.0] }];
    let th2 = tip_rotation(&cantilever(l, h, b, 16, 1, "poisson_split", NU, &loads2))[0];
    let e2 = (th2 - t2 * l / (g * j2)) / (t2 * l / (g * j2));
    println!("torque, 2:1 rectangle (limitation, no warping in BE24): poisson_split error {:+.2}%", 100.0 * e2);
    assert!(e2 < -0.2, "the 2:1 rectangle was expected to be too stiff (no warping), error {e2:.3e}");
}

/// Tip-loaded cantilever in large deflection at α = PL²/EI = 10 against the inextensible elastica (shooting oracle
/// `elastica_tip`, Bisshopp & Drucker 1945: v/L = 0.8106, u/L = 0.5550). Square section, L/h = 100, ν = 0.3 with
/// the remedy, 32 elements, 20 load steps. Tolerance 1% on both tip components. The same load at 30° from y
/// towards z must give the same elastica in the plane of the load (the square section's bending stiffness is
/// isotropic), with no displacement out of that plane (tolerance 1% and 1e-3·L).
#[test]
fn large_deflection_matches_elastica_in_and_out_of_plane() {
    let (u_ref, v_ref) = elastica_tip(10.0);
    let (l, h): (f64, f64) = (1.0, 0.01);
    let i = h.powi(4) / 12.0;
    let p = 10.0 * E * i / (l * l);
    for angle_deg in [0.0f64, 30.0] {
        let (s, c) = angle_deg.to_radians().sin_cos();
        let loads = point_load(l, [0.0, -p * c, -p * s]);
        let d = tip(&cantilever(l, h, h, 32, 20, "poisson_split", NU, &loads));
        let u = -d[0] / l;
        let v = -(d[1] * c + d[2] * s) / l; // along the load
        let off = (-d[1] * s + d[2] * c) / l; // perpendicular to the load plane
        println!(
            "elastica α = 10 at {angle_deg}°: u/L = {u:.5}, v/L = {v:.5}, out-of-plane {off:.2e}; reference {u_ref:.5}, {v_ref:.5}"
        );
        assert!(rel(v, v_ref) < 1e-2, "{angle_deg}°: v/L {v} vs {v_ref}");
        assert!(rel(u, u_ref) < 1e-2, "{angle_deg}°: u/L {u} vs {u_ref}");
        assert!(off.abs() < 1e-3, "{angle_deg}°: out-of-plane {off}");
    }
}

/// Same model, two elements: a 3-layer Beam2D12 laminate (plane stress, ν = 0) and the Beam3D24 laminate with the
/// same layers (ν = 0, where plane stress and 3D coincide and `full` has no Poisson locking) under a tip force in
/// the x–y plane. Small load (δ/L ≈ 1e-4): both integrate the linear stiffness exactly, so they agree to 1e-6;
/// large load (δ/L ≈ 0.3): they differ only by the quadrature of the nonlinear terms (5 × 3 vs 3 × 2 × 2
/// points), measured 3.4e-7 relative, tolerance 1e-5.
#[test]
fn beam2d12_and_beam3d24_laminates_agree() {
    let (l, b): (f64, f64) = (1.0, 0.02);
    let layers = [(0.004, 7.0e10), (0.008, 2.0e11), (0.006, 1.2e11)];
    let problem = |element: &str, p: f64, steps: usize| {
        let mut problem = if element == "beam2d" { Problem::beam2d(l, b, 16) } else { Problem::beam3d(l, b, 16) };
        // The plain continuum on both sides: with ν = 0 nothing locks, and the split's shear correction κ would
        // make BE24 a different (Timoshenko-corrected) model from the planar continuum.
        if element == "beam3d" {
            problem = problem.integration(Integration::Full);
        }
        for (k, &(t, e)) in layers.iter().enumerate() {
            let material = Material::svk(format!("m{k}"), e, 0.0, 1000.0);
            problem = problem.layer(t, if element == "beam2d" { material.with_plane(Plane::Stress) } else { material });
        }
        let (at, force) =
            if element == "beam2d" { (vec![l, 0.0], vec![0.0, -p]) } else { (vec![l, 0.0, 0.0], vec![0.0, -p, 0.0]) };
        problem.clamp(Boundary::XStart).point_load(at.clone(), force).probe("tip", at).load_steps(steps)
    };
    // E I of the laminate about its neutral axis, for the load scale only
    let ei: f64 = 1.0e11 * b * 0.018f64.powi(3) / 12.0;
    for (delta_over_l, steps, tol) in [(1e-4, 1, 1e-6), (0.3, 10, 1e-5)] {
        let p = 3.0 * ei * delta_over_l / l.powi(3);
        let run = |element: &str| {
            run_scene(&problem(element, p, steps), "agree.toml").expect("solves").probes[0].displacement.clone()
        };
        let (d2, d3) = (run("beam2d"), run("beam3d"));
        println!("agreement at δ/L ≈ {delta_over_l}: beam2d {d2:?}, beam3d {d3:?}");
        assert!(d3[2].abs() < 1e-12, "no out-of-plane motion, got {}", d3[2]);
        for i in 0..2 {
            assert!(rel(d3[i], d2[i]) < tol, "component {i}: {} vs {} (tol {tol})", d3[i], d2[i]);
        }
    }
}

/// One orthotropic ply (carbon/epoxy-like, ν12 = ν13 = 0.3, ν23 = 0.4) with the remedy: fibre along x (angle 0)
/// the bending stiffness is E1 I, at angle 90° (fibre turned about y from x towards −z) E2 I. Reference:
/// Timoshenko δ = PL³/3E_xI + PL/(κ G_xy A) with κ = 5/6, G_xy = G12 (angle 0) or G23 (angle 90°: the x–y plane
/// is then the 2–3 plane). L/h = 50, 16 elements; tolerance 2%.
#[test]
fn orthotropic_ply_bending_follows_the_fibre_angle() {
    let (l, h, b): (f64, f64, f64) = (1.0, 0.02, 0.03);
    let (e1, e2, g12, g23) = (1.4e11, 1.0e10, 5.0e9, 3.5e9);
    let i = b * h.powi(3) / 12.0;
    for (angle, ex, gxy) in [(0.0, e1, g12), (90.0, e2, g23)] {
        let p = 3.0 * ex * i * 1e-4 / l.powi(3);
        let reference = timoshenko_tip_deflection(p, l, ex, i, 5.0 / 6.0, gxy, b * h);
        let ply = Material::orthotropic("ply", [e1, e2, e2], [0.3, 0.3, 0.4], [g12, g12, g23], 1600.0);
        let mut problem = Problem::beam3d(l, b, 16)
            .integration(Integration::PoissonSplit)
            .ply(h, ply, angle)
            .clamp(Boundary::XStart)
            .probe("tip", [l, 0.0, 0.0])
            .load_steps(1);
        problem.loads.extend(point_load(l, [0.0, -p, 0.0]));
        let report = run_scene(&problem, "ply.toml").expect("solves");
        let err = (-tip(&report)[1] - reference) / reference;
        println!(
            "orthotropic ply at {angle}°: tip {:.6e}, reference {reference:.6e}, error {:+.3}%",
            -tip(&report)[1],
            100.0 * err
        );
        assert!(err.abs() < 0.02, "angle {angle}: error {err:.3e}");
        assert_eq!(report.kernel_name, "beam3d24-svk_aniso-poisson_split-L1-prismatic");
    }
}

/// The beam3d scene contract: keys as in issue #4 are accepted; wrong shapes and unavailable options name their
/// key.
#[test]
fn beam3d_scene_contract() {
    let base = "[analysis]\nkind = \"static\"\n[body]\nelement = \"beam3d\"\nlength = 0.508\nwidth = 0.003175\n\
                elements = 4\n[[body.layers]]\nthickness = 0.01\nmaterial = \"al\"\n[materials.al]\nmodel = \"svk\"\n\
                youngs_modulus = 7.0e10\npoisson_ratio = 0.33\ndensity = 2700.0\n[[supports]]\nat = \"x=0\"\n\
                kind = \"clamped\"\n";
    let ok = format!(
        "{base}[[loads]]\nkind = \"moment\"\nat = \"x=L\"\nmoment = [0.01, 0.0, 0.0]\n\
         [[probes]]\nname = \"corner\"\nat = [0.508, 0.005, 0.0015]\n"
    );
    let s = scene::load_str(&ok, "ok.toml").expect("the issue's beam3d keys are accepted");
    let report = run_scene(&s, "ok.toml").expect("solves");
    let json = report.to_json();
    assert!(json["probes"]["corner"]["rotation"][0].as_f64().is_some_and(|r| r > 0.0), "{json}");
    assert_eq!(json["probes"]["corner"]["displacement"].as_array().map(|a| a.len()), Some(3));
    let key_of = |text: &str| match scene::load_str(text, "bad.toml") {
        Err(laminate_ancf::Error::SceneValue { key, .. }) => key,
        other => panic!("expected a SceneValue error, got {:?}", other.map(|_| ())),
    };
    let cases = [
        (ok.replace("at = [0.508, 0.005, 0.0015]", "at = [0.508, 0.005, 0.002]"), "probes[0].at"),
        (ok.replace("at = [0.508, 0.005, 0.0015]", "at = [0.508, 0.005]"), "probes[0].at"),
        (ok.replace("moment = [0.01, 0.0, 0.0]", "moment = [0.01, 0.0]"), "loads[0].moment"),
        (ok.replace("at = \"x=L\"\nmoment", "at = \"x=0.2\"\nmoment"), "loads[0].at"),
        (ok.replace("at = \"x=L\"\nmoment", "at = [0.508, 0.0, 0.0]\nmoment"), "loads[0].at"),
        (ok.replace("elements = 4", "elements = 4\nintegration = \"sri\""), "body.integration"),
        (
            ok.replace("elements = 4", "elements = 4\nconnection = \"type2\"\nlayer_elements = \"combined\""),
            "body.layer_elements",
        ),
        (ok.replace("density = 2700.0", "density = 2700.0\nplane = \"stress\""), "materials.al.plane"),
    ];
    for (text, key) in cases {
        assert_eq!(key_of(&text), key, "{text}");
    }
}

/// Multi-layer sections with the remedy. The kernel samples the Poisson coupling Dv of each of its layers at that
/// layer's centre line; for several layers the centres lie off the neutral axis and the coupling locks again.
/// The runtime's default (`PoissonSampling::NeutralAxis`, what scenes use) passes one extra integration region
/// centred on the neutral axis carrying the summed coupling instead. One steel section (ν = 0.3, L/h = 50,
/// 16 elements) split into L = 1…4 equal layers under a tip force along y; reference Timoshenko as above.
/// Asserted: the scene default within 2% for every L; per-layer-centre sampling printed and shown to lock
/// (error below −15% for L ≥ 2: measured −20.7%, −23.6%, −24.6% for L = 2, 3, 4 against −25.8% fully locked).
#[test]
fn poisson_split_with_more_layers() {
    use laminate_ancf::runtime::constraints::{DEFAULT_TOLERANCE, eliminate};
    use laminate_ancf::runtime::element::{Beam3d24, Beam3dOptions, PoissonSampling};
    use laminate_ancf::runtime::kernel::generic;
    use laminate_ancf::runtime::model::{Body, Laminate, Layer, LayerMaterial, Layout, ReducedModel, Support};
    use laminate_ancf::runtime::solver::{StaticOptions, solve_static};

    let (l, h, b): (f64, f64, f64) = (1.0, 0.02, 0.03);
    let i = b * h.powi(3) / 12.0;
    let p = 3.0 * E * i * 1e-4 / l.powi(3);
    let reference = timoshenko_tip_deflection(p, l, E, i, cowper(NU), E / (2.0 * (1.0 + NU)), b * h);
    let (lambda, mu) = (E * NU / ((1.0 + NU) * (1.0 - 2.0 * NU)), E / (2.0 * (1.0 + NU)));
    for layers in [1usize, 2, 3, 4] {
        // through the scene (NeutralAxis)
        let mut problem = Problem::beam3d(l, b, 16).integration(Integration::PoissonSplit);
        for _ in 0..layers {
            problem = problem.layer(h / layers as f64, Material::svk("steel", E, NU, RHO));
        }
        let mut problem = problem.clamp(Boundary::XStart).probe("tip", [l, 0.0, 0.0]).load_steps(1);
        problem.loads.extend(point_load(l, [0.0, -p, 0.0]));
        let d = -tip(&run_scene(&problem, "layers.toml").expect("solves"))[1];
        let err_na = (d - reference) / reference;
        // through the library with per-layer-centre sampling
        let layer = Layer {
            thickness: h / layers as f64,
            material: LayerMaterial::Isotropic { lambda, mu },
            density: RHO,
            shear_correction: cowper(NU),
        };
        let body = Laminate::<Beam3d24> {
            options: Beam3dOptions {
                integration: Integration::PoissonSplit,
                poisson_sampling: PoissonSampling::LayerCentres,
            },
            ..Laminate::new(l, b, [16, 1], vec![layer; layers], Layout::MultiLayerElement)
        };
        let kernel = generic(body.kernel_key().expect("a key")).expect("a generic kernel");
        let mut mesh = Body::new(body, kernel).expect("valid body");
        mesh.support_node(0, Support::Clamped, "x=0");
        mesh.point_load(&[l, 0.0, 0.0], &[0.0, -p, 0.0]);
        let reduction = eliminate(mesh.model.n_coords, &mesh.model.constraints, DEFAULT_TOLERANCE).expect("consistent");
        let reduced = ReducedModel::new(&mesh.model, &reduction);
        let solution =
            solve_static(&reduced, &StaticOptions { load_steps: 1, ..StaticOptions::default() }).expect("solves");
        let dc = -mesh.displacement(&reduced.raw_coordinates(&solution.q), &[l, 0.0, 0.0])[1];
        let err_lc = (dc - reference) / reference;
        println!(
            "poisson_split, one section as {layers} layer(s): neutral-axis sampling {:+.3}%, layer-centre sampling {:+.3}%",
            100.0 * err_na,
            100.0 * err_lc
        );
        assert!(err_na.abs() < 0.02, "{layers} layers: neutral-axis sampling error {err_na:.3e}");
        if layers == 1 {
            assert!((err_lc - err_na).abs() < 1e-9, "one layer: both samplings are the same point");
        } else {
            assert!(err_lc < -0.15, "{layers} layers: expected per-layer-centre sampling to lock, error {err_lc:.3e}");
        }
    }
}
