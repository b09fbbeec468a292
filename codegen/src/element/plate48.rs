//! Plate48 — fully parameterized ANCF plate (Mikkola & Shabana 2003; Chrono's ShellANCF_3443).
//!
//! Element a × b, ξ = x/a, η = y/b ∈ [0, 1], z from the mid-surface; nodes counter-clockwise (0,0), (1,0),
//! (1,1), (0,1), each [r, r_x, r_y, r_z] ∈ R³ (shape k = 4·node + vector, block e[3k..3k+3]). With node-local
//! p = ξ or 1 − ξ (s_x = ±1), q = η or 1 − η (s_y = ±1):
//! S_r = (1−p)(1−q)(1 + p + q − 2p² − 2q²), S_rx = s_x a p(1−p)²(1−q), S_ry = s_y b q(1−q)²(1−p),
//! S_rz = z (1−p)(1−q) — the runtime's `element::plate48` documents the same set and its derivatives.
//! Parameters: `[a, b, (z_bot, z_top, material…) per layer]`; flat reference: F = ∂r/∂(x, y, z).
//!
//! Quadrature ([`super::points`]; Chrono's 3443 rule): `Full` 4 × 4 in-plane × 2 through each layer; `PoissonSplit` the D0 part
//! (a full symmetric plane-stress part) on 4 × 4 × 2 and the Dv part on 4 × 4 × 1 per layer, placed at z = 0
//! with the layer's weight; `Reduced` 3 × 3 × 1; `Sri` / `Fbar` the isochoric part on 4 × 4 × 2 and the
//! volumetric part on 4 × 4 × 1 at each layer's mid-thickness or at the centre.

use super::{Formulation, Gradients, LawPart, Order, Point, StationNumbers};
use crate::expr::{ExprId, Graph};
use crate::spec::KernelSpec;

/// The generator's Plate48.
pub struct Plate48;

impl Formulation for Plate48 {
    /// Sixteen shape functions; each carries 3 coordinates.
    fn shapes(&self) -> usize {
        16
    }

    /// Stations over (ξ, η).
    fn station_dims(&self) -> usize {
        2
    }

    /// 4 × 4 in-plane × 2 through each layer.
    fn full_rule(&self) -> Order {
        Order { stations: 4, cross: 2 }
    }

    /// 3 × 3 × 1 per layer.
    fn reduced_rule(&self) -> Order {
        Order { stations: 3, cross: 1 }
    }

    /// The point's z = mid + t·h/2 (the Poisson point of the split: z = 0) and its dV0 = a b dξ dη (h/2) dt
    /// without the station weight dξ dη.
    fn thickness(&self, g: &mut Graph, _spec: &KernelSpec, pt: &Point, layer_base: usize) -> (Vec<ExprId>, ExprId) {
        let (a, b) = (g.param(0), g.param(1));
        let (z, half_height) = super::layer_coordinate(g, pt.t, layer_base);
        // The Poisson part of the split sits on the element's mid-surface z = 0 for every layer: at a layer's own
        // mid-thickness the outer layers would see bending strain and lock again (measured by the runtime's
        // tests).
        let z = if pt.part == LawPart::Poisson { g.zero() } else { z };
        let weight = {
            let w = g.product(&[a, b, half_height]);
            g.scale(pt.thickness_weight, w)
        };
        (vec![z], weight)
    }

    /// Gradients of the 16 shape functions at the in-plane point `xi` = (ξ, η) for `coords = [z]` (affine in z).
    fn gradients(&self, g: &mut Graph, xi: [f64; 2], coords: &[ExprId], numbers: &mut StationNumbers) -> Gradients {
        let [xi, eta] = xi;
        let z = coords[0];
        let (a, b) = (g.param(0), g.param(1));
        let (inv_a, inv_b) = (g.powi(a, -1), g.powi(b, -1));
        let a_over_b = g.mul(a, inv_b);
        let b_over_a = g.mul(b, inv_a);
        let zero = g.zero();
        let mut grads: Gradients = Vec::with_capacity(self.shapes());
        for node in 0..4 {
            let (sx, p) = if node == 0 || node == 3 { (1.0, xi) } else { (-1.0, 1.0 - xi) };
            let (sy, q) = if node < 2 { (1.0, eta) } else { (-1.0, 1.0 - eta) };
            let (p1, q1) = (1.0 - p, 1.0 - q);
            let times = |g: &mut Graph, numbers: &mut StationNumbers, v: f64, x: ExprId| {
                let c = numbers.number(g, v);
                g.mul(c, x)
            };
            // S_r
            let rx = times(g, numbers, sx * q1 * (6.0 * p * p - 6.0 * p - q + 2.0 * q * q), inv_a);
            let ry = times(g, numbers, sy * p1 * (6.0 * q * q - 6.0 * q - p + 2.0 * p * p), inv_b);
            grads.push(vec![rx, ry, zero]);
            // S_rx
            let xy = times(g, numbers, -sx * sy * p * p1 * p1, a_over_b);
            let xx = numbers.number(g, (1.0 - 4.0 * p + 3.0 * p * p) * q1);
            grads.push(vec![xx, xy, zero]);
            // S_ry
            let yx = times(g, numbers, -sx * sy * q * q1 * q1, b_over_a);
            let yy = numbers.number(g, (1.0 - 4.0 * q + 3.0 * q * q) * p1);
            grads.push(vec![yx, yy, zero]);
            // S_rz = z (1 − p)(1 − q)
            let zx = g.product(&[z, inv_a]);
            let zx = times(g, numbers, -sx * q1, zx);
            let zy = g.product(&[z, inv_b]);
            let zy = times(g, numbers, -sy * p1, zy);
            let zz = numbers.number(g, p1 * q1);
            grads.push(vec![zx, zy, zz]);
        }
        grads
    }
}
