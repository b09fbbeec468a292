//! The table of the equal-accuracy race (issue #12), shared by the `race_cantilever` (planar) and
//! `race_cantilever_3d` examples: each builds its cantilever, this solves and times it.

use laminate_ancf::{Error, Problem, solve};

/// One element of the race: whether it is the quadratic one (what the example's problem builder takes), its
/// name, the element counts of the table and the count of its converged reference.
pub type Entry<'a> = (bool, &'a str, &'a [usize], usize);

/// (tip deflection along y, free coordinates, Newton iterations, best wall time in s) of `problem`, solved
/// `repeats` times.
fn run(problem: &Problem, repeats: usize) -> Result<(f64, usize, usize, f64), Error> {
    let mut best = f64::INFINITY;
    let mut out = (0.0, 0, 0);
    for _ in 0..repeats {
        let report = solve(problem)?.into_report();
        best = best.min(report.wall_time_s);
        out = (report.probes[0].displacement[1], report.dofs, report.newton_iterations);
    }
    Ok((out.0, out.1, out.2, best))
}

/// Prints the race as a Markdown table: for each entry and element count, the free coordinates (the column is
/// headed `coordinates`), the relative error of the tip deflection against the entry's converged value (solved
/// once), the Newton iterations and the best solve time of `repeats` — with the post-solve diagnostics (the
/// default) and without them (`analysis.diagnostics = false`, the same solve bit for bit; a peer's solve runs
/// none). `problem(quadratic, n)` builds the cantilever on n elements.
pub fn table(
    coordinates: &str,
    repeats: usize,
    entries: &[Entry],
    problem: impl Fn(bool, usize) -> Problem,
) -> Result<(), Error> {
    println!(
        "| element | elements | {coordinates} | error | Newton iterations | solve time (ms) | without diagnostics (ms) |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|");
    for &(quadratic, name, counts, converged) in entries {
        let (reference, ..) = run(&problem(quadratic, converged), 1)?;
        for &n in counts {
            let (v, dofs, iterations, time) = run(&problem(quadratic, n), repeats)?;
            let (.., bare) = run(&problem(quadratic, n).diagnostics(false), repeats)?;
            let error = ((v - reference) / reference).abs();
            println!("| {name} | {n} | {dofs} | {error:.2e} | {iterations} | {:.2} | {:.2} |", 1e3 * time, 1e3 * bare);
        }
    }
    Ok(())
}
