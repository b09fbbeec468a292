//! The command line: the embedded default scene, `ancf run … --json` with every contract key, and `ancf kernels`.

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

/// The default scene in a fresh directory of its own (`scene.toml`), for the output tests.
fn scene_in(test: &str) -> (PathBuf, PathBuf) {
    let dir = temp_dir(test);
    let scene = dir.join("scene.toml");
    std::fs::copy(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cantilever.toml"), &scene).expect("copy scene");
    (dir, scene)
}

fn ancf() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ancf"))
}

/// The file names in `dir`, sorted.
fn listing(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("read dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("JSON written")).expect("valid JSON")
}

/// `ancf run S --json o.json | true`: the JSON is written first and a closed stdout ends the summary quietly.
#[test]
fn closed_stdout_still_writes_the_json() {
    use std::process::Stdio;
    let (dir, scene) = scene_in("closed-stdout");
    let out = dir.join("o.json");
    let mut child = ancf()
        .arg("run")
        .arg(&scene)
        .arg("--json")
        .arg(&out)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn ancf");
    drop(child.stdout.take()); // the reader goes away before the summary is printed
    let result = child.wait_with_output().expect("wait");
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(0), "stderr:\n{stderr}");
    assert!(!stderr.contains("panicked") && stderr.is_empty(), "stderr:\n{stderr}");
    assert_eq!(json(&out)["converged"], true);
}

/// `ancf > /dev/full` and `2>/dev/full`: exit codes, never a panic (exit 101).
#[cfg(target_os = "linux")]
#[test]
fn full_stdout_or_stderr_is_not_a_panic() {
    use std::fs::OpenOptions;
    let full = || OpenOptions::new().write(true).open("/dev/full").expect("open /dev/full");
    let (dir, scene) = scene_in("dev-full");
    let out = dir.join("o.json");
    // a full stdout: the summary is lost, which is an error (exit 1); the JSON was written before it
    let r = ancf().arg("run").arg(&scene).arg("--json").arg(&out).stdout(full()).output().expect("run");
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "stderr:\n{stderr}");
    assert!(stderr.contains("stdout") && !stderr.contains("panicked"), "stderr:\n{stderr}");
    assert_eq!(json(&out)["converged"], true);
    let r = ancf().stdout(full()).output().expect("run");
    assert_eq!(r.status.code(), Some(1), "{}", String::from_utf8_lossy(&r.stderr));
    // a failing scene with a full stderr: exit 1 and the failure JSON
    let bad = dir.join("bad.toml");
    let text = std::fs::read_to_string(&scene).unwrap().replacen("thickness = 0.1 ", "thickness = -1 ", 1);
    std::fs::write(&bad, text).unwrap();
    std::fs::remove_file(&out).unwrap();
    let r = ancf().arg("run").arg(&bad).arg("--json").arg(&out).stderr(full()).output().expect("run");
    assert_eq!(r.status.code(), Some(1));
    assert!(json(&out)["error"].as_str().is_some_and(|e| e.contains("body.layers[0].thickness")));
    // help and usage errors to full streams
    assert_eq!(ancf().arg("--help").stdout(full()).status().expect("run").code(), Some(0));
    assert_eq!(ancf().arg("--no-such-flag").stderr(full()).status().expect("run").code(), Some(2));
}

/// `--json` naming the scene itself (the same path, another spelling, a symbolic or a hard link) is refused
/// with exit code 2 before anything runs, and the scene is left as it was.
#[test]
fn json_path_equal_to_the_scene_is_refused() {
    let (dir, scene) = scene_in("same-path");
    let before = std::fs::read(&scene).unwrap();
    let mut outputs = vec![scene.clone(), dir.join("sub").join("..").join("scene.toml")];
    std::fs::create_dir(dir.join("sub")).unwrap();
    std::fs::hard_link(&scene, dir.join("hard.toml")).unwrap();
    outputs.push(dir.join("hard.toml"));
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(&scene, dir.join("link.toml")).unwrap();
        outputs.push(dir.join("link.toml"));
    }
    for out in &outputs {
        let r = ancf().arg("run").arg(&scene).arg("--json").arg(out).output().expect("run");
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{}: {stderr}", out.display());
        assert!(stderr.starts_with("error: --json") && stderr.contains("refusing to overwrite"), "{stderr}");
        assert!(r.stdout.is_empty());
        assert_eq!(std::fs::read(&scene).unwrap(), before, "{} changed the scene", out.display());
    }
    // run from the scene's folder with a relative output path
    let r = ancf().args(["run", "scene.toml", "--json", "./scene.toml"]).current_dir(&dir).output().expect("run");
    assert_eq!(r.status.code(), Some(2));
    assert_eq!(std::fs::read(&scene).unwrap(), before);
}

/// The JSON replaces an old file atomically (a temporary file in the same folder, renamed): no temporary file
/// is left, after a success or a failed write, and a symbolic link at the output is followed, not replaced.
#[test]
fn json_is_written_atomically() {
    let (dir, scene) = scene_in("atomic");
    let out = dir.join("out.json");
    std::fs::write(&out, "old").unwrap();
    for _ in 0..2 {
        let r = ancf().arg("run").arg(&scene).arg("--json").arg(&out).output().expect("run");
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        assert_eq!(json(&out)["converged"], true);
        assert_eq!(listing(&dir), ["out.json", "scene.toml"]);
    }
    // a folder that does not exist: exit 1, the path named, nothing left behind
    let missing = dir.join("no-such-dir").join("out.json");
    let r = ancf().arg("run").arg(&scene).arg("--json").arg(&missing).output().expect("run");
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("no-such-dir") && !stderr.contains("panicked"), "{stderr}");
    assert_eq!(listing(&dir), ["out.json", "scene.toml"]);
    #[cfg(unix)]
    {
        let real = dir.join("real.json");
        std::fs::remove_file(&out).unwrap();
        std::fs::write(&real, "old").unwrap();
        std::os::unix::fs::symlink(&real, &out).unwrap();
        let r = ancf().arg("run").arg(&scene).arg("--json").arg(&out).output().expect("run");
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        assert!(std::fs::symlink_metadata(&out).unwrap().file_type().is_symlink());
        assert_eq!(json(&real)["converged"], true);
        assert_eq!(listing(&dir), ["out.json", "real.json", "scene.toml"]);
    }
}

/// The Newton tolerance used is reported: `"tolerance"` in the JSON and a summary line (default 1e-9).
#[test]
fn tolerance_used_is_reported() {
    let (dir, scene) = scene_in("tolerance");
    let out = dir.join("out.json");
    let r = ancf().arg("run").arg(&scene).arg("--json").arg(&out).output().expect("run");
    assert!(String::from_utf8_lossy(&r.stdout).contains("\ntolerance    1e-9 "));
    assert_eq!(json(&out)["tolerance"], 1e-9);
    let text = std::fs::read_to_string(&scene).unwrap().replacen("[analysis]\n", "[analysis]\ntolerance = 1e-6\n", 1);
    std::fs::write(&scene, text).unwrap();
    let r = ancf().arg("run").arg(&scene).arg("--json").arg(&out).output().expect("run");
    assert!(String::from_utf8_lossy(&r.stdout).contains("\ntolerance    1e-6 "));
    assert_eq!(json(&out)["tolerance"], 1e-6);
}

#[test]
fn kernels_prints_the_catalogue_entry_a_scene_needs_and_whether_it_is_generated() {
    let out = ancf()
        .args(["kernels", "scenes/laminate_type2_c0.toml"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run ancf");
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "exit {:?}; stderr:\n{stderr}", out.status.code());
    // Type 2 runs separate one-layer elements of the orthotropic plies' general stiffness: in the default catalogue.
    assert!(stdout.contains("(1 of 1 generated in this build)"), "stdout:\n{stdout}");
    assert!(
        stdout.contains("# beam2d12-svk_aniso-poisson_split-L1-prismatic: generated in this build\n"),
        "stdout:\n{stdout}"
    );
    let entry = "[[kernel]]\nelement = \"beam2d12\"\nmaterial = \"svk_aniso\"\nintegration = \"poisson_split\"\n\
                 geometry = \"prismatic\"\nlayers = [1]\n";
    assert!(stdout.contains(entry), "the catalogue entry, pasteable: stdout:\n{stdout}");
}

#[test]
fn kernels_names_an_entry_this_build_did_not_generate() {
    // Seven isotropic layers in one combined element: no default catalogue entry has seven layers.
    let dir = temp_dir("kernels-missing");
    let scene = dir.join("seven.toml");
    let layers = "[[body.layers]]\nthickness = 0.01\nmaterial = \"steel\"\n".repeat(7);
    let text = format!(
        "[analysis]\nkind = \"static\"\n\n[body]\nelement = \"beam2d\"\nlength = 1.0\nwidth = 0.1\nelements = 4\n\
         {layers}\n[materials.steel]\n\
         model = \"svk\"\nyoungs_modulus = 2.1e11\npoisson_ratio = 0.3\ndensity = 7800.0\n\n[[supports]]\n\
         at = \"x=0\"\nkind = \"clamped\"\n"
    );
    std::fs::write(&scene, text).expect("write scene");
    let out = ancf().arg("kernels").arg(&scene).output().expect("run ancf");
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "exit {:?}; stderr:\n{stderr}", out.status.code());
    assert!(stdout.contains("(0 of 1 generated in this build)"), "stdout:\n{stdout}");
    assert!(
        stdout.contains(
            "# beam2d12-svk_aniso-poisson_split-L7-prismatic: not generated in this build: runs the generic kernel"
        ),
        "stdout:\n{stdout}"
    );
    assert!(stdout.contains(
        "material = \"svk_aniso\"\nintegration = \"poisson_split\"\ngeometry = \"prismatic\"\nlayers = [7]\n"
    ));
    // Every line is a TOML comment, a table header or a key: the output can be saved as a catalogue file.
    for line in stdout.lines().filter(|l| !l.is_empty()) {
        assert!(line.starts_with('#') || line == "[[kernel]]" || line.contains(" = "), "line {line:?}");
    }
}

#[test]
fn kernels_of_a_bad_scene_is_an_error_naming_the_key() {
    let dir = temp_dir("kernels-bad");
    let scene = dir.join("bad.toml");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cantilever.toml"))
        .expect("read scene")
        .replace("length = 2.0", "length = -2.0");
    std::fs::write(&scene, text).expect("write scene");
    let out = ancf().arg("kernels").arg(&scene).output().expect("run ancf");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "stderr:\n{stderr}");
    assert!(stderr.starts_with("error: ") && stderr.contains("body.length"), "stderr:\n{stderr}");
    assert!(out.stdout.is_empty());
}
