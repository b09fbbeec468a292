//! Sparse Cholesky storage reused for one pattern: the symbolic analysis (AMD ordering, elimination tree,
//! supernodes), the values of L and the scratch, and the copy of the pattern they belong to.
//!
//! Two users: the Newton iterations' `TangentSolver` (linear.rs: one analysis for every iteration of a solve),
//! and the post-solve diagnostics' [`SymbolicCache`] (the zero-energy count and the condition estimate factorise
//! K_r's pattern at two states; the analysis of a 13 k-dof plate tangent costs about what its numeric
//! factorisation costs). With the same analysis the numeric factorisation is the one `sp_cholesky` computes, bit
//! for bit.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{LltRef, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky};
use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, Mat, MatMut, Par, Side};

/// A copy of the pattern an analysis was made for, and where its row indices were last seen.
pub(super) struct SeenPattern {
    nrows: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// Address of the row-index storage of the last matrix checked (equal address and length: same pattern).
    row_idx_at: usize,
}

impl SeenPattern {
    /// Whether `pattern` is the one in `seen`; if not, `seen` becomes a copy of it. The column pointers are
    /// compared on every call (n + 1 entries), the row indices only when they are not the storage seen last (the
    /// assembly hands the same pattern storage every iteration, so a plate's 1.3 M indices are not re-read).
    pub(super) fn check(seen: &mut Option<SeenPattern>, pattern: SymbolicSparseColMatRef<'_, usize>) -> bool {
        let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
        let same = seen.as_ref().is_some_and(|p| {
            p.col_ptr.as_slice() == cp
                && p.nrows == pattern.nrows()
                && ((p.row_idx_at == ri.as_ptr() as usize && p.row_idx.len() == ri.len()) || p.row_idx.as_slice() == ri)
        });
        match seen.as_mut() {
            Some(p) if same => p.row_idx_at = ri.as_ptr() as usize,
            _ => {
                *seen = Some(SeenPattern {
                    nrows: pattern.nrows(),
                    col_ptr: cp.to_vec(),
                    row_idx: ri.to_vec(),
                    row_idx_at: ri.as_ptr() as usize,
                })
            }
        }
        same
    }

    /// Whether `pattern` has the column pointers and row-index storage seen last (no index is re-read).
    pub(super) fn is_storage_of(&self, pattern: SymbolicSparseColMatRef<'_, usize>) -> bool {
        self.row_idx_at == pattern.row_idx().as_ptr() as usize && self.col_ptr.as_slice() == pattern.col_ptr()
    }
}

/// Sparse Cholesky storage for one pattern: the symbolic analysis, the values of L and the scratch of the
/// numeric factorisation and the solves. Allocating L anew each iteration (faer's `Llt`) cost 52–60 ms per
/// factorisation of a 32 × 32 plate tangent (3.4 M entries in L) against 42–44 ms for the numeric factorisation
/// into reused storage.
pub(super) struct CholeskyWorkspace {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    scratch: MemBuffer,
    /// Right-hand sides the scratch holds room for.
    scratch_columns: usize,
    par: Par,
}

impl CholeskyWorkspace {
    /// The symbolic analysis of `k`'s pattern (lower triangle) and storage for its factor.
    pub(super) fn new(k: SparseColMatRef<'_, usize, f64>) -> Option<Self> {
        let symbolic =
            factorize_symbolic_cholesky(k.symbolic(), Side::Lower, SymmetricOrdering::Amd, Default::default()).ok()?;
        let par = faer::get_global_parallelism();
        let scratch = MemBuffer::try_new(Self::scratch_for(&symbolic, 1, par)).ok()?;
        let values = vec![0.0; symbolic.len_val()];
        Some(CholeskyWorkspace { symbolic, values, scratch, scratch_columns: 1, par })
    }

    fn scratch_for(symbolic: &SymbolicCholesky<usize>, columns: usize, par: Par) -> StackReq {
        StackReq::any_of(&[
            symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(columns, par),
        ])
    }

    /// L Lᵀ = k (same pattern as at `new`); `None` on a non-positive pivot.
    pub(super) fn factor(&mut self, k: SparseColMatRef<'_, usize, f64>) -> Option<()> {
        self.symbolic
            .factorize_numeric_llt::<f64>(
                &mut self.values,
                k,
                Side::Lower,
                LltRegularization::default(),
                self.par,
                MemStack::new(&mut self.scratch),
                Default::default(),
            )
            .ok()
            .map(|_| ())
    }

    /// X with L Lᵀ X = B, in place, for every column of `x` (the scratch grows to the widest block asked for).
    pub(super) fn solve_in_place(&mut self, x: MatMut<'_, f64>) {
        if x.ncols() > self.scratch_columns {
            self.scratch = MemBuffer::new(Self::scratch_for(&self.symbolic, x.ncols(), self.par));
            self.scratch_columns = x.ncols();
        }
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            x,
            self.par,
            MemStack::new(&mut self.scratch),
        );
    }

    /// x with L Lᵀ x = b.
    pub(super) fn solve(&mut self, b: &[f64]) -> Vec<f64> {
        let mut x = b.to_vec();
        let n = x.len();
        self.solve_in_place(MatMut::from_column_major_slice_mut(&mut x, n, 1));
        x
    }
}

/// A [`CholeskyWorkspace`] kept for the pattern factorised last, for a sequence of factorisations of matrices that
/// mostly share one pattern (another pattern is analysed anew).
#[derive(Default)]
pub(crate) struct SymbolicCache {
    pattern: Option<SeenPattern>,
    workspace: Option<CholeskyWorkspace>,
}

impl SymbolicCache {
    /// L Lᵀ = a (its lower triangle), into the workspace of a's pattern; `false` when a is not positive definite
    /// or its pattern cannot be analysed (as `sp_cholesky` refuses it). The factor replaces the previous one.
    pub(crate) fn cholesky(&mut self, a: &SparseColMat<usize, f64>) -> bool {
        if !SeenPattern::check(&mut self.pattern, a.symbolic()) || self.workspace.is_none() {
            self.workspace = CholeskyWorkspace::new(a.as_ref());
        }
        self.workspace.as_mut().is_some_and(|w| w.factor(a.as_ref()).is_some())
    }

    /// X with L Lᵀ X = B for the factor of the last successful [`cholesky`](Self::cholesky).
    ///
    /// Panics if there is none (callers solve only after a factorisation succeeded).
    pub(crate) fn solve(&mut self, b: &Mat<f64>) -> Mat<f64> {
        let mut x = b.to_owned();
        self.workspace.as_mut().expect("solve after a successful cholesky").solve_in_place(x.as_mut());
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::linalg::solvers::Solve;
    use faer::sparse::Triplet;

    /// A tridiagonal SPD matrix with diagonal `d` (n × n).
    fn tridiagonal(n: usize, d: f64) -> SparseColMat<usize, f64> {
        let mut t = Vec::new();
        for i in 0..n {
            t.push(Triplet::new(i, i, d));
            if i + 1 < n {
                t.extend([Triplet::new(i, i + 1, -1.0), Triplet::new(i + 1, i, -1.0)]);
            }
        }
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    /// Two matrices of one pattern share the analysis and solve as faer's own `sp_cholesky` does, bit for bit
    /// (one and three right-hand sides: the scratch grows); another pattern is analysed anew; an indefinite
    /// matrix is refused.
    #[test]
    fn one_analysis_serves_one_pattern_and_matches_sp_cholesky() {
        let mut cache = SymbolicCache::default();
        for (n, d) in [(30, 2.5), (30, 4.0), (20, 3.0)] {
            let a = tridiagonal(n, d);
            assert!(cache.cholesky(&a), "positive definite");
            for columns in [1, 3] {
                let b = Mat::<f64>::from_fn(n, columns, |i, j| (i * 3 + j) as f64 / 7.0 - 1.0);
                let x = cache.solve(&b);
                let reference = a.sp_cholesky(Side::Lower).unwrap().solve(&b);
                for i in 0..n {
                    for j in 0..columns {
                        assert_eq!(x[(i, j)].to_bits(), reference[(i, j)].to_bits(), "n = {n}, d = {d}");
                    }
                }
            }
            assert_eq!(cache.pattern.as_ref().unwrap().col_ptr.len(), n + 1);
        }
        assert!(!cache.cholesky(&tridiagonal(20, 0.5)), "indefinite: 0.5 < 2 cos(π/21)");
    }
}
