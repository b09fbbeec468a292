//! Time per dynamic step (generalized-α, Newton per step) split into element kernels, assembly and
//! factorisation + solve ([`SolveTiming`] of the run), for a four-layer [0/90/90/0] carbon/epoxy plate (8 × 8
//! elements, clamped at x = 0, falling under its own weight) and a 64-element four-layer steel/aluminium beam2d
//! (clamped, tip load applied at t = 0), each on the generated and on the generic kernel. faer runs
//! single-threaded (as the CLI), the assembly on one thread.
//!
//! `cargo bench --bench dynamics`: first a table (ms per step and per phase, from one run of
//! `ANCF_DYNAMIC_STEPS` steps, default 20), then criterion's timing of whole runs.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use laminate_ancf::{Boundary, Integrator, KernelChoice, Material, Plane, Problem, solve};

fn steps() -> usize {
    std::env::var("ANCF_DYNAMIC_STEPS").ok().and_then(|s| s.parse().ok()).unwrap_or(20)
}

fn plate(kernel: KernelChoice, steps: usize) -> Problem {
    let carbon = Material::orthotropic("carbon", [140e9, 10e9, 10e9], [0.3, 0.3, 0.45], [5e9, 5e9, 3.45e9], 1600.0);
    let mut p = Problem::plate(1.0, 1.0, [8, 8]);
    for angle in [0.0, 90.0, 90.0, 0.0] {
        p = p.ply(0.0005, carbon.clone(), angle);
    }
    let h = 1e-3;
    p.clamp(Boundary::XStart)
        .gravity([0.0, 0.0, -9.81])
        .kernel(kernel)
        .threads(1)
        .dynamic(steps as f64 * h, h)
        .integrator(Integrator::GeneralizedAlpha, 0.8)
        .output_every(steps)
}

fn beam(kernel: KernelChoice, steps: usize) -> Problem {
    let steel = Material::svk("steel", 2.1e11, 0.3, 7800.0).with_plane(Plane::Stress);
    let aluminium = Material::svk("aluminium", 7.0e10, 0.33, 2700.0).with_plane(Plane::Stress);
    let h = 1e-4;
    Problem::beam2d(1.0, 0.02, 64)
        .layer(0.0025, steel.clone())
        .layer(0.0025, aluminium.clone())
        .layer(0.0025, steel)
        .layer(0.0025, aluminium)
        .clamp(Boundary::XStart)
        .point_load([1.0, 0.0], [0.0, -10.0])
        .kernel(kernel)
        .threads(1)
        .dynamic(steps as f64 * h, h)
        .integrator(Integrator::GeneralizedAlpha, 0.8)
        .output_every(steps)
}

type Case = (&'static str, fn(KernelChoice, usize) -> Problem);

const CASES: [Case; 2] = [("plate 8x8, 4 layers", plate), ("beam2d 64 el., 4 layers", beam)];
const KERNELS: [(&str, KernelChoice); 2] = [("generated", KernelChoice::Generated), ("generic", KernelChoice::Generic)];

fn table() {
    let n = steps();
    println!(
        "ms per step ({n} steps, best of 3): kernel / assembly / factorisation + solve / other; Newton its per step"
    );
    for (name, build) in CASES {
        for (label, kernel) in KERNELS {
            let mut best: Option<laminate_ancf::Report> = None;
            for _ in 0..3 {
                let report = solve(&build(kernel, n)).expect("solves").into_report();
                if best.as_ref().is_none_or(|b| report.timing.total_s < b.timing.total_s) {
                    best = Some(report);
                }
            }
            let Some(r) = best else { continue };
            let t = r.timing;
            let per = |s: f64| 1e3 * s / n as f64;
            println!(
                "{name:<26} {label:<9} dofs {:>6}: {:8.3} / {:8.3} / {:8.3} / {:8.3} ms, total {:8.3} ms, {:.2} its",
                r.dofs,
                per(t.kernel_s),
                per(t.assembly_s),
                per(t.factorisation_s),
                per(t.other_s),
                per(t.total_s),
                r.newton_iterations as f64 / n as f64
            );
        }
    }
}

fn bench(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    table();
    let mut group = c.benchmark_group("dynamic_steps");
    group.sample_size(10);
    for (name, build) in CASES {
        for (label, kernel) in KERNELS {
            let problem = build(kernel, 5);
            group.bench_function(format!("{name} {label} (5 steps)"), |b| {
                b.iter(|| black_box(solve(&problem).expect("solves")));
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
