//! Where F-bar and SRI add cost and where they save Newton iterations: the paper's rubber cantilever (BE24,
//! L = 1 m, h = w = 0.1 m, clamped at x = 0, self-weight ρ = 1100 kg/m³, g = 9.81 m/s², Neo-Hookean μ = 9.0e5 Pa,
//! κ = 4.5e8 Pa, 16 elements, connection type 2, C0, 4 equal layers, 10 load steps) solved with `full`, `sri`
//! and `fbar`, each on the generated kernel where catalogued (`kernel = "auto"`) and on the generic one. For each it
//! prints dofs, Newton iterations, the whole solve time and the share spent in the element kernels, and the tip
//! deflection against the plane-strain elastica of `tests/hyperelastic.rs` (0.39317 m), best of
//! `ANCF_HYPER_REPEATS` solves (default 3).
//!
//! `cargo bench --bench hyperelastic_solve` (under a minute).

use std::time::Instant;

use laminate_ancf::runtime::kernel::Integration;
use laminate_ancf::{Boundary, Connection, Continuity, KernelChoice, Material, Problem, solve};

/// The plane-strain elastica reference of the study (`tests/hyperelastic.rs`, `reference`).
const REFERENCE_TIP: f64 = 0.39317;

fn problem(integration: Integration, kernel: KernelChoice) -> Problem {
    let rubber = Material::neo_hookean("rubber", 9.0e5, 4.5e8, 1100.0);
    let mut p = Problem::beam3d(1.0, 0.1, 16)
        .connection(Connection::Type2)
        .continuity(Continuity::C0)
        .integration(integration)
        .kernel(kernel);
    for _ in 0..4 {
        p = p.layer(0.025, rubber.clone());
    }
    p.clamp(Boundary::XStart).gravity([0.0, -9.81, 0.0]).probe("tip", [1.0, 0.0, 0.0]).load_steps(10)
}

fn main() {
    faer::set_global_parallelism(faer::Par::Seq);
    let repeats: usize = std::env::var("ANCF_HYPER_REPEATS").ok().and_then(|s| s.parse().ok()).unwrap_or(3);
    println!(
        "{:<6} {:<10} {:<42} {:>5} {:>7} {:>9} {:>10} {:>10} {:>10}",
        "scheme", "kernel", "kernel name", "dofs", "Newton", "solve ms", "kernel ms", "ms/iter", "tip error"
    );
    for integration in [Integration::Full, Integration::Sri, Integration::Fbar] {
        for (label, kernel) in [("auto", KernelChoice::Auto), ("generic", KernelChoice::Generic)] {
            let p = problem(integration, kernel);
            let mut best: Option<(f64, laminate_ancf::Solution)> = None;
            for _ in 0..repeats.max(1) {
                let start = Instant::now();
                let s = match solve(&p) {
                    Ok(s) => s,
                    Err(e) => {
                        println!("{integration:<6} {label:<10} failed: {e}");
                        break;
                    }
                };
                let t = start.elapsed().as_secs_f64();
                if best.as_ref().is_none_or(|(b, _)| t < *b) {
                    best = Some((t, s));
                }
            }
            let Some((_, s)) = best else { continue };
            let r = s.report();
            let tip = -s.probe("tip").map_or(f64::NAN, |p| p.displacement[1]);
            println!(
                "{integration:<6} {label:<10} {:<42} {:>5} {:>7} {:>9.1} {:>10.1} {:>10.2} {:>+9.1}%",
                r.kernel_name,
                r.dofs,
                r.newton_iterations,
                1e3 * r.timing.total_s,
                1e3 * r.timing.kernel_s,
                1e3 * r.timing.total_s / r.newton_iterations.max(1) as f64,
                100.0 * (tip / REFERENCE_TIP - 1.0)
            );
        }
    }
}
