//! Hostile input through the library API and the command line: absurd values, wrong lengths, NaN and inf,
//! empty or degenerate bodies, models too large for the memory, and evaluation calls out of range must give a
//! clear error naming the place (or, where the input is legal, an answer) and never a panic. The cases whose
//! doc says so panicked, aborted, named the wrong place or gave NaN before they were fixed; the two library-API
//! sweeps (absurd problems, evaluation out of range) were already errors and guard the API. The scene-file
//! cases that were already errors are in tests/bad_input.rs and tests/error_messages.rs.

use std::path::PathBuf;
use std::process::Command;

use laminate_ancf::{Boundary, Error, Material, Problem, scene, solve};

const CANTILEVER: &str = include_str!("../scenes/cantilever.toml");
const MODAL: &str = include_str!("../scenes/cantilever_modal.toml");

fn steel() -> Material {
    Material::svk("steel", 2.07e11, 0.3, 7800.0)
}

/// A clamped two-element steel cantilever with a tip probe, built in code.
fn cantilever() -> Problem {
    Problem::beam2d(1.0, 0.1, 2)
        .layer(0.01, steel())
        .clamp(Boundary::XStart)
        .point_load([1.0, 0.0], [0.0, -1.0])
        .probe("tip", [1.0, 0.0])
}

/// The value error's (key, message), or a panic naming what came back.
fn value_error(result: Result<impl std::fmt::Debug, Error>) -> (String, String) {
    match result {
        Err(Error::SceneValue { key, message, .. }) => (key, message),
        other => panic!("expected a value error, got {other:?}"),
    }
}

fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ancf-hostile-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create temp dir");
    dir
}

/// A NaN or infinite body size was blamed on the support read against it (`supports[0].at`: "x=0" is not a
/// boundary … L = NaN); now the size's own key is named.
#[test]
fn non_finite_body_size_names_the_size_not_the_support() {
    for (from, to, key) in [
        ("length = 2.0", "length = nan", "body.length"),
        ("length = 2.0", "length = -inf", "body.length"),
        ("width = 0.1 ", "width = nan ", "body.width"),
    ] {
        let text = CANTILEVER.replacen(from, to, 1);
        let (k, m) = value_error(scene::load_str(&text, "h.toml"));
        assert_eq!(k, key, "{to}: {m}");
        assert!(m.contains("positive finite number"), "{to}: {m}");
    }
}

/// `modes = 1000` on a 100 000-element beam asked the eigensolver for dense blocks of 6e5 × 2012 numbers: an
/// allocation failure (a panic inside faer, 9.6 GB for the first block) after the model was built. The memory
/// estimate now counts the eigensolver's block and refuses the model at once, naming `analysis.modes`. With
/// 300 000 elements the model fits in about 4 GiB with one mode and needs about 170 GiB with 1000.
#[test]
fn too_many_modes_for_the_memory_are_refused_by_key() {
    let memory = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|t| t.lines().find(|l| l.starts_with("MemTotal:"))?.split_whitespace().nth(1)?.parse::<f64>().ok())
        .map_or(16e9, |kib| kib * 1024.0);
    if !(6e9..150e9).contains(&memory) {
        eprintln!("skipped: the machine's {memory:.3e} bytes are outside the range this case is sized for");
        return;
    }
    let text = MODAL.replacen("elements = 32", "elements = 300000", 1).replacen("modes = 6 ", "modes = 1000 ", 1);
    let problem = scene::load_str(&text, "m.toml").expect("valid scene");
    let (k, m) = value_error(laminate_ancf::run_scene(&problem, "m.toml"));
    assert_eq!(k, "analysis.modes", "{m}");
    assert!(m.contains("eigensolver block") && m.contains("fewer modes"), "{m}");
}

/// Under an address-space limit (`ulimit -v`) a plate that fits the machine's memory but not the limit aborted
/// with `memory allocation of 2375994960 bytes failed` in the diagnostics' eigensolver; the limit now counts as
/// the machine's memory, so the model is refused by key, naming the limit.
#[cfg(target_os = "linux")]
#[test]
fn an_address_space_limit_is_the_memory_the_model_must_fit() {
    let dir = temp_dir("ulimit");
    let text = include_str!("../scenes/plate_pareto.toml").replacen("elements = [8, 8]", "elements = [100000, 1]", 1);
    std::fs::write(dir.join("scene.toml"), text).expect("write scene");
    let script = format!("ulimit -v 4000000 && exec '{}' run scene.toml", env!("CARGO_BIN_EXE_ancf"));
    let out = Command::new("sh").arg("-c").arg(script).current_dir(&dir).output().expect("run sh");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(!stderr.contains("memory allocation") && !stderr.contains("panicked"), "{stderr}");
    assert!(stderr.contains("`body.elements`") && stderr.contains("ulimit -v"), "{stderr}");
}

/// A dynamic run keeps its output states; their record was capped at 4 GiB whatever the memory, so under a
/// 2 GB limit a 2.8 GiB record was accepted and the run aborted on the way. The cap is now also what the memory
/// leaves beside the model: refused at once, naming `analysis.output_every` and the allowance.
#[cfg(target_os = "linux")]
#[test]
fn a_dynamic_record_must_fit_the_memory_left() {
    let dir = temp_dir("record");
    let text = include_str!("../scenes/flexible_pendulum.toml")
        .replacen("elements = 8", "elements = 60", 1)
        .replacen("time_step = 1.0e-3 ", "time_step = 1.0e-6 ", 1)
        .replacen("output_every = 10 ", "output_every = 1 ", 1);
    std::fs::write(dir.join("scene.toml"), text).expect("write scene");
    let script = format!("ulimit -v 2000000 && exec '{}' run scene.toml", env!("CARGO_BIN_EXE_ancf"));
    let out = Command::new("sh").arg("-c").arg(script).current_dir(&dir).output().expect("run sh");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("`analysis.output_every`") && stderr.contains("GiB allowed"), "{stderr}");
}

/// `ancf run /dev/zero` read zeros until the memory ran out: a scene file is read up to 64 MiB.
#[cfg(unix)]
#[test]
fn an_endless_scene_file_is_refused() {
    let out = Command::new(env!("CARGO_BIN_EXE_ancf")).args(["run", "/dev/zero"]).output().expect("run ancf");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("/dev/zero") && stderr.contains("larger than 64 MiB"), "{stderr}");
}

/// More modes than the model has free dofs: all of them, and a notice saying so (the count was silently lower).
#[test]
fn more_modes_than_dofs_is_a_notice() {
    let text = MODAL.replacen("elements = 32", "elements = 2", 1).replacen("modes = 6 ", "modes = 100 ", 1);
    let problem = scene::load_str(&text, "m.toml").expect("valid scene");
    let report = laminate_ancf::run_scene(&problem, "m.toml").expect("modal solve");
    let modes = report.modal.as_ref().expect("modal result").modes.len();
    assert_eq!(modes, 12, "2 elements: 3 nodes × 6 coordinates − 6 clamped");
    assert!(
        report.notices.iter().any(|n| n.contains("analysis.modes = 100") && n.contains("all 12")),
        "{:?}",
        report.notices
    );
}

/// Library-API problems with absurd values are validated like scene files: errors, never panics (a guard).
#[test]
fn absurd_problems_built_in_code_are_errors() {
    let cases: Vec<(&str, Problem)> = vec![
        ("no layers", Problem::beam2d(1.0, 0.1, 2).clamp(Boundary::XStart)),
        ("zero elements", Problem::beam2d(1.0, 0.1, 0).layer(0.01, steel()).clamp(Boundary::XStart)),
        ("zero plate row", Problem::plate(1.0, 1.0, [4, 0]).layer(0.01, steel()).clamp(Boundary::XStart)),
        ("NaN thickness", Problem::beam2d(1.0, 0.1, 2).layer(f64::NAN, steel()).clamp(Boundary::XStart)),
        ("inf angle", Problem::beam2d(1.0, 0.1, 2).ply(0.01, steel(), f64::INFINITY).clamp(Boundary::XStart)),
        ("NaN modulus", Problem::beam2d(1.0, 0.1, 2).layer(0.01, Material::svk("s", f64::NAN, 0.3, 1.0))),
        ("NaN radius", cantilever().curved(f64::NAN)),
        ("short load", cantilever().point_load([1.0], [0.0, 1.0])),
        ("NaN load", cantilever().point_load([1.0, 0.0], [f64::NAN, 1.0])),
        ("short gravity", cantilever().gravity(Vec::<f64>::new())),
        ("NaN moment", cantilever().moment(Boundary::XEnd, [0.0, 0.0, f64::NAN])),
        ("probe outside", cantilever().probe("far", [5.0, 0.0])),
        ("point support, wrong length", cantilever().pin_point([0.5, 0.0, 0.0], &[])),
        ("zero load steps", cantilever().load_steps(0)),
        ("NaN tolerance", cantilever().tolerance(f64::NAN)),
        ("zero threads", cantilever().threads(0)),
        ("zero modes", cantilever().modal(0)),
        ("NaN time step", cantilever().dynamic(1.0, f64::NAN)),
        ("1e300 steps", cantilever().dynamic(1e300, 1.0)),
        ("short angular velocity", cantilever().dynamic(1.0, 0.1).initial_velocity([0.0, 1.0], [0.0, 0.0])),
    ];
    // The fields are public: a problem edited after it was built is validated the same way.
    let mut grid_beam = cantilever();
    grid_beam.body.elements = laminate_ancf::problem::Elements::Grid([2, 2]);
    let mut many_modes = cantilever().modal(6);
    many_modes.analysis.modes = usize::MAX;
    let mut no_layers = cantilever();
    no_layers.body.layup.layers.clear();
    let mut huge_steps = cantilever();
    huge_steps.analysis.load_steps = usize::MAX;
    let cases = cases.into_iter().chain([
        ("grid on a beam", grid_beam),
        ("usize::MAX modes", many_modes),
        ("layers cleared", no_layers),
        ("usize::MAX load steps", huge_steps),
    ]);
    for (what, problem) in cases {
        match solve(&problem) {
            Err(e) => assert!(!e.to_string().is_empty(), "{what}"),
            Ok(_) => panic!("{what}: accepted"),
        }
    }
}

/// The solution's point evaluations take any slice: a wrong length, NaN or a point outside the body is an
/// error naming the point, and a mode index past the last mode is `None` (a guard).
#[test]
fn solution_evaluation_out_of_range_is_an_error() {
    let solution = solve(&cantilever()).expect("solves");
    for at in [&[][..], &[0.5][..], &[0.5, 0.0, 0.0][..], &[f64::NAN, 0.0][..], &[2.0, 0.0][..], &[0.5, 1.0][..]] {
        assert!(solution.displacement_at(at).is_err(), "{at:?}");
        assert!(solution.deformation_gradient_at(at).is_err(), "{at:?}");
        assert!(solution.green_lagrange_strain_at(at).is_err(), "{at:?}");
        assert!(solution.displacement_history_at(at).is_err(), "{at:?}");
    }
    assert!(solution.mode_shape(usize::MAX).is_none());
    assert!(matches!(solution.mode_displacement_at(usize::MAX, &[0.5, 0.0]), Ok(None)));
    assert!(solution.probe("").is_none() && solution.probe_history("tip").is_none());
}

/// `ancf sweep --out FILE` answered "File exists (os error 17)": now the path and what is wrong.
#[test]
fn sweep_out_naming_a_file_says_so() {
    let dir = temp_dir("sweep-out-file");
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, CANTILEVER).expect("write scene");
    let out = Command::new(env!("CARGO_BIN_EXE_ancf"))
        .args(["sweep", "--repeats", "1", "--out"])
        .arg(&scene)
        .arg(&scene)
        .output()
        .expect("run ancf");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.contains("is not a directory") && stderr.contains("scene.toml"), "{stderr}");
}

/// Two shards of a small sweep in a fresh directory; returns it.
fn shards(test: &str) -> PathBuf {
    let dir = temp_dir(test);
    let text = include_str!("../scenes/laminate_pareto.toml").replacen(
        "elements = [4, 8, 16, 32, 64]\nkernel = [\"generated\", \"generic\"]",
        "elements = [4, 8]",
        1,
    );
    std::fs::write(dir.join("scene.toml"), text).expect("write scene");
    for shard in ["0/2", "1/2"] {
        let out = Command::new(env!("CARGO_BIN_EXE_ancf"))
            .args(["sweep", "scene.toml", "--repeats", "1", "--out", "out", "--shard", shard])
            .current_dir(&dir)
            .output()
            .expect("run ancf");
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    dir.join("out")
}

/// `ancf sweep --merge` on edited shard files: a `points` count of 1e18 in the meta file was used to size a
/// vector (abort: `memory allocation of 8000000000000000000 bytes failed`); a reference of the wrong length,
/// of zeros or of a probe the table lacks gave an error column of NaN, inf or −0; an infinite probe value or
/// time was charted. Each is now an error naming the file and what is wrong.
#[test]
fn edited_shard_files_are_errors_not_aborts_or_nan() {
    let dir = shards("merge");
    let meta = dir.join("sweep.shard-0-of-2.json");
    let meta1 = dir.join("sweep.shard-1-of-2.json");
    let csv = dir.join("sweep.shard-0-of-2.csv");
    let (meta_text, csv_text) = (std::fs::read_to_string(&meta).unwrap(), std::fs::read_to_string(&csv).unwrap());
    let reference = "[-0.000064796114,-0.0103921922]";
    assert!(meta_text.contains("\"points\":2") && meta_text.contains(reference), "{meta_text}");
    let merge = || {
        let out = Command::new(env!("CARGO_BIN_EXE_ancf")).arg("sweep").arg("--merge").arg(&dir).output().unwrap();
        (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
    };
    assert_eq!(merge().0, Some(0), "the unedited shards merge: {}", merge().1);
    let edits: [(&str, String, &str); 5] = [
        ("points", meta_text.replace("\"points\":2", "\"points\":1000000000000000000"), "once each"),
        ("short reference", meta_text.replace(reference, "[1.0]"), "1 components for probe \"tip\"'s 2"),
        ("zero reference", meta_text.replace(reference, "[0.0,0.0]"), "must be finite and not zero"),
        ("unknown probe", meta_text.replace("\"probe\":\"tip\"", "\"probe\":\"nope\""), "no columns of probe"),
        ("text reference", meta_text.replace(reference, "[\"a\",\"b\"]"), "expected numbers"),
    ];
    for (what, text, expected) in edits {
        std::fs::write(&meta, &text).unwrap();
        std::fs::write(&meta1, text.replace("\"shard\":0", "\"shard\":1")).unwrap();
        let (code, stderr) = merge();
        assert_eq!(code, Some(1), "{what}: {stderr}");
        assert!(!stderr.contains("memory allocation") && !stderr.contains("panicked"), "{what}: {stderr}");
        assert!(stderr.contains(expected), "{what}: {stderr}");
    }
    std::fs::write(&meta, &meta_text).unwrap();
    std::fs::write(&meta1, meta_text.replace("\"shard\":0", "\"shard\":1")).unwrap();
    let uy = csv_text.lines().nth(1).unwrap().split(',').nth(12).unwrap().to_owned();
    std::fs::write(&csv, csv_text.replacen(&uy, "inf", 1)).unwrap();
    let (code, stderr) = merge();
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains("column \"tip.uy\": cannot read \"inf\""), "{stderr}");
}

/// `ancf run --json out --csv out` wrote the JSON and then the CSV over it, exit 0: the JSON was silently lost.
/// Now a usage error (exit 2) before anything runs.
#[test]
fn json_and_csv_to_the_same_file_is_refused() {
    let dir = temp_dir("json-csv");
    std::fs::write(dir.join("d.toml"), include_str!("../scenes/flexible_pendulum.toml")).expect("write scene");
    for (json, csv) in [("out", "out"), ("out", "./out")] {
        let out = Command::new(env!("CARGO_BIN_EXE_ancf"))
            .args(["run", "d.toml", "--json", json, "--csv", csv])
            .current_dir(&dir)
            .output()
            .expect("run ancf");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{json} {csv}: {stderr}");
        assert!(stderr.contains("name the same file"), "{stderr}");
        assert!(!dir.join("out").exists(), "nothing is written");
    }
}

/// `[sweep] sublayers = [1000000]` on a 100-layer scene split the layup into 1e8 layers before the solve's memory
/// check: `memory allocation of 8192000000 bytes failed`, the sweep aborted. The split now asks first: a failed
/// point naming `sweep.sublayers` (about 600 GiB), and the sweep goes on.
#[test]
fn a_sublayer_split_too_large_for_the_memory_is_a_failed_point() {
    let dir = temp_dir("sublayers");
    let layers = "[[body.layers]]\nthickness = 0.005              # m\nmaterial = \"steel\"\n[[body.layers]]\nthickness = 0.01\nmaterial = \"aluminium\"\n[[body.layers]]\nthickness = 0.005\nmaterial = \"steel\"\n";
    let text = include_str!("../scenes/laminate_pareto.toml");
    assert!(text.contains(layers));
    let sweep = text.find("[sweep]").expect("a [sweep] table");
    let text =
        text[..sweep].replacen(layers, &"[[body.layers]]\nthickness = 0.0002\nmaterial = \"steel\"\n".repeat(100), 1)
            + "[sweep]\nsublayers = [1000000]\n";
    std::fs::write(dir.join("scene.toml"), text).expect("write scene");
    let out = Command::new(env!("CARGO_BIN_EXE_ancf"))
        .args(["sweep", "scene.toml", "--repeats", "1", "--out", "out"])
        .current_dir(&dir)
        .output()
        .expect("run ancf");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    let table = std::fs::read_to_string(dir.join("out/sweep.csv")).expect("sweep.csv");
    let row = table.lines().nth(1).expect("one row");
    assert!(row.contains("failed") && row.contains("`sweep.sublayers`") && row.contains("100000000 layers"), "{row}");
}

/// A `[sweep]` grid's point count is the product of its axis lengths: six 1000-value material axes (1e18
/// points, here) started a sweep that could never end, and seven (1e21) wrapped around usize in a release build,
/// so the sweep ran some other, smaller grid. The count is now checked: at most 1e6 points, an error naming
/// `sweep`.
#[test]
fn a_sweep_grid_too_large_to_count_is_an_error() {
    let text = include_str!("../scenes/laminate_pareto.toml");
    let sweep = text.find("[sweep]").expect("a [sweep] table");
    let values =
        |base: f64, step: f64| (0..1000).map(|i| (base + step * i as f64).to_string()).collect::<Vec<_>>().join(", ");
    let axes = format!(
        "[sweep]\n[sweep.materials.steel]\nyoungs_modulus = [{}]\npoisson_ratio = [{}]\ndensity = [{}]\n\
         [sweep.materials.aluminium]\nyoungs_modulus = [{}]\npoisson_ratio = [{}]\ndensity = [{}]\n",
        values(1e9, 1.0),
        values(0.1, 1e-5),
        values(1000.0, 1.0),
        values(1e9, 1.0),
        values(0.1, 1e-5),
        values(1000.0, 1.0),
    );
    let text = format!("{}{axes}\n[sweep.reference]\nprobe = \"tip\"\nfinest = true\n", &text[..sweep]);
    let err = laminate_ancf::sweep::Grid::from_str(&text, "g.toml").map(|g| g.len()).unwrap_err().to_string();
    assert!(err.contains("`sweep`") && err.contains("1.000e18 points") && err.contains("at most 1000000"), "{err}");
}

/// `tolerance = 1e-300` was accepted and reported `converged` without a word, though no residual in double
/// precision gets there: the solver stops at the round-off floor of the forces. Now a notice says so.
#[test]
fn a_tolerance_below_round_off_is_a_notice() {
    let text = CANTILEVER.replacen("load_steps = 10", "load_steps = 10\ntolerance = 1e-300", 1);
    let problem = scene::load_str(&text, "t.toml").expect("valid scene");
    let report = laminate_ancf::run_scene(&problem, "t.toml").expect("converges at the round-off floor");
    assert!(report.converged);
    let n = &report.notices;
    assert!(n.iter().any(|n| n.contains("`analysis.tolerance` = 1e-300") && n.contains("round-off floor")), "{n:?}");
    assert!(n.iter().all(|n| !n.contains("  ")), "one space between words: {n:?}");
    let default = laminate_ancf::run_scene(&scene::load_str(CANTILEVER, "c.toml").unwrap(), "c.toml").unwrap();
    assert!(!default.notices.iter().any(|n| n.contains("analysis.tolerance")), "{:?}", default.notices);
}
