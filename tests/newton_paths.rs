//! The static Newton iteration's linear-solver paths: the banded Cholesky (after RCM) and faer's sparse one
//! give the same equilibrium — to 1e-12 of the largest displacement, the round-off of two orderings — on a
//! beam and a plate, and the solve states which one it used (`SolveTiming::linear_solver`, the JSON's
//! `timing.linear_solver`). Reference: the sparse path (the solver before the banded one existed).

use std::sync::Arc;

use laminate_ancf::runtime::constraints::{DEFAULT_TOLERANCE, eliminate};
use laminate_ancf::runtime::element::{Beam2d12, Beam2dOptions, Plate48, PlateIntegration};
use laminate_ancf::runtime::kernel::generated::find;
use laminate_ancf::runtime::kernel::{ElementKernel, Integration, KernelKey, generic};
use laminate_ancf::runtime::material::OrthotropicPly;
use laminate_ancf::runtime::model::{Body, Edge, Laminate, Layer, LayerMaterial, Layout, Model, ReducedModel, Support};
use laminate_ancf::runtime::solver::{LinearSolver, StaticOptions, StaticSolution, solve_static};

fn kernel(key: KernelKey) -> Arc<dyn ElementKernel> {
    match find(&key) {
        Some(entry) => Arc::new(entry),
        None => generic(key).expect("a generic kernel"),
    }
}

/// A steel cantilever (L = 2 m, b = h = 0.1 m, E = 2.07e11 Pa, ν = 0) of `elements` Beam2D12 under the tip force
/// 3EI/L² (tip deflection ≈ 0.6 L: large rotation).
fn beam(elements: usize) -> Model {
    let e = 2.07e11;
    let layers = vec![Layer::isotropic(0.1, 0.0, 0.5 * e, 7800.0)];
    let laminate = Laminate::<Beam2d12> {
        options: Beam2dOptions { integration: Integration::PoissonSplit },
        ..Laminate::new(2.0, 0.1, [elements, 1], layers, Layout::MultiLayerElement)
    };
    let key = laminate.kernel_key().expect("a beam2d key");
    let mut body = Body::new(laminate, kernel(key)).expect("valid beam");
    body.support_node(0, Support::Clamped, "clamp");
    let ei = e * 0.1 * 0.1f64.powi(3) / 12.0;
    body.point_load(&[2.0, 0.0], &[0.0, -3.0 * ei / 4.0]);
    body.model
}

/// A 4 × 4 carbon/epoxy plate (1 m × 1 m × 2 mm, one [0] ply, Poisson split) clamped at x = 0 under its own
/// weight (tip deflection of a few cm: several Newton iterations).
fn plate() -> Model {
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
        ..Laminate::new(1.0, 1.0, [4, 4], layers, Layout::MultiLayerElement)
    };
    let key = laminate.kernel_key().expect("a plate key");
    let mut body = Body::new(laminate, kernel(key)).expect("valid plate");
    body.support(Edge::XStart, Support::Clamped, "clamp");
    body.gravity(&[0.0, 0.0, -9.81]);
    body.model
}

fn solve(model: &Model, linear_solver: LinearSolver, load_steps: usize) -> (StaticSolution, Vec<f64>) {
    let reduction = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).expect("supported");
    let reduced = ReducedModel::new(model, &reduction);
    let options = StaticOptions { load_steps, linear_solver, ..StaticOptions::default() };
    let solution = solve_static(&reduced, &options).expect("converges");
    let u: Vec<f64> = solution.q.iter().zip(reduced.reference_q()).map(|(q, r)| q - r).collect();
    (solution, u)
}

/// max |a − b| / max |a|.
fn relative_difference(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) / scale
}

#[test]
fn banded_and_sparse_agree_on_a_beam() {
    let model = beam(32);
    let (sparse, u_sparse) = solve(&model, LinearSolver::Sparse, 5);
    let (banded, u_banded) = solve(&model, LinearSolver::Banded, 5);
    let (auto, u_auto) = solve(&model, LinearSolver::Auto, 5);
    assert_eq!(sparse.timing.linear_solver, "sparse");
    assert_eq!(banded.timing.linear_solver, "banded");
    assert_eq!(auto.timing.linear_solver, "banded", "a beam's band (b = 11) is narrow");
    assert_eq!(u_auto, u_banded, "auto took the banded path: bit-identical");
    let d = relative_difference(&u_sparse, &u_banded);
    println!(
        "beam: {} vs {} iterations, max relative difference {d:.1e}",
        sparse.newton_iterations, banded.newton_iterations
    );
    assert!(d <= 1e-12, "banded vs sparse on the beam: {d:e}");
    assert!(u_sparse.iter().any(|x| x.abs() > 0.5), "a large deflection");
}

#[test]
fn banded_and_sparse_agree_on_a_plate() {
    let model = plate();
    let (sparse, u_sparse) = solve(&model, LinearSolver::Sparse, 1);
    let (banded, u_banded) = solve(&model, LinearSolver::Banded, 1);
    assert_eq!((sparse.timing.linear_solver, banded.timing.linear_solver), ("sparse", "banded"));
    assert!(sparse.newton_iterations >= 3, "{} iterations", sparse.newton_iterations);
    let d = relative_difference(&u_sparse, &u_banded);
    println!(
        "plate: {} vs {} iterations, max relative difference {d:.1e}",
        sparse.newton_iterations, banded.newton_iterations
    );
    assert!(d <= 1e-12, "banded vs sparse on the plate: {d:e}");
}

fn solve_with(model: &Model, options: &StaticOptions) -> (StaticSolution, Vec<f64>) {
    let reduction = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).expect("supported");
    let reduced = ReducedModel::new(model, &reduction);
    let solution = solve_static(&reduced, options).expect("converges");
    let u: Vec<f64> = solution.q.iter().zip(reduced.reference_q()).map(|(q, r)| q - r).collect();
    (solution, u)
}

/// The secant predictor (`StaticOptions::extrapolate`, on by default) only changes the start of each load step's
/// iteration: the accepted equilibrium agrees with the one reached from the last converged state to the
/// round-off of the residual tolerance (1e-12 of the largest displacement; measured 4e-16 on this beam), in
/// fewer iterations (the 64-element beam of benches/small_solve.rs: 117 → 104).
#[test]
fn the_predictor_changes_the_iterations_not_the_answer() {
    let model = beam(32);
    let on = StaticOptions { load_steps: 10, ..StaticOptions::default() };
    assert!(on.extrapolate, "the predictor is the default");
    let off = StaticOptions { extrapolate: false, ..on.clone() };
    let (with, u_with) = solve_with(&model, &on);
    let (without, u_without) = solve_with(&model, &off);
    let d = relative_difference(&u_without, &u_with);
    println!("predictor: {} vs {} iterations, difference {d:.1e}", with.newton_iterations, without.newton_iterations);
    assert!(d <= 1e-12, "predictor on vs off: {d:e}");
    assert!(
        with.newton_iterations < without.newton_iterations,
        "{} vs {}",
        with.newton_iterations,
        without.newton_iterations
    );
}

/// Modified Newton (`StaticOptions::reuse_tangent`) reaches the equilibrium of full Newton — both pass the same
/// residual and increment tests, so they differ by the tolerance's share of the displacement (1e-8 of the
/// largest, a bound with margin over what the tests allow) — with fewer factorisations than iterations, on the
/// beam and on the plate. Reference: full Newton, the default.
#[test]
fn modified_newton_reaches_the_same_equilibrium() {
    for (name, model, steps) in [("beam", beam(32), 5), ("plate", plate(), 1)] {
        let full = StaticOptions { load_steps: steps, ..StaticOptions::default() };
        let (f, u_full) = solve_with(&model, &full);
        assert_eq!((f.timing.factorisations, f.timing.force_evaluations), (f.newton_iterations, 0), "{name}");
        for rho in [0.1, 0.5] {
            let options = StaticOptions { reuse_tangent: rho, max_iterations: 60, ..full.clone() };
            let (m, u) = solve_with(&model, &options);
            let d = relative_difference(&u_full, &u);
            let t = m.timing;
            println!(
                "{name}, ρ = {rho}: {} iterations ({} factorisations, {} reused, {} force-only assemblies) vs {}; \
                 difference {d:.1e}",
                m.newton_iterations,
                t.factorisations,
                t.reused_factorisations,
                t.force_evaluations,
                f.newton_iterations
            );
            assert!(d <= 1e-8, "{name}, ρ = {rho}: {d:e}");
            assert!(t.factorisations < m.newton_iterations, "{name}, ρ = {rho}: {t:?}");
            assert_eq!(t.factorisations + t.reused_factorisations, m.newton_iterations, "{name}, ρ = {rho}");
            assert_eq!(t.force_evaluations, m.newton_iterations, "{name}: one force-only assembly per iteration");
        }
    }
}

#[test]
fn reuse_tangent_outside_its_range_is_an_error() {
    let model = beam(4);
    let reduction = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).expect("supported");
    let reduced = ReducedModel::new(&model, &reduction);
    for rho in [-0.1, 1.0, f64::NAN] {
        let options = StaticOptions { reuse_tangent: rho, ..StaticOptions::default() };
        let message = solve_static(&reduced, &options).expect_err("out of range").to_string();
        assert!(message.contains("reuse_tangent"), "{message}");
    }
}
