//! Continuum lowering: from the deformation gradient F at a point to the element's force and tangent.
//!
//! E = ½(FᵀF − I) (Voigt, shear entries 2E_αβ), S and its tangent C = ∂S/∂E imported from the law's own DAG
//! ([`crate::material`]), the first Piola–Kirchhoff stress P = F S, and the contraction with the gradients
//! ∂F/∂e: Q_(a,c) = Σ_α ∇S_a,α P_cα and K = ∂Q/∂e through the tangent Ã = ∂P/∂F.

use crate::element::LawPart;
use crate::expr::{ExprId, Graph};
use crate::material::{Law, law, voigt_pairs};
use crate::spec::{HEAD_PARAMS, KernelSpec};
use std::ops::Range;

/// Force and upper-triangle Jacobian contributions of one quadrature point or one station.
pub(super) struct PointKernel {
    /// Q_g, length n.
    pub(super) force: Vec<ExprId>,
    /// (i, j, K_g[i][j]) for j ≥ i.
    pub(super) upper: Vec<(usize, usize, ExprId)>,
}

/// The material response of one point, weighted by its dV0: P = F (wS) as `p[c][α]`, and (for the
/// Jacobian) the tangent Ã_(α,c),(δ,dd) = Σ_vu M_v,αc (wC)_vu M_u,δdd + δ_c,dd wS_αδ, slot (α, c) = α d + c.
pub(super) struct Response {
    /// `p[c][α]` = (F wS)_cα.
    pub(super) p: Vec<Vec<ExprId>>,
    /// Ã, slot (α, c) = α d + c (empty for the force alone).
    pub(super) a_tilde: Vec<Vec<ExprId>>,
}

/// E = ½(FᵀF − I), S = S(E) with tangent C = ∂S/∂E from the law's DAG, weighted by `weight`; M_v,αc =
/// ∂ε_v/∂F_cα (Voigt strain).
pub(super) fn response(
    g: &mut Graph,
    d: usize,
    law: &Law,
    f: &[Vec<ExprId>],
    weight: ExprId,
    jacobian: bool,
) -> Response {
    // Voigt Green strain: normal entries E_αα = ½(F_:α·F_:α − 1), shear entries 2E_αβ = F_:α·F_:β.
    let pairs = voigt_pairs(d);
    let column = |f: &[Vec<ExprId>], a: usize| -> Vec<ExprId> { (0..d).map(|c| f[c][a]).collect() };
    let strain: Vec<ExprId> = pairs
        .iter()
        .map(|&(a, b)| {
            let (fa, fb) = (column(f, a), column(f, b));
            let dot = g.dot(&fa, &fb);
            if a == b {
                let m = g.constant(-1.0);
                let s = g.add(dot, m);
                g.scale(0.5, s)
            } else {
                dot
            }
        })
        .collect();
    let stress = g.import(&law.graph, &law.stress, &strain);
    let ws_voigt: Vec<ExprId> = stress.iter().map(|&s| g.mul(weight, s)).collect();
    let mut ws = vec![vec![g.zero(); d]; d];
    for (v, &(a, b)) in pairs.iter().enumerate() {
        ws[a][b] = ws_voigt[v];
        ws[b][a] = ws_voigt[v];
    }
    // P = F (wS).
    let p: Vec<Vec<ExprId>> = (0..d).map(|c| (0..d).map(|alpha| g.dot(&f[c], &column(&ws, alpha))).collect()).collect();
    if !jacobian {
        return Response { p, a_tilde: Vec::new() };
    }
    // Tangent imported at this strain (constant for SVK), weighted.
    let flat: Vec<ExprId> = law.tangent.iter().flatten().copied().collect();
    let c_flat = g.import(&law.graph, &flat, &strain);
    let nv = pairs.len();
    let wc: Vec<Vec<ExprId>> = (0..nv).map(|u| (0..nv).map(|v| g.mul(weight, c_flat[u * nv + v])).collect()).collect();
    // M_v,(α,c) = ∂ε_v/∂F_cα: normal (γ,γ): δ_αγ 2·½ F_cγ = δ_αγ F_cγ; shear (γ,η): δ_αγ F_cη + δ_αη F_cγ.
    let zero = g.zero();
    let m = |v: usize, alpha: usize, c: usize| -> ExprId {
        let (gm, eta) = pairs[v];
        if gm == eta {
            if alpha == gm { f[c][gm] } else { zero }
        } else if alpha == gm {
            f[c][eta]
        } else if alpha == eta {
            f[c][gm]
        } else {
            zero
        }
    };
    // N_u,(δ,d) = Σ_v wC_uv M_v,(δ,d); Ã_(α,c),(δ,dd) = Σ_u M_u,(α,c) N_u,(δ,dd) + δ_c,dd wS_αδ.
    let slots: Vec<(usize, usize)> = (0..d).flat_map(|alpha| (0..d).map(move |c| (alpha, c))).collect();
    let n_mat: Vec<Vec<ExprId>> = slots
        .iter()
        .map(|&(delta, dd)| {
            let mv: Vec<ExprId> = (0..nv).map(|v| m(v, delta, dd)).collect();
            (0..nv).map(|u| g.dot(&wc[u], &mv)).collect()
        })
        .collect();
    let mut a_tilde = vec![vec![zero; slots.len()]; slots.len()];
    for (i, &(alpha, c)) in slots.iter().enumerate() {
        let mv: Vec<ExprId> = (0..nv).map(|u| m(u, alpha, c)).collect();
        for (j, &(delta, dd)) in slots.iter().enumerate().skip(i) {
            let mut value = g.dot(&mv, &n_mat[j]);
            if c == dd {
                value = g.add(value, ws[alpha][delta]);
            }
            a_tilde[i][j] = value;
            a_tilde[j][i] = value;
        }
    }
    Response { p, a_tilde }
}

/// The element-sized contraction with gradients `grads[a][j]` (j over `grads[a].len()` gradient slots):
/// Q_(a,c) = Σ_j grads_a,j P_c,j and, given `a_hat` (slot (j, c) = j d + c, symmetric),
/// K_(a,c),(b,dd) = Σ_δ V_a,(c;δ,dd) grads_b,δ with V_a,(c;δ,dd) = Σ_j grads_a,j Â_(j,c),(δ,dd).
/// Zero gradients vanish from the DAG. Only the rows of the shapes `rows` are formed (`force` holds the
/// entries of those rows, in order).
pub(super) fn contract(
    g: &mut Graph,
    d: usize,
    grads: &[Vec<ExprId>],
    p: &[Vec<ExprId>],
    a_hat: Option<&Vec<Vec<ExprId>>>,
    rows: Range<usize>,
) -> PointKernel {
    let shapes = grads.len();
    let slots = grads[0].len();
    let force: Vec<ExprId> = (rows.start * d..rows.end * d)
        .map(|i| {
            let (a, c) = (i / d, i % d);
            g.dot(&grads[a], &p[c])
        })
        .collect();
    let Some(a_hat) = a_hat else {
        return PointKernel { force, upper: Vec::new() };
    };
    let slot = |j: usize, c: usize| j * d + c;
    let mut upper = Vec::new();
    for a in rows {
        let v: Vec<Vec<Vec<ExprId>>> = (0..d)
            .map(|c| {
                (0..slots)
                    .map(|delta| {
                        (0..d)
                            .map(|dd| {
                                let col: Vec<ExprId> = (0..slots).map(|j| a_hat[slot(j, c)][slot(delta, dd)]).collect();
                                g.dot(&grads[a], &col)
                            })
                            .collect()
                    })
                    .collect()
            })
            .collect();
        for c in 0..d {
            let i = a * d + c;
            for j in i..shapes * d {
                let (b, dd) = (j / d, j % d);
                let col: Vec<ExprId> = (0..slots).map(|delta| v[c][delta][dd]).collect();
                let value = g.dot(&col, &grads[b]);
                upper.push((i, j, value));
            }
        }
    }
    PointKernel { force, upper }
}

/// F[c][β] = Σ_k e[k d + c] grads[k][β].
pub(super) fn deformation_gradient(
    g: &mut Graph,
    d: usize,
    grads: &[Vec<ExprId>],
    coords: &[ExprId],
) -> Vec<Vec<ExprId>> {
    (0..d)
        .map(|c| {
            (0..d)
                .map(|beta| {
                    let terms: Vec<ExprId> =
                        (0..grads.len()).map(|k| g.mul(grads[k][beta], coords[k * d + c])).collect();
                    g.sum(&terms)
                })
                .collect()
        })
        .collect()
}

/// Index of K[i][j] (j ≥ i) in the packed upper triangle, row-major: Σ_{r<i} (n − r) + (j − i).
pub(super) fn packed_upper(n: usize, i: usize, j: usize) -> usize {
    i * n - i * i.saturating_sub(1) / 2 + (j - i)
}

/// `laws[layer][part]` of a spec: the whole law, and the two halves of the Poisson split (index = [`LawPart`]).
pub(super) fn layer_laws(spec: &KernelSpec) -> Vec<[Law; 3]> {
    (0..spec.layers)
        .map(|layer| {
            let base = HEAD_PARAMS + layer * spec.layer_params() + 2;
            [LawPart::Whole, LawPart::NuZero, LawPart::Poisson]
                .map(|part| law(spec.material, spec.dim(), base, part, spec.split_layout()))
        })
        .collect()
}
