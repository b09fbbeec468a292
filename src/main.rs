//! `ancf`: runs a laminate-ancf scene file and prints a summary (optionally writes JSON).
//!
//! `ancf` runs the embedded default scene (scenes/cantilever.toml); `ancf run SCENE.toml [--json OUT.json]
//! [--csv OUT.csv]` runs a scene file (`--csv`: a dynamic analysis's probe and energy time histories, one row per
//! output time; a progress bar on stderr when stderr is a terminal); `ancf kernels SCENE.toml` prints the kernel
//! catalogue entries the scene needs and whether this build generated each ([`kernels`]); `ancf sweep SCENE.toml
//! --out DIR` runs the scene over its `[sweep]` grid and `ancf sweep --merge DIR` joins shards ([`sweep_cmd`],
//! docs/sweep.md). Errors go to stderr as `error: <message>` with exit code 1 (usage errors, and `--json` naming the
//! scene file itself: 2). The JSON file is written first and atomically, then the summary; a closed stdout ends
//! the summary without an error, and no failure to write stdout or stderr panics.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use laminate_ancf::report::failure_json;
use laminate_ancf::runtime::run_scene_with_progress;
use laminate_ancf::runtime::solver::StaticOptions;
use laminate_ancf::scene;
use laminate_ancf::{AnalysisKind, Error, run_scene};
use output::{Printed, print_stderr};
use serde_json::Value;

mod kernels;
mod output;
mod progress;
#[cfg(feature = "sweep")]
mod sweep_cmd;

const DEFAULT_SCENE: &str = include_str!("../scenes/cantilever.toml");
const DEFAULT_NAME: &str = "<embedded default: scenes/cantilever.toml>";

#[derive(Parser)]
#[command(name = "ancf", version, about = "Composite laminated ANCF beams and plates")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene file and print a summary.
    Run {
        /// Scene file (TOML).
        scene: PathBuf,
        /// Also write the results (or the failure) as JSON to this file.
        #[arg(long, value_name = "OUT.json")]
        json: Option<PathBuf>,
        /// A dynamic analysis: also write the probe displacements and energies at every output time as CSV.
        #[arg(long, value_name = "OUT.csv")]
        csv: Option<PathBuf>,
    },
    /// Print the kernel catalogue entries a scene needs and whether this build generated each.
    Kernels {
        /// Scene file (TOML).
        scene: PathBuf,
    },
    /// Run a scene over the grid of model choices of its `[sweep]` table: DIR/sweep.csv, DIR/stability.svg,
    /// DIR/pareto.svg (docs/sweep.md).
    #[cfg(feature = "sweep")]
    Sweep {
        /// Scene file (TOML) with a `[sweep]` table.
        #[arg(required_unless_present = "merge", conflicts_with = "merge")]
        scene: Option<PathBuf>,
        /// Directory for the table and the charts (created if missing).
        #[arg(long, value_name = "DIR", required_unless_present = "merge", conflicts_with = "merge")]
        out: Option<PathBuf>,
        /// Solves per grid point; time_s is the best of them.
        #[arg(long, value_name = "N", default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..=1000))]
        repeats: u64,
        /// Run only the points whose index ≡ I (mod N), 0 ≤ I < N, into DIR/sweep.shard-I-of-N.csv.
        #[arg(long, value_name = "I/N", conflicts_with = "merge")]
        shard: Option<laminate_ancf::sweep::Shard>,
        /// Join the shard files of DIR into DIR/sweep.csv and draw the charts.
        #[arg(long, value_name = "DIR")]
        merge: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    // One thread for faer: the same scene gives bit-identical results on every run and machine load.
    faer::set_global_parallelism(faer::Par::Seq);
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // help and version (exit 0) and usage errors (exit 2); a closed or full stream is not a panic
            let _ = e.print();
            return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2));
        }
    };
    let (scene_path, json, csv) = match cli.command {
        None => (None, None, None),
        Some(Command::Run { scene, json, csv }) => (Some(scene), json, csv),
        Some(Command::Kernels { scene }) => return kernels::run(&scene),
        #[cfg(feature = "sweep")]
        Some(Command::Sweep { scene, out, repeats, shard, merge }) => {
            return match (merge, scene, out) {
                (Some(dir), _, _) => sweep_cmd::merge(&dir),
                (None, Some(scene), Some(out)) => sweep_cmd::run(&scene, &out, repeats as usize, shard),
                // clap requires both without --merge
                (None, _, _) => ExitCode::from(2),
            };
        }
    };
    for (flag, out) in [("--json", &json), ("--csv", &csv)] {
        if let (Some(scene), Some(out)) = (&scene_path, out)
            && output::same_file(scene, out)
        {
            print_stderr(&format!(
                "error: {flag} {} is the scene file {} itself (the same file): refusing to overwrite the scene; \
                 choose another output path",
                out.display(),
                scene.display()
            ));
            return ExitCode::from(2);
        }
    }
    if let (Some(j), Some(c)) = (&json, &csv)
        && (output::same_file(j, c) || std::path::absolute(j).ok() == std::path::absolute(c).ok())
    {
        print_stderr(&format!(
            "error: --json {} and --csv {} name the same file: one would overwrite the other; choose two paths",
            j.display(),
            c.display()
        ));
        return ExitCode::from(2);
    }
    let file = scene_path.as_ref().map_or_else(|| DEFAULT_NAME.to_owned(), |p| p.display().to_string());
    let scene = match &scene_path {
        None => scene::load_str(DEFAULT_SCENE, DEFAULT_NAME),
        Some(p) => scene::load_file(p),
    };
    let analysis = scene.as_ref().ok().map(|s| s.analysis.kind.name());
    // What a failed run used and noticed: the Newton tolerance and the problem's notices.
    let tolerance = scene
        .as_ref()
        .ok()
        .map(|s| s.analysis.tolerance.unwrap_or_else(|| StaticOptions::default().residual_tolerance));
    let notices = scene.as_ref().map(|s| s.notices()).unwrap_or_default();
    let dynamic = scene.as_ref().is_ok_and(|s| s.analysis.kind == AnalysisKind::Dynamic);
    if csv.is_some() && scene.is_ok() && !dynamic {
        print_stderr(
            "error: --csv writes the time histories of a dynamic analysis; this scene's analysis.kind is not \
             \"dynamic\"",
        );
        return ExitCode::from(2);
    }
    let bar = (dynamic && std::io::stderr().is_terminal()).then(progress::bar);
    let result = scene.and_then(|s| match &bar {
        Some(bar) => run_scene_with_progress(&s, &file, &mut |t, end| progress::update(bar, t, end)),
        None => run_scene(&s, &file),
    });
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    let mut code = ExitCode::SUCCESS;
    // The JSON is written first: a closed stdout (`ancf run … | head`) must not lose it.
    let csv_text = result.as_ref().ok().and_then(|r| r.dynamic.as_ref()).map(|d| d.csv());
    let (value, stdout_text, stderr_lines) = match result {
        // The report carries the tolerance it used and the problem's notices.
        Ok(report) => (report.to_json(), report.summary(), Vec::new()),
        Err(e) => {
            // Scene and I/O errors name their file already; solver errors get it here.
            let message = match e {
                Error::SceneSyntax { .. } | Error::SceneValue { .. } | Error::Io { .. } => e.to_string(),
                _ => format!("{file}: {e}"),
            };
            let message = output::bounded(&message);
            code = ExitCode::FAILURE;
            let mut value = failure_json(analysis, &file, &message);
            if let Value::Object(map) = &mut value {
                if let Some(t) = tolerance {
                    map.insert("tolerance".into(), t.into());
                }
                map.insert("notices".into(), notices.clone().into());
            }
            let mut lines = vec![format!("error: {message}")];
            lines.extend(notices.iter().map(|n| format!("notice: {n}")));
            (value, String::new(), lines)
        }
    };
    if let Some(out) = json
        && let Err(e) = write_json(&out, &value)
    {
        print_stderr(&format!("error: {e}"));
        code = ExitCode::FAILURE;
    }
    if let (Some(out), Some(text)) = (csv, &csv_text) {
        let io = |source| Error::Io { path: out.display().to_string(), source };
        if let Err(e) = output::write_atomic(&out, text.as_bytes()).map_err(io) {
            print_stderr(&format!("error: {e}"));
            code = ExitCode::FAILURE;
        }
    }
    match output::print_stdout(&stdout_text) {
        Ok(Printed::All | Printed::Closed) => {}
        Err(e) => {
            print_stderr(&format!("error: writing the summary to stdout: {e}"));
            code = ExitCode::FAILURE;
        }
    }
    for line in &stderr_lines {
        print_stderr(line);
    }
    code
}

/// Writes `value` as pretty JSON to `path`, atomically ([`output::write_atomic`]).
fn write_json(path: &Path, value: &Value) -> Result<(), Error> {
    let io = |source| Error::Io { path: path.display().to_string(), source };
    let text = serde_json::to_string_pretty(value).map_err(|e| io(e.into()))?;
    output::write_atomic(path, (text + "\n").as_bytes()).map_err(io)
}
