//! Linear solves of the tangent with a fixed pattern, over the Newton iterations of a solve.
//!
//! Two Cholesky backends behind one [`TangentSolver`], chosen once per pattern ([`LinearSolver`]):
//! - **banded** (`banded.rs`): after a reverse Cuthill–McKee ordering the reduced tangent of a beam or a small plate
//!   has a narrow band (half-bandwidth b, e.g. 11 for a Beam2D12 cantilever), and L Lᵀ in band storage costs
//!   n b²/2 multiply-adds with no index work at all; the values are copied into the band through a scatter map
//!   computed once;
//! - **sparse** (faer's supernodal/simplicial Cholesky): the symbolic analysis (AMD ordering, elimination tree,
//!   supernodes), the storage of L and the scratch are computed once and reused.
//!
//! `Auto` takes the banded backend when the ordered half-bandwidth is at most [`BANDED_MAX_BANDWIDTH`] (measured:
//! docs/performance.md, "Linear solver"). Sparse LU is the fallback when Cholesky fails (an indefinite tangent
//! after buckling), and every solve is accepted only after an accuracy check. The pattern is compared on every
//! call (pointer equality first, then the index arrays): a new pattern — a tangent of another model, or the
//! solver reused after a modal prestress solve — discards the analysis and starts again.

use std::time::Instant;

use faer::prelude::*;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMat, SparseColMatRef, SymbolicSparseColMatRef};

use super::banded::{BandedCholesky, band_ordering};
use super::sparse_cholesky::{CholeskyWorkspace, SeenPattern};

/// Largest half-bandwidth (after ordering) at which [`LinearSolver::Auto`] factorises in band storage. Measured
/// on Plate48 plates of growing size (`benches/small_solve.rs`, docs/performance.md "Linear solver"): banded is
/// faster up to 4 × 4 elements, sparse from 6 × 6 (clamped at x = 0 in node order b = 12 (N + 1) + 11: 71 and
/// 95); a beam's band stays narrow (Beam2D12: 11) whatever its length.
pub const BANDED_MAX_BANDWIDTH: usize = 80;

/// Which Cholesky backend factorises the tangent (sparse LU stays the fallback of both).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LinearSolver {
    /// Banded when the ordered half-bandwidth is at most [`BANDED_MAX_BANDWIDTH`], sparse otherwise.
    #[default]
    Auto,
    /// faer's sparse Cholesky (AMD ordering, supernodal or simplicial by faer's own choice).
    Sparse,
    /// Banded Cholesky after a reverse Cuthill–McKee ordering, whatever the bandwidth.
    Banded,
}

impl LinearSolver {
    /// The name in reports: `auto`, `sparse`, `banded`.
    pub fn name(self) -> &'static str {
        match self {
            LinearSolver::Auto => "auto",
            LinearSolver::Sparse => "sparse",
            LinearSolver::Banded => "banded",
        }
    }
}

/// Why a solve failed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum SolveFailure {
    /// Zero/non-finite pivot, non-finite result or a result that does not satisfy the system.
    Singular(String),
}

/// The Cholesky backend of one pattern.
enum Backend {
    Banded(BandedCholesky),
    Sparse(CholeskyWorkspace),
}

/// Reusable solver for a sequence of matrices with one sparsity pattern (Newton iterations).
#[derive(Default)]
pub(crate) struct TangentSolver {
    choice: LinearSolver,
    /// The pattern the analysis below belongs to (a copy, checked on every solve).
    pattern: Option<SeenPattern>,
    llt: Option<Backend>,
    lu: Option<SymbolicLu<usize>>,
    /// Set when Cholesky failed on this pattern's current stretch; cleared by `reset_preference`.
    prefer_lu: bool,
    /// The Cholesky backend holds the factor of the last matrix solved (for [`solve_reused`](Self::solve_reused)).
    factored: bool,
    /// Number of Cholesky and LU factorisations done (diagnostics).
    pub(crate) factorisations: (usize, usize),
    /// Seconds in factorisations (symbolic analysis included) and in solves (triangular solves, iterative
    /// refinement, the accuracy check).
    pub(crate) seconds: (f64, f64),
}

impl TangentSolver {
    /// A solver with the given backend choice.
    pub(crate) fn new(choice: LinearSolver) -> Self {
        TangentSolver { choice, ..Default::default() }
    }

    /// Try Cholesky again on the next solve (call at the start of a load step).
    pub(crate) fn reset_preference(&mut self) {
        self.prefer_lu = false;
    }

    /// Half-bandwidth of the banded backend (0 for the sparse one or before the first solve).
    pub(crate) fn bandwidth(&self) -> usize {
        match &self.llt {
            Some(Backend::Banded(band)) => band.bandwidth(),
            _ => 0,
        }
    }

    /// The Cholesky backend in use for the current pattern: `banded`, `sparse`, or `none` before the first solve.
    pub(crate) fn backend(&self) -> &'static str {
        match &self.llt {
            Some(Backend::Banded(_)) => "banded",
            Some(Backend::Sparse(_)) => "sparse",
            None => "none",
        }
    }

    /// Solves K x = b (an owned matrix: the entry point of callers that assemble with
    /// [`ReducedModel::evaluate`](crate::model::ReducedModel::evaluate)). The result is accepted when finite and its normwise backward error
    /// ‖K x − b‖∞ / (‖K‖∞ ‖x‖∞ + ‖b‖∞) is ≤ 1e-10 (after up to two steps of iterative refinement).
    #[allow(dead_code)] // the static solve uses `solve_ref`; kept for the transient and modal callers
    pub(crate) fn solve(&mut self, k: &SparseColMat<usize, f64>, b: &[f64]) -> Result<Vec<f64>, SolveFailure> {
        self.solve_ref(k.as_ref(), b)
    }

    /// [`solve`](Self::solve) for a borrowed matrix (the assembly's pattern and value buffers).
    pub(crate) fn solve_ref(
        &mut self,
        k: SparseColMatRef<'_, usize, f64>,
        b: &[f64],
    ) -> Result<Vec<f64>, SolveFailure> {
        let n = b.len();
        if n == 0 {
            return Ok(Vec::new());
        }
        let norm_k = inf_norm(k);
        if !norm_k.is_finite() {
            return Err(SolveFailure::Singular("tangent has non-finite entries".into()));
        }
        self.check_pattern(k.symbolic());
        self.factored = false;
        if !self.prefer_lu {
            let start = Instant::now();
            let factored = self.factor_llt(k);
            self.seconds.0 += start.elapsed().as_secs_f64();
            if factored {
                let start = Instant::now();
                let llt = self.llt.as_mut();
                let solved = llt.and_then(|llt| {
                    let x = llt.solve(b);
                    refine_and_check(k, b, x, norm_k, |r| Some(llt.solve(r)))
                });
                self.seconds.1 += start.elapsed().as_secs_f64();
                if let Some(x) = solved {
                    self.factored = true;
                    return Ok(x);
                }
            }
            self.prefer_lu = true;
        }
        let start = Instant::now();
        let lu = self.factor_lu(k);
        self.seconds.0 += start.elapsed().as_secs_f64();
        let lu = lu.ok_or_else(|| SolveFailure::Singular("LU factorisation failed".into()))?;
        let start = Instant::now();
        let solve = |r: &[f64]| solve_with(&lu, r);
        let x = refine_and_check(k, b, solve(b), norm_k, |r| Some(solve(r)));
        self.seconds.1 += start.elapsed().as_secs_f64();
        x.ok_or_else(|| SolveFailure::Singular("the LU solution does not satisfy the system".into()))
    }

    /// Solves K x = b with the Cholesky factor of the last [`solve_ref`](Self::solve_ref), without factorising
    /// again (a modified Newton iteration): `k` is the matrix that was factorised (it serves the iterative
    /// refinement and the same backward-error check, ‖K x − b‖∞ / (‖K‖∞ ‖x‖∞ + ‖b‖∞) ≤ 1e-10). `None` when there
    /// is no such factor (none yet, the last solve fell back to LU, or the pattern changed) or the check fails:
    /// the caller then factorises a fresh tangent.
    pub(crate) fn solve_reused(&mut self, k: SparseColMatRef<'_, usize, f64>, b: &[f64]) -> Option<Vec<f64>> {
        let same = self.pattern.as_ref().is_some_and(|p| p.is_storage_of(k.symbolic()));
        if !self.factored || !same || b.is_empty() {
            return None;
        }
        let start = Instant::now();
        let norm_k = inf_norm(k);
        let llt = self.llt.as_mut()?;
        let x = llt.solve(b);
        let solved = refine_and_check(k, b, x, norm_k, |r| Some(llt.solve(r)));
        self.seconds.1 += start.elapsed().as_secs_f64();
        solved
    }

    /// Drops the analysis when `pattern` is not the one it was made for ([`SeenPattern::check`]).
    fn check_pattern(&mut self, pattern: SymbolicSparseColMatRef<'_, usize>) {
        if !SeenPattern::check(&mut self.pattern, pattern) {
            self.llt = None;
            self.lu = None;
            self.prefer_lu = false;
            self.factored = false;
        }
    }

    /// Factorises `k` in the reused workspace; `false` if `k` is not (numerically) positive definite.
    fn factor_llt(&mut self, k: SparseColMatRef<'_, usize, f64>) -> bool {
        if self.llt.is_none() {
            self.llt = Backend::new(k, self.choice);
        }
        let factored = self.llt.as_mut().is_some_and(|llt| llt.factor(k));
        if factored {
            self.factorisations.0 += 1;
        }
        factored
    }

    fn factor_lu(&mut self, k: SparseColMatRef<'_, usize, f64>) -> Option<Lu<usize, f64>> {
        if self.lu.is_none() {
            self.lu = Some(SymbolicLu::try_new(k.symbolic()).ok()?);
        }
        let lu = Lu::try_new_with_symbolic(self.lu.clone()?, k).ok()?;
        self.factorisations.1 += 1;
        Some(lu)
    }
}

impl Backend {
    /// The backend `choice` gives for `k`'s pattern.
    fn new(k: SparseColMatRef<'_, usize, f64>, choice: LinearSolver) -> Option<Self> {
        if choice != LinearSolver::Sparse {
            let (perm, inv, b) = band_ordering(k.symbolic());
            // Band slots and value positions are stored as u32 (a band of 4 G entries would not fit anyway).
            let fits = k.ncols().saturating_mul(b + 1) < u32::MAX as usize && k.val().len() < u32::MAX as usize;
            if fits && (choice == LinearSolver::Banded || b <= BANDED_MAX_BANDWIDTH) {
                return Some(Backend::Banded(BandedCholesky::new(k.symbolic(), perm, &inv, b)));
            }
        }
        CholeskyWorkspace::new(k).map(Backend::Sparse)
    }

    fn factor(&mut self, k: SparseColMatRef<'_, usize, f64>) -> bool {
        match self {
            Backend::Banded(band) => band.factor(k.val()),
            Backend::Sparse(sparse) => sparse.factor(k).is_some(),
        }
    }

    fn solve(&mut self, b: &[f64]) -> Vec<f64> {
        match self {
            Backend::Banded(band) => {
                let mut x = vec![0.0; b.len()];
                band.solve(b, &mut x);
                x
            }
            Backend::Sparse(sparse) => sparse.solve(b),
        }
    }
}

fn solve_with(f: &impl Solve<f64>, b: &[f64]) -> Vec<f64> {
    let mut x = b.to_vec();
    let n = x.len();
    f.solve_in_place(MatMut::from_column_major_slice_mut(&mut x, n, 1));
    x
}

/// ‖A‖∞ (max row sum; the tangent is symmetric, so column sums are used).
fn inf_norm(a: SparseColMatRef<'_, usize, f64>) -> f64 {
    let v = a.val();
    a.symbolic().col_ptr().windows(2).map(|c| v[c[0]..c[1]].iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// r = b − A x.
pub(crate) fn residual(a: SparseColMatRef<'_, usize, f64>, x: &[f64], b: &[f64]) -> Vec<f64> {
    let mut r = b.to_vec();
    let ri = a.symbolic().row_idx();
    let v = a.val();
    // faer's pattern holds row indices < nrows only; with r that long, every r[i] below is in bounds.
    assert!(r.len() == a.nrows(), "residual: b has {} entries, the matrix {} rows", r.len(), a.nrows());
    for (c, &xj) in a.symbolic().col_ptr().windows(2).zip(x) {
        if xj != 0.0 {
            for (&i, &aij) in ri[c[0]..c[1]].iter().zip(&v[c[0]..c[1]]) {
                // SAFETY: i < nrows = r.len() (the pattern's invariant, asserted length above).
                unsafe { *r.get_unchecked_mut(i) -= aij * xj };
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
    a: SparseColMatRef<'_, usize, f64>,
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
        assert!(max_abs(&residual(k.as_ref(), &x, &[1.0, 2.0])) < 1e-14);
        assert_eq!(s.factorisations, (1, 0));
        let k = mat(2, &[(0, 0, 1.0), (1, 1, -3.0), (0, 1, 1.0), (1, 0, 1.0)]);
        s.reset_preference();
        let x = s.solve(&k, &[1.0, 2.0]).unwrap();
        assert!(max_abs(&residual(k.as_ref(), &x, &[1.0, 2.0])) < 1e-14);
        assert!(s.factorisations.1 >= 1);
        let k = mat(2, &[(0, 0, 1.0), (1, 1, 1.0), (0, 1, -1.0), (1, 0, -1.0)]);
        s.reset_preference();
        assert!(s.solve(&k, &[1.0, 0.0]).is_err());
    }

    /// A chain of overlapping 6 × 6 symmetric, diagonally dominant blocks (a beam-like band) whose coordinates
    /// have scales 1, 10, 100.
    fn chain(blocks: usize, scale: f64) -> SparseColMat<usize, f64> {
        let n = 3 * blocks + 3;
        let w = |a: usize| 10f64.powi((a % 3) as i32);
        let mut t = Vec::new();
        for e in 0..blocks {
            for a in 0..6 {
                for c in 0..6 {
                    let v = if a == c { 8.0 * w(a) } else { (w(a) * w(c)).sqrt() / (2.0 + (a * c) as f64) };
                    t.push(Triplet::new(3 * e + a, 3 * e + c, v * scale));
                }
            }
        }
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    /// The banded and the sparse Cholesky give the same solution (to 1e-12 relative: different orderings,
    /// different round-off), and `Auto` picks the banded one for a band this narrow.
    #[test]
    fn banded_matches_sparse() {
        let k = chain(60, 1.0);
        let b: Vec<f64> = (0..k.nrows()).map(|i| (i as f64).cos()).collect();
        let mut sparse = TangentSolver::new(LinearSolver::Sparse);
        let mut banded = TangentSolver::new(LinearSolver::Banded);
        let mut auto = TangentSolver::new(LinearSolver::Auto);
        let xs = sparse.solve(&k, &b).unwrap();
        let xb = banded.solve(&k, &b).unwrap();
        let xa = auto.solve(&k, &b).unwrap();
        assert_eq!((sparse.backend(), banded.backend(), auto.backend()), ("sparse", "banded", "banded"));
        let scale = max_abs(&xs);
        let diff = xs.iter().zip(&xb).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(diff <= 1e-12 * scale, "banded vs sparse: {diff:e} of {scale:e}");
        assert_eq!(xa, xb, "auto is the banded solve here");
        assert_eq!((sparse.factorisations, banded.factorisations), ((1, 0), (1, 0)));
    }

    /// One solver, a new pattern (a larger model, then the first again, as a solver reused after a modal
    /// prestress solve would see): the analysis is rebuilt each time and every solution satisfies its system.
    #[test]
    fn a_new_pattern_rebuilds_the_analysis() {
        for choice in [LinearSolver::Sparse, LinearSolver::Banded] {
            let mut s = TangentSolver::new(choice);
            for k in [chain(10, 1.0), chain(14, 2.0), chain(10, 3.0)] {
                let b: Vec<f64> = (0..k.nrows()).map(|i| 1.0 + i as f64).collect();
                let x = s.solve(&k, &b).unwrap();
                let r = max_abs(&residual(k.as_ref(), &x, &b));
                assert!(r <= 1e-12 * max_abs(&b), "{choice:?}: residual {r:e}");
                let again = s.solve(&k, &b).unwrap();
                assert_eq!(x, again, "{choice:?}: same pattern, same answer");
            }
            assert_eq!(s.factorisations, (6, 0), "{choice:?}");
        }
    }
}
