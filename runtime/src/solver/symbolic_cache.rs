//! One symbolic Cholesky analysis (AMD ordering, elimination tree, supernodes) shared by the sparse
//! factorisations of matrices with one pattern. The post-solve diagnostics factorise K_r twice — at the reference
//! state for the zero-energy count and at the converged state for the condition estimate — on the same pattern,
//! and the analysis of a 13 k-dof plate tangent costs about what its numeric factorisation costs (40–70 ms against
//! 50 ms). With the same analysis the numeric factorisation is the one `sp_cholesky` computes, bit for bit.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::SparseColMat;
use faer::sparse::linalg::cholesky::{LltRef, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky};
use faer::{Conj, Mat, Side};

/// The analysis of the last pattern factorised, with that pattern (to recognise it).
#[derive(Default)]
pub(crate) struct SymbolicCache {
    analysed: Option<Analysed>,
}

struct Analysed {
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    symbolic: SymbolicCholesky<usize>,
}

/// The values of L of one factorisation through a [`SymbolicCache`] (solve with the same cache).
pub(crate) struct CachedLlt {
    values: Vec<f64>,
}

impl SymbolicCache {
    /// L Lᵀ = a (its lower triangle), the analysis reused when a has the pattern analysed last; `None` when a is
    /// not positive definite or its pattern cannot be analysed (as `sp_cholesky` refuses it).
    pub(crate) fn cholesky(&mut self, a: &SparseColMat<usize, f64>) -> Option<CachedLlt> {
        let (col_ptr, row_idx) = (a.symbolic().col_ptr(), a.symbolic().row_idx());
        let known = self.analysed.as_ref().is_some_and(|s| s.col_ptr == col_ptr && s.row_idx == row_idx);
        if !known {
            let symbolic =
                factorize_symbolic_cholesky(a.symbolic(), Side::Lower, SymmetricOrdering::Amd, Default::default())
                    .ok()?;
            self.analysed = Some(Analysed { col_ptr: col_ptr.to_vec(), row_idx: row_idx.to_vec(), symbolic });
        }
        let symbolic = &self.analysed.as_ref()?.symbolic;
        let par = faer::get_global_parallelism();
        let mut scratch = MemBuffer::new(symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default()));
        let mut values = vec![0.0; symbolic.len_val()];
        symbolic
            .factorize_numeric_llt::<f64>(
                &mut values,
                a.as_ref(),
                Side::Lower,
                LltRegularization::default(),
                par,
                MemStack::new(&mut scratch),
                Default::default(),
            )
            .ok()?;
        Some(CachedLlt { values })
    }

    /// X with L Lᵀ X = B for `llt`, a factor from this cache's current analysis.
    ///
    /// Panics if the cache holds no analysis (a factor can only come from one).
    pub(crate) fn solve(&self, llt: &CachedLlt, b: &Mat<f64>) -> Mat<f64> {
        let symbolic = &self.analysed.as_ref().expect("a factor comes with its analysis").symbolic;
        let par = faer::get_global_parallelism();
        let mut scratch = MemBuffer::new(StackReq::any_of(&[symbolic.solve_in_place_scratch::<f64>(b.ncols(), par)]));
        let mut x = b.to_owned();
        LltRef::new(symbolic, &llt.values).solve_in_place_with_conj(
            Conj::No,
            x.as_mut(),
            par,
            MemStack::new(&mut scratch),
        );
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

    /// Two matrices of one pattern share the analysis and solve as faer's own `sp_cholesky` does, bit for bit;
    /// another pattern is analysed anew; an indefinite matrix is refused.
    #[test]
    fn one_analysis_serves_one_pattern_and_matches_sp_cholesky() {
        let mut cache = SymbolicCache::default();
        let b = Mat::<f64>::from_fn(30, 3, |i, j| (i * 3 + j) as f64 / 7.0 - 1.0);
        for (n, d) in [(30, 2.5), (30, 4.0), (20, 3.0)] {
            let a = tridiagonal(n, d);
            let b = b.subrows(0, n).to_owned();
            let llt = cache.cholesky(&a).expect("positive definite");
            let x = cache.solve(&llt, &b);
            let reference = a.sp_cholesky(Side::Lower).unwrap().solve(&b);
            for i in 0..n {
                for j in 0..3 {
                    assert_eq!(x[(i, j)].to_bits(), reference[(i, j)].to_bits(), "n = {n}, d = {d}");
                }
            }
            assert_eq!(cache.analysed.as_ref().unwrap().col_ptr.len(), n + 1);
        }
        assert!(cache.cholesky(&tridiagonal(20, 0.5)).is_none(), "indefinite: 0.5 < 2 cos(π/21)");
    }
}
