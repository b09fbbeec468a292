//! The one entry point the scene fuzz target drives: scene text → parse → lower and validate → the kernels
//! the problem needs (which builds the body: layout, mesh, supports, loads, probes) and its notices. Any outcome
//! is fine except a panic, a hang or an abort.

use laminate_ancf::problem::Elements;
use laminate_ancf::{Problem, kernels_needed, scene};

/// Bodies with more element columns × layers than this are validated but not built (a valid scene may name a
/// million elements; building it is slow, not wrong).
pub const MAX_BUILT_CELLS: usize = 256;

/// Runs one fuzz input (bytes that are not UTF-8 are taken lossily: the reader takes `&str`).
pub fn check_scene(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let problem = match scene::load_str(&text, "fuzz.toml") {
        Ok(problem) => problem,
        Err(e) => {
            let _ = e.to_string();
            return;
        }
    };
    let _ = problem.notices();
    if cells(&problem) <= MAX_BUILT_CELLS {
        match kernels_needed(&problem, "fuzz.toml") {
            Ok(needs) => assert!(!needs.is_empty(), "a valid problem needs a kernel"),
            Err(e) => {
                let _ = e.to_string();
            }
        }
    }
}

/// Element columns × layers of the problem's body.
fn cells(problem: &Problem) -> usize {
    let columns = match problem.body.elements {
        Elements::Count(n) => n,
        Elements::Grid([nx, ny]) => nx.saturating_mul(ny),
    };
    columns.saturating_mul(problem.body.layup.len())
}
