//! `ancf kernels SCENE.toml`: the kernel combinations a scene needs, as a catalogue file (each `[[kernel]]`
//! entry under a `#` line saying whether this build generated it), so the output can be saved and named by
//! `ANCF_KERNELS_EXTRA` in a depending project's build (docs/kernels.md).

use std::path::Path;
use std::process::ExitCode;

use laminate_ancf::{Error, kernels_needed, scene};

use crate::output::{self, print_stderr, print_stdout};

/// Prints the catalogue entries `path` needs; a scene that does not load or build is an error (exit 1).
pub fn run(path: &Path) -> ExitCode {
    let file = path.display().to_string();
    let needs = scene::load_file(path).and_then(|problem| kernels_needed(&problem, &file));
    let needs = match needs {
        Ok(needs) => needs,
        Err(e) => {
            let message = match e {
                Error::SceneSyntax { .. } | Error::SceneValue { .. } | Error::Io { .. } => e.to_string(),
                _ => format!("{file}: {e}"),
            };
            print_stderr(&format!("error: {}", output::bounded(&message)));
            return ExitCode::FAILURE;
        }
    };
    let generated = needs.iter().filter(|n| n.generated).count();
    let mut text =
        format!("# kernel catalogue entries {file} needs ({generated} of {} generated in this build)\n", needs.len());
    for need in &needs {
        let status = match need.generated {
            true => "generated in this build".to_owned(),
            false => "not generated in this build: runs the generic kernel (add this entry to a catalogue, \
                      docs/kernels.md)"
                .to_owned(),
        };
        text.push_str(&format!("\n# {}: {status}\n{}", need.key, need.catalogue_entry));
    }
    match print_stdout(&text) {
        Ok(_) => ExitCode::SUCCESS,
        Err(e) => {
            print_stderr(&format!("error: writing to stdout: {e}"));
            ExitCode::FAILURE
        }
    }
}
