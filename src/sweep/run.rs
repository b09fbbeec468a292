//! Running one grid point: its problem solved (best wall time of a few repeats), classified as converged,
//! flagged or failed. A failing point is a row with its error text, never an abort.

use super::grid::Grid;
use super::table::{Columns, Row, Status};
use crate::solve_named;

/// The columns of `grid`'s table.
pub fn columns(grid: &Grid) -> Columns {
    let base = grid.base();
    Columns {
        choices: grid.choice_columns(),
        probes: Columns::probe_names(base.probes.iter().map(|p| p.name.as_str()), base.body.dimension()),
    }
}

/// Solves point `index` of `grid` `repeats` times (at least once; a failed first solve is not repeated) and
/// returns its row without `error` (filled by the reference, [`super::Reference::apply`]). `time_s` is the
/// best of the repeats' static solve time (the report's `timing.total_s`: Newton with load stepping — kernels,
/// assembly, factorisations — without the model build and the diagnostics, which are this program's checks,
/// not the model's cost); the results themselves are the first solve's (every repeat gives bit-identical
/// numbers).
pub fn run_point(grid: &Grid, columns: &Columns, index: usize, repeats: usize) -> Row {
    let choices = grid.choices(index);
    let mut row = Row {
        index,
        choices: grid.choice_cells(&choices),
        layers: None,
        status: Status::Failed,
        zero_energy_modes: None,
        tangent_condition: None,
        probes: vec![None; columns.probes.len()],
        error: None,
        dofs: None,
        newton_iterations: None,
        time_s: None,
        threads: None,
        kernel_used: String::new(),
        message: String::new(),
    };
    let problem = match grid.problem(&choices) {
        Ok(p) => p,
        Err(e) => {
            row.message = e.to_string();
            return row;
        }
    };
    row.layers = Some(problem.body.layup.len());
    let solution = match solve_named(&problem, grid.file()) {
        Ok(s) => s,
        Err(e) => {
            row.message = e.to_string();
            return row;
        }
    };
    let mut best = solution.report().timing.total_s;
    for _ in 1..repeats {
        if let Ok(again) = solve_named(&problem, grid.file()) {
            best = best.min(again.report().timing.total_s);
        }
    }
    let report = solution.report();
    let d = &report.diagnostics;
    row.zero_energy_modes = d.zero_energy_modes.as_ref().map(|z| z.count);
    row.tangent_condition = d.tangent_condition;
    for (k, p) in problem.probes.iter().enumerate() {
        let dim = problem.body.dimension();
        if let Some(r) = solution.probe(&p.name) {
            for (c, u) in r.displacement.iter().take(dim).enumerate() {
                row.probes[k * dim + c] = Some(*u);
            }
        }
    }
    row.dofs = Some(report.dofs);
    row.newton_iterations = Some(report.newton_iterations);
    row.time_s = Some(best);
    row.threads = Some(report.timing.threads);
    row.kernel_used = report.kernel.name().to_owned();
    let unreliable: Vec<&str> =
        report.notices.iter().filter(|n| n.starts_with("UNRELIABLE")).map(String::as_str).collect();
    row.status = if !report.converged {
        row.message = "the solve did not reach load factor 1".into();
        Status::Failed
    } else if !unreliable.is_empty() || row.zero_energy_modes.is_some_and(|z| z > 0) {
        row.message = if unreliable.is_empty() {
            format!("{} zero-energy mode(s) at the reference state", row.zero_energy_modes.unwrap_or(0))
        } else {
            unreliable.join("; ")
        };
        Status::Flagged
    } else {
        Status::Converged
    };
    row
}
