//! Beam3D3Q — spatial three-node ANCF beam with quadratic interpolation (Nachbagauer, Gruber & Gerstmayr 2013,
//! "Structural and continuum mechanics approaches for a 3D shear deformable ANCF beam finite element",
//! J Comput Nonlinear Dyn 8; Chrono's ChElementBeamANCF_3333).
//!
//! ξ = x/l ∈ [0, 1], y and z from the element's reference line; nodes A (ξ = 0), M (ξ = ½), B (ξ = 1), each
//! (r, r_y, r_z), e = [r^A, r_y^A, r_z^A, r^M, r_y^M, r_z^M, r^B, r_y^B, r_z^B] ∈ R²⁷,
//! r(x, y, z) = Σ_i N_i(ξ) (r_i + y r_y,i + z r_z,i) with the quadratic Lagrange polynomials of Beam2D3Q.
//! Parameters and cross-section coordinates as BE24 (its `thickness`): `[l, width, (y_bot, y_top, material…)
//! per layer]`.
//!
//! Quadrature ([`super::points`]) — the quadratic element's locking remedy, as for Beam2D3Q: 2 Gauss points
//! along ξ (one order below the quadratic field's 3) × BE24's 2 × 2 over each layer's section (y, z).
//! `PoissonSplit`: the ν = 0 part D0 on those points and the Poisson coupling Dv at one point per layer and
//! station, at the layer's centre (y_mid, z = 0), as BE24 samples it (a multi-layer body passes its neutral-axis
//! region as one more layer, `runtime::element::Beam3dOptions`).

use super::{Formulation, Gradients, Order, Point, StationNumbers};
use crate::expr::{ExprId, Graph};
use crate::spec::KernelSpec;

/// The generator's Beam3D3Q: Beam2D3Q's quadratic field with BE24's cross-section.
pub struct Beam3d3q;

impl Formulation for Beam3d3q {
    /// Nine shape functions; each carries 3 coordinates.
    fn shapes(&self) -> usize {
        9
    }

    /// y and z.
    fn thickness_coords(&self) -> usize {
        2
    }

    /// 2 × 2 × 2 per layer: 2 Gauss points along ξ, the locking remedy (see the module documentation).
    fn full_rule(&self) -> Order {
        Order { stations: 2, cross: 2 }
    }

    /// 1 × 1 × 1 per layer.
    fn reduced_rule(&self) -> Order {
        Order { stations: 1, cross: 1 }
    }

    /// BE24's cross-section coordinates and weight.
    fn thickness(&self, g: &mut Graph, spec: &KernelSpec, pt: &Point, layer_base: usize) -> (Vec<ExprId>, ExprId) {
        super::beam3d24::Beam3d24.thickness(g, spec, pt, layer_base)
    }

    /// Beam2D3Q's gradients with the two cross-section coordinates `coords = [y, z]`: S_3i = N_i,
    /// S_3i+1 = y N_i, S_3i+2 = z N_i.
    fn gradients(&self, g: &mut Graph, xi: [f64; 2], coords: &[ExprId], numbers: &mut StationNumbers) -> Gradients {
        super::beam2d3q::Beam2d3q.gradients(g, xi, coords, numbers)
    }
}
