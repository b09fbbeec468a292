//! The small end of the Newton iteration: a 64-element Beam2D12 cantilever (384 dofs; L = 2 m, b = h = 0.1 m,
//! steel E = 2.07e11 Pa, ν = 0, the default Poisson-split kernel, generated), clamped at x = 0 under the tip force
//! 3EI/L² in 20 load steps — the model of the Exudyn comparison in the README. Overhead dominates a model this size,
//! so the bench measures what a Newton iteration costs apart from the element kernels.
//!
//! Criterion measures the whole 20-step [`solve_static`] (`small_solve/20-step solve`) and one assembly
//! (force + tangent) at the converged state (`small_solve/assembly`); a closing table prints the fastest solve's
//! split per Newton iteration ([`SolveTiming`]: kernel, assembly, factorisation + solve, other), its iterations and
//! the linear solver it chose.
//!
//! Two more tables follow: the iteration count against the tolerances, load steps and the secant predictor
//! (`StaticOptions::extrapolate`), with each variant's tip deflection against the default's; and the linear-solver
//! crossover — factorisation + solve per Newton iteration, banded vs sparse Cholesky, on this beam and on
//! N × N Plate48 plates (the measurement behind `BANDED_MAX_BANDWIDTH`).
//!
//! `cargo bench --bench small_solve` (add `-- --quick` for a fast pass). `ANCF_SMALL_N` changes the element
//! count (default 64), `ANCF_SMALL_THREADS` the assembly threads (default 1), `ANCF_SMALL_REPEATS` the solves of
//! the closing tables (default 20, the fastest is reported), `ANCF_SMALL_SOLVER` the linear solver of the main
//! measurement (`auto`, `banded`, `sparse`), `ANCF_SMALL_EXTRAPOLATE=0|1` turns the predictor off or on there
//! (default: `StaticOptions::default()`, on), `ANCF_SMALL_REUSE=ρ` selects modified Newton
//! (`StaticOptions::reuse_tangent`, default 0: full Newton); `ANCF_SMALL_PROFILE=1` runs only the closing table
//! (no criterion, no studies: for `valgrind --tool=callgrind`, whose instruction counts do not depend on the
//! machine's load). "Before" defaults: `ANCF_SMALL_EXTRAPOLATE=0`.

use std::hint::black_box;
use std::sync::Arc;

use criterion::Criterion;
use laminate_ancf::runtime::constraints::{DEFAULT_TOLERANCE, Reduction, eliminate};
use laminate_ancf::runtime::element::{Beam2d12, Beam2dOptions, Plate48, PlateIntegration};
use laminate_ancf::runtime::kernel::generated::find;
use laminate_ancf::runtime::kernel::{Integration, generic};
use laminate_ancf::runtime::material::OrthotropicPly;
use laminate_ancf::runtime::model::{Body, Edge, Laminate, Layer, LayerMaterial, Layout, Model, ReducedModel, Support};
use laminate_ancf::runtime::solver::{LinearSolver, SolveTiming, StaticOptions, StaticSolution, solve_static};

const LENGTH: f64 = 2.0;
const SIDE: f64 = 0.1;
const YOUNGS: f64 = 2.07e11;

fn env_usize(name: &str, default: usize) -> usize {
    std::env::var(name).ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

/// The clamped cantilever with its tip force, and its constraint reduction.
fn cantilever(elements: usize) -> (Model, Reduction, String) {
    // ν = 0 plane stress: λ = 0, μ = E / 2.
    let layers = vec![Layer::isotropic(SIDE, 0.0, 0.5 * YOUNGS, 7800.0)];
    let laminate = Laminate::<Beam2d12> {
        options: Beam2dOptions { integration: Integration::PoissonSplit },
        ..Laminate::new(LENGTH, SIDE, [elements, 1], layers, Layout::MultiLayerElement)
    };
    let key = laminate.kernel_key().expect("a beam2d key");
    let (kernel, label): (Arc<dyn laminate_ancf::runtime::kernel::ElementKernel>, &str) = match find(&key) {
        Some(entry) => (Arc::new(entry), "generated"),
        None => (generic(key).expect("a generic beam2d kernel"), "generic"),
    };
    let mut body = Body::new(laminate, kernel).expect("valid cantilever");
    body.support_node(0, Support::Clamped, "clamp");
    let ei = YOUNGS * SIDE * SIDE.powi(3) / 12.0;
    body.point_load(&[LENGTH, 0.0], &[0.0, -3.0 * ei / (LENGTH * LENGTH)]);
    let model = body.model;
    let reduction = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).expect("consistent supports");
    (model, reduction, format!("{key} ({label})"))
}

fn options() -> StaticOptions {
    let linear_solver = match std::env::var("ANCF_SMALL_SOLVER").as_deref() {
        Ok("banded") => LinearSolver::Banded,
        Ok("sparse") => LinearSolver::Sparse,
        _ => LinearSolver::Auto,
    };
    let defaults = StaticOptions::default();
    let extrapolate = std::env::var("ANCF_SMALL_EXTRAPOLATE").map_or(defaults.extrapolate, |v| v == "1");
    let reuse_tangent =
        std::env::var("ANCF_SMALL_REUSE").ok().and_then(|v| v.parse().ok()).unwrap_or(defaults.reuse_tangent);
    StaticOptions { load_steps: 20, linear_solver, extrapolate, reuse_tangent, ..defaults }
}

/// Fastest of `repeats` solves.
fn fastest(reduced: &ReducedModel, options: &StaticOptions, repeats: usize) -> StaticSolution {
    let mut best: Option<StaticSolution> = None;
    for _ in 0..repeats.max(1) {
        let s = solve_static(reduced, options).expect("converges");
        if best.as_ref().is_none_or(|b| s.timing.total_s < b.timing.total_s) {
            best = Some(s);
        }
    }
    best.expect("at least one solve")
}

/// An N × N carbon/epoxy plate, 1 m × 1 m × 2 mm, one ply, clamped at x = 0, sagging under its own weight.
fn plate(n: usize) -> (Model, Reduction) {
    let carbon = OrthotropicPly {
        youngs_modulus: [140e9, 10e9, 10e9],
        poisson_ratio: [0.3, 0.3, 0.45],
        shear_modulus: [5e9, 5e9, 10e9 / (2.0 * 1.45)],
        density: 1600.0,
    };
    let layers = vec![Layer {
        thickness: 0.002,
        material: LayerMaterial::Spatial(carbon.element_stiffness(2, 0.0)),
        density: carbon.density,
        shear_correction: 1.0,
    }];
    let laminate = Laminate::<Plate48> {
        options: PlateIntegration::PoissonSplit,
        ..Laminate::new(1.0, 1.0, [n, n], layers, Layout::MultiLayerElement)
    };
    let key = laminate.kernel_key().expect("a plate key");
    let kernel: Arc<dyn laminate_ancf::runtime::kernel::ElementKernel> = match find(&key) {
        Some(entry) => Arc::new(entry),
        None => generic(key).expect("a generic plate kernel"),
    };
    let mut body = Body::new(laminate, kernel).expect("valid plate");
    body.support(Edge::XStart, Support::Clamped, "clamp");
    body.gravity(&[0.0, 0.0, -9.81]);
    let model = body.model;
    let reduction = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).expect("consistent supports");
    (model, reduction)
}

/// The iteration count against tolerances, load steps and the predictor, on the cantilever.
fn iteration_study(reduced: &ReducedModel, repeats: usize) {
    let reference =
        fastest(reduced, &StaticOptions { load_steps: 20, extrapolate: false, ..StaticOptions::default() }, 1);
    let tip = |s: &StaticSolution| {
        let e = reduced.raw_coordinates(&s.q);
        e[e.len() - 5]
    };
    let v0 = tip(&reference);
    println!(
        "\niteration count (cantilever above; tip deflection against the 20-step solve without predictor, {v0:.12e} m)"
    );
    println!(
        "{:>5} {:>8} {:>8} {:>6} {:>5} {:>6} {:>9} {:>10}",
        "steps", "res.tol", "inc.tol", "extrap", "it", "it/st", "solve ms", "tip diff"
    );
    for (steps, rtol, itol, extrapolate) in [
        (20, 1e-9, 1e-10, false),
        (20, 1e-9, 1e-10, true),
        (20, 1e-9, 1e-8, false),
        (20, 1e-8, 1e-8, false),
        (20, 1e-6, 1e-6, false),
        (20, 1e-8, 1e-8, true),
        (10, 1e-9, 1e-10, false),
        (10, 1e-9, 1e-10, true),
        (5, 1e-9, 1e-10, false),
        (5, 1e-9, 1e-10, true),
        (1, 1e-9, 1e-10, false),
    ] {
        let o = StaticOptions {
            load_steps: steps,
            residual_tolerance: rtol,
            increment_tolerance: itol,
            extrapolate,
            max_iterations: 40,
            ..StaticOptions::default()
        };
        match solve_static(reduced, &o) {
            Ok(_) => {
                let s = fastest(reduced, &o, repeats.min(5));
                println!(
                    "{steps:>5} {rtol:>8.0e} {itol:>8.0e} {:>6} {:>5} {:>6.2} {:>9.2} {:>10.1e}",
                    extrapolate,
                    s.newton_iterations,
                    s.newton_iterations as f64 / s.steps.len() as f64,
                    s.timing.total_s * 1e3,
                    (tip(&s) - v0).abs() / v0.abs()
                );
            }
            Err(e) => println!("{steps:>5} {rtol:>8.0e} {itol:>8.0e} {extrapolate:>6} failed: {e}"),
        }
    }
}

/// Factorisation + solve per Newton iteration, banded against sparse Cholesky.
fn crossover(beam: &ReducedModel, repeats: usize) {
    println!(
        "\nlinear solver crossover: factorisation + solve, µs per Newton iteration (fastest of {} solves)",
        repeats.min(5)
    );
    println!("{:<22} {:>6} {:>8} {:>10} {:>10} {:>7}", "model", "dofs", "nnz", "banded", "sparse", "ratio");
    let row = |name: String, reduced: &ReducedModel, steps: usize| {
        let mut per = [0.0; 2];
        for (slot, linear_solver) in [LinearSolver::Banded, LinearSolver::Sparse].into_iter().enumerate() {
            let o = StaticOptions { load_steps: steps, linear_solver, ..StaticOptions::default() };
            let s = fastest(reduced, &o, repeats.min(5));
            per[slot] = s.timing.factorisation_s / s.timing.newton_iterations.max(1) as f64 * 1e6;
        }
        println!(
            "{name:<22} {:>6} {:>8} {:>10.1} {:>10.1} {:>7.2}",
            reduced.n(),
            reduced.tangent_nnz(),
            per[0],
            per[1],
            per[1] / per[0]
        );
    };
    row("beam (above)".to_string(), beam, 5);
    for n in [2, 3, 4, 6, 8, 12] {
        let (model, reduction) = plate(n);
        let reduced = ReducedModel::new(&model, &reduction).with_threads(1);
        row(format!("plate {n} x {n}"), &reduced, 1);
    }
}

fn main() {
    faer::set_global_parallelism(faer::Par::Seq);
    let elements = env_usize("ANCF_SMALL_N", 64);
    let threads = env_usize("ANCF_SMALL_THREADS", 1);
    let repeats = env_usize("ANCF_SMALL_REPEATS", 20);
    let (model, reduction, kernel) = cantilever(elements);
    let reduced = ReducedModel::new(&model, &reduction).with_threads(threads);
    let solve = || solve_static(&reduced, &options()).expect("the cantilever converges");
    let converged = solve().q;

    // ANCF_SMALL_PROFILE=1: only the closing table (no criterion, no studies), e.g. under callgrind.
    let profile = env_usize("ANCF_SMALL_PROFILE", 0) == 1;
    if !profile {
        let mut criterion = Criterion::default().configure_from_args();
        let mut group = criterion.benchmark_group("small_solve");
        group.bench_function("20-step solve", |b| b.iter(|| black_box(solve())));
        group.bench_function("assembly", |b| b.iter(|| black_box(reduced.evaluate(&converged, true).expect("finite"))));
        group.finish();
        criterion.final_summary();
    }

    let mut best: Option<StaticSolution> = None;
    for _ in 0..repeats.max(1) {
        let s = solve();
        if best.as_ref().is_none_or(|b| s.timing.total_s < b.timing.total_s) {
            best = Some(s);
        }
    }
    let best = best.expect("at least one solve");
    let t: SolveTiming = best.timing;
    let it = t.newton_iterations.max(1) as f64;
    let us = |s: f64| s * 1e6 / it;
    let e = reduced.raw_coordinates(&best.q);
    println!(
        "\n{elements}-element Beam2D12 cantilever, {} dofs, {} stored tangent entries (half-bandwidth {}), kernel \
         {kernel}, {threads} assembly thread(s), faer single-threaded; 20 load steps, fastest of {repeats} solves",
        reduced.n(),
        reduced.tangent_nnz(),
        t.bandwidth
    );
    let o = options();
    println!("options: extrapolate = {}, reuse_tangent = {}", o.extrapolate, o.reuse_tangent);
    println!(
        "{:>4} {:>5} {:>6} {:>5} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>12}",
        "it", "evals", "f-only", "fact", "kernel", "assembly", "factor.", "other", "per it.", "solve", "tip v (m)"
    );
    println!(
        "{:>4} {:>5} {:>6} {:>5} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>8.2}ms {:>12.6e}",
        t.newton_iterations,
        t.evaluations,
        t.force_evaluations,
        t.factorisations,
        us(t.kernel_s),
        us(t.assembly_s),
        us(t.factorisation_s),
        us(t.other_s),
        us(t.total_s),
        t.total_s * 1e3,
        e[e.len() - 5],
    );
    println!(
        "\nµs per Newton iteration (phase total / iterations; the solve assembles once more per load step than it\n\
         iterates, that share is in the kernel and assembly columns); solve: the whole 20-step solve; linear solver: {}.",
        t.linear_solver
    );
    if !profile {
        iteration_study(&reduced, repeats);
        crossover(&reduced, repeats);
    }
}
