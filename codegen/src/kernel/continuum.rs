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

/// The laws of a spec's layers: for each layer, one [`Law`] per [`LawPart`] its points integrate.
pub(super) struct LayerLaws {
    by_layer: Vec<Vec<Option<Law>>>,
}

impl LayerLaws {
    /// The law of `part` in `layer`; panics if the spec's points never integrate that part.
    pub(super) fn get(&self, layer: usize, part: LawPart) -> &Law {
        self.by_layer[layer][part as usize].as_ref().expect("the spec's points integrate this law part")
    }
}

/// The laws of `spec`: the parts its points use (the whole law; the halves of the Poisson split or of a
/// hyperelastic law), each built once per layer.
pub(super) fn layer_laws(spec: &KernelSpec) -> LayerLaws {
    let pts = crate::element::points(spec);
    let by_layer = (0..spec.layers)
        .map(|layer| {
            let base = HEAD_PARAMS + layer * spec.layer_params() + 2;
            LawPart::ALL
                .iter()
                .map(|&part| {
                    pts.iter()
                        .any(|p| p.part == part)
                        .then(|| law(spec.material, spec.dim(), base, part, spec.split_layout()))
                })
                .collect()
        })
        .collect();
    LayerLaws { by_layer }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::SplitLayout;
    use crate::spec::Material;

    /// Deterministic numbers in [−1, 1).
    fn numbers(seed: u64, n: usize) -> Vec<f64> {
        let mut x = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
        (0..n)
            .map(|_| {
                x ^= x >> 12;
                x ^= x << 25;
                x ^= x >> 27;
                (x.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    /// F as `Input(c d + β)`.
    fn gradient_inputs(g: &mut Graph, d: usize) -> Vec<Vec<ExprId>> {
        (0..d).map(|c| (0..d).map(|beta| g.input(c * d + beta)).collect()).collect()
    }

    fn close(a: f64, b: f64, scale: f64) -> bool {
        (a - b).abs() <= 1e-12 * scale.max(1.0)
    }

    /// A homogeneous deformation: P = w F S with E = ½(FᵀF − I), S = λ tr(E) I + 2μ E (SVK), by hand.
    #[test]
    fn homogeneous_deformation_gives_the_svk_stress() {
        for d in [2, 3] {
            let mut g = Graph::new();
            let f = gradient_inputs(&mut g, d);
            let law = law(Material::SvkIsotropic, d, 0, LawPart::Whole, SplitLayout::Diagonal);
            let weight = g.param(2);
            let r = response(&mut g, d, &law, &f, weight, false);
            assert!(r.a_tilde.is_empty(), "the force alone forms no tangent");
            let fv: Vec<f64> = numbers(d as u64, d * d)
                .iter()
                .enumerate()
                .map(|(i, x)| 0.2 * x + f64::from(i % (d + 1) == 0))
                .collect();
            let (lambda, mu, w) = (1.7, 0.9, 0.3);
            let fm = |c: usize, b: usize| fv[c * d + b];
            let e = |a: usize, b: usize| 0.5 * ((0..d).map(|c| fm(c, a) * fm(c, b)).sum::<f64>() - f64::from(a == b));
            let trace: f64 = (0..d).map(|a| e(a, a)).sum();
            let s = |a: usize, b: usize| lambda * trace * f64::from(a == b) + 2.0 * mu * e(a, b);
            let roots: Vec<ExprId> = r.p.iter().flatten().copied().collect();
            let got = g.eval(&roots, &fv, &[lambda, mu, w]);
            for c in 0..d {
                for alpha in 0..d {
                    let want = w * (0..d).map(|b| fm(c, b) * s(b, alpha)).sum::<f64>();
                    assert!(
                        close(got[c * d + alpha], want, want.abs()),
                        "d {d}: P[{c}][{alpha}] {} vs {want}",
                        got[c * d + alpha]
                    );
                }
            }
        }
    }

    /// The tangent Ã_(α,c),(δ,dd) is ∂P_cα/∂F_ddδ (differentiated on the DAG), for both laws.
    #[test]
    fn tangent_is_the_derivative_of_the_stress() {
        for (d, material) in [(2, Material::SvkIsotropic), (3, Material::SvkIsotropic), (3, Material::SvkAnisotropic)] {
            let mut g = Graph::new();
            let f = gradient_inputs(&mut g, d);
            let law = law(material, d, 1, LawPart::Whole, SplitLayout::Diagonal);
            let weight = g.param(0);
            let r = response(&mut g, d, &law, &f, weight, true);
            let p: Vec<ExprId> =
                (0..d).flat_map(|alpha| (0..d).map(move |c| (alpha, c))).map(|(alpha, c)| r.p[c][alpha]).collect();
            let fv: Vec<f64> = numbers(7 + d as u64, d * d)
                .iter()
                .enumerate()
                .map(|(i, x)| 0.3 * x + f64::from(i % (d + 1) == 0))
                .collect();
            let params: Vec<f64> = std::iter::once(0.7).chain(numbers(3, 21).iter().map(|x| 2.0 + x)).collect();
            for (j, &(delta, dd)) in
                (0..d).flat_map(|delta| (0..d).map(move |dd| (delta, dd))).collect::<Vec<_>>().iter().enumerate()
            {
                let dp = crate::diff::derivative(&mut g, &p, dd * d + delta);
                let want = g.eval(&dp, &fv, &params);
                let column: Vec<ExprId> = (0..d * d).map(|i| r.a_tilde[i][j]).collect();
                let got = g.eval(&column, &fv, &params);
                for i in 0..d * d {
                    assert!(
                        close(got[i], want[i], want[i].abs()),
                        "d {d} {material:?}: Ã[{i}][{j}] {} vs {}",
                        got[i],
                        want[i]
                    );
                }
            }
        }
    }

    /// Q from the contraction, and K = ∂Q/∂e differentiated on the DAG equals the contracted tangent; a
    /// range of rows gives exactly those rows.
    #[test]
    fn contraction_gives_the_force_and_its_jacobian() {
        let (d, shapes) = (2, 4);
        let n = shapes * d;
        let mut g = Graph::new();
        let mut values = numbers(11, shapes * d).into_iter();
        // Gradients with a zero entry, as on a real element.
        let grads: Vec<Vec<ExprId>> = (0..shapes)
            .map(|a| {
                (0..d)
                    .map(|alpha| if (a, alpha) == (1, 1) { g.zero() } else { g.constant(values.next().unwrap()) })
                    .collect()
            })
            .collect();
        let coords: Vec<ExprId> = (0..n).map(|i| g.input(i)).collect();
        let f = deformation_gradient(&mut g, d, &grads, &coords);
        let law = law(Material::SvkAnisotropic, d, 0, LawPart::Whole, SplitLayout::Diagonal);
        let one = g.one();
        let r = response(&mut g, d, &law, &f, one, true);
        let all = contract(&mut g, d, &grads, &r.p, Some(&r.a_tilde), 0..shapes);
        let some = contract(&mut g, d, &grads, &r.p, Some(&r.a_tilde), 1..3);
        let e: Vec<f64> = numbers(5, n).iter().map(|x| 1.0 + 0.3 * x).collect();
        let params: Vec<f64> = numbers(6, 6).iter().map(|x| 2.0 + x).collect();
        let k = crate::diff::jacobian(&mut g, &all.force, n);
        assert_eq!(all.force.len(), n);
        assert_eq!(all.upper.len(), n * (n + 1) / 2);
        for &(i, j, v) in &all.upper {
            let (got, want) = (g.eval(&[v], &e, &params)[0], g.eval(&[k[i][j]], &e, &params)[0]);
            assert!(close(got, want, want.abs()), "K[{i}][{j}] {got} vs ∂Q/∂e {want}");
            let sym = g.eval(&[k[j][i]], &e, &params)[0];
            assert!(close(sym, want, want.abs()), "∂Q/∂e not symmetric at ({i}, {j})");
        }
        assert_eq!(some.force, all.force[d..3 * d]);
        let rows: Vec<_> = all.upper.iter().filter(|&&(i, _, _)| (d..3 * d).contains(&i)).copied().collect();
        assert_eq!(some.upper, rows);
    }

    #[test]
    fn packed_upper_numbers_the_upper_triangle_row_major() {
        for n in [1, 2, 5, 12] {
            let mut next = 0;
            for i in 0..n {
                for j in i..n {
                    assert_eq!(packed_upper(n, i, j), next, "n {n}: ({i}, {j})");
                    next += 1;
                }
            }
            assert_eq!(next, n * (n + 1) / 2);
        }
    }
}
