//! Bad input gets a clear error naming the place (key, file, line), exit code 1, and never a panic.
//! Runs the `ancf` binary on scene files written to a per-test temporary directory.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const DEFAULT: &str = include_str!("../scenes/cantilever.toml");

/// A fresh directory for one test.
fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ancf-bad-input-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create temp dir");
    dir
}

/// The default scene with one exact substring replaced.
fn with(from: &str, to: &str) -> String {
    assert!(DEFAULT.contains(from), "default scene lacks {from:?}");
    DEFAULT.replacen(from, to, 1)
}

fn run(dir: &Path, scene: &str, extra: &[&str]) -> Output {
    let path = dir.join("scene.toml");
    std::fs::write(&path, scene).expect("write scene");
    Command::new(env!("CARGO_BIN_EXE_ancf"))
        .arg("run")
        .arg(&path)
        .args(extra)
        .current_dir(dir)
        .output()
        .expect("run ancf")
}

/// Runs `scene`, expects failure with exit code 1 and no panic; returns stderr.
fn fails(test: &str, scene: &str) -> String {
    let out = run(&temp_dir(test), scene, &[]);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "expected exit code 1; stderr:\n{stderr}");
    assert!(!stderr.contains("panicked"), "panic:\n{stderr}");
    assert!(stderr.starts_with("error: "), "stderr:\n{stderr}");
    assert!(stderr.contains("scene.toml"), "file not named:\n{stderr}");
    stderr
}

#[test]
fn malformed_toml_shows_line_and_column() {
    let err = fails("malformed", &with("length = 2.0", "length = = 2.0"));
    assert!(err.contains("line 10, column"), "{err}");
}

#[test]
fn unknown_key_is_named() {
    let err = fails("unknown-key", &with("elements = 16", "elements = 16\nelemnts = 8"));
    assert!(err.contains("elemnts") && err.contains("line 13"), "{err}");
}

#[test]
fn missing_material_names_layer_and_material() {
    let err = fails("missing-material", &with("material = \"steel\"", "material = \"aluminium\""));
    assert!(err.contains("body.layers[0].material") && err.contains("aluminium"), "{err}");
    assert!(err.contains("steel"), "defined materials not listed: {err}");
}

#[test]
fn negative_thickness_is_named() {
    let err = fails("negative-thickness", &with("thickness = 0.1 ", "thickness = -0.002 "));
    assert!(err.contains("body.layers[0].thickness") && err.contains("-0.002"), "{err}");
}

#[test]
fn probe_outside_the_body_is_named() {
    let err = fails("probe-outside", &with("name = \"tip\"\nat = [2.0, 0.0]", "name = \"tip\"\nat = [2.5, 0.0]"));
    assert!(err.contains("probes[0]") && err.contains("\"tip\"") && err.contains("outside"), "{err}");
}

/// Needs the solver's rigid-body check.
#[test]
fn unsupported_model_names_a_free_motion() {
    let scene = with(
        "[[supports]]\nat = \"x=0\"                     # the whole cross-section at x = 0\nkind = \"clamped\"",
        "",
    );
    assert!(!scene.contains("[[supports]]"));
    let err = fails("unsupported", &scene);
    assert!(err.contains("not supported") && err.contains("translation"), "{err}");
}

/// Needs the static solver.
#[test]
fn non_converging_load_names_the_load_factor() {
    let scene = with("force = [0.0, -155250.0]", "force = [0.0, -1e13]").replace("load_steps = 10", "load_steps = 1");
    let err = fails("no-convergence", &scene);
    assert!(err.contains("load factor"), "{err}");
}

#[test]
fn failure_json_is_written() {
    let dir = temp_dir("failure-json");
    let out = run(&dir, &with("thickness = 0.1 ", "thickness = -0.002 "), &["--json", "out.json"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let text = std::fs::read_to_string(dir.join("out.json")).expect("failure JSON written");
    let json: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    assert_eq!(json["converged"], false, "{json}");
    let error = json["error"].as_str().expect("error is a string");
    assert!(error.contains("body.layers[0].thickness"), "{error}");
}

#[test]
fn missing_file_is_named() {
    let dir = temp_dir("missing-file");
    let out = Command::new(env!("CARGO_BIN_EXE_ancf"))
        .args(["run", "no-such-scene.toml"])
        .current_dir(&dir)
        .output()
        .expect("run ancf");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("no-such-scene.toml") && !stderr.contains("panicked"), "{stderr}");
}

#[test]
fn usage_error_exits_with_2() {
    let out = Command::new(env!("CARGO_BIN_EXE_ancf")).arg("--no-such-flag").output().expect("run ancf");
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn zero_threads_is_named() {
    let err = fails("zero-threads", &with("[analysis]\n", "[analysis]\nthreads = 0\n"));
    assert!(err.contains("analysis.threads"), "{err}");
}

#[test]
fn loose_tolerance_is_named() {
    let err = fails("loose-tolerance", &with("[analysis]\n", "[analysis]\ntolerance = 0.999999\n"));
    assert!(err.contains("analysis.tolerance") && err.contains("0.999999") && err.contains("≤ 0.001"), "{err}");
}

/// A 5 MB single-line value gives an error of a few hundred bytes, and so does the failure JSON.
#[test]
fn huge_scene_line_gives_a_short_error() {
    let dir = temp_dir("huge-line");
    let scene = with("length = 2.0", &format!("length = \"{}\"", "x".repeat(5_000_000)));
    let out = run(&dir, &scene, &["--json", "out.json"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr.len() < 1000 && stderr.contains("(5000000 characters)"), "{} bytes", stderr.len());
    let json = std::fs::read_to_string(dir.join("out.json")).expect("failure JSON");
    assert!(json.len() < 1500, "{} bytes", json.len());
}

#[test]
fn non_name_where_a_name_belongs_lists_the_names() {
    let err = fails("kind-3", &with("kind = \"static\"", "kind = 3"));
    assert!(err.contains("expected one of \"static\", \"modal\", \"dynamic\""), "{err}");
}

/// A near-singular Poisson ratio is a notice in the JSON (the run goes on), naming the layer and material key.
#[test]
fn near_singular_poisson_ratio_is_a_notice() {
    let dir = temp_dir("poisson-notice");
    let out = run(&dir, &with("poisson_ratio = 0.0", "poisson_ratio = -0.9999999"), &["--json", "out.json"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("notice: body.layers[0] (materials.steel.poisson_ratio = -0.9999999)"), "{stdout}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out.json")).unwrap()).unwrap();
    let notices = json["notices"].as_array().expect("notices");
    assert!(notices.iter().any(|n| n.as_str().is_some_and(|n| n.contains("near-singular"))), "{json}");
}
