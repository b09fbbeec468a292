//! Whole solves with the batched kernels (four elements per call, `kernel::batched`) against the same solves with
//! batching turned off (`force_scalar`): a large-deflection plate strip, one layer and four layers, on meshes
//! whose element counts are not multiples of four (a padded last batch in every colour group). The batched lanes
//! perform the scalar kernel's operations in its order but fuse multiply–adds (each fused product rounded once
//! instead of twice), so the equilibria agree to rounding: 1e-12 relative to the largest coordinate. A second
//! batched solve must repeat the first bit for bit (the batched path is deterministic).

use laminate_ancf::runtime::constraints::{DEFAULT_TOLERANCE, check_supported, eliminate};
use laminate_ancf::runtime::element::{Plate48, PlateIntegration};
use laminate_ancf::runtime::kernel::batched::{available, force_scalar};
use laminate_ancf::runtime::kernel::{self, KernelChoice, KernelOrigin};
use laminate_ancf::runtime::model::{
    Body, Edge as PlateEdge, Laminate, Layer, LayerMaterial, Layout, ReducedModel, Support as PlateSupport,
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
    let batched = kernel.origin() == KernelOrigin::Generated
        && kernel.generated_entry().is_some_and(|entry| entry.force_jacobian_x4.is_some());
    let mut mesh = Body::new(body, kernel).expect("valid plate");
    mesh.support(PlateEdge::XStart, PlateSupport::Clamped, "clamp");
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

#[test]
fn batched_solve_equals_the_scalar_solve() {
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
