//! General (curved or otherwise non-prismatic) stress-free references: the per-point map from the element's
//! parametric gradients to the local orthonormal frame its law acts in, and the pull-back of a point's response
//! to the parametric gradients, so the station's thickness moments and contraction stay those of the
//! prismatic kernel.
//!
//! At a point with parametric shape gradients G (the prismatic table, affine in the thickness coordinates over a
//! station) and reference coordinates e0: J0 = ē0 G = R0 U (Gram–Schmidt; U upper triangular with a positive
//! diagonal, the Cholesky factor of the metric J0ᵀJ0 = UᵀU), and with A = U⁻¹
//!
//! F_loc = ē G A,   dV0 = (prismatic weight) · det U,
//!
//! exactly the runtime's generic general kernels (`runtime/src/kernel/generic/general.rs`). With P = F_loc wS and
//! Ã the point's tangent in the local frame, Q_(a,c) = Σ_α (G A)_aα P_cα = Σ_β G_aβ (P Aᵀ)_cβ and likewise
//! Ã' = (A ⊗ I) Ã (A ⊗ I)ᵀ: the moments are formed from the pulled-back P Aᵀ and Ã', and contract with the
//! prismatic G. J0 varies through the thickness (it is affine in t, U is not), so A and det U are formed at
//! every point; nothing element-sized is added.
//!
//! A degenerate reference (dependent gradients) takes the square root of a non-positive number or divides by
//! zero: the kernel output is non-finite and the runtime's assembly reports the element.

use crate::expr::{ExprId, Graph};

/// A = U⁻¹ (`a[β][α]`, zero below the diagonal) and det U of the Gram–Schmidt factor of `j0[c][β]`, from the
/// Cholesky factor of the metric M = J0ᵀJ0 (d = 2 or 3).
pub fn local_frame(g: &mut Graph, j0: &[Vec<ExprId>]) -> (Vec<Vec<ExprId>>, ExprId) {
    let d = j0.len();
    let column = |b: usize| -> Vec<ExprId> { (0..d).map(|c| j0[c][b]).collect() };
    let metric: Vec<Vec<ExprId>> = (0..d).map(|a| (0..d).map(|b| g.dot(&column(a), &column(b))).collect()).collect();
    let zero = g.zero();
    // Cholesky M = UᵀU, row by row: u_aa = √(M_aa − Σ_k<a u_ka²), u_ab = (M_ab − Σ_k<a u_ka u_kb) / u_aa.
    let mut u = vec![vec![zero; d]; d];
    let mut inv_diag = vec![zero; d];
    for a in 0..d {
        let above: Vec<ExprId> = (0..a).map(|k| u[k][a]).collect();
        let sq = g.dot(&above, &above);
        let pivot = g.sub(metric[a][a], sq);
        u[a][a] = g.sqrt(pivot);
        inv_diag[a] = g.powi(u[a][a], -1);
        for b in a + 1..d {
            let (ka, kb): (Vec<ExprId>, Vec<ExprId>) = (0..a).map(|k| (u[k][a], u[k][b])).unzip();
            let s = g.dot(&ka, &kb);
            let r = g.sub(metric[a][b], s);
            u[a][b] = g.mul(r, inv_diag[a]);
        }
    }
    // Back substitution U A = I, column by column: A_aa = 1/u_aa, A_ab = −(Σ_a<k≤b u_ak A_kb) / u_aa.
    let mut inv = vec![vec![zero; d]; d];
    for b in 0..d {
        inv[b][b] = inv_diag[b];
        for a in (0..b).rev() {
            let (ua, ak): (Vec<ExprId>, Vec<ExprId>) = (a + 1..=b).map(|k| (u[a][k], inv[k][b])).unzip();
            let s = g.dot(&ua, &ak);
            let r = g.mul(s, inv_diag[a]);
            inv[a][b] = g.neg(r);
        }
    }
    let diagonal: Vec<ExprId> = (0..d).map(|a| u[a][a]).collect();
    (inv, g.product(&diagonal))
}

/// `f[c][β] · a[β][α]`: the parametric gradient table (or deformation gradient) in the local frame.
pub fn to_local(g: &mut Graph, f: &[Vec<ExprId>], a: &[Vec<ExprId>]) -> Vec<Vec<ExprId>> {
    let d = a.len();
    f.iter()
        .map(|row| {
            (0..d)
                .map(|alpha| {
                    let col: Vec<ExprId> = (0..d).map(|beta| a[beta][alpha]).collect();
                    g.dot(row, &col)
                })
                .collect()
        })
        .collect()
}

/// The pull-back of a point's response to the parametric gradients: P' = P Aᵀ (`p[c][α]`), and
/// Ã'_(β,c),(γ,dd) = Σ_αδ A_βα A_γδ Ã_(α,c),(δ,dd) (slot (α, c) = α d + c; symmetric, empty when `a_tilde` is).
pub fn pull_back(
    g: &mut Graph,
    a: &[Vec<ExprId>],
    p: &[Vec<ExprId>],
    a_tilde: &[Vec<ExprId>],
) -> (Vec<Vec<ExprId>>, Vec<Vec<ExprId>>) {
    let d = a.len();
    let p_back: Vec<Vec<ExprId>> = p.iter().map(|row| (0..d).map(|beta| g.dot(row, &a[beta])).collect()).collect();
    if a_tilde.is_empty() {
        return (p_back, Vec::new());
    }
    let n = d * d;
    // Left factor: T_(β,c),j = Σ_α A_βα Ã_(α,c),j.
    let left: Vec<Vec<ExprId>> = (0..n)
        .map(|i| {
            let (beta, c) = (i / d, i % d);
            (0..n)
                .map(|j| {
                    let col: Vec<ExprId> = (0..d).map(|alpha| a_tilde[alpha * d + c][j]).collect();
                    g.dot(&a[beta], &col)
                })
                .collect()
        })
        .collect();
    let zero = g.zero();
    let mut out = vec![vec![zero; n]; n];
    for i in 0..n {
        for j in i..n {
            let (gamma, dd) = (j / d, j % d);
            let row: Vec<ExprId> = (0..d).map(|delta| left[i][delta * d + dd]).collect();
            let value = g.dot(&a[gamma], &row);
            out[i][j] = value;
            out[j][i] = value;
        }
    }
    (p_back, out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// J0 = R U with a known rotation and upper-triangular U: the map returns U⁻¹ and det U (1e-14), in 2D and
    /// 3D; F_loc of J0 itself is the rotation R.
    #[test]
    fn recovers_the_gram_schmidt_factor() {
        let (c, s) = (0.9f64.cos(), 0.9f64.sin());
        let cases: Vec<(Vec<Vec<f64>>, Vec<Vec<f64>>)> = vec![
            (vec![vec![c, -s], vec![s, c]], vec![vec![1.3, 0.2], vec![0.0, 0.8]]),
            (
                // Rotation about z by 0.9, then about x by 0.4.
                {
                    let (cx, sx) = (0.4f64.cos(), 0.4f64.sin());
                    let rz = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
                    let rx = [[1.0, 0.0, 0.0], [0.0, cx, -sx], [0.0, sx, cx]];
                    (0..3).map(|i| (0..3).map(|j| (0..3).map(|k| rx[i][k] * rz[k][j]).sum()).collect()).collect()
                },
                vec![vec![1.3, 0.2, -0.1], vec![0.0, 0.8, 0.3], vec![0.0, 0.0, 1.1]],
            ),
        ];
        for (r, u) in cases {
            let d = r.len();
            let j0: Vec<Vec<f64>> =
                (0..d).map(|i| (0..d).map(|j| (0..d).map(|k| r[i][k] * u[k][j]).sum()).collect()).collect();
            let mut g = Graph::new();
            let leaves: Vec<Vec<ExprId>> = (0..d).map(|i| (0..d).map(|j| g.input(i * d + j)).collect()).collect();
            let (a, det) = local_frame(&mut g, &leaves);
            let local = to_local(&mut g, &leaves, &a);
            let inputs: Vec<f64> = j0.iter().flatten().copied().collect();
            let det_u: f64 = (0..d).map(|i| u[i][i]).product();
            assert!((g.eval(&[det], &inputs, &[])[0] - det_u).abs() < 1e-14);
            for i in 0..d {
                for j in 0..d {
                    let ua: f64 = (0..d).map(|k| u[i][k] * g.eval(&[a[k][j]], &inputs, &[])[0]).sum();
                    assert!((ua - if i == j { 1.0 } else { 0.0 }).abs() < 1e-14, "U A at ({i}, {j})");
                    assert!((g.eval(&[local[i][j]], &inputs, &[])[0] - r[i][j]).abs() < 1e-14, "R at ({i}, {j})");
                }
            }
        }
    }

    /// Pulling back with A = identity changes nothing (the graph returns the same nodes).
    #[test]
    fn identity_pull_back_is_exact() {
        let mut g = Graph::new();
        let (zero, one) = (g.zero(), g.one());
        let a = vec![vec![one, zero], vec![zero, one]];
        let p: Vec<Vec<ExprId>> = (0..2).map(|c| (0..2).map(|k| g.input(2 * c + k)).collect()).collect();
        let at: Vec<Vec<ExprId>> = (0..4)
            .map(|i| (0..4).map(|j| if i <= j { g.input(4 + 4 * i + j) } else { g.input(4 + 4 * j + i) }).collect())
            .collect();
        let (pb, ab) = pull_back(&mut g, &a, &p, &at);
        assert_eq!(pb, p);
        assert_eq!(ab, at);
    }
}
