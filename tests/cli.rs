//! The command line: the embedded default scene, and `ancf run … --json` with every contract key.

use std::path::PathBuf;
use std::process::Command;

fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ancf-cli-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create temp dir");
    dir
}

#[test]
fn default_run_prints_the_tip_displacement() {
    let out = Command::new(env!("CARGO_BIN_EXE_ancf")).output().expect("run ancf");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "exit {:?}; stderr:\n{stderr}", out.status.code());
    assert!(stdout.contains("tip") && stdout.contains("uy ="), "stdout:\n{stdout}");
    assert!(stdout.contains("cantilever.toml"), "stdout:\n{stdout}");
}

#[test]
fn run_writes_json_with_every_contract_key() {
    let out_path = temp_dir("json").join("out.json");
    let out = Command::new(env!("CARGO_BIN_EXE_ancf"))
        .args(["run", "scenes/cantilever.toml", "--json"])
        .arg(&out_path)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run ancf");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "exit {:?}; stderr:\n{stderr}", out.status.code());
    let text = std::fs::read_to_string(&out_path).expect("JSON written");
    let j: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    assert_eq!(j["analysis"], "static", "{j}");
    assert_eq!(j["converged"], true, "{j}");
    assert!(j["dofs"].as_u64().is_some_and(|d| d > 0), "{j}");
    assert!(matches!(j["kernel"].as_str(), Some("generated" | "generic")), "{j}");
    assert!(j["newton_iterations"].as_u64().is_some_and(|n| n >= 1), "{j}");
    assert!(j["wall_time_s"].as_f64().is_some_and(|t| t >= 0.0), "{j}");
    for phase in ["kernel_s", "assembly_s", "factorisation_s", "other_s", "total_s"] {
        assert!(j["timing"][phase].as_f64().is_some_and(|t| t >= 0.0), "timing.{phase}: {j}");
    }
    assert_eq!(j["timing"]["newton_iterations"], j["newton_iterations"], "{j}");
    let tip = j["probes"]["tip"]["displacement"].as_array().expect("probes.tip.displacement");
    assert_eq!(tip.len(), 2, "{j}");
    assert!(tip.iter().all(|u| u.as_f64().is_some_and(f64::is_finite)), "{j}");
    assert!(tip[1].as_f64().is_some_and(|uy| uy < 0.0), "the tip moves down: {j}");
    assert!(j["constraints"]["rows"].as_u64().is_some(), "{j}");
    assert!(j["constraints"]["redundant"].as_u64().is_some(), "{j}");
}
