//! Whole solves with the batched kernels (four elements per call, `kernel::batched`) against the same solves with
//! batching turned off (`force_scalar`): a large-deflection plate strip, one layer and four layers, and the
//! Beam2D12 cantilever of `benches/small_solve.rs` (one layer), on meshes whose element counts are not multiples
//! of four (a padded last batch in every colour group). The batched lanes
//! perform the scalar kernel's operations in its order but fuse multiply–adds (each fused product rounded once
//! instead of twice), so the equilibria agree to rounding: 1e-12 relative to the largest coordinate. A second
//! batched solve must repeat the first bit for bit (the batched path is deterministic).
//!
//! The force-only batched entry (`force_x4`, [`force_slots`]) is checked per catalogued batched kernel against
//! the scalar and the generic force, and in a modified-Newton solve (`reuse_tangent`, whose reused-tangent
//! iterations evaluate the force alone) against full Newton and against the same solve with batching off.

use laminate_ancf::runtime::constraints::{DEFAULT_TOLERANCE, check_supported, eliminate};
use laminate_ancf::runtime::element::{Beam2d12, Beam2dOptions, Plate48, PlateIntegration};
use std::sync::{Arc, Mutex, MutexGuard};

use laminate_ancf::runtime::kernel::batched::{available, force_scalar, force_slots};
use laminate_ancf::runtime::kernel::generated::{CATALOGUE, GeneratedEntry};
use laminate_ancf::runtime::kernel::samples::{SampleRng, sample};
use laminate_ancf::runtime::kernel::{
    self, ElementKernel, Integration, KernelChoice, KernelOrigin, generic, generic_column,
};
use laminate_ancf::runtime::model::{
    Body, Edge as PlateEdge, Laminate, Layer, LayerMaterial, Layout, ReducedModel, Support,
};
use laminate_ancf::runtime::solver::{StaticOptions, solve_static};

/// `force_scalar` switches the whole process: the tests that flip it take turns.
static SWITCH: Mutex<()> = Mutex::new(());

fn switch() -> MutexGuard<'static, ()> {
    SWITCH.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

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
    let (e, batched, _) = sag_with(layers, 0.0);
    (e, batched)
}

/// [`sag`] solved with `StaticOptions::reuse_tangent = rho` (0: full Newton); also returns the displacement
/// (raw coordinates minus the reference) and the solve's force-only assemblies, in that order after the first.
fn sag_with(layers: usize, rho: f64) -> (Vec<f64>, bool, (Vec<f64>, usize)) {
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
    let options = StaticOptions { load_steps: 2, max_iterations: 30, reuse_tangent: rho, ..StaticOptions::default() };
    let solution = solve_static(&reduced, &options).expect("converges");
    assert!(solution.newton_iterations >= 3, "a nonlinear solve");
    let e = reduced.raw_coordinates(&solution.q);
    let u = e.iter().zip(&model.reference).map(|(x, x0)| x - x0).collect();
    (e, batched, (u, solution.timing.force_evaluations))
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

/// `solve` with batching on (twice: bit-identical) and off: it reports whether it had a batched kernel
/// (`expected` says why it must, on a CPU that runs batches), and the two solves agree to 1e-12 relative.
fn batched_equals_scalar(label: &str, expected: &str, solve: impl Fn() -> (Vec<f64>, bool)) {
    force_scalar(false);
    let (batched, has_batched) = solve();
    if available() {
        assert!(has_batched, "{label}: {expected}");
    }
    let (again, _) = solve();
    assert!(again == batched, "{label}: two batched solves differ");
    force_scalar(true);
    let (scalar, _) = solve();
    force_scalar(false);
    let scale = scalar.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = batched.iter().zip(&scalar).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / scale;
    assert!(worst <= 1e-12, "{label}: batched vs scalar solve differ by {worst:e}");
}

/// One test for both models: `force_scalar` switches a process-wide state, which tests running in parallel
/// would share.
#[test]
fn batched_solve_equals_the_scalar_solve() {
    let _turn = switch();
    for elements in [13, 64] {
        batched_equals_scalar(
            &format!("cantilever, {elements} elements"),
            "the default catalogue batches the single-layer Beam2D12 Poisson split",
            || cantilever(elements),
        );
    }
    for layers in [1, 4] {
        batched_equals_scalar(
            &format!("{layers} layers"),
            "the default catalogue batches the plate's poisson_split kernels",
            || sag(layers),
        );
    }
}

/// `count` sampled elements of `entry` (coordinates, parameters).
fn cases(entry: &'static GeneratedEntry, count: usize, seed: u64) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut rng = SampleRng::new(seed);
    (0..count).filter_map(|_| sample(&entry.key, &mut rng, 0.01)).collect()
}

/// The force of every case through [`force_slots`] (slots of stride n).
fn forces_through_slots(kernel: &Arc<dyn ElementKernel>, cases: &[(Vec<f64>, Vec<f64>)]) -> Vec<f64> {
    let n = kernel.n_coords();
    let e: Vec<f64> = cases.iter().flat_map(|(e, _)| e.iter().copied()).collect();
    let mut f = vec![f64::NAN; cases.len() * n];
    force_slots(cases.len(), |s| (kernel, &cases[s].1[..]), &e, &mut f, n);
    f
}

/// max |a − b| / max |b|.
fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

/// For every catalogued kernel with a batched force (`force_x4`) and element counts 1..=9 (every remainder of
/// 4): the batched force equals the scalar and the generic force to 1e-12 relative to its largest entry (the
/// lanes fuse multiply–adds); an element's batched force is the same bit for bit whatever its position in a
/// batch and on a second run; forced off, the path is the scalar kernel bit for bit.
#[test]
fn batched_force_equals_scalar_and_generic_to_1e_12() {
    let _turn = switch();
    let batched: Vec<&'static GeneratedEntry> = CATALOGUE.iter().filter(|entry| entry.force_x4.is_some()).collect();
    if cfg!(target_arch = "x86_64") && available() {
        assert!(!batched.is_empty(), "the default catalogue batches the plate and BE24 split kernels");
    }
    for entry in batched {
        assert!(entry.force_jacobian_x4.is_some(), "{}: a batched force without a batched Jacobian", entry.name);
        let kernel: Arc<dyn ElementKernel> = Arc::new(entry);
        let generic_kernel = match entry.key.column {
            None => generic(entry.key),
            Some(reference) => generic_column(entry.key, reference),
        }
        .expect("every generated combination has a generic kernel");
        let n = entry.n_coords;
        let all = cases(entry, 9, 0xf0ce_0a11 ^ entry.flops_force);
        assert!(!all.is_empty(), "{}: no sampled elements", entry.name);
        let mut f_scalar = vec![0.0; all.len() * n];
        for (i, (e, p)) in all.iter().enumerate() {
            kernel.force(e, p, &mut f_scalar[i * n..(i + 1) * n]);
        }
        let f_all = forces_through_slots(&kernel, &all);
        assert!(forces_through_slots(&kernel, &all) == f_all, "{}: a second batched run differs", entry.name);
        assert!(forces_through_slots(&kernel, &all[1..]) == f_all[n..], "{}: lane position matters", entry.name);
        for count in 1..=all.len() {
            assert!(
                forces_through_slots(&kernel, &all[..count]) == f_all[..count * n],
                "{}: batched force of {count} elements",
                entry.name
            );
        }
        force_scalar(true);
        let f_off = forces_through_slots(&kernel, &all);
        force_scalar(false);
        assert!(f_off == f_scalar, "{}: forced-off path", entry.name);
        for (i, (e, p)) in all.iter().enumerate() {
            let mut fg = vec![0.0; n];
            generic_kernel.force(e, p, &mut fg);
            let f = i * n..(i + 1) * n;
            for (what, a, b) in [
                ("batched force vs scalar", &f_all[f.clone()], &f_scalar[f.clone()]),
                ("batched force vs generic", &f_all[f.clone()], &fg[..]),
                ("scalar force vs generic", &f_scalar[f.clone()], &fg[..]),
            ] {
                let rel = max_rel(a, b);
                assert!(rel < 1e-12, "{}: element {i}, {what}: {rel:e}", entry.name);
            }
        }
    }
}

/// Modified Newton (`reuse_tangent`: its reused-tangent iterations run the batched force alone) reaches full
/// Newton's equilibrium to the solver's tolerance (1e-7 of the largest displacement; both stop at a 1e-9
/// relative residual), and equals the same modified-Newton solve with batching off to 1e-12 of the largest
/// coordinate (the same iterations, the lanes' fused rounding apart).
#[test]
fn modified_newton_with_batched_forces_equals_full_newton() {
    let _turn = switch();
    for layers in [1, 4] {
        force_scalar(false);
        let (_, _, (u_full, none)) = sag_with(layers, 0.0);
        assert_eq!(none, 0, "{layers} layers: full Newton evaluates no force alone");
        let (e_mod, _, (u_mod, force_only)) = sag_with(layers, 0.5);
        assert!(force_only > 0, "{layers} layers: modified Newton reused no tangent");
        let scale = u_full.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let worst = u_mod.iter().zip(&u_full).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / scale;
        assert!(worst <= 1e-7, "{layers} layers: modified vs full Newton displacement differ by {worst:e}");
        force_scalar(true);
        let (e_scalar, _, _) = sag_with(layers, 0.5);
        force_scalar(false);
        let scale = e_scalar.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let worst = e_mod.iter().zip(&e_scalar).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / scale;
        assert!(worst <= 1e-12, "{layers} layers: batched vs scalar modified Newton differ by {worst:e}");
    }
}
