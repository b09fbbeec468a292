//! The library API: a Problem built in code is the Problem its scene file lowers to, and solves to the same
//! numbers bit for bit (same DOFs, constraint rows, probes); validation names the scene key; the Solution
//! evaluates any material point consistently with the probes and with a uniform stretch.

use laminate_ancf::{
    Axis, Boundary, Connection, Continuity, Error, Integration, KernelChoice, Material, Plane, Problem, SupportLayers,
    scene, solve, solve_named,
};

/// Loads `path` and builds `code`; asserts the two Problems are equal and solve to identical reports.
fn same_as_scene(text: &str, code: &Problem) {
    let parsed = scene::load_str(text, "api.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(&parsed, code, "the scene lowers to the Problem built in code");
    let a = solve_named(&parsed, "api.toml").expect("scene solves");
    let b = solve_named(code, "api.toml").expect("code solves");
    let (ra, rb) = (a.report(), b.report());
    assert_eq!((ra.dofs, ra.raw_coordinates, ra.constraints.rows), (rb.dofs, rb.raw_coordinates, rb.constraints.rows));
    assert_eq!(ra.constraints.redundant, rb.constraints.redundant);
    assert_eq!(ra.probes, rb.probes, "probe values bit for bit");
    assert_eq!(a.coordinates(), b.coordinates());
}

#[test]
fn default_scene_equals_the_code_built_cantilever() {
    let steel = Material::svk("steel", 2.07e11, 0.0, 7800.0).with_plane(Plane::Stress);
    let problem = Problem::beam2d(2.0, 0.1, 16)
        .integration(Integration::PoissonSplit)
        .kernel(KernelChoice::Auto)
        .layer(0.1, steel)
        .clamp(Boundary::XStart)
        .point_load([2.0, 0.0], [0.0, -155250.0])
        .gravity([0.0, -9.81])
        .probe("tip", [2.0, 0.0])
        .load_steps(10);
    same_as_scene(include_str!("../scenes/cantilever.toml"), &problem);
}

#[test]
fn sandwich_scene_equals_the_code_built_laminate() {
    let carbon =
        Material::orthotropic("carbon", [181e9, 10.3e9, 10.3e9], [0.28, 0.28, 0.4], [7.17e9, 7.17e9, 3.68e9], 1600.0)
            .with_plane(Plane::Stress);
    let foam = Material::svk("foam", 0.2e9, 0.3, 100.0);
    let problem = Problem::beam2d(0.5, 0.02, 8)
        .connection(Connection::Type2)
        .continuity(Continuity::C0)
        .layer_supports(SupportLayers::EveryLayer)
        .ply(0.002, carbon.clone(), 0.0)
        .layer(0.01, foam)
        .ply(0.002, carbon, 0.0)
        .clamp(Boundary::XStart)
        .point_load([0.5, 0.0], [0.0, -20.0])
        .probe("tip", [0.5, 0.0])
        .probe("tip_top", [0.5, 0.007])
        .load_steps(2);
    same_as_scene(include_str!("../scenes/laminate_type2_c0.toml"), &problem);
}

#[test]
fn spatial_scenes_equal_their_code_built_problems() {
    let beam3d = r#"
[analysis]
kind = "static"
load_steps = 2
[body]
element = "beam3d"
length = 1.0
width = 0.03
elements = 6
continuity = "C0"
[[body.layers]]
thickness = 0.01
material = "ply"
angle = 30.0
[[body.layers]]
thickness = 0.01
material = "steel"
[materials.ply]
model = "orthotropic"
youngs_modulus = [140e9, 10e9, 10e9]
poisson_ratio = [0.3, 0.3, 0.45]
shear_modulus = [5e9, 5e9, 3.4e9]
density = 1600.0
[materials.steel]
model = "svk"
youngs_modulus = 2.0e11
poisson_ratio = 0.3
density = 7800.0
[[supports]]
at = "x=0"
kind = "clamped"
[[loads]]
kind = "moment"
at = "x=L"
moment = [5.0, 0.0, 2.0]
[[loads]]
kind = "point"
at = [1.0, 0.0, 0.0]
force = [0.0, -50.0, 10.0]
[[probes]]
name = "tip"
at = [1.0, 0.0, 0.0]
"#;
    let ply = Material::orthotropic("ply", [140e9, 10e9, 10e9], [0.3, 0.3, 0.45], [5e9, 5e9, 3.4e9], 1600.0);
    let problem = Problem::beam3d(1.0, 0.03, 6)
        .continuity(Continuity::C0)
        .ply(0.01, ply, 30.0)
        .layer(0.01, Material::svk("steel", 2.0e11, 0.3, 7800.0))
        .clamp(Boundary::XStart)
        .moment(Boundary::XEnd, [5.0, 0.0, 2.0])
        .point_load([1.0, 0.0, 0.0], [0.0, -50.0, 10.0])
        .probe("tip", [1.0, 0.0, 0.0])
        .load_steps(2);
    same_as_scene(beam3d, &problem);

    let plate = r#"
[analysis]
kind = "static"
load_steps = 1
[body]
element = "plate"
length = 0.4
width = 0.2
elements = [4, 2]
radius = 2.0
[[body.layers]]
thickness = 0.004
material = "steel"
[materials.steel]
model = "svk"
youngs_modulus = 2.0e11
poisson_ratio = 0.3
density = 7800.0
[[supports]]
at = "x=0"
kind = "clamped"
[[supports]]
at = [0.4, 0.1, 0.0]
kind = "pinned"
components = ["z"]
[[loads]]
kind = "gravity"
acceleration = [0.0, 0.0, -9.81]
[[probes]]
name = "edge"
at = [0.4, 0.0, 0.0]
"#;
    let problem = Problem::plate(0.4, 0.2, [4, 2])
        .curved(2.0)
        .layer(0.004, Material::svk("steel", 2.0e11, 0.3, 7800.0))
        .clamp(Boundary::XStart)
        .pin_point([0.4, 0.1, 0.0], &[Axis::Z])
        .gravity([0.0, 0.0, -9.81])
        .probe("edge", [0.4, 0.0, 0.0])
        .load_steps(1);
    same_as_scene(plate, &problem);
}

#[test]
fn validation_names_the_scene_key() {
    let steel = Material::svk("steel", 2.0e11, 0.3, 7800.0);
    let bad = Problem::beam2d(1.0, 0.1, 4).layer(0.01, steel.clone()).layer(-0.002, steel.clone());
    match solve(&bad) {
        Err(Error::SceneValue { file, key, message }) => {
            assert_eq!((file.as_str(), key.as_str()), ("<problem>", "body.layers[1].thickness"), "{message}");
        }
        other => panic!("expected a SceneValue error, got {:?}", other.map(|s| s.report().dofs)),
    }
    let no_layers = Problem::beam2d(1.0, 0.1, 4).clamp(Boundary::XStart);
    assert!(matches!(no_layers.validate(), Err(Error::SceneValue { key, .. }) if key == "body.layers"));
    let plane_in_3d = Problem::plate(1.0, 1.0, [2, 2]).layer(0.01, steel.clone().with_plane(Plane::Strain));
    assert!(matches!(plane_in_3d.validate(), Err(Error::SceneValue { key, .. }) if key == "materials.steel.plane"));
    let bad_nu = Problem::beam2d(1.0, 0.1, 4).layer(0.01, Material::svk("rubber", 1e6, 0.5, 1000.0));
    assert!(matches!(bad_nu.validate(), Err(Error::SceneValue { key, .. }) if key == "materials.rubber.poisson_ratio"));
    let outside = Problem::beam2d(1.0, 0.1, 4).layer(0.01, steel).probe("far", [1.5, 0.0]);
    assert!(matches!(outside.validate(), Err(Error::SceneValue { key, .. }) if key == "probes[0].at"));
}

/// A straight bar (ν = 0, pinned at x = 0, its end held along y only) pulled along x: the field is a uniform stretch, so F = diag(1 + ε, 1) and the
/// Green–Lagrange strain is E_xx = ε + ε²/2 everywhere; St. Venant–Kirchhoff equilibrium gives the nominal stress
/// P/A = (1 + ε) E E_xx. Tolerances: 1e-9 on the kinematics (the field is exact), 1e-8 on the equilibrium (the
/// Newton tolerance).
#[test]
fn solution_evaluates_material_points() {
    let (l, h, w, e): (f64, f64, f64, f64) = (1.0, 0.02, 0.01, 2.0e11);
    let p = 1e-3 * e * w * h;
    let problem = Problem::beam2d(l, w, 4)
        .layer(h, Material::svk("steel", e, 0.0, 0.0))
        .pin(Boundary::XStart)
        .pin_point([l, 0.0], &[Axis::Y])
        .point_load([l, 0.0], [p, 0.0])
        .probe("tip", [l, 0.0])
        .load_steps(1)
        .tolerance(1e-12);
    let solution = solve(&problem).expect("solves");
    let tip = solution.probe("tip").expect("probe");
    assert_eq!(solution.displacement_at(&[l, 0.0]).expect("inside"), tip.displacement, "bit for bit");
    let eps = tip.displacement[0] / l;
    for at in [[0.3, 0.0], [0.6, 0.005], [0.9, -0.01]] {
        assert_eq!(solution.reference_position_at(&at).expect("inside"), at.to_vec());
        let f = solution.deformation_gradient_at(&at).expect("inside");
        let strain = solution.green_lagrange_strain_at(&at).expect("inside");
        assert!((f[0][0] - (1.0 + eps)).abs() < 1e-9 && (f[1][1] - 1.0).abs() < 1e-9, "{f:?}");
        assert!(f[0][1].abs() < 1e-9 && f[1][0].abs() < 1e-9, "{f:?}");
        assert!((strain[0][0] - (eps + 0.5 * eps * eps)).abs() < 1e-9 * eps, "{strain:?} vs ε = {eps}");
        let nominal = (1.0 + eps) * e * strain[0][0];
        assert!((nominal - p / (w * h)).abs() < 1e-8 * p / (w * h), "{nominal} vs {}", p / (w * h));
        let position = solution.position_at(&at).expect("inside");
        assert!((position[0] - at[0] * (1.0 + eps)).abs() < 1e-12, "{position:?}");
    }
    assert!(solution.displacement_at(&[1.5, 0.0]).is_err(), "outside the body");
    assert!(solution.gradients_at(&[0.5, 0.0, 0.0]).is_err(), "a beam2d point has 2 components");
}

/// `analysis.diagnostics = false` (scene key and builder) skips the post-solve diagnostics and nothing else: the
/// same Newton path, coordinates and probes bit for bit; the diagnostics are `null` with the reason, where the
/// default run has them (no zero-energy mode, a finite condition estimate).
#[test]
fn diagnostics_off_skips_the_diagnostics_only() {
    let steel = Material::svk("steel", 2.07e11, 0.0, 7800.0).with_plane(Plane::Stress);
    let on = Problem::beam2d3q(2.0, 0.1, 8)
        .layer(0.1, steel)
        .clamp(Boundary::XStart)
        .point_load([2.0, 0.0], [0.0, -1.0e5])
        .probe("tip", [2.0, 0.0])
        .load_steps(4);
    let off = on.clone().diagnostics(false);
    let text = "[analysis]\nkind = \"static\"\nload_steps = 4\ndiagnostics = false\n\n[body]\nelement = \"beam2d3q\"\n\
                length = 2.0\nwidth = 0.1\nelements = 8\n\n[[body.layers]]\nthickness = 0.1\nmaterial = \"steel\"\n\n\
                [materials.steel]\nmodel = \"svk\"\nyoungs_modulus = 2.07e11\npoisson_ratio = 0.0\ndensity = 7800.0\n\
                plane = \"stress\"\n\n[[supports]]\nat = \"x=0\"\nkind = \"clamped\"\n\n[[loads]]\nkind = \"point\"\n\
                at = [2.0, 0.0]\nforce = [0.0, -1.0e5]\n\n[[probes]]\nname = \"tip\"\nat = [2.0, 0.0]\n";
    assert_eq!(
        scene::load_str(text, "api.toml").unwrap_or_else(|e| panic!("{e}")),
        off,
        "the scene key is the builder's"
    );
    let (a, b) = (solve(&on).expect("solves"), solve(&off).expect("solves"));
    assert_eq!(a.coordinates(), b.coordinates(), "the same solve bit for bit");
    assert_eq!(a.report().probes, b.report().probes);
    assert_eq!(a.report().newton_iterations, b.report().newton_iterations);
    let (da, db) = (a.diagnostics(), b.diagnostics());
    assert_eq!(da.zero_energy_modes.map(|z| z.count), Some(0), "{da:?}");
    assert!(da.tangent_condition.is_some_and(f64::is_finite), "{da:?}");
    assert!(db.zero_energy_modes.is_none() && db.tangent_condition.is_none(), "{db:?}");
    assert!(db.unavailable.iter().any(|r| r.contains("analysis.diagnostics = false")), "{db:?}");
    assert_eq!(da.newton_history, db.newton_history, "the Newton history is kept");
}
