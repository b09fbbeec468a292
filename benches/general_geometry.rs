//! Kernels on a general (curved) reference vs the same kernels on the prismatic reference: what the per-point
//! reference map (J0 from e0, Gram–Schmidt, G U⁻¹, det) costs, in the generic kernels and (where the catalogue
//! has both geometries) in the generated ones. 1024 distinct deformed elements per key, one thread, force and
//! force + Jacobian; a closing table prints ns per element and the ratios measured in this run.
//!
//! `cargo bench --bench general_geometry` (add `-- --quick` for a fast pass).

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, Throughput};
use laminate_ancf::runtime::kernel::generated::find;
use laminate_ancf::runtime::kernel::samples::{SampleRng, sample};
use laminate_ancf::runtime::kernel::{
    ElementKernel, ElementKind, Geometry, Integration, KernelKey, MaterialKind, generic,
};

const ELEMENTS: usize = 1024;

type Cases = Vec<(Vec<f64>, Vec<f64>)>;

/// (prismatic cases, general cases): the same deformed states; the general parameters append the sample's
/// (straight, rigidly placed) reference, so both kernels compute the same numbers.
fn inputs(key: &KernelKey) -> (Cases, Cases) {
    let mut rng = SampleRng::new(0x5eed_1234_abcd_ef01);
    let (mut prismatic, mut general) = (Vec::new(), Vec::new());
    for _ in 0..ELEMENTS {
        let Some((e0, p)) = sample(key, &mut rng, 0.0) else { break };
        let e: Vec<f64> = e0.iter().map(|v| v + 0.01 * rng.next()).collect();
        general.push((e.clone(), p.iter().chain(&e0).copied().collect()));
        prismatic.push((e, p));
    }
    (prismatic, general)
}

fn sweep(kernel: &dyn ElementKernel, cases: &Cases, jacobian: bool) {
    let n = kernel.n_coords();
    let (mut q, mut k) = (vec![0.0; n], vec![0.0; n * n]);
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
fn time_per_element(kernel: &dyn ElementKernel, cases: &Cases, jacobian: bool) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..20 {
        let start = Instant::now();
        sweep(kernel, cases, jacobian);
        best = best.min(start.elapsed().as_secs_f64());
    }
    best / cases.len() as f64 * 1e9
}

fn main() {
    faer::set_global_parallelism(faer::Par::Seq);
    let mut criterion = Criterion::default().configure_from_args();
    let keys = [
        (ElementKind::Beam2D12, MaterialKind::SvkIsotropic, Integration::Full, 1),
        (ElementKind::Beam2D12, MaterialKind::SvkAnisotropic, Integration::Full, 3),
        (ElementKind::Beam3D24, MaterialKind::SvkAnisotropic, Integration::PoissonSplit, 1),
        (ElementKind::Plate48, MaterialKind::SvkIsotropic, Integration::Full, 1),
        (ElementKind::Plate48, MaterialKind::SvkAnisotropic, Integration::PoissonSplit, 1),
        (ElementKind::Plate48, MaterialKind::SvkAnisotropic, Integration::PoissonSplit, 4),
    ];
    let mut rows = Vec::new();
    for (element, material, integration, layers) in keys {
        let key = KernelKey { element, material, integration, layers, geometry: Geometry::Prismatic, column: None };
        let general_key = KernelKey { geometry: Geometry::General, ..key };
        let (Some(prismatic), Some(general)) = (generic(key), generic(general_key)) else { continue };
        let (cases_p, cases_g) = inputs(&key);
        for (mode, jacobian) in [("force", false), ("force+jacobian", true)] {
            let mut group = criterion.benchmark_group(format!("{general_key}/{mode}"));
            group.throughput(Throughput::Elements(cases_p.len() as u64));
            group.bench_function("generic prismatic", |b| b.iter(|| sweep(prismatic.as_ref(), &cases_p, jacobian)));
            group.bench_function("generic general", |b| b.iter(|| sweep(general.as_ref(), &cases_g, jacobian)));
            group.finish();
            let t_p = time_per_element(prismatic.as_ref(), &cases_p, jacobian);
            let t_g = time_per_element(general.as_ref(), &cases_g, jacobian);
            // The generated pair, when both geometries are catalogued.
            let generated = match (find(&key), find(&general_key)) {
                (Some(p), Some(g)) => Some((
                    time_per_element(&p, &cases_p, jacobian),
                    time_per_element(&g, &cases_g, jacobian),
                    if jacobian { g.flops_jacobian } else { g.flops_force },
                )),
                _ => None,
            };
            rows.push((general_key.to_string(), mode, t_p, t_g, generated));
        }
    }
    criterion.final_summary();
    println!(
        "\n{:<44} {:<15} {:>11} {:>11} {:>6} {:>11} {:>11} {:>6} {:>8} {:>8}",
        "kernel", "mode", "generic P", "generic G", "G/P", "generated P", "generated G", "G/P", "speedup", "GFLOP/s"
    );
    for (name, mode, t_p, t_g, generated) in rows {
        let tail = match generated {
            Some((gp, gg, flops)) => {
                format!("{gp:>11.1} {gg:>11.1} {:>5.2}x {:>7.2}x {:>8.2}", gg / gp, t_g / gg, flops as f64 / gg)
            }
            None => format!("{:>11} {:>11}", "-", "-"),
        };
        println!("{name:<44} {mode:<15} {t_p:>11.1} {t_g:>11.1} {:>5.2}x {tail}", t_g / t_p);
    }
    println!("(ns per element; G/P = general over prismatic; speedup = generic general over generated general)");
}
