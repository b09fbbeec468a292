//! Scene parsing and validation: the default scene, defaults, announced-but-unavailable features, bad values.

use super::*;
use crate::error::Error;
use crate::problem::{self, BodyKind, Integration, Load, ProbeQuantity, SupportAt};

const DEFAULT: &str = include_str!("../../../scenes/cantilever.toml");

fn with(from: &str, to: &str) -> String {
    assert!(DEFAULT.contains(from), "{from}");
    DEFAULT.replacen(from, to, 1)
}

/// The error's key (SceneValue) or message (SceneSyntax), for assertions.
fn failure(text: &str) -> (String, String) {
    match load_str(text, "t.toml") {
        Err(Error::SceneValue { key, message, .. }) => (key, message),
        Err(Error::SceneSyntax { message, .. }) => ("<syntax>".into(), message),
        Err(e) => panic!("unexpected error {e}"),
        Ok(_) => panic!("accepted:\n{text}"),
    }
}

#[test]
fn default_scene_parses_with_defaults() {
    let s = load_str(DEFAULT, "d").unwrap();
    assert_eq!(s.analysis.kind, problem::AnalysisKind::Static);
    assert_eq!(s.analysis.load_steps, 10);
    assert_eq!(s.analysis.max_iterations, 25);
    assert_eq!(s.body.elements, Elements::Count(16));
    assert_eq!(s.body.connection, problem::Connection::Type1);
    assert_eq!(s.body.continuity, problem::Continuity::C1);
    assert_eq!(s.body.layup.layers[0].angle_deg, 0.0);
    assert_eq!(s.body.total_thickness(), 0.1);
    assert_eq!(s.body.layup.interfaces(), vec![-0.05, 0.05]);
    let steel = s.body.layup.layers[0].material.isotropic_svk().unwrap();
    assert_eq!(steel.youngs_modulus, 2.07e11);
    assert_eq!(s.supports[0].at, SupportAt::Boundary(Boundary::XStart));
    assert_eq!(s.loads[0], Load::Point { at: vec![2.0, 0.0], force: vec![0.0, -155250.0] });
    assert_eq!(s.loads[1], Load::Gravity { acceleration: vec![0.0, -9.81] });
    assert_eq!(s.probes[0].name, "tip");
}

#[test]
fn minimal_scene_uses_defaults() {
    let text = "[analysis]\nkind = \"static\"\n[body]\nelement = \"beam2d\"\nlength = 1\nwidth = 1\nelements = 2\n\
                [[body.layers]]\nthickness = 0.1\nmaterial = \"m\"\n\
                [materials.m]\nmodel = \"svk\"\nyoungs_modulus = 1e9\npoisson_ratio = 0.3\ndensity = 0\n";
    let scene = parse_str(text, "m").unwrap();
    assert_eq!(scene.materials["m"].plane, None);
    assert_eq!(scene.body.integration, None);
    let s = lower(&scene, "m").unwrap();
    assert_eq!(s.body.integration, None);
    // Every element defaults to the Poisson-locking remedy (chosen by measurement, README; beam2d since the
    // split exists for it: `full` bends 1/(1 − ν²) too stiff in plane stress)
    assert_eq!(s.body.integration_kind(), Integration::PoissonSplit);
    for kind in [BodyKind::Beam3d, BodyKind::Plate] {
        let body = problem::Body { kind, ..s.body.clone() };
        assert_eq!(body.integration_kind(), Integration::PoissonSplit, "{kind:?}");
    }
    assert_eq!(s.body.kernel, problem::KernelChoice::Auto);
    assert_eq!(s.body.layup.layers[0].material.plane(), problem::Plane::Stress);
    assert!(s.supports.is_empty() && s.loads.is_empty() && s.probes.is_empty());
    assert_eq!(s.analysis.tolerance, None);
}

#[test]
fn announced_features_parse_then_are_rejected() {
    // dynamic is available: without its time keys it names the first missing one
    let (k, m) = failure(&with("kind = \"static\"", "kind = \"dynamic\""));
    assert_eq!(k, "analysis.end_time", "{m}");
    assert!(m.contains("missing"), "{m}");
    let cases = [
        (with("kind = \"clamped\"", "kind = \"simply_supported\""), "supports[0].kind"),
        (
            with(
                "kind = \"gravity\"\nacceleration = [0.0, -9.81]",
                "kind = \"moment\"\nat = \"x=L\"\nmoment = [0.0, 0.0, 1.0]",
            ),
            "loads[1].kind",
        ),
    ];
    for (text, key) in cases {
        let (k, m) = failure(&text);
        assert_eq!(k, key, "{m}");
        assert!(m.contains("not available yet"), "{key}: {m}");
    }
    // sri and fbar are available for hyperelastic layers; with the scene's SVK layer they are refused, naming
    // body.integration and why
    for text in [
        with("element = \"beam2d\"", "element = \"plate\"")
            .replace("elements = 16", "elements = [4, 2]")
            .replace("integration = \"poisson_split\"", "integration = \"fbar\""),
        with("integration = \"poisson_split\"", "integration = \"sri\""),
    ] {
        let (k, m) = failure(&text);
        assert_eq!(k, "body.integration", "{m}");
        assert!(m.contains("hyperelastic"), "{m}");
    }
    // layer angle is accepted (isotropic layers do not depend on it)
    load_str(&with("material = \"steel\"", "material = \"steel\"\nangle = 45.0"), "a").unwrap();
    // laminates (issue #3): type 2, C0, orthotropic plies and the layer element keys are accepted
    load_str(&with("kernel = \"auto\"", "kernel = \"auto\"\nconnection = \"type2\"\ncontinuity = \"C0\""), "a")
        .unwrap();
    let ortho = with("model = \"svk\" ", "model = \"orthotropic\"\nshear_modulus = [1e9, 1e9, 1e9] ")
        .replace("youngs_modulus = 2.07e11", "youngs_modulus = [1e11, 1e10, 1e10]")
        .replace("poisson_ratio = 0.0", "poisson_ratio = [0.3, 0.3, 0.3]");
    load_str(&ortho, "a").unwrap();
    // "combined" is one element per column: type 1 only (C0 included: the C0 column kernel)
    load_str(&with("kernel = \"auto\"", "kernel = \"auto\"\ncontinuity = \"C0\"\nlayer_elements = \"combined\""), "a")
        .unwrap();
    let (k, _) =
        failure(&with("kernel = \"auto\"", "kernel = \"auto\"\nconnection = \"type2\"\nlayer_elements = \"combined\""));
    assert_eq!(k, "body.layer_elements");
    let (k, _) = failure(&with("kernel = \"auto\"", "kernel = \"auto\"\nlayer_supports = \"reference\""));
    assert_eq!(k, "body.layer_supports");
}

/// The default scene with its support turned into `kind = "pinned"` at `at` (TOML, may add keys after it).
fn pinned_at(at: &str) -> String {
    with("at = \"x=0\"", &format!("at = {at}")).replacen("kind = \"clamped\"", "kind = \"pinned\"", 1)
}

#[test]
fn bad_values_name_their_key() {
    let cases = [
        (with("length = 2.0", "length = 0.0"), "body.length"),
        (with("width = 0.1", "width = nan"), "body.width"),
        (with("elements = 16", "elements = 0"), "body.elements"),
        (with("elements = 16", "elements = 2000000"), "body.elements"),
        (with("load_steps = 10", "load_steps = 0"), "analysis.load_steps"),
        (with("poisson_ratio = 0.0", "poisson_ratio = 0.5"), "materials.steel.poisson_ratio"),
        (with("youngs_modulus = 2.07e11", "youngs_modulus = -1"), "materials.steel.youngs_modulus"),
        (with("youngs_modulus = 2.07e11", "youngs_modulus = [1.0, 2.0, 3.0]"), "materials.steel.youngs_modulus"),
        (with("density = 7800.0", "density = -1.0"), "materials.steel.density"),
        (with("force = [0.0, -155250.0]", "force = [0.0, inf]"), "loads[0].force[1]"),
        (with("force = [0.0, -155250.0]", "force = [0.0, 1.0, 2.0]"), "loads[0].force"),
        (with("at = [2.0, 0.0]", "at = [2.0, 0.2]"), "loads[0].at"),
        (with("force = [0.0, -155250.0]", ""), "loads[0].force"),
        (with("acceleration = [0.0, -9.81]", "acceleration = [0.0, -9.81]\nat = [1.0, 0.0]"), "loads[1].at"),
        (with("name = \"tip\"", "name = \"\""), "probes[0].name"),
        (with("name = \"tip\"", "name = \"tip\"\nquantities = [\"strain\", \"stres\"]"), "probes[0].quantities[1]"),
        (with("name = \"tip\"", "name = \"tip\"\nquantities = [\"rotation\"]"), "probes[0].quantities[0]"),
        (with("at = \"x=0\"", "at = \"x=0.5\""), "supports[0].at"),
        (with("at = \"x=0\"", "at = \"y=0\""), "supports[0].at"),
        (with("at = \"x=0\"", "at = \"left\""), "supports[0].at"),
        // point supports: pinned only, inside the body, known distinct components; components need a point
        (with("at = \"x=0\"", "at = [0.0, 0.0]"), "supports[0].kind"),
        (pinned_at("[2.5, 0.0]"), "supports[0].at"),
        (pinned_at("[1.0, 0.0]\ncomponents = [\"z\"]"), "supports[0].components[0]"),
        (pinned_at("[1.0, 0.0]\ncomponents = [\"y\", \"y\"]"), "supports[0].components[1]"),
        (pinned_at("[1.0, 0.0]\ncomponents = []"), "supports[0].components"),
        (pinned_at("\"x=0\"\ncomponents = [\"y\"]"), "supports[0].components"),
        (DEFAULT.replace("[[body.layers]]", "[[body.layers]]\nthickness = 0.1\nmaterial = \"steel\"\n[[body.layers]]")
            .replacen("thickness = 0.1 ", "thickness = -0.002 ", 1), "body.layers[1].thickness"),
        (format!("{DEFAULT}\n[[probes]]\nname = \"tip\"\nat = [0.0, 0.0]\n"), "probes[1].name"),
        (DEFAULT.replace("[[body.layers]]                # bottom (lowest y) to top; y = 0 is the laminate's mid-surface\nthickness = 0.1                # m\nmaterial = \"steel\"\n", ""), "body.layers"),
    ];
    for (text, key) in cases {
        let (k, m) = failure(&text);
        assert_eq!(k, key, "{m}");
    }
    // numeric boundaries equal to 0 or L are accepted
    let s = load_str(&with("at = \"x=0\"", "at = \"x=2.0\""), "a").unwrap();
    assert_eq!(s.supports[0].at, SupportAt::Boundary(Boundary::XEnd));
    // probe quantities: optional, known names
    let s = load_str(&with("name = \"tip\"", "name = \"tip\"\nquantities = [\"stress\", \"strain\"]"), "a").unwrap();
    let p = &s.probes[0];
    assert!(p.wants(ProbeQuantity::Strain) && p.wants(ProbeQuantity::Stress) && !p.wants(ProbeQuantity::Rotation));
    // a probe on the top surface, within slack
    load_str(&with("name = \"tip\"\nat = [2.0, 0.0]", "name = \"tip\"\nat = [2.0, 0.05]"), "a").unwrap();
}

#[test]
fn unknown_keys_are_rejected_everywhere() {
    for (from, to) in [
        ("load_steps = 10", "load_steps = 10\nsteps = 3"),
        ("kernel = \"auto\"", "kernel = \"auto\"\nkernal = 1"),
        ("material = \"steel\"", "material = \"steel\"\nmaterail = 1"),
        ("density = 7800.0", "density = 7800.0\ndensty = 1"),
        ("kind = \"clamped\"", "kind = \"clamped\"\nside = 1"),
        ("acceleration = [0.0, -9.81]", "acceleration = [0.0, -9.81]\ng = 1"),
        ("name = \"tip\"", "name = \"tip\"\nlabel = 1"),
    ] {
        let (k, m) = failure(&with(from, to));
        let bad = to.lines().last().unwrap().split(' ').next().unwrap();
        assert_eq!(k, "<syntax>");
        assert!(m.contains("unknown field") && m.contains(bad) && m.contains("line "), "{m}");
    }
    let (_, m) = failure(&format!("{DEFAULT}\n[outputs]\nvtk = true\n"));
    assert!(m.contains("unknown field `outputs`"), "{m}");
}

#[test]
fn syntax_errors_carry_line_and_column() {
    let (_, m) = failure(&with("length = 2.0", "length = 2.0.0"));
    assert!(m.starts_with("line 10, column"), "{m}");
    let (_, m) = failure(&with("length = 2.0", "length = \"long\""));
    assert!(m.contains("line 10, column 10") && m.contains("expected a number"), "{m}");
}

/// Parser messages in the scene's terms (issue #13): names listed for a non-name, `[[t]]` for `[t]` and back,
/// a date-time where a number belongs, an element count beyond i64 with its own value.
#[test]
fn parser_messages_use_the_scenes_terms() {
    let (_, m) = failure(&with("kind = \"static\"", "kind = 3"));
    assert!(m.contains("integer `3`, expected one of \"static\", \"modal\", \"dynamic\""), "{m}");
    assert!(!m.contains("wanted string or table"), "{m}");
    let (_, m) = failure(&with("[analysis]", "[[analysis]]"));
    assert!(
        m.starts_with("line 4, column 1: [analysis] is one table") && m.contains("write the header [analysis]"),
        "{m}"
    );
    let (_, m) = failure(&with("[[supports]]", "[supports]"));
    assert!(m.contains("write each entry's header as [[supports]]"), "{m}");
    let (_, m) = failure(&with("length = 2.0", "length = 1979-05-27T07:32:00Z"));
    assert!(m.contains("invalid type: date-time 1979-05-27T07:32:00Z, expected a number"), "{m}");
    let (_, m) = failure(&with("length = 2.0", "length = { value = 2.0 }"));
    assert!(m.contains("invalid type: table, expected a number"), "{m}");
    let (_, m) = failure(&with("kind = \"clamped\"", "kind = \"glued\""));
    assert!(m.contains("unknown variant `glued`, expected one of `clamped`, `pinned`, `simply_supported`"), "{m}");
    // 2^63 does not fit an i64: the message quotes it, not i64::MAX
    let (k, m) = failure(&with("elements = 16", "elements = 9223372036854775808"));
    assert_eq!(k, "body.elements");
    assert!(m.contains("got 9223372036854775808"), "{m}");
    let (_, m) = failure(&with("elements = 16", "elements = -3"));
    assert!(m.contains("must be a positive integer, got -3"), "{m}");
    // continuity takes its lower-case aliases still
    load_str(&with("kernel = \"auto\"", "kernel = \"auto\"\ncontinuity = \"c0\""), "a").unwrap();
}

/// Every scene name deserializes from the name it serializes to (the names are hand-listed for the messages).
#[test]
fn scene_names_round_trip() {
    fn round<T: serde::Serialize + serde::de::DeserializeOwned + PartialEq + std::fmt::Debug>(values: &[T]) {
        for v in values {
            let j = serde_json::to_value(v).unwrap();
            assert!(j.is_string(), "{j}");
            assert_eq!(&serde_json::from_value::<T>(j).unwrap(), v);
        }
    }
    use schema::*;
    round(&[AnalysisKind::Static, AnalysisKind::Modal, AnalysisKind::Dynamic]);
    round(BodyKind::ALL);
    use IntegrationKind as I;
    round(&[I::Full, I::Reduced, I::Sri, I::Fbar, I::PoissonSplit]);
    round(&[KernelChoice::Auto, KernelChoice::Generated, KernelChoice::Generic]);
    round(&[Connection::Type1, Connection::Type2]);
    round(&[LayerElements::Auto, LayerElements::Combined, LayerElements::Separate]);
    round(&[LayerSupports::EveryLayer, LayerSupports::Reference]);
    round(&[Continuity::C0, Continuity::C1]);
    round(&[MaterialModel::Svk, MaterialModel::Orthotropic]);
    round(&[Plane::Stress, Plane::Strain]);
    round(&[SupportKind::Clamped, SupportKind::Pinned, SupportKind::SimplySupported]);
    round(&[LoadKind::Point, LoadKind::Gravity, LoadKind::Moment]);
}

/// Huge names and values are cut in messages (80 characters, an ellipsis and the length), and numbers print
/// short (issue #13).
#[test]
fn echoed_names_values_and_numbers_are_bounded() {
    let n = 200_000;
    let huge = "p".repeat(n);
    let cut = format!("({n} characters)");
    let probes = format!("{DEFAULT}\n[[probes]]\nname = \"{huge}\"\nat = [1.0, 0.0]\n");
    for text in [
        probes.clone() + &format!("[[probes]]\nname = \"{huge}\"\nat = [1.0, 0.0]\n"),
        probes.replace("at = [1.0, 0.0]", "at = [3.0, 0.0]"),
        with("material = \"steel\"", &format!("material = \"{huge}\"")),
        with("at = \"x=0\"", &format!("at = \"x={huge}\"")),
        with("length = 2.0", &format!("length = \"{huge}\"")),
        with("length = 2.0", &format!("length = 2.0\n{huge} = 1")),
        format!("length = 1\n[body]\nlength = \"{huge}\""),
        DEFAULT
            .replace("[materials.steel]", &format!("[materials.{huge}]"))
            .replace("density = 7800.0", "density = -1"),
    ] {
        let e = load_str(&text, "t.toml").unwrap_err().to_string();
        assert!(e.len() < 1000, "{} bytes: {}", e.len(), &e[..300]);
        assert!(e.contains(&cut) || e.contains(&format!("({} characters)", n + 2)) || e.contains("…\n"), "{e}");
    }
    let (_, m) = failure(&with("thickness = 0.1 ", "thickness = -5e-324 "));
    assert!(m.ends_with("got -5e-324"), "{m}");
    let (_, m) = failure(&with("width = 0.1", "width = -1e308"));
    assert!(m.ends_with("got -1e308"), "{m}");
    let (_, m) = failure(&with("at = [2.0, 0.0]", "at = [1e300, 0.0]"));
    assert!(m.contains("at (1e300, 0) is outside") && m.len() < 200, "{m}");
    use crate::problem::checks::{clip, num, quoted};
    assert_eq!(num(2.07e11), "2.07e11");
    assert_eq!(num(-0.002), "-0.002");
    assert_eq!(num(0.0), "0");
    assert_eq!(clip("short"), "short");
    assert_eq!(clip(&"é".repeat(81)), format!("{}… (81 characters)", "é".repeat(80)));
    assert_eq!(quoted(&"a".repeat(90)), format!("\"{}…\" (90 characters)", "a".repeat(80)));
}

/// `analysis.reuse_tangent` (modified Newton) is in [0, 1), named in the error; a reused tangent reaches full
/// Newton's equilibrium (the Newton tolerance 1e-9 bounds the difference; asserted to 1e-7 relative on the tip)
/// with fewer factorisations than iterations.
#[test]
fn reuse_tangent_is_bounded_and_reaches_the_same_equilibrium() {
    for bad in ["1", "1.5", "-0.1", "nan"] {
        let (k, m) = failure(&with("[analysis]\n", &format!("[analysis]\nreuse_tangent = {bad}\n")));
        assert_eq!(k, "analysis.reuse_tangent", "{m}");
        assert!(m.contains("0 ≤ reuse_tangent < 1"), "{m}");
    }
    let full = load_str(&with("[analysis]\n", "[analysis]\n"), "a").unwrap();
    let modified = load_str(&with("[analysis]\n", "[analysis]\nreuse_tangent = 0.5\n"), "a").unwrap();
    assert_eq!(full.analysis.reuse_tangent, 0.0);
    assert_eq!(modified.analysis.reuse_tangent, 0.5);
    let a = crate::run_scene(&full, "a").expect("full Newton solves");
    let b = crate::run_scene(&modified, "a").expect("modified Newton solves");
    let (ua, ub) = (&a.probes[0].displacement, &b.probes[0].displacement);
    let norm = ua.iter().map(|x| x * x).sum::<f64>().sqrt();
    let diff = ua.iter().zip(ub).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt();
    assert!(diff <= 1e-7 * norm, "modified Newton: {ub:?} against {ua:?}");
    assert!(b.timing.factorisations < b.timing.newton_iterations, "{:?}", b.timing);
}

/// `analysis.tolerance` is bounded by what can be trusted (0.999999 returned half the deflection).
#[test]
fn tolerance_is_bounded() {
    for bad in ["0.999999", "0.01", "0", "-1e-9", "nan"] {
        let (k, m) = failure(&with("[analysis]\n", &format!("[analysis]\ntolerance = {bad}\n")));
        assert_eq!(k, "analysis.tolerance", "{m}");
        assert!(m.contains("0 < tolerance ≤ 0.001") && m.contains("not in equilibrium"), "{m}");
    }
    for good in ["1e-3", "1e-6", "1e-12"] {
        let s = load_str(&with("[analysis]\n", &format!("[analysis]\ntolerance = {good}\n")), "a").unwrap();
        assert_eq!(s.analysis.tolerance, Some(good.parse().unwrap()));
    }
}

/// Poisson ratios near −1 or 0.5 give a notice naming the layer and the material key, not an error.
#[test]
fn near_singular_poisson_ratio_is_noticed() {
    let at = |nu: &str| load_str(&with("poisson_ratio = 0.0", &format!("poisson_ratio = {nu}")), "a").unwrap();
    assert!(at("0.3").notices().is_empty() && at("0.49").notices().is_empty() && at("-0.9").notices().is_empty());
    let n = at("-0.9999999").notices();
    assert_eq!(n.len(), 1, "{n:?}");
    assert!(
        n[0].starts_with("body.layers[0] (materials.steel.poisson_ratio = -0.9999999): the SVK layer is near-singular"),
        "{n:?}"
    );
    // plane stress (beam2d) stays regular as ν → 0.5 and says so; 3D bodies and plane strain are near-singular
    let mut p = at("0.4999999");
    let n = p.notices();
    assert!(n.len() == 1 && n[0].contains("nearly incompressible") && n[0].contains("stays regular"), "{n:?}");
    p.body.kind = BodyKind::Plate;
    let n = p.notices();
    assert!(n.len() == 1 && n[0].contains("near-singular and the elements lock") && n[0].contains("≤ 0.49"), "{n:?}");
    let strain =
        with("poisson_ratio = 0.0", "poisson_ratio = 0.4999999").replace("plane = \"stress\"", "plane = \"strain\"");
    let n = load_str(&strain, "a").unwrap().notices();
    assert!(
        n.len() == 1 && n[0].contains("body.layers[0] (materials.steel.poisson_ratio") && n[0].contains("lock"),
        "{n:?}"
    );
}
