//! Constitutive laws as symbolic expressions: second Piola–Kirchhoff stress S from Green strain E.

use crate::expr::{ExprId, Graph};

/// Plane St. Venant–Kirchhoff: S = λ tr(E) I + 2μ E on the in-plane strain [E11, E22, E12].
///
/// Plane stress passes λ* = 2λμ/(λ + 2μ) as `lambda` — exact for SVK, which is linear in E.
pub fn svk_plane(g: &mut Graph, strain: [ExprId; 3], lambda: ExprId, mu: ExprId) -> [ExprId; 3] {
    let [e11, e22, e12] = strain;
    let trace = g.add(e11, e22);
    let lambda_trace = g.mul(lambda, trace);
    let two_mu = g.scale(2.0, mu);
    let s11 = {
        let t = g.mul(two_mu, e11);
        g.add(lambda_trace, t)
    };
    let s22 = {
        let t = g.mul(two_mu, e22);
        g.add(lambda_trace, t)
    };
    let s12 = g.mul(two_mu, e12);
    [s11, s22, s12]
}
