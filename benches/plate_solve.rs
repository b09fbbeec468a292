//! Where the time of a plate static solve goes: a 32 × 32-element carbon/epoxy plate, clamped at x = 0 and
//! sagging under its own weight (large deflection: Newton takes several iterations), solved by
//! [`solve_static`] with faer single-threaded (as the CLI runs it). For each layup and integration rule it
//! prints dofs, nnz of the tangent, Newton iterations and the milliseconds per Newton iteration spent in element
//! kernels, assembly, factorisation, solve and the rest ([`SolveTiming`]), plus µs per element kernel call and,
//! for generated kernels (which carry flop counts), the achieved GFLOP/s.
//!
//! Layups: four 0.5 mm T300/5208-like plies [0/90/90/0] and one 2 mm ply [0], each with
//! `integration = "poisson_split"` and `"full"`, on the generated kernel (where catalogued) and the generic one.
//! The generated kernel also runs with the assembly split between the machine's threads (colour groups: the
//! results are bit-identical, see `model/assembly.rs`); every other row assembles on one thread.
//!
//! `cargo bench --bench plate_solve` (about a minute). Each case is solved `ANCF_PLATE_REPEATS` times (default 3)
//! and the fastest solve is reported; `ANCF_PLATE_N` changes the mesh (default 32 × 32); `ANCF_PLATE_EVALUATE=N`
//! also prints the best of N assemblies at the reference state.
//!
//! A closing table compares full and modified Newton (`StaticOptions::reuse_tangent`, values from
//! `ANCF_PLATE_REUSE`, default `0,0.1,0.25,0.5`) on the four-layer generated case with the machine's threads: time
//! to the converged load step and per iteration, factorisations, force-only assemblies and process CPU time.
//! `ANCF_PLATE_ONLY=variants` runs that table alone.

use std::hint::black_box;
use std::sync::Arc;
use std::time::Instant;

use laminate_ancf::runtime::constraints::{DEFAULT_TOLERANCE, eliminate};
use laminate_ancf::runtime::element::{Plate48, PlateIntegration};
use laminate_ancf::runtime::kernel::batched::{batch_elements, force_packed_jacobian_slots};
use laminate_ancf::runtime::kernel::generated::find;
use laminate_ancf::runtime::kernel::{ElementKernel, generic};
use laminate_ancf::runtime::material::OrthotropicPly;
use laminate_ancf::runtime::model::{
    Body, Edge as PlateEdge, Laminate, Layer, LayerMaterial, Layout, Model, ReducedModel, Support as PlateSupport,
};
use laminate_ancf::runtime::solver::{SolveTiming, StaticOptions, solve_static};

/// A T300/5208-like carbon/epoxy ply (as in tests/plate_validation.rs), transversely isotropic in 2–3.
const CARBON: OrthotropicPly = OrthotropicPly {
    youngs_modulus: [140e9, 10e9, 10e9],
    poisson_ratio: [0.3, 0.3, 0.45],
    shear_modulus: [5e9, 5e9, 10e9 / (2.0 * 1.45)],
    density: 1600.0,
};

/// Laminate thickness (m) of every case; the plate is 1 m × 1 m.
const THICKNESS: f64 = 0.002;

fn env_usize(name: &str, default: usize) -> usize {
    std::env::var(name).ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

fn body(angles: &[f64], integration: PlateIntegration, n: usize) -> Laminate<Plate48> {
    let layers = angles
        .iter()
        .map(|&angle| Layer {
            thickness: THICKNESS / angles.len() as f64,
            material: LayerMaterial::Spatial(CARBON.element_stiffness(2, angle)),
            density: CARBON.density,
            shear_correction: 1.0,
        })
        .collect();
    Laminate { options: integration, ..Laminate::new(1.0, 1.0, [n, n], layers, Layout::MultiLayerElement) }
}

/// One measured case.
struct Row {
    case: String,
    kernel: &'static str,
    threads: usize,
    elements: usize,
    dofs: usize,
    nnz: usize,
    tip: f64,
    timing: SolveTiming,
    kernel_alone_us: f64,
    flops_jacobian: Option<u64>,
}

/// Fastest of `repeats` solves of the clamped, self-weighted plate.
fn run(
    case: &str,
    body: Laminate<Plate48>,
    kernel: Arc<dyn ElementKernel>,
    label: &'static str,
    threads: usize,
    repeats: usize,
) -> Row {
    let flops_jacobian =
        find(&body.kernel_key().expect("a plate key")).filter(|_| label == "generated").map(|e| e.flops_jacobian);
    let mut mesh = Body::new(body, kernel).expect("valid plate");
    mesh.support(PlateEdge::XStart, PlateSupport::Clamped, "clamp");
    mesh.gravity(&[0.0, 0.0, -9.81]);
    let model = &mesh.model;
    let reduction = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).expect("consistent supports");
    let reduced = ReducedModel::new(model, &reduction).with_threads(threads);
    let options = StaticOptions { load_steps: 1, max_iterations: 30, ..StaticOptions::default() };
    let mut best: Option<(SolveTiming, Vec<f64>)> = None;
    for _ in 0..repeats.max(1) {
        let solution = solve_static(&reduced, &options).expect("the plate solve converges");
        if best.as_ref().is_none_or(|(t, _)| solution.timing.total_s < t.total_s) {
            best = Some((solution.timing, solution.q));
        }
    }
    let (timing, q) = best.expect("at least one solve");
    // ANCF_PLATE_EVALUATE=N: best of N assemblies (force + tangent) at the reference state, to compare the
    // assembly code between builds (the instrumentation overhead was measured this way).
    let evaluations = env_usize("ANCF_PLATE_EVALUATE", 0);
    if evaluations > 0 {
        let q_ref = reduced.reference_q();
        let mut fastest = f64::INFINITY;
        for _ in 0..evaluations {
            let start = Instant::now();
            let evaluated = reduced.evaluate(&q_ref, true).expect("finite reference state");
            fastest = fastest.min(start.elapsed().as_secs_f64());
            drop(evaluated);
        }
        eprintln!(
            "{case} ({label}): one assembly at the reference state, best of {evaluations}: {:.2} ms",
            fastest * 1e3
        );
    }
    let e = reduced.raw_coordinates(&q);
    let w = mesh.displacement(&e, &[1.0, 0.5, 0.0])[2];
    let kernel_alone_us = kernel_alone(model, &e);
    Row {
        case: case.to_string(),
        kernel: label,
        threads,
        elements: model.elements.len(),
        dofs: reduced.n(),
        nnz: reduced.tangent_nnz(),
        tip: w,
        timing,
        kernel_alone_us,
        flops_jacobian,
    }
}

/// The kernel on its own: µs per element force + Jacobian, best of 20 sweeps over every element at the converged
/// state `e` (less exposed to a busy machine than the in-solve figure, which is one pass per assembly), called as
/// the assembly calls it: in batches of `batch_elements` slots through `force_packed_jacobian_slots`, so a kernel
/// with a batched form runs four elements per call (the scalar kernel alone would be timed otherwise).
fn kernel_alone(model: &Model, e: &[f64]) -> f64 {
    let n = model.elements.first().map_or(0, |el| el.dofs.len());
    let states: Vec<f64> = model.elements.iter().flat_map(|el| el.dofs.iter().map(|&d| e[d])).collect();
    let batch = batch_elements(n, true);
    let (mut f, mut k) = (vec![0.0; batch * n], vec![0.0; batch * n * n]);
    let mut packed = vec![false; batch];
    let mut best = f64::INFINITY;
    for _ in 0..20 {
        let start = Instant::now();
        for (b, part) in model.elements.chunks(batch).enumerate() {
            let element = |s: usize| (&part[s].kernel, &part[s].params[..]);
            let e = &states[b * batch * n..];
            force_packed_jacobian_slots(part.len(), element, e, &mut f, &mut k, n, n * n, &mut packed);
            black_box((&f, &k));
        }
        best = best.min(start.elapsed().as_secs_f64());
    }
    best / model.elements.len().max(1) as f64 * 1e6
}

/// Seconds of CPU time of the whole process (every thread): steadier than wall time on a shared machine; wall time
/// where the platform has no such clock.
fn process_seconds() -> f64 {
    #[cfg(unix)]
    {
        let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
        // SAFETY: `ts` is a valid timespec to write into.
        if unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) } == 0 {
            return ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9;
        }
    }
    use std::sync::OnceLock;
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64()
}

/// Full against modified Newton (`StaticOptions::reuse_tangent`) on the four-layer generated case: time to the
/// converged solution (one load step) and per iteration, with the factorisations and force-only assemblies each
/// variant needed, and its tip deflection against full Newton's. `ANCF_PLATE_REUSE` lists the ρ values
/// (comma-separated, default `0,0.1,0.25,0.5`; 0 is full Newton).
fn newton_variants(n: usize, threads: usize, repeats: usize) {
    let b = body(&[0.0, 90.0, 90.0, 0.0], PlateIntegration::PoissonSplit, n);
    let Some(entry) = find(&b.kernel_key().expect("a plate key")) else {
        eprintln!("Newton variants: no generated four-layer kernel in this catalogue");
        return;
    };
    let mut mesh = Body::new(b, Arc::new(entry)).expect("valid plate");
    mesh.support(PlateEdge::XStart, PlateSupport::Clamped, "clamp");
    mesh.gravity(&[0.0, 0.0, -9.81]);
    let model = &mesh.model;
    let reduction = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).expect("consistent supports");
    let reduced = ReducedModel::new(model, &reduction).with_threads(threads);
    let rhos: Vec<f64> = std::env::var("ANCF_PLATE_REUSE")
        .ok()
        .map(|v| v.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![0.0, 0.1, 0.25, 0.5]);
    println!(
        "\nNewton variants: [0/90/90/0] poisson_split, generated, {threads} assembly thread(s), 1 load step; fastest of \
         {repeats} (wall), ms"
    );
    println!(
        "{:>5} {:>3} {:>5} {:>6} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>10} {:>10} {:>10}",
        "ρ",
        "it",
        "fact",
        "f-only",
        "kernel",
        "assembly",
        "factor.",
        "solve",
        "other",
        "per it.",
        "step (ms)",
        "cpu (ms)",
        "tip diff"
    );
    let mut w_full = None;
    for rho in rhos {
        let options =
            StaticOptions { load_steps: 1, max_iterations: 60, reuse_tangent: rho, ..StaticOptions::default() };
        let mut best: Option<(SolveTiming, Vec<f64>, f64)> = None;
        for _ in 0..repeats.max(1) {
            let cpu = process_seconds();
            let solution = match solve_static(&reduced, &options) {
                Ok(s) => s,
                Err(e) => {
                    println!("{rho:>5} failed: {e}");
                    break;
                }
            };
            let cpu = process_seconds() - cpu;
            if best.as_ref().is_none_or(|(t, _, _)| solution.timing.total_s < t.total_s) {
                best = Some((solution.timing, solution.q, cpu));
            }
        }
        let Some((t, q, cpu)) = best else { continue };
        let e = reduced.raw_coordinates(&q);
        let w = mesh.displacement(&e, &[1.0, 0.5, 0.0])[2];
        let w0 = *w_full.get_or_insert(w);
        let it = t.newton_iterations.max(1) as f64;
        let ms = |s: f64| s * 1e3 / it;
        println!(
            "{rho:>5} {:>3} {:>5} {:>6} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>10.1} {:>10.1} {:>10.1e}",
            t.newton_iterations,
            t.factorisations,
            t.force_evaluations,
            ms(t.kernel_s),
            ms(t.assembly_s),
            ms(t.factorisation_s - t.solve_s),
            ms(t.solve_s),
            ms(t.other_s),
            ms(t.total_s),
            t.total_s * 1e3,
            cpu * 1e3,
            ((w - w0) / w0).abs()
        );
    }
    println!(
        "phase columns in ms per Newton iteration; step: the whole converged load step (wall); cpu: its process CPU\n\
         time (all threads); tip diff: |w − w_full| / |w_full| at (1, 0.5)."
    );
}

fn main() {
    faer::set_global_parallelism(faer::Par::Seq);
    if std::env::var("ANCF_PLATE_ONLY").as_deref() == Ok("variants") {
        let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
        newton_variants(env_usize("ANCF_PLATE_N", 32), cores, env_usize("ANCF_PLATE_REPEATS", 3));
        return;
    }
    let n = env_usize("ANCF_PLATE_N", 32);
    let repeats = env_usize("ANCF_PLATE_REPEATS", 3);
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
    let cases: [(&str, &[f64], PlateIntegration); 4] = [
        ("[0/90/90/0] poisson_split", &[0.0, 90.0, 90.0, 0.0], PlateIntegration::PoissonSplit),
        ("[0/90/90/0] full", &[0.0, 90.0, 90.0, 0.0], PlateIntegration::Full),
        ("[0] poisson_split", &[0.0], PlateIntegration::PoissonSplit),
        ("[0] full", &[0.0], PlateIntegration::Full),
    ];
    let mut rows = Vec::new();
    for (case, angles, integration) in cases {
        let b = body(angles, integration, n);
        let key = b.kernel_key().expect("a plate key");
        if let Some(entry) = find(&key) {
            rows.push(run(case, b.clone(), Arc::new(entry), "generated", 1, repeats));
            if cores > 1 {
                rows.push(run(case, b.clone(), Arc::new(entry), "generated", cores, repeats));
            }
        }
        let Some(kernel) = generic(key) else {
            eprintln!("{case}: no generic kernel for {key}");
            continue;
        };
        rows.push(run(case, b, kernel, "generic", 1, repeats));
    }
    println!(
        "\n{n} × {n} Plate48 elements, 1 m × 1 m × {} mm carbon/epoxy, clamped at x = 0, self-weight, 1 load step;",
        THICKNESS * 1e3
    );
    println!("fastest of {repeats} solves, faer single-threaded; ms per Newton iteration (phase total / iterations)\n");
    println!(
        "{:<27} {:<9} {:>3} {:>6} {:>9} {:>3} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>10} {:>10} {:>8} {:>10}",
        "case",
        "kernel",
        "thr",
        "dofs",
        "nnz",
        "it",
        "kernel",
        "assembly",
        "factor.",
        "solve",
        "other",
        "total",
        "µs/elem",
        "alone µs",
        "GFLOP/s",
        "tip w (m)"
    );
    for r in &rows {
        let t = &r.timing;
        let it = t.newton_iterations.max(1) as f64;
        let ms = |s: f64| s * 1e3 / it;
        let calls = (t.evaluations * r.elements).max(1) as f64;
        let gflops =
            r.flops_jacobian.map_or("–".to_string(), |f| format!("{:.2}", f as f64 * calls / t.kernel_s / 1e9));
        println!(
            "{:<27} {:<9} {:>3} {:>6} {:>9} {:>3} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>10.1} {:>10.1} {:>8} {:>10.4e}",
            r.case,
            r.kernel,
            r.threads,
            r.dofs,
            r.nnz,
            t.newton_iterations,
            ms(t.kernel_s),
            ms(t.assembly_s),
            ms(t.factorisation_s - t.solve_s),
            ms(t.solve_s),
            ms(t.other_s),
            ms(t.total_s),
            t.kernel_s / calls * 1e6,
            r.kernel_alone_us,
            gflops,
            r.tip
        );
    }
    println!(
        "\nfactor. is the factorisation alone, solve the triangular solves, refinement and accuracy check (together\n\
         SolveTiming::factorisation_s)."
    );
    println!(
        "\nms per iteration: phase total / Newton iterations. The solve assembles once more than it iterates (before the\n\
         first iteration); kernel and assembly include that share. µs/elem: in-solve kernel time per element call;\n\
         alone µs: the same kernel as the assembly calls it (batched where it can be), best of 20 sweeps over the\n\
         converged elements. GFLOP/s only for generated kernels\n\
         (the generic kernel has no flop count). thr: assembly threads (with more than one, the kernel and assembly\n\
         columns split each colour group's wall time as the threads' own times were split)."
    );
    newton_variants(n, cores, repeats);
}
