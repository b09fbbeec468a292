//! Modal solve time against DOF count, dense vs shift-invert subspace iteration (`solver/modal.rs`): a square
//! 1 m × 1 m, 2 mm carbon/epoxy [0] plate (Plate48) clamped along x = 0, n × n elements for growing n, and a
//! 1 m steel beam2d cantilever (h = 10 mm) of 8n elements; K_r at the reference state and M_r = TᵀMT are
//! assembled once, then `lowest_modes` computes the 6 lowest modes with the
//! dense method (`dense_limit = usize::MAX`) and with the subspace iteration (`dense_limit = 0`), faer
//! single-threaded (as the CLI runs it). The crossover sets `ModalOptions::dense_limit` (README, "Modal
//! analysis"). `cargo bench --bench modal` (a few minutes); `ANCF_MODAL_SIZES=4,6,8` picks the meshes.

use std::hint::black_box;
use std::sync::Arc;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use faer::sparse::SparseColMat;
use laminate_ancf::runtime::constraints::{DEFAULT_TOLERANCE, eliminate};
use laminate_ancf::runtime::element::{Beam2d12, Plate48, PlateIntegration};
use laminate_ancf::runtime::kernel::generated::find;
use laminate_ancf::runtime::kernel::{ElementKernel, generic};
use laminate_ancf::runtime::material::OrthotropicPly;
use laminate_ancf::runtime::model::{
    Body, Edge, Laminate, Layer, LayerMaterial, Layout, ReducedModel, Support, reduced_mass,
};
use laminate_ancf::runtime::solver::{ModalOptions, lowest_modes};

/// A T300/5208-like carbon/epoxy ply (as in benches/plate_solve.rs).
const CARBON: OrthotropicPly = OrthotropicPly {
    youngs_modulus: [140e9, 10e9, 10e9],
    poisson_ratio: [0.3, 0.3, 0.45],
    shear_modulus: [5e9, 5e9, 10e9 / (2.0 * 1.45)],
    density: 1600.0,
};

/// K_r and M_r of the n × n clamped plate.
fn matrices(n: usize) -> (SparseColMat<usize, f64>, SparseColMat<usize, f64>) {
    let layer = Layer {
        thickness: 0.002,
        material: LayerMaterial::Spatial(CARBON.element_stiffness(2, 0.0)),
        density: CARBON.density,
        shear_correction: 1.0,
    };
    let laminate = Laminate {
        options: PlateIntegration::PoissonSplit,
        ..Laminate::<Plate48>::new(1.0, 1.0, [n, n], vec![layer], Layout::MultiLayerElement)
    };
    let key = laminate.kernel_key().expect("a plate key");
    let kernel: Arc<dyn ElementKernel> = match find(&key) {
        Some(entry) => Arc::new(entry),
        None => generic(key).expect("a generic plate kernel"),
    };
    let mut mesh = Body::new(laminate, kernel).expect("valid plate");
    mesh.support(Edge::XStart, Support::Clamped, "clamp");
    reduce(&mesh.model, &mesh.mass_matrices())
}

/// K_r and M_r of a clamped steel beam2d cantilever of `n` elements (1 m, h = 10 mm, ν = 0).
fn beam(n: usize) -> (SparseColMat<usize, f64>, SparseColMat<usize, f64>) {
    let layer = Layer {
        thickness: 0.01,
        material: LayerMaterial::Isotropic { lambda: 0.0, mu: 1.035e11 },
        density: 7800.0,
        shear_correction: 1.0,
    };
    let laminate = Laminate::<Beam2d12>::new(1.0, 0.02, [n, 1], vec![layer], Layout::MultiLayerElement);
    let key = laminate.kernel_key().expect("a beam key");
    let kernel: Arc<dyn ElementKernel> = match find(&key) {
        Some(entry) => Arc::new(entry),
        None => generic(key).expect("a generic beam kernel"),
    };
    let mut mesh = Body::new(laminate, kernel).expect("valid beam");
    mesh.support(Edge::XStart, Support::Clamped, "clamp");
    reduce(&mesh.model, &mesh.mass_matrices())
}

/// K_r at the reference state and M_r of a model with element mass blocks `mass`.
fn reduce(
    model: &laminate_ancf::runtime::model::Model,
    mass: &[(Vec<usize>, Vec<f64>)],
) -> (SparseColMat<usize, f64>, SparseColMat<usize, f64>) {
    let reduction = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).expect("consistent supports");
    let reduced = ReducedModel::new(model, &reduction);
    let k = reduced.evaluate(&reduced.reference_q(), true).expect("finite reference").1.expect("a tangent");
    (k, reduced_mass(mass, &reduction).expect("mass"))
}

fn sizes() -> Vec<usize> {
    std::env::var("ANCF_MODAL_SIZES")
        .ok()
        .map(|s| s.split(',').filter_map(|v| v.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![4, 6, 8, 10, 12])
}

fn modal(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let mut group = c.benchmark_group("modal_6_modes");
    group.sample_size(10);
    for n in sizes() {
        for (case, (k, m)) in [(format!("plate {n}x{n}"), matrices(n)), (format!("beam {}", 8 * n), beam(8 * n))] {
            let dofs = k.nrows();
            let body = case.split(' ').next().unwrap_or_default().to_owned();
            for (name, limit) in [("dense", usize::MAX), ("subspace", 0)] {
                let options = ModalOptions { modes: 6, dense_limit: limit, ..ModalOptions::default() };
                let first = lowest_modes(&k, &m, &options).expect("modes");
                eprintln!(
                    "{case}, {dofs} dofs, {name}: f1 = {:.4} Hz ({})",
                    first.frequencies_hz()[0],
                    first.method.name()
                );
                group.bench_with_input(BenchmarkId::new(format!("{body}/{name}"), dofs), &options, |b, options| {
                    b.iter(|| black_box(lowest_modes(&k, &m, options).expect("modes")))
                });
            }
        }
    }
    group.finish();
}

criterion_group!(benches, modal);
criterion_main!(benches);
