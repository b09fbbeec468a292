//! The element trait is enough to add an element: a two-node planar truss bar (positions only, linear shape
//! functions) implemented here, outside the library, meshed by the same laminated [`Body`], eliminated and solved
//! by the same static solver, against the analytic answer.
//!
//! Reference: a chain of n bars of axial stiffness E A / l_e in series, pinned at x = 0 and held transversely at
//! x = L, under an axial tip force F: u(x) = F x / (E A) (exact for the linear bar at every node and in between,
//! the field being linear); A = width × thickness. The bar has no bending stiffness, so every node is held
//! transversely (point supports through the body's own rows; the support check proves the rigid motions are
//! held). Tolerance 1e-12 relative.

mod common;

use std::sync::Arc;

use common::rel;
use laminate_ancf::runtime::constraints::{DEFAULT_TOLERANCE, check_supported, eliminate};
use laminate_ancf::runtime::element::{Derivative, Element, Shape};
use laminate_ancf::runtime::kernel::{
    ElementKernel, ElementKind, Geometry, HEAD_PARAMS, Integration, KernelKey, KernelOrigin, MaterialKind,
};
use laminate_ancf::runtime::model::{
    Body, Edge, Laminate, Layer, LayerMaterial, Layout, ReducedModel, ReferenceLine, Support,
};
use laminate_ancf::runtime::solver::{StaticOptions, solve_static};

/// A planar bar of length `length` and cross-section width `width`: nodes A (ξ = 0), B (ξ = 1) with r ∈ R²,
/// r(ξ) = (1 − ξ) r^A + ξ r^B.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Truss2 {
    length: f64,
    width: f64,
}

impl Shape for Truss2 {
    fn n_shape(&self) -> usize {
        2
    }
    fn dim(&self) -> usize {
        2
    }
    fn shape(&self, point: &[f64], derivative: Derivative) -> Vec<f64> {
        let xi = point.first().copied().unwrap_or(0.0);
        match derivative {
            Derivative::Value => vec![1.0 - xi, xi],
            Derivative::Dx => vec![-1.0 / self.length, 1.0 / self.length],
            Derivative::Dy | Derivative::Dz => vec![0.0, 0.0],
        }
    }
    fn normal(&self) -> Derivative {
        Derivative::Dy
    }
    fn tangents(&self) -> &'static [Derivative] {
        &[Derivative::Dx]
    }
}

impl Element for Truss2 {
    // The kernel vocabulary names the catalogued elements only; the bar's kernel borrows Beam2D12's kind.
    const KIND: ElementKind = ElementKind::Beam2D12;
    const DIM: usize = 2;
    const N_SHAPE: usize = 2;
    const NORMAL_AXIS: usize = 1;
    const SURFACE_DIMS: usize = 1;
    type Options = ();

    fn sized(length: f64, width: f64, cells: [usize; 2]) -> Self {
        Truss2 { length: length / cells[0] as f64, width }
    }
    fn corners(&self) -> &'static [[f64; 3]] {
        &[[0.0; 3], [1.0, 0.0, 0.0]]
    }
    fn node_reference(_line: &ReferenceLine, s: f64, _across: f64) -> Vec<f64> {
        vec![s, 0.0]
    }
    fn head(&self) -> [f64; HEAD_PARAMS] {
        [self.length, self.width]
    }
    fn mass_points(&self, layers: &[(f64, f64, f64)], f: &mut dyn FnMut([f64; 3], f64)) {
        let (g, w) = (0.5 / 3f64.sqrt(), 0.5);
        for &(bottom, top, rho) in layers {
            for xi in [0.5 - g, 0.5 + g] {
                f([xi, 0.5 * (bottom + top), 0.0], rho * self.length * self.width * (top - bottom) * w);
            }
        }
    }
    fn kernel_kind(_layers: &[Layer], _: &()) -> Result<(MaterialKind, Integration), String> {
        Ok((MaterialKind::SvkIsotropic, Integration::Full))
    }
    /// Per layer (E, 0): the bar reads the Young's modulus from the Lamé slot λ.
    fn material_blocks(layers: &[Layer], bounds: &[(f64, f64)], _: &(), _: MaterialKind) -> Vec<(f64, f64, Vec<f64>)> {
        let modulus = |l: &Layer| match l.material {
            LayerMaterial::Isotropic { lambda, .. } => lambda,
            _ => f64::NAN,
        };
        layers.iter().zip(bounds).map(|(l, &(b, t))| (b, t, vec![modulus(l), 0.0])).collect()
    }
}

/// The bar's linear kernel: Q = (E A / l) [[1, −1], [−1, 1]] ⊗ diag(1, 0) (e − e0) with e0 the straight reference
/// of length l along x (axial stiffness only). Parameters [l, width, bottom, top, E, 0].
struct TrussKernel;

impl ElementKernel for TrussKernel {
    fn key(&self) -> KernelKey {
        KernelKey::element(ElementKind::Beam2D12, MaterialKind::SvkIsotropic, Integration::Full, 1, Geometry::Prismatic)
    }
    fn origin(&self) -> KernelOrigin {
        KernelOrigin::Generic
    }
    fn n_coords(&self) -> usize {
        4
    }
    fn n_params(&self) -> usize {
        6
    }
    fn force(&self, e: &[f64], p: &[f64], q: &mut [f64]) {
        let k = p[4] * p[1] * (p[3] - p[2]) / p[0];
        let t = k * (e[2] - e[0] - p[0]);
        q.copy_from_slice(&[-t, 0.0, t, 0.0]);
    }
    fn force_jacobian(&self, e: &[f64], p: &[f64], q: &mut [f64], k: &mut [f64]) {
        self.force(e, p, q);
        let s = p[4] * p[1] * (p[3] - p[2]) / p[0];
        k.iter_mut().for_each(|v| *v = 0.0);
        for (i, j, v) in [(0, 0, s), (0, 2, -s), (2, 0, -s), (2, 2, s)] {
            k[4 * i + j] = v;
        }
    }
}

#[test]
fn a_truss_element_solves_through_the_same_body_and_solver() {
    let (length, width, thickness, modulus, force) = (2.0, 0.05, 0.02, 2.0e11, 3.0e4);
    let layers = vec![Layer::isotropic(thickness, modulus, 0.0, 7800.0)];
    let laminate = Laminate::<Truss2>::new(length, width, [5, 1], layers, Layout::MultiLayerElement);
    assert_eq!(laminate.kernel_key().expect("a key"), TrussKernel.key());
    let mut body = Body::new(laminate, Arc::new(TrussKernel)).expect("a truss body");
    assert_eq!(body.model.n_coords, 2 * 6);
    body.support(Edge::XStart, Support::Pinned, "pin");
    for i in 1..=5 {
        body.hold_point(&[i as f64 * length / 5.0, 0.0], &[1], "roller"); // no bending stiffness: hold every y
    }
    body.point_load(&[length, 0.0], &[force, 0.0]);
    // the self-weight's resultant is the body's weight (the exact mass rule of the trait's default)
    let mut weighed = Body::new(body.laminate.clone(), Arc::new(TrussKernel)).expect("a truss body");
    weighed.gravity(&[0.0, -9.81]);
    let weight: f64 = (0..6).map(|n| weighed.model.external_force[2 * n + 1]).sum();
    assert!(rel(weight, -9.81 * weighed.mass()) < 1e-12, "{weight} vs {}", -9.81 * weighed.mass());

    let model = &body.model;
    check_supported(model.n_coords, &model.constraints, &body.rigid_body_modes()).expect("supported");
    let reduction = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).expect("consistent");
    assert_eq!((reduction.n_reduced(), reduction.redundant()), (5, 0)); // the axial positions of nodes 1..5
    let reduced = ReducedModel::new(model, &reduction);
    let solution = solve_static(&reduced, &StaticOptions { load_steps: 1, ..StaticOptions::default() });
    let e = reduced.raw_coordinates(&solution.expect("solves").q);
    let axial = modulus * width * thickness;
    for x in [0.3, 0.8, 1.7, length] {
        let u = body.displacement(&e, &[x, 0.0]);
        let want = force * x / axial;
        println!("truss: u({x}) = {:.12e}, analytic {want:.12e}", u[0]);
        assert!(rel(u[0], want) < 1e-12 && u[1].abs() < 1e-15, "x = {x}: {u:?} vs {want}");
    }
}
