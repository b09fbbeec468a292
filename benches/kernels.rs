//! Generated vs generic element kernels: force only, and force + Jacobian, on 1024 distinct deformed elements
//! (same inputs for both), one thread. Criterion measures each; a closing table prints ns per element, the
//! generated/generic ratio measured in this run, the generated kernel's flop count and achieved GFLOP/s.
//!
//! `cargo bench --bench kernels` (add `-- --quick` for a fast pass; `ANCF_BENCH_KERNELS=beam3d` to run a subset).

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, Throughput};
use laminate_ancf::runtime::kernel::generated::CATALOGUE;
use std::sync::Arc;

use laminate_ancf::runtime::kernel::generated::{GeneratedEntry, find};
use laminate_ancf::runtime::kernel::generic::GenericColumn;
use laminate_ancf::runtime::kernel::samples::{SampleRng, sample, sample_column};
use laminate_ancf::runtime::kernel::{ElementKernel, KernelKey, generic, generic_column};

const ELEMENTS: usize = 1024;

/// 1024 distinct deformed elements (coordinates, parameters) for `entry`, the same for both kernels.
fn inputs(entry: &GeneratedEntry) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut rng = SampleRng::new(0x5eed_1234_abcd_ef01);
    (0..ELEMENTS)
        .filter_map(|_| match entry.key.column {
            None => sample(&entry.key, &mut rng, 0.01),
            Some(_) => sample_column(&entry.key, &mut rng, 0.01),
        })
        .collect()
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

/// Best-of-repeats time per element, ns.
fn time_per_element(kernel: &dyn ElementKernel, cases: &[(Vec<f64>, Vec<f64>)], jacobian: bool) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..30 {
        let start = Instant::now();
        sweep(kernel, cases, jacobian);
        best = best.min(start.elapsed().as_secs_f64());
    }
    best / cases.len() as f64 * 1e9
}

fn main() {
    faer::set_global_parallelism(faer::Par::Seq);
    let mut criterion = Criterion::default().configure_from_args();
    let mut rows = Vec::new();
    let mut layer_rows = Vec::new();
    // ANCF_BENCH_KERNELS=substring limits the run to matching kernel names.
    let only = std::env::var("ANCF_BENCH_KERNELS").unwrap_or_default();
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
            let mut group = criterion.benchmark_group(format!("{}/{mode}", entry.name));
            group.throughput(Throughput::Elements(ELEMENTS as u64));
            group.bench_function("generated", |b| b.iter(|| sweep(&entry, &cases, jacobian)));
            group.bench_function("generic", |b| b.iter(|| sweep(generic_kernel.as_ref(), &cases, jacobian)));
            group.finish();
            let t_gen = time_per_element(&entry, &cases, jacobian);
            let t_ref = time_per_element(generic_kernel.as_ref(), &cases, jacobian);
            let flops = if jacobian { entry.flops_jacobian } else { entry.flops_force };
            rows.push((entry.name, mode, t_gen, t_ref, flops));
            if let Some(layered) = &layered {
                let t_layers = time_per_element(layered.as_ref(), &cases, jacobian);
                layer_rows.push((entry.name, mode, t_gen, t_layers));
            }
        }
    }
    criterion.final_summary();
    println!(
        "\n{:<44} {:<15} {:>12} {:>12} {:>8} {:>9} {:>9}",
        "kernel", "mode", "generated ns", "generic ns", "speedup", "flops", "GFLOP/s"
    );
    for (name, mode, t_gen, t_ref, flops) in rows {
        println!(
            "{name:<44} {mode:<15} {t_gen:>12.1} {t_ref:>12.1} {:>7.2}x {flops:>9} {:>9.2}",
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
