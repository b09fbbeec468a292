//! Beam2D3Q — planar three-node ANCF beam with quadratic interpolation (Nachbagauer, Pechstein, Irschik &
//! Gerstmayr 2011, Multibody Syst Dyn 26).
//!
//! ξ = x/l ∈ [0, 1], y from the element's reference line; nodes A (ξ = 0), M (ξ = ½), B (ξ = 1), each (r, r_y),
//! e = [r^A, r_y^A, r^M, r_y^M, r^B, r_y^B] ∈ R¹², r(x, y) = Σ_i N_i(ξ) (r_i + y r_y,i) with the quadratic
//! Lagrange polynomials N_A = (1 − ξ)(1 − 2ξ), N_M = 4ξ(1 − ξ), N_B = ξ(2ξ − 1). Parameters and thickness
//! coordinate as Beam2D12 (its `thickness`).
//!
//! Quadrature ([`super::points`]) — the locking remedy: 2 Gauss points along ξ (one order below the 3 of the
//! quadratic field, as Nachbagauer et al. integrate their quadratic element) × 3 through each layer. The reduced
//! axial order frees the transverse shear and thickness strains of the constraints a quadratic field cannot meet
//! in bending (shear locking); the Poisson split handles Poisson locking as for Beam2D12: D0 on the 2 × 3 points,
//! Dv on 2 × 1 per layer.

use super::{Formulation, Gradients, Order, Point, StationNumbers};
use crate::expr::{ExprId, Graph};
use crate::spec::KernelSpec;

/// The generator's Beam2D3Q.
pub struct Beam2d3q;

impl Formulation for Beam2d3q {
    /// Six shape functions; each carries 2 coordinates.
    fn shapes(&self) -> usize {
        6
    }

    /// 2 × 3 per layer: 2 Gauss points along ξ, the locking remedy (see the module documentation).
    fn full_rule(&self) -> Order {
        Order { stations: 2, cross: 3 }
    }

    /// 1 × 2 per layer.
    fn reduced_rule(&self) -> Order {
        Order { stations: 1, cross: 2 }
    }

    /// Beam2D12's thickness coordinate and weight.
    fn thickness(&self, g: &mut Graph, spec: &KernelSpec, pt: &Point, layer_base: usize) -> (Vec<ExprId>, ExprId) {
        super::beam2d12::Beam2d12.thickness(g, spec, pt, layer_base)
    }

    /// Gradients `[k][α]` = (∂S_k/∂x, ∂S_k/∂t_1, ..) at ξ (a number) for the m thickness coordinates `coords`
    /// (y in the plane; y, z for Beam3D3Q): S_(1+m)i = N_i, S_(1+m)i+j = t_j N_i (j = 1..m), ∂/∂x = (1/l) ∂/∂ξ
    /// (affine in the t_j).
    fn gradients(&self, g: &mut Graph, xi: [f64; 2], coords: &[ExprId], numbers: &mut StationNumbers) -> Gradients {
        let m = coords.len();
        let l = g.param(0);
        let inv_l = g.powi(l, -1);
        let zero = g.zero();
        let (n, dn) = lagrange(xi[0]);
        let mut out = Vec::with_capacity(3 * (1 + m));
        for i in 0..3 {
            let c = numbers.number(g, dn[i]);
            let dx = g.mul(c, inv_l);
            let value = numbers.number(g, n[i]);
            // The rows of N_i, t_1 N_i, ..: ∂/∂x, and N_i in the column of the row's own t_j.
            let x: Vec<ExprId> = std::iter::once(dx).chain(coords.iter().map(|&t| g.mul(t, dx))).collect();
            for (k, &x) in x.iter().enumerate() {
                let mut row = vec![zero; 1 + m];
                row[0] = x;
                if k > 0 {
                    row[k] = value;
                }
                out.push(row);
            }
        }
        out
    }
}

/// The quadratic Lagrange polynomials at ξ and their ξ-derivatives.
fn lagrange(xi: f64) -> ([f64; 3], [f64; 3]) {
    (
        [(1.0 - xi) * (1.0 - 2.0 * xi), 4.0 * xi * (1.0 - xi), xi * (2.0 * xi - 1.0)],
        [4.0 * xi - 3.0, 4.0 - 8.0 * xi, 4.0 * xi - 1.0],
    )
}
