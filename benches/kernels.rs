//! Generated vs generic element kernels: force only, and force + Jacobian, on 1024 distinct deformed elements
//! (same inputs for both), one thread. Criterion measures each; a closing table prints ns per element, the
//! generated/generic ratio measured in this run, the generated kernel's flop count and achieved GFLOP/s. For
//! kernels with a batched form (`batched = true` in the catalogue) both rows add the batched path (four elements
//! per call through `kernel::batched`: `force_slots` for the force, `force_packed_jacobian_slots` for force +
//! Jacobian, transposition included, the Jacobian left packed as the assembly takes it, in the assembly's batches
//! of `batch_elements` slots whose buffers are reused, so the batched path writes its Jacobians to L2 as in a
//! solve, not to a 19 MB array), its speedup
//! over the generic kernel and the fraction of the core's double-precision peak, derived from the clock this
//! run measures (a chain of dependent adds, 3 cycles each on Zen 3) × 4 lanes × 2 FMA pipes × 2 flops.
//!
//! `cargo bench --bench kernels` (add `-- --quick` for a fast pass; `ANCF_BENCH_KERNELS=beam3d` to run a subset;
//! `ANCF_BENCH_TABLE=1` for the table alone, `ANCF_BENCH_REPEATS=N` sweeps per entry). The table's times are
//! thread CPU times, best of the sweeps, so other processes on a shared machine inflate them less than wall time.

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, Throughput};
use laminate_ancf::runtime::kernel::generated::CATALOGUE;
use std::sync::Arc;

use laminate_ancf::runtime::kernel::batched::{available, batch_elements, force_packed_jacobian_slots, force_slots};
use laminate_ancf::runtime::kernel::generated::{GeneratedEntry, find};
use laminate_ancf::runtime::kernel::generic::GenericColumn;
use laminate_ancf::runtime::kernel::samples::{SampleRng, sample};
use laminate_ancf::runtime::kernel::{ElementKernel, KernelKey, generic, generic_column};

const ELEMENTS: usize = 1024;

/// 1024 distinct deformed elements (coordinates, parameters) for `entry`, the same for both kernels.
fn inputs(entry: &GeneratedEntry) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut rng = SampleRng::new(0x5eed_1234_abcd_ef01);
    (0..ELEMENTS).filter_map(|_| sample(&entry.key, &mut rng, 0.01)).collect()
}

fn sweep(kernel: &dyn ElementKernel, cases: &[(Vec<f64>, Vec<f64>)], jacobian: bool) {
    let n = kernel.n_coords();
    let mut q = vec![0.0; n];
    let mut k = vec![0.0; n * n];
    for (e, p) in cases {
        if jacobian {
            kernel.force_jacobian(e, p, &mut q, &mut k);
        } else {
            kernel.force(e, p, &mut q);
        }
        black_box((&q, &k));
    }
}

/// Seconds of CPU time this thread has used (the machine is shared by other builds: wall time counts theirs
/// too); wall time where the platform has no thread clock.
fn thread_seconds() -> f64 {
    #[cfg(unix)]
    {
        let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
        // SAFETY: `ts` is a valid timespec to write into.
        if unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) } == 0 {
            return ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9;
        }
    }
    use std::sync::OnceLock;
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64()
}

/// Sweeps per table entry (`ANCF_BENCH_REPEATS`, default 30); the best one is reported.
fn repeats() -> usize {
    std::env::var("ANCF_BENCH_REPEATS").ok().and_then(|s| s.parse().ok()).unwrap_or(30).max(1)
}

/// Best-of-repeats thread CPU time per element, ns.
fn time_per_element(kernel: &dyn ElementKernel, cases: &[(Vec<f64>, Vec<f64>)], jacobian: bool) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..repeats() {
        let start = thread_seconds();
        sweep(kernel, cases, jacobian);
        best = best.min(thread_seconds() - start);
    }
    best / cases.len() as f64 * 1e9
}

/// All cases through the batched path, force + Jacobian, as the assembly runs it: in batches of
/// [`batch_elements`] slots (stride n, n²) whose force and Jacobian buffers `f`, `k` are reused batch after batch,
/// each Jacobian left as its packed upper triangle (the assembly adds it to both places in K_r).
fn sweep_batched(
    kernel: &Arc<dyn ElementKernel>,
    e: &[f64],
    cases: &[(Vec<f64>, Vec<f64>)],
    f: &mut [f64],
    k: &mut [f64],
) {
    let n = kernel.n_coords();
    let batch = batch_elements(n, true);
    let mut packed = vec![false; batch];
    for (b, part) in cases.chunks(batch).enumerate() {
        let e = &e[b * batch * n..];
        force_packed_jacobian_slots(part.len(), |s| (kernel, &part[s].1[..]), e, f, k, n, n * n, &mut packed);
        black_box((&mut *f, &mut *k));
    }
}

/// All cases through the batched force-only path, in batches as [`sweep_batched`] (slots of stride n).
fn sweep_batched_force(kernel: &Arc<dyn ElementKernel>, e: &[f64], cases: &[(Vec<f64>, Vec<f64>)], f: &mut [f64]) {
    let n = kernel.n_coords();
    let batch = batch_elements(n, false);
    for (b, part) in cases.chunks(batch).enumerate() {
        force_slots(part.len(), |s| (kernel, &part[s].1[..]), &e[b * batch * n..], f, n);
        black_box(&mut *f);
    }
}

/// One batch's force and (with `tangent`) Jacobian buffers for elements of n coordinates.
fn batch_buffers(n: usize, tangent: bool) -> (Vec<f64>, Vec<f64>) {
    let batch = batch_elements(n, tangent);
    (vec![0.0; batch * n], vec![0.0; if tangent { batch * n * n } else { 0 }])
}

/// Best-of-repeats thread CPU time per element of the batched path (`jacobian`: force + Jacobian, else the
/// force alone), ns; `None` when the kernel has no such batched form or this CPU cannot run it.
fn time_batched_mode(entry: &'static GeneratedEntry, cases: &[(Vec<f64>, Vec<f64>)], jacobian: bool) -> Option<f64> {
    let has = if jacobian { entry.force_jacobian_x4.is_some() } else { entry.force_x4.is_some() };
    if !has || !available() {
        return None;
    }
    let kernel: Arc<dyn ElementKernel> = Arc::new(entry);
    let e: Vec<f64> = cases.iter().flat_map(|(e, _)| e.iter().copied()).collect();
    let (mut f, mut k) = batch_buffers(entry.n_coords, jacobian);
    let mut best = f64::INFINITY;
    for _ in 0..repeats() {
        let start = thread_seconds();
        match jacobian {
            true => sweep_batched(&kernel, &e, cases, &mut f, &mut k),
            false => sweep_batched_force(&kernel, &e, cases, &mut f),
        }
        best = best.min(thread_seconds() - start);
    }
    Some(best / cases.len() as f64 * 1e9)
}

/// The core clock in GHz, from a chain of dependent double adds (latency 3 cycles on Zen 3 and most x86 cores
/// since Skylake; the result is only as right as that latency).
fn measured_clock_ghz() -> f64 {
    const ADDS: u64 = 100_000_000;
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let (mut x, y) = (black_box(1.0f64), black_box(1e-300f64));
        let start = thread_seconds();
        for _ in 0..ADDS {
            x += y; // not reassociable: one dependent add per iteration
        }
        black_box(x);
        best = best.min(thread_seconds() - start);
    }
    3.0 * ADDS as f64 / best / 1e9
}

fn main() {
    faer::set_global_parallelism(faer::Par::Seq);
    let mut criterion = Criterion::default().configure_from_args();
    let mut rows = Vec::new();
    let mut layer_rows = Vec::new();
    // ANCF_BENCH_KERNELS=substring limits the run to matching kernel names.
    let only = std::env::var("ANCF_BENCH_KERNELS").unwrap_or_default();
    // ANCF_BENCH_TABLE=1: only the closing table (thread CPU times), no criterion runs.
    let table_only = std::env::var_os("ANCF_BENCH_TABLE").is_some();
    for entry in CATALOGUE.iter().filter(|e| e.name.contains(only.as_str())) {
        let cases = inputs(entry);
        if cases.is_empty() {
            continue;
        }
        // Columns compare against L single-layer generic kernels plus the T-transform.
        let reference = match entry.key.column {
            None => generic(entry.key),
            Some(r) => generic_column(entry.key, r),
        };
        let Some(generic_kernel) = reference else { continue };
        // Columns also against L *generated* single-layer kernels plus the same T-transform: what a runtime
        // without layer-count kernels would do with the best element kernel it has.
        let layered: Option<Arc<dyn ElementKernel>> = entry.key.column.and_then(|r| {
            let layer_key = KernelKey { layers: 1, column: None, ..entry.key };
            let layer = find(&layer_key)?;
            Some(Arc::new(GenericColumn::new(entry.key, Arc::new(layer), r)) as Arc<dyn ElementKernel>)
        });
        for (mode, jacobian) in [("force", false), ("force+jacobian", true)] {
            if table_only {
                let (t_gen, t_ref) = (
                    time_per_element(&entry, &cases, jacobian),
                    time_per_element(generic_kernel.as_ref(), &cases, jacobian),
                );
                let flops = if jacobian { entry.flops_jacobian } else { entry.flops_force };
                let t_batched = time_batched_mode(entry, &cases, jacobian);
                rows.push((entry.name, mode, t_gen, t_ref, flops, t_batched));
                continue;
            }
            let mut group = criterion.benchmark_group(format!("{}/{mode}", entry.name));
            group.throughput(Throughput::Elements(ELEMENTS as u64));
            group.bench_function("generated", |b| b.iter(|| sweep(&entry, &cases, jacobian)));
            group.bench_function("generic", |b| b.iter(|| sweep(generic_kernel.as_ref(), &cases, jacobian)));
            if jacobian && entry.force_jacobian_x4.is_some() && available() {
                let kernel: Arc<dyn ElementKernel> = Arc::new(entry);
                let n = entry.n_coords;
                let e: Vec<f64> = cases.iter().flat_map(|(e, _)| e.iter().copied()).collect();
                let (mut f, mut k) = batch_buffers(n, true);
                group.bench_function("batched", |b| b.iter(|| sweep_batched(&kernel, &e, &cases, &mut f, &mut k)));
            }
            if !jacobian && entry.force_x4.is_some() && available() {
                let kernel: Arc<dyn ElementKernel> = Arc::new(entry);
                let e: Vec<f64> = cases.iter().flat_map(|(e, _)| e.iter().copied()).collect();
                let (mut f, _) = batch_buffers(entry.n_coords, false);
                group.bench_function("batched", |b| b.iter(|| sweep_batched_force(&kernel, &e, &cases, &mut f)));
            }
            group.finish();
            let t_gen = time_per_element(&entry, &cases, jacobian);
            let t_ref = time_per_element(generic_kernel.as_ref(), &cases, jacobian);
            let flops = if jacobian { entry.flops_jacobian } else { entry.flops_force };
            let t_batched = time_batched_mode(entry, &cases, jacobian);
            rows.push((entry.name, mode, t_gen, t_ref, flops, t_batched));
            if let Some(layered) = &layered {
                let t_layers = time_per_element(layered.as_ref(), &cases, jacobian);
                layer_rows.push((entry.name, mode, t_gen, t_layers));
            }
        }
    }
    criterion.final_summary();
    let clock = measured_clock_ghz();
    let peak = clock * 4.0 * 2.0 * 2.0;
    println!(
        "\nclock {clock:.2} GHz (dependent adds) → double-precision peak {peak:.1} GFLOP/s (4 lanes × 2 FMA pipes × 2)"
    );
    println!(
        "{:<44} {:<15} {:>12} {:>12} {:>8} {:>9} {:>9} {:>11} {:>8} {:>9} {:>6}",
        "kernel",
        "mode",
        "generated ns",
        "generic ns",
        "speedup",
        "flops",
        "GFLOP/s",
        "batched ns",
        "×generic",
        "GFLOP/s",
        "peak"
    );
    for (name, mode, t_gen, t_ref, flops, t_batched) in rows {
        let batched = match t_batched {
            Some(t) => format!(
                "{t:>11.1} {:>7.2}x {:>9.2} {:>5.0}%",
                t_ref / t,
                flops as f64 / t,
                100.0 * flops as f64 / t / peak
            ),
            None => String::new(),
        };
        println!(
            "{name:<44} {mode:<15} {t_gen:>12.1} {t_ref:>12.1} {:>7.2}x {flops:>9} {:>9.2} {batched}",
            t_ref / t_gen,
            flops as f64 / t_gen
        );
    }
    if !layer_rows.is_empty() {
        println!("\ncolumn kernels vs L generated single-layer kernels + T-transform (ns per column)");
        println!("{:<44} {:<15} {:>12} {:>14} {:>8}", "kernel", "mode", "column ns", "layers+T ns", "speedup");
        for (name, mode, t_gen, t_layers) in layer_rows {
            println!("{name:<44} {mode:<15} {t_gen:>12.1} {t_layers:>14.1} {:>7.2}x", t_layers / t_gen);
        }
    }
}
