//! `ancf sweep SCENE.toml --out DIR [--repeats N] [--shard I/N]` and `ancf sweep --merge DIR`: the command-line
//! side of [`laminate_ancf::sweep`] — a progress bar on stderr (only when stderr is a terminal) and a
//! one-paragraph summary on stdout. A failing grid point is a row of the table, not a failure of the command:
//! the exit code is 1 only when the sweep itself cannot run (a bad `[sweep]` value, an unwritable directory).

use std::io::IsTerminal;
use std::path::Path;
use std::process::ExitCode;

use indicatif::{ProgressBar, ProgressStyle};
use laminate_ancf::sweep::{self, Grid, Row, Shard, Summary};

use crate::output::{self, print_stderr};

/// Runs the grid of `scene` (or its `shard`) into `out`.
pub fn run(scene: &Path, out: &Path, repeats: usize, shard: Option<Shard>) -> ExitCode {
    let grid = match Grid::from_file(scene) {
        Ok(g) => g,
        Err(e) => return fail(&e.to_string()),
    };
    let total = match shard {
        None => grid.len(),
        Some(s) => (0..grid.len()).filter(|i| i % s.count == s.index).count(),
    };
    let bar = if std::io::stderr().is_terminal() { ProgressBar::new(total as u64) } else { ProgressBar::hidden() };
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} points, {elapsed} ({eta} left) {msg}") {
        bar.set_style(style);
    }
    let mut progress = |row: &Row| {
        bar.set_message(format!("last: #{} {}", row.index, row.status.name()));
        bar.inc(1);
    };
    let result = sweep::run_sweep(&grid, out, repeats, shard, &mut progress);
    bar.finish_and_clear();
    report(result)
}

/// Merges the shard files of `dir`.
pub fn merge(dir: &Path) -> ExitCode {
    report(sweep::merge(dir))
}

fn report(result: Result<Summary, laminate_ancf::Error>) -> ExitCode {
    match result {
        Ok(s) => {
            let files: Vec<String> = s.files.iter().map(|f| f.display().to_string()).collect();
            let text = format!(
                "{} points: {} converged, {} flagged, {} failed\nwrote {}\n",
                s.points,
                s.converged,
                s.flagged,
                s.failed,
                files.join(", ")
            );
            match output::print_stdout(&text) {
                Ok(_) => ExitCode::SUCCESS,
                Err(e) => fail(&format!("writing the summary to stdout: {e}")),
            }
        }
        Err(e) => fail(&e.to_string()),
    }
}

fn fail(message: &str) -> ExitCode {
    print_stderr(&format!("error: {}", output::bounded(message)));
    ExitCode::FAILURE
}
