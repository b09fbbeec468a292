//! Beam2D12 — planar fully parameterized beam (Omar & Shabana 2001).
//!
//! ξ = x/l ∈ [0, 1], y from the element's reference line; e = [r^A, r_x^A, r_y^A, r^B, r_x^B, r_y^B] ∈ R¹²,
//! r(x, y) = Σ_k S_k(x, y) e_k with
//! S1 = 1 − 3ξ² + 2ξ³, S2 = l(ξ − 2ξ² + ξ³), S3 = y(1 − ξ), S4 = 3ξ² − 2ξ³, S5 = l(−ξ² + ξ³), S6 = yξ.

use crate::expr::{ExprId, Graph};

/// Number of shape functions (nodal vectors); each carries 2 coordinates.
pub const SHAPES: usize = 6;

/// Physical-coordinate gradients (∂S_k/∂x, ∂S_k/∂y) at ξ (a number), y (a symbol); `inv_l` = 1/l.
///
/// ∂/∂x = (1/l) ∂/∂ξ. The ξ-polynomials are evaluated here, so zero entries vanish from the DAG.
pub fn shape_gradients(g: &mut Graph, xi: f64, y: ExprId, inv_l: ExprId) -> [(ExprId, ExprId); SHAPES] {
    let zero = g.zero();
    let dx_over_l = |g: &mut Graph, c: f64| g.scale(c, inv_l);
    let s1x = dx_over_l(g, -6.0 * xi + 6.0 * xi * xi);
    let s2x = g.constant(1.0 - 4.0 * xi + 3.0 * xi * xi);
    let y_over_l = g.mul(y, inv_l);
    let s3x = g.neg(y_over_l);
    let s3y = g.constant(1.0 - xi);
    let s4x = dx_over_l(g, 6.0 * xi - 6.0 * xi * xi);
    let s5x = g.constant(-2.0 * xi + 3.0 * xi * xi);
    let s6y = g.constant(xi);
    [(s1x, zero), (s2x, zero), (s3x, s3y), (s4x, zero), (s5x, zero), (y_over_l, s6y)]
}
