//! Whole solves with the batched kernels (four elements per call, `kernel::batched`) against the same solves with
//! batching turned off (`force_scalar`): a large-deflection plate strip, one layer and four layers, and the
//! Beam2D12 cantilever of `benches/small_solve.rs` (one layer), on meshes whose element counts are not multiples
//! of four (a padded last batch in every colour group). The batched lanes
//! perform the scalar kernel's operations in its order but fuse multiply–adds (each fused product rounded once
//! instead of twice), so the equilibria agree to rounding: 1e-12 relative to the largest coordinate. A second
//! batched solve must repeat the first bit for bit (the batched path is deterministic).

use laminate_ancf::runtime::constraints::{DEFAULT_TOLERANCE, check_supported, eliminate};
use laminate_ancf::runtime::element::{Beam2d12, Beam2dOptions, Plate48, PlateIntegration};
use laminate_ancf::runtime::kernel::batched::{available, force_scalar};
use laminate_ancf::runtime::kernel::{self, ElementKernel, Integration, KernelChoice, KernelOrigin};
use laminate_ancf::runtime::model::{
    Body, Edge as PlateEdge, Laminate, Layer, LayerMaterial, Layout, ReducedModel, Support,
};
use laminate_ancf::runtime::solver::{StaticOptions, solve_static};

fn steel(t: f64) -> Layer {
    let (e, nu) = (2.1e11, 0.3);
    let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    Layer {
        thickness: t,
        material: LayerMaterial::Isotropic { lambda, mu: e / (2.0 * (1.0 + nu)) },
        density: 7800.0,
        shear_correction: 1.0,
    }
}

/// A clamped 1 m × 0.3 m plate of `layers` steel layers (10 mm in all) on a 7 × 3 mesh sagging under a large
/// gravity (Newton takes several iterations); returns the raw coordinates at equilibrium and whether its kernel
/// has a batched form.
fn sag(layers: usize) -> (Vec<f64>, bool) {
    let body: Laminate<Plate48> = Laminate {
        options: PlateIntegration::PoissonSplit,
        ..Laminate::new(1.0, 0.3, [7, 3], vec![steel(0.01 / layers as f64); layers], Layout::MultiLayerElement)
    };
    let key = body.kernel_key().expect("a plate key");
    let (kernel, _) = kernel::select(key, KernelChoice::Auto).expect("a kernel");
    let batched = has_batched_form(kernel.as_ref());
    let mut mesh = Body::new(body, kernel).expect("valid plate");
    mesh.support(PlateEdge::XStart, Support::Clamped, "clamp");
    mesh.gravity(&[0.0, 0.0, -2000.0]);
    let model = &mesh.model;
    check_supported(model.n_coords, &model.constraints, &mesh.rigid_body_modes()).expect("supported");
    let reduction = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).expect("consistent supports");
    let reduced = ReducedModel::new(model, &reduction);
    let options = StaticOptions { load_steps: 2, max_iterations: 30, ..StaticOptions::default() };
    let solution = solve_static(&reduced, &options).expect("converges");
    assert!(solution.newton_iterations >= 3, "a nonlinear solve");
    (reduced.raw_coordinates(&solution.q), batched)
}

/// Whether `kernel` is a generated kernel with a batched form.
fn has_batched_form(kernel: &dyn ElementKernel) -> bool {
    kernel.origin() == KernelOrigin::Generated
        && kernel.generated_entry().is_some_and(|entry| entry.force_jacobian_x4.is_some())
}

/// The 2 m steel cantilever of `benches/small_solve.rs` (0.1 m square, ν = 0, Poisson split) on `elements`
/// Beam2D12 elements under the tip force 3EI/L² (tip deflection ≈ 0.6 L), in 5 load steps: the raw coordinates
/// at equilibrium and whether its kernel has a batched form.
fn cantilever(elements: usize) -> (Vec<f64>, bool) {
    let (length, side, youngs) = (2.0, 0.1, 2.07e11);
    let laminate = Laminate::<Beam2d12> {
        options: Beam2dOptions { integration: Integration::PoissonSplit },
        ..Laminate::new(
            length,
            side,
            [elements, 1],
            vec![Layer::isotropic(side, 0.0, 0.5 * youngs, 7800.0)],
            Layout::MultiLayerElement,
        )
    };
    let key = laminate.kernel_key().expect("a beam2d key");
    let (kernel, _) = kernel::select(key, KernelChoice::Auto).expect("a kernel");
    let batched = has_batched_form(kernel.as_ref());
    let mut body = Body::new(laminate, kernel).expect("valid cantilever");
    body.support_node(0, Support::Clamped, "clamp");
    let ei = youngs * side.powi(4) / 12.0;
    body.point_load(&[length, 0.0], &[0.0, -3.0 * ei / (length * length)]);
    let model = &body.model;
    let reduction = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).expect("consistent supports");
    let reduced = ReducedModel::new(model, &reduction);
    let solution =
        solve_static(&reduced, &StaticOptions { load_steps: 5, ..StaticOptions::default() }).expect("converges");
    assert!(solution.newton_iterations >= 10, "a nonlinear solve");
    (reduced.raw_coordinates(&solution.q), batched)
}

/// One test for both models: `force_scalar` switches a process-wide state, which tests running in parallel
/// would share.
#[test]
fn batched_solve_equals_the_scalar_solve() {
    for elements in [13, 64] {
        force_scalar(false);
        let (batched, has_batched) = cantilever(elements);
        if available() {
            assert!(has_batched, "the default catalogue batches the single-layer Beam2D12 Poisson split");
        }
        let (again, _) = cantilever(elements);
        assert!(again == batched, "cantilever, {elements} elements: two batched solves differ");
        force_scalar(true);
        let (scalar, _) = cantilever(elements);
        force_scalar(false);
        let scale = scalar.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let worst = batched.iter().zip(&scalar).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / scale;
        assert!(worst <= 1e-12, "cantilever, {elements} elements: batched vs scalar solve differ by {worst:e}");
    }
    for layers in [1, 4] {
        force_scalar(false);
        let (batched, has_batched) = sag(layers);
        if available() {
            assert!(has_batched, "{layers} layers: the default catalogue batches the plate's poisson_split kernels");
        }
        let (again, _) = sag(layers);
        assert!(again == batched, "{layers} layers: two batched solves differ");
        force_scalar(true);
        let (scalar, _) = sag(layers);
        force_scalar(false);
        let scale = scalar.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let worst = batched.iter().zip(&scalar).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / scale;
        assert!(worst <= 1e-12, "{layers} layers: batched vs scalar solve differ by {worst:e}");
    }
}
