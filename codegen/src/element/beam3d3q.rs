//! Beam3D3Q — spatial three-node ANCF beam with quadratic interpolation (Nachbagauer, Gruber & Gerstmayr 2013,
//! "Structural and continuum mechanics approaches for a 3D shear deformable ANCF beam finite element",
//! J Comput Nonlinear Dyn 8; Chrono's ChElementBeamANCF_3333).
//!
//! ξ = x/l ∈ [0, 1], y and z from the element's reference line; nodes A (ξ = 0), M (ξ = ½), B (ξ = 1), each
//! (r, r_y, r_z), e = [r^A, r_y^A, r_z^A, r^M, r_y^M, r_z^M, r^B, r_y^B, r_z^B] ∈ R²⁷,
//! r(x, y, z) = Σ_i N_i(ξ) (r_i + y r_y,i + z r_z,i) with the quadratic Lagrange polynomials of
//! [`super::beam2d3q::lagrange`]. Parameters and cross-section coordinates as BE24
//! ([`super::beam3d24::thickness`]): `[l, width, (y_bot, y_top, material…) per layer]`.
//!
//! Quadrature — the quadratic element's locking remedy, as for Beam2D3Q: 2 Gauss points along ξ (one order
//! below the quadratic field's 3) × BE24's 2 × 2 over each layer's section (y, z). `PoissonSplit`: the ν = 0
//! part D0 on those points and the Poisson coupling Dv at one point per layer and station, at the layer's
//! centre (y_mid, z = 0), as BE24 samples it (a multi-layer body passes its neutral-axis region as one more
//! layer, `runtime::element::Beam3dOptions`).

use super::{LawPart, Point, StationNumbers};
use crate::expr::{ExprId, Graph};
use crate::quadrature::{gauss_legendre, gauss_legendre_unit};
use crate::spec::{Integration, KernelSpec};

/// Number of shape functions (nodal vectors); each carries 3 coordinates.
pub const SHAPES: usize = 9;

/// Gauss points along ξ of the element's rule (the remedy: see the module documentation).
pub const ALONG: usize = 2;

/// Quadrature: ξ-major, then layer, then y, then z (then the layer's reduced Poisson point), as BE24.
pub fn points(spec: &KernelSpec) -> Vec<Point> {
    let (part, poisson) = match spec.integration {
        Integration::Full => (LawPart::Whole, false),
        Integration::PoissonSplit => (LawPart::NuZero, true),
        Integration::Reduced | Integration::Sri | Integration::Fbar => {
            return super::scheme_points(spec, &rule(ALONG, 2), &rule(ALONG - 1, 1), [0.5, 0.0]);
        }
    };
    let mut out = Vec::new();
    for &(xi, station_weight) in &gauss_legendre_unit(ALONG) {
        for layer in 0..spec.layers {
            for &(t, w_t) in &gauss_legendre(2) {
                for &(s, w_s) in &gauss_legendre(2) {
                    let thickness_weight = w_t * w_s;
                    out.push(Point { xi: [xi, 0.0], t, s, station_weight, thickness_weight, layer, part });
                }
            }
            if poisson {
                let (t, s, thickness_weight, part) = (0.0, 0.0, 4.0, LawPart::Poisson);
                out.push(Point { xi: [xi, 0.0], t, s, station_weight, thickness_weight, layer, part });
            }
        }
    }
    out
}

/// The tensor rule of `along` stations × `cross` × `cross` points per layer (y, then z).
fn rule(along: usize, cross: usize) -> super::Rule {
    let line = gauss_legendre(cross);
    super::Rule {
        stations: gauss_legendre_unit(along).into_iter().map(|(xi, w)| ([xi, 0.0], w)).collect(),
        cross: line.iter().flat_map(|&(t, wt)| line.iter().map(move |&(s, ws)| (t, s, wt * ws))).collect(),
    }
}

/// Gradients `[k][α]` = (∂S_k/∂x, ∂S_k/∂y, ∂S_k/∂z) at ξ (a number) for the cross-section coordinates
/// `coords = [y, z]`: S_3i = N_i, S_3i+1 = y N_i, S_3i+2 = z N_i, ∂/∂x = (1/l) ∂/∂ξ (affine in y, z).
pub fn gradients(g: &mut Graph, xi: f64, coords: &[ExprId], numbers: &mut StationNumbers) -> Vec<Vec<ExprId>> {
    let (y, z) = (coords[0], coords[1]);
    let l = g.param(0);
    let inv_l = g.powi(l, -1);
    let zero = g.zero();
    let (n, dn) = super::beam2d3q::lagrange(xi);
    let mut out = Vec::with_capacity(SHAPES);
    for i in 0..3 {
        let c = numbers.number(g, dn[i]);
        let dx = g.mul(c, inv_l);
        let value = numbers.number(g, n[i]);
        let ydx = g.mul(y, dx);
        let zdx = g.mul(z, dx);
        out.push(vec![dx, zero, zero]);
        out.push(vec![ydx, value, zero]);
        out.push(vec![zdx, zero, value]);
    }
    out
}

/// The generator's Beam3D3Q ([`super::Formulation`]); its cross-section is BE24's.
pub struct Beam3d3q;

impl super::Formulation for Beam3d3q {
    fn shapes(&self) -> usize {
        SHAPES
    }

    fn thickness_coords(&self) -> usize {
        2
    }

    fn points(&self, spec: &KernelSpec) -> Vec<Point> {
        points(spec)
    }

    fn thickness(&self, g: &mut Graph, _spec: &KernelSpec, pt: &Point, layer_base: usize) -> (Vec<ExprId>, ExprId) {
        super::beam3d24::thickness(g, pt, layer_base)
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
