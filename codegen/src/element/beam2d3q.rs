//! Beam2D3Q — planar three-node ANCF beam with quadratic interpolation (Nachbagauer, Pechstein, Irschik &
//! Gerstmayr 2011, Multibody Syst Dyn 26).
//!
//! ξ = x/l ∈ [0, 1], y from the element's reference line; nodes A (ξ = 0), M (ξ = ½), B (ξ = 1), each (r, r_y),
//! e = [r^A, r_y^A, r^M, r_y^M, r^B, r_y^B] ∈ R¹², r(x, y) = Σ_i N_i(ξ) (r_i + y r_y,i) with the quadratic
//! Lagrange polynomials N_A = (1 − ξ)(1 − 2ξ), N_M = 4ξ(1 − ξ), N_B = ξ(2ξ − 1). Parameters and thickness
//! coordinate as Beam2D12 ([`super::beam2d12::thickness`]).
//!
//! Quadrature — the locking remedy: 2 Gauss points along ξ (one order below the 3 of the quadratic field, as
//! Nachbagauer et al. integrate their quadratic element) × 3 through each layer. The reduced axial order frees
//! the transverse shear and thickness strains of the constraints a quadratic field cannot meet in bending
//! (shear locking); the Poisson split handles Poisson locking as for Beam2D12: D0 on the 2 × 3 points, Dv on
//! 2 × 1 per layer.

use super::{LawPart, Point, StationNumbers};
use crate::expr::{ExprId, Graph};
use crate::quadrature::{gauss_legendre, gauss_legendre_unit};
use crate::spec::{Integration, KernelSpec};

/// Number of shape functions (nodal vectors); each carries 2 coordinates.
pub const SHAPES: usize = 6;

/// Gauss points along ξ of the element's rule (the remedy: see the module documentation).
pub const ALONG: usize = 2;

/// Quadrature: ξ-major, then layer, then thickness (then the layer's reduced Poisson point), as Beam2D12.
pub fn points(spec: &KernelSpec) -> Vec<Point> {
    let (part, poisson) = match spec.integration {
        Integration::Full => (LawPart::Whole, false),
        Integration::PoissonSplit => (LawPart::NuZero, true),
        Integration::Reduced | Integration::Sri | Integration::Fbar => {
            return super::scheme_points(spec, &rule(ALONG, 3), &rule(ALONG - 1, 2), [0.5, 0.0]);
        }
    };
    let mut out = Vec::new();
    for &(xi, w_xi) in &gauss_legendre_unit(ALONG) {
        for layer in 0..spec.layers {
            for &(t, w_t) in &gauss_legendre(3) {
                out.push(Point { xi: [xi, 0.0], t, s: 0.0, station_weight: w_xi, thickness_weight: w_t, layer, part });
            }
            if poisson {
                let part = LawPart::Poisson;
                let (t, s, thickness_weight) = (0.0, 0.0, 2.0);
                out.push(Point { xi: [xi, 0.0], t, s, station_weight: w_xi, thickness_weight, layer, part });
            }
        }
    }
    out
}

/// The tensor rule of `along` × `through` points per layer.
fn rule(along: usize, through: usize) -> super::Rule {
    super::Rule {
        stations: gauss_legendre_unit(along).into_iter().map(|(xi, w)| ([xi, 0.0], w)).collect(),
        cross: gauss_legendre(through).into_iter().map(|(t, w)| (t, 0.0, w)).collect(),
    }
}

/// The quadratic Lagrange polynomials at ξ and their ξ-derivatives.
pub fn lagrange(xi: f64) -> ([f64; 3], [f64; 3]) {
    (
        [(1.0 - xi) * (1.0 - 2.0 * xi), 4.0 * xi * (1.0 - xi), xi * (2.0 * xi - 1.0)],
        [4.0 * xi - 3.0, 4.0 - 8.0 * xi, 4.0 * xi - 1.0],
    )
}

/// Gradients `[k][α]` = (∂S_k/∂x, ∂S_k/∂y) at ξ (a number) for the thickness coordinate `coords = [y]`:
/// S_2i = N_i, S_2i+1 = y N_i, ∂/∂x = (1/l) ∂/∂ξ (affine in y).
pub fn gradients(g: &mut Graph, xi: f64, coords: &[ExprId], numbers: &mut StationNumbers) -> Vec<Vec<ExprId>> {
    let l = g.param(0);
    let inv_l = g.powi(l, -1);
    let y = coords[0];
    let zero = g.zero();
    let (n, dn) = lagrange(xi);
    let mut out = Vec::with_capacity(SHAPES);
    for i in 0..3 {
        let c = numbers.number(g, dn[i]);
        let dx = g.mul(c, inv_l);
        let value = numbers.number(g, n[i]);
        let ydx = g.mul(y, dx);
        out.push(vec![dx, zero]);
        out.push(vec![ydx, value]);
    }
    out
}

/// The generator's Beam2D3Q ([`super::Formulation`]).
pub struct Beam2d3q;

impl super::Formulation for Beam2d3q {
    fn shapes(&self) -> usize {
        SHAPES
    }

    fn points(&self, spec: &KernelSpec) -> Vec<Point> {
        points(spec)
    }

    fn thickness(&self, g: &mut Graph, spec: &KernelSpec, pt: &Point, layer_base: usize) -> (Vec<ExprId>, ExprId) {
        super::beam2d12::thickness(g, spec, pt, layer_base)
    }

    fn gradients(
        &self,
        g: &mut Graph,
        xi: [f64; 2],
        coords: &[ExprId],
        numbers: &mut StationNumbers,
    ) -> Vec<Vec<ExprId>> {
        gradients(g, xi[0], coords, numbers)
    }
}
