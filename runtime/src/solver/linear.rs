//! Sparse linear solves with a fixed pattern: Cholesky first (symbolic factorisation computed once and reused,
//! and so are the storage of L and the scratch), sparse LU when Cholesky fails (indefinite tangent after
//! buckling), with an accuracy check of every solve.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::prelude::*;
use faer::sparse::SparseColMat;
use faer::sparse::linalg::cholesky::{LltRef, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky};
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::{Conj, Side};

/// Why a solve failed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum SolveFailure {
    /// Zero/non-finite pivot, non-finite result or a result that does not satisfy the system.
    Singular(String),
}

/// Reusable solver for a sequence of matrices with one sparsity pattern (Newton iterations).
#[derive(Default)]
pub(crate) struct TangentSolver {
    llt: Option<CholeskyWorkspace>,
    lu: Option<SymbolicLu<usize>>,
    /// Set when Cholesky failed on this pattern's current stretch; cleared by `reset_preference`.
    prefer_lu: bool,
    /// Number of Cholesky and LU factorisations done (diagnostics).
    pub(crate) factorisations: (usize, usize),
}

impl TangentSolver {
    /// Try Cholesky again on the next solve (call at the start of a load step).
    pub(crate) fn reset_preference(&mut self) {
        self.prefer_lu = false;
    }

    /// Solves K x = b. The result is accepted when finite and its normwise backward error
    /// ‖K x − b‖∞ / (‖K‖∞ ‖x‖∞ + ‖b‖∞) is ≤ 1e-10 (after up to two steps of iterative refinement).
    pub(crate) fn solve(&mut self, k: &SparseColMat<usize, f64>, b: &[f64]) -> Result<Vec<f64>, SolveFailure> {
        let n = b.len();
        if n == 0 {
            return Ok(Vec::new());
        }
        let norm_k = inf_norm(k);
        if !norm_k.is_finite() {
            return Err(SolveFailure::Singular("tangent has non-finite entries".into()));
        }
        if !self.prefer_lu {
            if let Some(llt) = self.factor_llt(k) {
                let x = llt.solve(b);
                if let Some(x) = refine_and_check(k, b, x, norm_k, |r| Some(llt.solve(r))) {
                    return Ok(x);
                }
            }
            self.prefer_lu = true;
        }
        let lu = self.factor_lu(k).ok_or_else(|| SolveFailure::Singular("LU factorisation failed".into()))?;
        let solve = |r: &[f64]| solve_with(&lu, r);
        refine_and_check(k, b, solve(b), norm_k, |r| Some(solve(r)))
            .ok_or_else(|| SolveFailure::Singular("the LU solution does not satisfy the system".into()))
    }

    /// The Cholesky factor of `k` in the reused workspace, or `None` if `k` is not (numerically) positive
    /// definite.
    fn factor_llt(&mut self, k: &SparseColMat<usize, f64>) -> Option<&mut CholeskyWorkspace> {
        if self.llt.is_none() {
            self.llt = Some(CholeskyWorkspace::new(k)?);
        }
        let llt = self.llt.as_mut()?;
        llt.factor(k)?;
        self.factorisations.0 += 1;
        Some(llt)
    }

    fn factor_lu(&mut self, k: &SparseColMat<usize, f64>) -> Option<Lu<usize, f64>> {
        if self.lu.is_none() {
            self.lu = Some(SymbolicLu::try_new(k.symbolic()).ok()?);
        }
        let lu = Lu::try_new_with_symbolic(self.lu.clone()?, k.as_ref()).ok()?;
        self.factorisations.1 += 1;
        Some(lu)
    }
}

/// Sparse Cholesky storage for one pattern, kept across Newton iterations: the symbolic analysis (AMD ordering,
/// elimination tree, supernodes), the values of L and the scratch of the numeric factorisation and the solves.
/// Allocating L anew each iteration (faer's `Llt`) cost 52–60 ms per factorisation of a 32 × 32 plate tangent
/// (3.4 M entries in L) against 42–44 ms for the numeric factorisation into reused storage.
struct CholeskyWorkspace {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    scratch: MemBuffer,
    par: Par,
}

impl CholeskyWorkspace {
    /// The symbolic analysis of `k`'s pattern (lower triangle) and storage for its factor.
    fn new(k: &SparseColMat<usize, f64>) -> Option<Self> {
        let symbolic =
            factorize_symbolic_cholesky(k.symbolic(), Side::Lower, SymmetricOrdering::Amd, Default::default()).ok()?;
        let par = faer::get_global_parallelism();
        let scratch = MemBuffer::try_new(StackReq::any_of(&[
            symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(1, par),
        ]))
        .ok()?;
        let values = vec![0.0; symbolic.len_val()];
        Some(CholeskyWorkspace { symbolic, values, scratch, par })
    }

    /// L Lᵀ = k (same pattern as at `new`); `None` on a non-positive pivot.
    fn factor(&mut self, k: &SparseColMat<usize, f64>) -> Option<()> {
        self.symbolic
            .factorize_numeric_llt::<f64>(
                &mut self.values,
                k.as_ref(),
                Side::Lower,
                LltRegularization::default(),
                self.par,
                MemStack::new(&mut self.scratch),
                Default::default(),
            )
            .ok()
            .map(|_| ())
    }

    /// x with L Lᵀ x = b.
    fn solve(&mut self, b: &[f64]) -> Vec<f64> {
        let mut x = b.to_vec();
        let n = x.len();
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut x, n, 1),
            self.par,
            MemStack::new(&mut self.scratch),
        );
        x
    }
}

fn solve_with(f: &impl Solve<f64>, b: &[f64]) -> Vec<f64> {
    let mut x = b.to_vec();
    let n = x.len();
    f.solve_in_place(MatMut::from_column_major_slice_mut(&mut x, n, 1));
    x
}

/// ‖A‖∞ (max row sum; the tangent is symmetric, so column sums are used).
fn inf_norm(a: &SparseColMat<usize, f64>) -> f64 {
    let cp = a.symbolic().col_ptr();
    let v = a.val();
    (0..a.ncols()).map(|j| v[cp[j]..cp[j + 1]].iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// r = b − A x.
pub(crate) fn residual(a: &SparseColMat<usize, f64>, x: &[f64], b: &[f64]) -> Vec<f64> {
    let mut r = b.to_vec();
    let cp = a.symbolic().col_ptr();
    let ri = a.symbolic().row_idx();
    let v = a.val();
    for j in 0..a.ncols() {
        let xj = x[j];
        if xj != 0.0 {
            for p in cp[j]..cp[j + 1] {
                r[ri[p]] -= v[p] * xj;
            }
        }
    }
    r
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// Accepts x if finite with small backward error, refining up to twice with `resolve` (solves A d = r).
fn refine_and_check(
    a: &SparseColMat<usize, f64>,
    b: &[f64],
    mut x: Vec<f64>,
    norm_a: f64,
    mut resolve: impl FnMut(&[f64]) -> Option<Vec<f64>>,
) -> Option<Vec<f64>> {
    let norm_b = max_abs(b);
    for attempt in 0..3 {
        if x.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let r = residual(a, &x, b);
        let eta = max_abs(&r) / (norm_a * max_abs(&x) + norm_b).max(f64::MIN_POSITIVE);
        if eta <= 1e-13 || (attempt == 2 && eta <= 1e-10) {
            return Some(x);
        }
        if attempt == 2 {
            return None;
        }
        let d = resolve(&r)?;
        x.iter_mut().zip(&d).for_each(|(xi, di)| *xi += di);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::Triplet;

    fn mat(n: usize, entries: &[(usize, usize, f64)]) -> SparseColMat<usize, f64> {
        let t: Vec<_> = entries.iter().map(|&(i, j, v)| Triplet::new(i, j, v)).collect();
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    #[test]
    fn spd_indefinite_and_singular() {
        let mut s = TangentSolver::default();
        let k = mat(2, &[(0, 0, 4.0), (1, 1, 3.0), (0, 1, 1.0), (1, 0, 1.0)]);
        let x = s.solve(&k, &[1.0, 2.0]).unwrap();
        assert!(max_abs(&residual(&k, &x, &[1.0, 2.0])) < 1e-14);
        assert_eq!(s.factorisations, (1, 0));
        let k = mat(2, &[(0, 0, 1.0), (1, 1, -3.0), (0, 1, 1.0), (1, 0, 1.0)]);
        s.reset_preference();
        let x = s.solve(&k, &[1.0, 2.0]).unwrap();
        assert!(max_abs(&residual(&k, &x, &[1.0, 2.0])) < 1e-14);
        assert!(s.factorisations.1 >= 1);
        let k = mat(2, &[(0, 0, 1.0), (1, 1, 1.0), (0, 1, -1.0), (1, 0, -1.0)]);
        s.reset_preference();
        assert!(s.solve(&k, &[1.0, 0.0]).is_err());
    }
}
