//! One test per class of error and notice a user can see that tests/bad_input.rs does not cover already (the
//! list of every class is docs/errors.md): a model too large for the machine's memory, an element turned inside
//! out, a load far too large for the model, a Newton failure that says what happened, and the sanity notices
//! (large strain, implausible modulus, an ignored key, a self-overlapping arc, calm redundant rows, short
//! elements). Scene texts are parsed here because the messages name scene keys.

use std::path::PathBuf;
use std::process::Command;

use laminate_ancf::{Error, run_scene, scene};

const DEFAULT: &str = include_str!("../scenes/cantilever.toml");

/// The default scene with one exact substring replaced.
fn with(from: &str, to: &str) -> String {
    assert!(DEFAULT.contains(from), "default scene lacks {from:?}");
    DEFAULT.replacen(from, to, 1)
}

/// A one-layer steel scene of `element` with `elements`, layer thickness `h`, clamped at x = 0, and `extra`
/// tables (loads, probes).
fn scene_of(element: &str, elements: &str, h: f64, extra: &str) -> String {
    format!(
        "[analysis]\nkind = \"static\"\nload_steps = 1\n\n[body]\nelement = \"{element}\"\nlength = 1.0\nwidth = 0.1\n\
         elements = {elements}\n\n[[body.layers]]\nthickness = {h}\nmaterial = \"steel\"\n\n[materials.steel]\n\
         model = \"svk\"\nyoungs_modulus = 2.07e11\npoisson_ratio = 0.3\ndensity = 7800.0\n\n[[supports]]\n\
         at = \"x=0\"\nkind = \"clamped\"\n{extra}"
    )
}

fn run_text(text: &str) -> Result<laminate_ancf::Report, Error> {
    scene::load_str(text, "scene.toml").and_then(|p| run_scene(&p, "scene.toml"))
}

fn notices(text: &str) -> Vec<String> {
    scene::load_str(text, "scene.toml").expect("scene parses").notices()
}

fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ancf-error-messages-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create temp dir");
    dir
}

/// Runs the CLI on `text` with `--json out.json`: (exit code, stderr, the JSON).
fn cli(test: &str, text: &str) -> (Option<i32>, String, serde_json::Value) {
    let dir = temp_dir(test);
    std::fs::write(dir.join("scene.toml"), text).expect("write scene");
    let out = Command::new(env!("CARGO_BIN_EXE_ancf"))
        .args(["run", "scene.toml", "--json", "out.json"])
        .current_dir(&dir)
        .output()
        .expect("run ancf");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let json = std::fs::read_to_string(dir.join("out.json")).expect("the JSON is written, also on failure");
    (out.status.code(), stderr, serde_json::from_str(&json).expect("valid JSON"))
}

/// Models that would abort the process with an allocation failure (`memory allocation of 96000192000096 bytes
/// failed` for the first) are refused before anything is allocated, naming the key, the estimate and the
/// machine's memory; the failure JSON is written. Each estimate is above 1 TiB, so the test holds on any
/// ordinary machine.
#[test]
fn models_too_large_for_memory_are_refused_by_key() {
    let plate = |grid: &str| scene_of("plate", grid, 0.01, "");
    for (test, text, key) in [
        ("plate-1e6x1e6", plate("[1000000, 1000000]"), "`body.elements`"),
        ("plate-3000x3000", plate("[3000, 3000]"), "`body.elements`"),
        (
            "c0-20000-layers",
            scene_of("beam2d", "20", 1e-5, "").replace("[body]\n", "[body]\ncontinuity = \"C0\"\n").replace(
                "[[body.layers]]\nthickness = 0.00001\nmaterial = \"steel\"\n",
                &"[[body.layers]]\nthickness = 0.00001\nmaterial = \"steel\"\n".repeat(20_000),
            ),
            "`body.layers`",
        ),
    ] {
        let (code, stderr, json) = cli(test, &text);
        assert_eq!(code, Some(1), "{test}: {stderr}");
        assert!(!stderr.contains("panicked") && !stderr.contains("memory allocation"), "{test}: {stderr}");
        assert!(stderr.contains(key) && stderr.contains("more than this machine's"), "{test}: {stderr}");
        assert!(stderr.contains("iB of memory"), "{test}: {stderr}");
        let error = json["error"].as_str().expect("error string");
        assert!(error.contains(key) && json["converged"] == false, "{test}: {json}");
    }
}

/// One element under an axial compression of 2e9 N "converged" with the tip at ux = −2.33 m on a 1 m beam,
/// folded through itself (det F < 0). Now the accepted state is checked: an error naming the element, layer and
/// load factor.
#[test]
fn inverted_element_is_an_error_naming_element_layer_and_load_factor() {
    let load = "[[loads]]\nkind = \"point\"\nat = [1.0, 0.0]\nforce = [-2e9, 0.0]\n";
    let text = scene_of("beam2d", "1", 0.05, load);
    match run_text(&text) {
        Err(e @ Error::Inverted { .. }) => {
            let m = e.to_string();
            assert!(m.contains("inside out") && m.contains("layer 0, element 0") && m.contains("load factor"), "{m}");
            assert!(m.contains("det F"), "{m}");
        }
        other => panic!("expected Error::Inverted, got {other:?}"),
    }
    // Half the elastic limit of compression is accepted (det F > 0 throughout).
    let text = scene_of("beam2d", "1", 0.05, &load.replace("-2e9", "-1e8"));
    assert!(run_text(&text).is_ok());
}

/// The same check for beam3d (a two-layer laminate, layers as one combined element and as separate elements) and
/// for the plate: a compression beyond SVK's limit point (0.19 E A for a bar) turns the loaded element inside out.
#[test]
fn inverted_elements_are_found_in_every_element_and_layer_layout() {
    let two_layers = |text: String| {
        text.replace(
            "[[body.layers]]\nthickness = 0.05\nmaterial = \"steel\"\n",
            "[[body.layers]]\nthickness = 0.025\nmaterial = \"steel\"\n\n[[body.layers]]\nthickness = 0.025\nmaterial = \"steel\"\n",
        )
    };
    let beam3d =
        scene_of("beam3d", "1", 0.05, "[[loads]]\nkind = \"point\"\nat = [1.0, 0.0, 0.0]\nforce = [-2e9, 0.0, 0.0]\n");
    let separate = two_layers(beam3d.clone()).replace("[body]\n", "[body]\nlayer_elements = \"separate\"\n");
    let plate = scene_of(
        "plate",
        "[1, 1]",
        0.05,
        "[[loads]]\nkind = \"point\"\nat = [1.0, 0.05, 0.0]\nforce = [-2e9, 0.0, 0.0]\n\n[[loads]]\nkind = \"point\"\nat = [1.0, 0.1, 0.0]\nforce = [-2e9, 0.0, 0.0]\n\n[[loads]]\nkind = \"point\"\nat = [1.0, 0.0, 0.0]\nforce = [-2e9, 0.0, 0.0]\n",
    );
    for (name, text) in [
        ("beam3d", beam3d.clone()),
        ("beam3d two layers", two_layers(beam3d)),
        ("beam3d separate", separate),
        ("plate", plate),
    ] {
        match run_text(&text) {
            Err(e @ Error::Inverted { .. }) => assert!(e.to_string().contains("element"), "{name}: {e}"),
            other => panic!("{name}: expected Error::Inverted, got {other:?}"),
        }
    }
}

/// A load 10¹² times too large used to be reported as "singular at load factor 0 (is the model supported?)":
/// now both possibilities and the load factor.
#[test]
fn huge_load_names_both_causes() {
    let text = with("force = [0.0, -155250.0]", "force = [0.0, -1.5e17]").replace("load_steps = 10", "load_steps = 1");
    match run_text(&text) {
        Err(Error::NoConvergence { load_factor, reason }) => {
            assert_eq!(load_factor, 1.0);
            assert!(reason.contains("not fully supported") && reason.contains("far too large"), "{reason}");
        }
        other => panic!("expected NoConvergence, got {other:?}"),
    }
}

/// "did not converge … (residual 3.9e1 → 2.2e-7, not converging)" says what equilibrium needed.
#[test]
fn newton_failure_says_what_was_needed() {
    let text = with("force = [0.0, -155250.0]", "force = [0.0, -3e7]")
        .replace("load_steps = 10", "load_steps = 1\nmax_iterations = 1");
    match run_text(&text) {
        Err(Error::NoConvergence { reason, .. }) => {
            assert!(reason.contains("did not converge in 1 iterations"), "{reason}");
            assert!(
                reason.contains("equilibrium needs a residual ≤") && reason.contains("last correction"),
                "{reason}"
            );
        }
        other => panic!("expected NoConvergence, got {other:?}"),
    }
}

/// A clamped beam2d cantilever (length 1, thickness 0.05) with 10 000 elements (l_e/h = 0.002) failed Newton at
/// load factor 1/256 after 8 cuts; its residual stalls at the round-off floor of the forces (~1e-4 of the load),
/// which the solver now accepts. Reference: the same cantilever with 1 000 elements (l_e/h = 0.02, residual
/// 3.6e-6 of the load, below the notice's 1e-5); the meshes agree to 1e-6 (measured 3.4e-7, docs/validation.md).
#[test]
fn short_elements_converge_at_the_roundoff_floor() {
    let extra = "[[loads]]\nkind = \"point\"\nat = [1.0, 0.0]\nforce = [0.0, -1000.0]\n\n[[probes]]\nname = \"tip\"\n\
                 at = [1.0, 0.0]\n";
    let tip = |n: usize| {
        let report = run_text(&scene_of("beam2d", &n.to_string(), 0.05, extra)).expect("converges");
        (report.probes[0].displacement[1], report.notices)
    };
    let (coarse, coarse_notices) = tip(1000);
    let (fine, fine_notices) = tip(10_000);
    assert!((fine / coarse - 1.0).abs() < 1e-6, "{fine} vs {coarse}");
    assert!(!coarse_notices.iter().any(|n| n.contains("round-off")), "{coarse_notices:?}");
    assert!(fine_notices.iter().any(|n| n.contains("l_e/h = 0.002") && n.contains("round-off")), "{fine_notices:?}");
}

/// Strains beyond what SVK represents: a steel bar stretched by about 10 % gets a notice naming the layer and
/// the law; a 0.1 % stretch does not. Reference: E11 = (λ² − 1)/2 for the stretch λ; uniaxial SVK stress
/// S11 ≈ E E11, so F = E A E11 gives E11 ≈ 0.1 for F = 2.07e11 × 5e-3 × 0.1.
#[test]
fn large_strain_in_an_svk_layer_is_a_notice() {
    let load = |f: &str| format!("[[loads]]\nkind = \"point\"\nat = [1.0, 0.0]\nforce = [{f}, 0.0]\n");
    let report = run_text(&scene_of("beam2d", "2", 0.05, &load("1.035e8"))).expect("converges");
    let notice = report.notices.iter().find(|n| n.contains("large strain")).expect("a large-strain notice");
    assert!(notice.contains("layer 0") && notice.contains("St. Venant–Kirchhoff"), "{notice}");
    let report = run_text(&scene_of("beam2d", "2", 0.05, &load("1.035e6"))).expect("converges");
    assert!(!report.notices.iter().any(|n| n.contains("large strain")), "{:?}", report.notices);
}

/// `youngs_modulus = 210` typed for 210 GPa, and an `angle` on an isotropic layer (ignored), are notices.
#[test]
fn implausible_modulus_and_ignored_angle_are_notices() {
    let n = notices(&with("youngs_modulus = 2.07e11", "youngs_modulus = 210"));
    assert!(n.iter().any(|n| n.contains("`materials.steel.youngs_modulus` = 210 Pa") && n.contains("GPa")), "{n:?}");
    let n = notices(&with("material = \"steel\"", "material = \"steel\"\nangle = 30.0"));
    assert!(n.iter().any(|n| n.contains("`body.layers[0].angle` = 30 is ignored") && n.contains("isotropic")), "{n:?}");
    assert!(notices(DEFAULT).is_empty(), "{:?}", notices(DEFAULT));
}

/// A curved beam whose arc turns twice around its centre overlaps itself: a notice naming `body.radius`.
#[test]
fn self_overlapping_arc_is_a_notice() {
    let turns = |radius: f64| {
        let text = with("length = 2.0", &format!("length = 2.0\nradius = {radius}"));
        notices(&text).into_iter().filter(|n| n.contains("`body.radius`") && n.contains("overlaps itself")).count()
    };
    assert_eq!(turns(1.0 / (2.0 * std::f64::consts::PI)), 1); // two full turns
    assert_eq!(turns(1.0), 0); // a third of one
}

/// The connection type 2 default (`layer_supports = "every_layer"`) repeats support rows the layer ties hold:
/// the notice says that calmly, as expected; it does not warn.
#[test]
fn expected_redundant_rows_are_said_calmly() {
    let layer = "[[body.layers]]\nthickness = 0.05\nmaterial = \"steel\"\n";
    let text = with("[[body.layers]]                # bottom (lowest y) to top; y = 0 is the laminate's mid-surface\nthickness = 0.1                # m\nmaterial = \"steel\"\n", &layer.repeat(2))
        .replace("[body]\n", "[body]\nconnection = \"type2\"\n");
    let report = run_text(&text).expect("solves");
    let notice = report.notices.iter().find(|n| n.contains("redundant")).expect("a redundant-rows notice");
    assert!(notice.contains("expected with layer_supports = \"every_layer\""), "{notice}");
}
