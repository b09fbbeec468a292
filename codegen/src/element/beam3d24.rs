//! Beam3D24 — spatial fully parameterized beam BE24 (Shabana & Yakoub 2001).
//!
//! ξ = x/l ∈ [0, 1], y and z from the element's reference line; e = [r^A, r_x^A, r_y^A, r_z^A, r^B, r_x^B,
//! r_y^B, r_z^B] ∈ R²⁴, r = Σ_k S_k e_k with S1 = 1 − 3ξ² + 2ξ³, S2 = l(ξ − 2ξ² + ξ³), S3 = y(1 − ξ),
//! S4 = z(1 − ξ), S5 = 3ξ² − 2ξ³, S6 = l(−ξ² + ξ³), S7 = yξ, S8 = zξ.
//! Layers are stacked along y; the width is along z, z ∈ [−width/2, width/2].
//! Parameters: `[l, width, (y_bot, y_top, material…) per layer]`; prismatic reference: F = ∂r/∂(x, y, z).
//!
//! Quadrature ([`super::points`]; Chrono's BE24 rules, so timings compare like with like): `Full` 3 × 2 × 2 points
//! (ξ, y per layer, z); `PoissonSplit` the ν = 0 part D0 on 3 × 2 × 2 and the Poisson coupling Dv on 3 × 1 × 1;
//! `Reduced` 2 × 1 × 1; `Sri` / `Fbar` the isochoric part on 3 × 2 × 2 and the volumetric part on 3 × 1 × 1 or
//! at the centre.

use super::{Formulation, Gradients, Order, Point, StationNumbers};
use crate::expr::{ExprId, Graph};
use crate::spec::KernelSpec;

/// The generator's BE24.
pub struct Beam3d24;

impl Formulation for Beam3d24 {
    /// Eight shape functions; each carries 3 coordinates.
    fn shapes(&self) -> usize {
        8
    }

    /// y and z.
    fn thickness_coords(&self) -> usize {
        2
    }

    /// 3 × 2 × 2 per layer (ξ, y, z).
    fn full_rule(&self) -> Order {
        Order { stations: 3, cross: 2 }
    }

    /// 2 × 1 × 1 per layer.
    fn reduced_rule(&self) -> Order {
        Order { stations: 2, cross: 1 }
    }

    /// The point's y = mid + t·h/2 in the layer and z = s·width/2, and its dV0 = l dξ · (h/2) dt · (width/2) ds
    /// without the station weight dξ.
    fn thickness(&self, g: &mut Graph, _spec: &KernelSpec, pt: &Point, layer_base: usize) -> (Vec<ExprId>, ExprId) {
        let l = g.param(0);
        let width = g.param(1);
        let (y, half_height) = super::layer_coordinate(g, pt.t, layer_base);
        let z = g.scale(0.5 * pt.s, width);
        let weight = {
            let w = g.product(&[l, half_height, width]);
            g.scale(0.5 * pt.thickness_weight, w)
        };
        (vec![y, z], weight)
    }

    /// Gradients (∂/∂x, ∂/∂y, ∂/∂z) of S1..S8 at ξ for the cross-section coordinates `coords = [y, z]` (affine
    /// in them).
    fn gradients(&self, g: &mut Graph, xi: [f64; 2], coords: &[ExprId], numbers: &mut StationNumbers) -> Gradients {
        let (xi, y, z) = (xi[0], coords[0], coords[1]);
        let l = g.param(0);
        let inv_l = g.powi(l, -1);
        let zero = g.zero();
        let s1x = {
            let c = numbers.number(g, -6.0 * xi + 6.0 * xi * xi);
            g.mul(c, inv_l)
        };
        // S5,x = −S1,x.
        let s5x = g.neg(s1x);
        let s2x = numbers.number(g, 1.0 - 4.0 * xi + 3.0 * xi * xi);
        let one_minus_xi = numbers.number(g, 1.0 - xi);
        let s6x = numbers.number(g, -2.0 * xi + 3.0 * xi * xi);
        let xi = numbers.number(g, xi);
        let y_l = g.mul(y, inv_l);
        let z_l = g.mul(z, inv_l);
        vec![
            vec![s1x, zero, zero],
            vec![s2x, zero, zero],
            vec![g.neg(y_l), one_minus_xi, zero],
            vec![g.neg(z_l), zero, one_minus_xi],
            vec![s5x, zero, zero],
            vec![s6x, zero, zero],
            vec![y_l, xi, zero],
            vec![z_l, zero, xi],
        ]
    }
}
