//! `ancf`: runs a laminate-ancf scene file and prints a summary (optionally writes JSON).
//!
//! `ancf` runs the embedded default scene (scenes/cantilever.toml); `ancf run SCENE.toml [--json OUT.json]` runs a
//! scene file. Errors go to stderr as `error: <message>` with exit code 1 (usage errors: 2).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use laminate_ancf::report::failure_json;
use laminate_ancf::scene;
use laminate_ancf::{Error, run_scene};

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
    },
}

fn main() -> ExitCode {
    // One thread for faer: the same scene gives bit-identical results on every run and machine load.
    faer::set_global_parallelism(faer::Par::Seq);
    let (scene_path, json) = match Cli::parse().command {
        None => (None, None),
        Some(Command::Run { scene, json }) => (Some(scene), json),
    };
    let file = scene_path.as_ref().map_or_else(|| DEFAULT_NAME.to_owned(), |p| p.display().to_string());
    let scene = match &scene_path {
        None => scene::load_str(DEFAULT_SCENE, DEFAULT_NAME),
        Some(p) => scene::load_file(p),
    };
    let analysis = scene.as_ref().ok().map(|s| s.analysis.kind.name());
    let result = scene.and_then(|s| run_scene(&s, &file));
    let mut code = ExitCode::SUCCESS;
    let value = match &result {
        Ok(report) => {
            print!("{}", report.summary());
            report.to_json()
        }
        Err(e) => {
            // Scene and I/O errors name their file already; solver errors get it here.
            let message = match e {
                Error::SceneSyntax { .. } | Error::SceneValue { .. } | Error::Io { .. } => e.to_string(),
                _ => format!("{file}: {e}"),
            };
            eprintln!("error: {message}");
            code = ExitCode::FAILURE;
            failure_json(analysis, &file, &message)
        }
    };
    if let Some(out) = json
        && let Err(e) = write_json(&out, &value)
    {
        eprintln!("error: {e}");
        code = ExitCode::FAILURE;
    }
    code
}

fn write_json(path: &Path, value: &serde_json::Value) -> Result<(), Error> {
    let io = |source| Error::Io { path: path.display().to_string(), source };
    let text = serde_json::to_string_pretty(value).map_err(|e| io(e.into()))?;
    std::fs::write(path, text + "\n").map_err(io)
}
