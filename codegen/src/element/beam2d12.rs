//! Beam2D12 — planar fully parameterized beam (Omar & Shabana 2001).
//!
//! ξ = x/l ∈ [0, 1], y from the element's reference line; e = [r^A, r_x^A, r_y^A, r^B, r_x^B, r_y^B] ∈ R¹²,
//! r(x, y) = Σ_k S_k(x, y) e_k with
//! S1 = 1 − 3ξ² + 2ξ³, S2 = l(ξ − 2ξ² + ξ³), S3 = y(1 − ξ), S4 = 3ξ² − 2ξ³, S5 = l(−ξ² + ξ³), S6 = yξ.
//! Parameters: `[l, width, (y_bot, y_top, material…) per layer]`; a prismatic reference makes (x, y) the
//! material coordinates, so F = ∂r/∂(x, y) and dV0 = width dx dy.
//!
//! Quadrature ([`super::points`]): `Full` 5 × 3 per layer (exact for SVK on a prismatic element); `PoissonSplit`
//! the ν = 0 part D0 on the same 5 × 3 and the Poisson coupling Dv on 5 × 1 per layer (at y = 0 when the layers
//! share r_y).

use super::{Formulation, Gradients, LawPart, Order, Point, StationNumbers};
use crate::expr::{ExprId, Graph};
use crate::spec::KernelSpec;

/// The generator's Beam2D12.
pub struct Beam2d12;

impl Formulation for Beam2d12 {
    /// Six shape functions; each carries 2 coordinates.
    fn shapes(&self) -> usize {
        6
    }

    /// 5 × 3 per layer: the integrand is of degree 8 in ξ and 4 in y for SVK on a prismatic element, so these
    /// points integrate it exactly. `PoissonSplit`: the ν = 0 part D0 on them, and the Poisson coupling Dv at one
    /// point per layer and station with the layer's weight, on the element's reference line y = 0 (several
    /// layers sharing r_y) or the layer's centre (see [`Beam2d12::thickness`]).
    fn full_rule(&self) -> Order {
        Order { stations: 5, cross: 3 }
    }

    /// 4 × 2 per layer.
    fn reduced_rule(&self) -> Order {
        Order { stations: 4, cross: 2 }
    }

    /// The layer's y = mid + t·h/2 at `pt` (the Poisson point of a combined multi-layer split: y = 0) and the
    /// point's dV0 = width · l dξ · (h/2) dt without the station weight dξ.
    fn thickness(&self, g: &mut Graph, spec: &KernelSpec, pt: &Point, layer_base: usize) -> (Vec<ExprId>, ExprId) {
        let l = g.param(0);
        let width = g.param(1);
        let (y, half_height) = super::layer_coordinate(g, pt.t, layer_base);
        // The Poisson part of a multi-layer element sits on its reference line y = 0 for every layer
        // (ARCHITECTURE.md §9.3): its layers share one thickness stretch, and at their own centre lines the outer
        // layers would see bending strain and lock again. A layer with its own r_y (one layer, a C0 column's
        // layers) samples it at its centre (t = 0), as its separate layer element does.
        let shared = spec.layers > 1 && spec.column.is_none();
        let y = if pt.part == LawPart::Poisson && shared { g.zero() } else { y };
        let weight = {
            let w = g.product(&[l, half_height, width]);
            g.scale(pt.thickness_weight, w)
        };
        (vec![y], weight)
    }

    /// Physical-coordinate gradients (∂S_k/∂x, ∂S_k/∂y) at ξ (a number) for `coords = [y]` (a symbol; affine in
    /// it): ∂/∂x = (1/l) ∂/∂ξ. The ξ-polynomials are evaluated here, so zero entries vanish from the DAG.
    fn gradients(&self, g: &mut Graph, xi: [f64; 2], coords: &[ExprId], numbers: &mut StationNumbers) -> Gradients {
        let (xi, y) = (xi[0], coords[0]);
        let l = g.param(0);
        let inv_l = g.powi(l, -1);
        let zero = g.zero();
        let dx_over_l = |g: &mut Graph, numbers: &mut StationNumbers, c: f64| {
            let c = numbers.number(g, c);
            g.mul(c, inv_l)
        };
        // S4,x = −S1,x: one number.
        let s1x = dx_over_l(g, numbers, -6.0 * xi + 6.0 * xi * xi);
        let s2x = numbers.number(g, 1.0 - 4.0 * xi + 3.0 * xi * xi);
        let y_over_l = g.mul(y, inv_l);
        let s3x = g.neg(y_over_l);
        let s3y = numbers.number(g, 1.0 - xi);
        let s4x = g.neg(s1x);
        let s5x = numbers.number(g, -2.0 * xi + 3.0 * xi * xi);
        let s6y = numbers.number(g, xi);
        [(s1x, zero), (s2x, zero), (s3x, s3y), (s4x, zero), (s5x, zero), (y_over_l, s6y)]
            .iter()
            .map(|&(x, y)| vec![x, y])
            .collect()
    }
}
