//! The lowest eigenpairs of the symmetric generalized problem K φ = λ M φ (λ = ω²) in reduced coordinates:
//! K the (symmetric, positive semi-definite for a stable state) tangent, M the constant, positive definite ANCF
//! mass matrix. Two methods, chosen by size ([`ModalOptions::dense_limit`]) and named in the result:
//!
//! * **Dense** — M = L Lᵀ (Cholesky), C = L⁻¹ K L⁻ᵀ, the symmetric eigen-decomposition C y = λ y, φ = L⁻ᵀ y,
//!   O(n³); the wanted pairs then polished by a few steps of the subspace iteration below started from them
//!   (C resolves small eigenvalues only to ε λ_max κ(M), and the ANCF mass matrix is ill-conditioned).
//! * **Shift-invert subspace iteration** (Bathe's subspace iteration with a shift) — for large sparse models: one
//!   sparse Cholesky of A = K − σM, then X ← A⁻¹ M X on a block of p = max(2m, m + 8) vectors, each step followed
//!   by the Rayleigh–Ritz projection onto span(X) (the small dense problem above), until the m wanted eigenvalues
//!   change by less than the tolerance. Each Ritz value of pair j converges like ((λ_j − σ)/(λ_{p+1} − σ))^k.
//!   σ = 0 when K is positive definite; otherwise (a free body: rigid-body modes at λ = 0, or round-off making
//!   K slightly indefinite) σ is a small negative shift, so A is positive definite and the rigid modes come out
//!   as λ ≈ 0.
//!
//! Eigenvectors are M-orthonormal (φᵢᵀ M φⱼ = δᵢⱼ). An eigenvalue whose magnitude is below
//! [`ModalOptions::zero_tolerance`] times the largest computed one counts as a zero-frequency (rigid-body or
//! mechanism) mode.

use std::borrow::Cow;

use faer::prelude::*;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};

use super::sparse_cholesky::SymbolicCache;
use crate::error::{Error, Result};

/// How [`lowest_modes`] works.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModalOptions {
    /// Number of eigenpairs wanted (the lowest).
    pub modes: usize,
    /// Models with at most this many dofs use the dense method, larger ones the sparse subspace iteration.
    pub dense_limit: usize,
    /// Relative change of every wanted eigenvalue between two subspace iterations below which they have
    /// converged.
    pub tolerance: f64,
    /// Subspace iterations before giving up.
    pub max_iterations: usize,
    /// |λ| ≤ zero_tolerance · max |λ| counts as a zero-frequency mode.
    pub zero_tolerance: f64,
}

impl Default for ModalOptions {
    fn default() -> Self {
        ModalOptions { modes: 6, dense_limit: 200, tolerance: 1e-12, max_iterations: 200, zero_tolerance: 1e-10 }
    }
}

/// Which method computed the eigenpairs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EigenMethod {
    /// Dense Cholesky reduction and symmetric eigen-decomposition.
    Dense,
    /// Sparse shift-invert subspace iteration.
    SubspaceIteration {
        /// Vectors in the iterated block.
        block: usize,
        /// Iterations to convergence.
        iterations: usize,
    },
}

impl EigenMethod {
    /// Name used in reports and JSON.
    pub fn name(&self) -> &'static str {
        match self {
            EigenMethod::Dense => "dense",
            EigenMethod::SubspaceIteration { .. } => "shift-invert subspace iteration",
        }
    }
}

/// The lowest eigenpairs, ascending.
#[derive(Clone, Debug)]
pub struct Modes {
    /// λ = ω² (rad²/s²), ascending.
    pub eigenvalues: Vec<f64>,
    /// φ for each eigenvalue, M-orthonormal, length n each.
    pub shapes: Vec<Vec<f64>>,
    /// How they were computed.
    pub method: EigenMethod,
    /// How many of them are zero-frequency modes (|λ| below the zero tolerance).
    pub zero_modes: usize,
    /// How many of them are negative beyond the zero tolerance (an unstable state: past buckling).
    pub negative_modes: usize,
}

impl Modes {
    /// Frequencies f = √λ / 2π in Hz (a slightly negative λ of a zero-frequency mode gives 0).
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.eigenvalues.iter().map(|&l| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)).collect()
    }
}

fn failure(message: impl Into<String>) -> Error {
    Error::LinearAlgebra { context: "modal analysis".into(), message: message.into() }
}

/// The `options.modes` lowest eigenpairs of K φ = λ M φ (both n × n, symmetric, full pattern or lower triangle
/// as assembled; M positive definite).
pub fn lowest_modes(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    options: &ModalOptions,
) -> Result<Modes> {
    lowest_modes_with_null(k, m, &[], options)
}

/// [`lowest_modes`] for a K whose null vectors `null` (length n each, linearly independent; a free body's
/// rigid-body modes) are known exactly: they are returned first with λ = 0 (M-orthonormalised), and the other
/// modes are computed M-orthogonal to them (deflation) — round-off in a direct solve would otherwise leave a
/// rigid rotation of a slender ANCF beam at a visible fraction of a hertz.
pub fn lowest_modes_with_null(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    null: &[Vec<f64>],
    options: &ModalOptions,
) -> Result<Modes> {
    lowest_modes_cached(k, m, null, options, &mut SymbolicCache::default())
}

/// [`lowest_modes_with_null`] whose sparse factorisation of K − σM reuses `cache`'s symbolic analysis when the
/// pattern is the one it analysed last (the diagnostics factorise K_r's pattern again for the condition estimate).
pub(crate) fn lowest_modes_cached(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    null: &[Vec<f64>],
    options: &ModalOptions,
    cache: &mut SymbolicCache,
) -> Result<Modes> {
    let n = k.nrows();
    if k.ncols() != n || m.nrows() != n || m.ncols() != n {
        return Err(failure(format!("K is {}×{}, M is {}×{}", k.nrows(), k.ncols(), m.nrows(), m.ncols())));
    }
    let wanted = options.modes.min(n);
    if wanted == 0 {
        return Ok(Modes {
            eigenvalues: Vec::new(),
            shapes: Vec::new(),
            method: EigenMethod::Dense,
            zero_modes: 0,
            negative_modes: 0,
        });
    }
    if [k, m].iter().any(|a| a.val().iter().any(|v| !v.is_finite())) {
        return Err(Error::NonFinite { place: "stiffness or mass matrix of the modal analysis".into() });
    }
    if null.iter().any(|v| v.len() != n) {
        return Err(failure("a known null vector has the wrong length"));
    }
    let rigid = m_orthonormal(m, null)?;
    let known = rigid.ncols().min(wanted);
    let rest = wanted - known;
    let (values, vectors, method) = if rest == 0 {
        (Vec::new(), Mat::<f64>::zeros(n, 0), EigenMethod::Dense)
    } else {
        let iterative = (n > options.dense_limit).then(|| {
            let p = block_size(rest, n - rigid.ncols());
            subspace_iteration(k, m, rest, options, start_block(n, p), &rigid, cache)
        });
        match iterative {
            Some(Ok(pairs)) => pairs,
            // Zero-energy (hourglass) modes cluster eigenvalues at 0, where the shift-invert iteration may not
            // separate them: mid-sized models then take the dense method, which always does.
            Some(Err(error)) if n > DENSE_FALLBACK_LIMIT => return Err(error),
            _ => dense_modes(k, m, &rigid, rest, options, cache)?,
        }
    };
    // The known null vectors first, at λ = 0.
    let values: Vec<f64> = std::iter::repeat_n(0.0, known).chain(values.into_iter().take(rest)).collect();
    let vectors =
        Mat::<f64>::from_fn(n, wanted, |i, j| if j < known { rigid[(i, j)] } else { vectors[(i, j - known)] });
    // The zero test's scale: an estimate of the largest eigenvalue. The subspace iteration only computes the
    // lowest ones, so take the largest diagonal ratio K_ii / M_ii too — a Rayleigh quotient, hence ≤ λ_max.
    let scale = values.iter().fold(largest_diagonal_ratio(k, m), |a, v| a.max(v.abs()));
    let eigenvalues: Vec<f64> = values.into_iter().take(wanted).collect();
    let shapes: Vec<Vec<f64>> = (0..wanted).map(|j| vectors.col(j).iter().copied().collect()).collect();
    let zero_modes = eigenvalues.iter().filter(|l| l.abs() <= options.zero_tolerance * scale).count();
    let negative_modes = eigenvalues.iter().filter(|&&l| l < -options.zero_tolerance * scale).count();
    Ok(Modes { eigenvalues, shapes, method, zero_modes, negative_modes })
}

/// Models up to this many dofs whose subspace iteration does not converge are solved by the dense method.
const DENSE_FALLBACK_LIMIT: usize = 2000;

/// The `rest` lowest pairs by the dense method (with the known null vectors `rigid` shifted out), polished by
/// the subspace iteration.
fn dense_modes(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    rigid: &Mat<f64>,
    rest: usize,
    options: &ModalOptions,
    cache: &mut SymbolicCache,
) -> Result<(Vec<f64>, Mat<f64>, EigenMethod)> {
    let n = k.nrows();
    let mut kd = to_dense(k);
    if rigid.ncols() > 0 {
        // K + s (M R)(M R)ᵀ moves the known null vectors to λ = s, above the wanted spectrum.
        let s = 10.0 * largest_diagonal_ratio(k, m).max(1.0);
        let mr = sparse_times(m, &rigid);
        for j in 0..n {
            for i in 0..n {
                let v: f64 = (0..mr.ncols()).map(|c| mr[(i, c)] * mr[(j, c)]).sum();
                kd[(i, j)] += s * v;
            }
        }
    }
    let (values, vectors) = dense_pairs(&kd, &to_dense(m))?;
    // The reduction C = L⁻¹ K L⁻ᵀ resolves the small eigenvalues only to ε λ_max κ(M), and the ANCF mass of
    // the thickness gradients is tiny (κ(M) large): a free beam's rigid rotation came out at 0.8 Hz. The
    // lowest pairs are therefore polished by the shift-invert subspace iteration started from the dense
    // eigenvectors (it converges in a few steps), whose Rayleigh–Ritz step works on K and M directly.
    let p = block_size(rest, n - rigid.ncols());
    let polish = (p + rigid.ncols() < n)
        .then(|| subspace_iteration(k, m, rest, options, vectors.subcols(0, p).to_owned(), &rigid, cache));
    Ok(match polish {
        Some(Ok((values, vectors, _))) => (values, vectors, EigenMethod::Dense),
        _ => (values, vectors, EigenMethod::Dense),
    })
}

/// The columns of `vectors` made M-orthonormal (modified Gram–Schmidt in the M inner product).
fn m_orthonormal(m: &SparseColMat<usize, f64>, vectors: &[Vec<f64>]) -> Result<Mat<f64>> {
    let n = m.nrows();
    let mut out = Mat::<f64>::zeros(n, vectors.len());
    for (j, v) in vectors.iter().enumerate() {
        let mut x = Mat::<f64>::from_fn(n, 1, |i, _| v[i]);
        for c in 0..j {
            let col = Mat::<f64>::from_fn(n, 1, |i, _| out[(i, c)]);
            let mc = sparse_times(m, &col);
            let dot: f64 = (0..n).map(|i| mc[(i, 0)] * x[(i, 0)]).sum();
            for i in 0..n {
                x[(i, 0)] -= dot * col[(i, 0)];
            }
        }
        let mx = sparse_times(m, &x);
        let norm2: f64 = (0..n).map(|i| mx[(i, 0)] * x[(i, 0)]).sum();
        if !(norm2 > 0.0 && norm2.is_finite()) {
            return Err(failure("a known null vector has no mass or depends on the others"));
        }
        let scale = 1.0 / norm2.sqrt();
        for i in 0..n {
            out[(i, j)] = x[(i, 0)] * scale;
        }
    }
    Ok(out)
}

/// max_i K_ii / M_ii over the dofs with M_ii > 0 (0 if there is none).
pub(crate) fn largest_diagonal_ratio(k: &SparseColMat<usize, f64>, m: &SparseColMat<usize, f64>) -> f64 {
    let (dk, dm) = (diagonal(k), diagonal(m));
    dk.iter().zip(&dm).filter(|(_, m)| **m > 0.0).fold(0.0f64, |a, (k, m)| a.max(k.abs() / m))
}

/// The diagonal of a sparse matrix (duplicate entries summed).
pub(crate) fn diagonal(a: &SparseColMat<usize, f64>) -> Vec<f64> {
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    (0..a.ncols()).map(|j| (cp[j]..cp[j + 1]).filter(|&q| ri[q] == j).map(|q| v[q]).sum()).collect()
}

pub(crate) fn to_dense(a: &SparseColMat<usize, f64>) -> Mat<f64> {
    let mut d = Mat::<f64>::zeros(a.nrows(), a.ncols());
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    for j in 0..a.ncols() {
        for p in cp[j]..cp[j + 1] {
            d[(ri[p], j)] += v[p];
        }
    }
    d
}

/// Every eigenpair of the dense K x = λ M x, ascending, eigenvectors M-orthonormal (columns).
pub(crate) fn dense_pairs(k: &Mat<f64>, m: &Mat<f64>) -> Result<(Vec<f64>, Mat<f64>)> {
    let n = k.nrows();
    let llt = m.llt(Side::Lower).map_err(|_| failure("the mass matrix is not positive definite"))?;
    let l = llt.L();
    // C = L⁻¹ K L⁻ᵀ: solve L Z = K, then L Cᵀ = Zᵀ (C is symmetric).
    let mut z = k.to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, z.as_mut(), Par::Seq);
    let mut c = z.transpose().to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, c.as_mut(), Par::Seq);
    // Symmetrise away the round-off of the two solves.
    let sym = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    let eig = sym.self_adjoint_eigen(Side::Lower).map_err(|e| failure(format!("eigen-decomposition: {e:?}")))?;
    let values: Vec<f64> = (0..n).map(|i| eig.S()[i]).collect();
    let mut x = eig.U().to_owned();
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(l.transpose(), x.as_mut(), Par::Seq);
    Ok((values, x))
}

/// y = A x for each column of x.
fn sparse_times(a: &SparseColMat<usize, f64>, x: &Mat<f64>) -> Mat<f64> {
    let mut y = Mat::<f64>::zeros(a.nrows(), x.ncols());
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    for c in 0..x.ncols() {
        for j in 0..a.ncols() {
            let xj = x[(j, c)];
            if xj != 0.0 {
                for p in cp[j]..cp[j + 1] {
                    y[(ri[p], c)] += v[p] * xj;
                }
            }
        }
    }
    y
}

/// A = K − σ M.
fn shifted(k: &SparseColMat<usize, f64>, m: &SparseColMat<usize, f64>, sigma: f64) -> Result<SparseColMat<usize, f64>> {
    let mut triplets = Vec::with_capacity(k.val().len() + m.val().len());
    for (a, factor) in [(k, 1.0), (m, -sigma)] {
        let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
        for j in 0..a.ncols() {
            for p in cp[j]..cp[j + 1] {
                triplets.push(Triplet::new(ri[p], j, factor * v[p]));
            }
        }
    }
    SparseColMat::try_new_from_triplets(k.nrows(), k.ncols(), &triplets)
        .map_err(|e| failure(format!("shifted matrix: {e:?}")))
}

/// A deterministic start block: the unit vector of each of the p largest diagonal ratios of M to K would
/// converge fastest for diagonal problems; a smooth, non-symmetric fill covers every dof for general ones.
fn start_block(n: usize, p: usize) -> Mat<f64> {
    Mat::<f64>::from_fn(n, p, |i, j| {
        let t = (i as f64 + 1.0) / (n as f64 + 1.0);
        (((j + 1) as f64) * std::f64::consts::PI * t).sin() + 0.1 * ((i * 7919 + j * 104_729) % 1013) as f64 / 1013.0
    })
}

/// Vectors in the subspace iteration's block for `wanted` eigenpairs of an n × n problem.
fn block_size(wanted: usize, n: usize) -> usize {
    (2 * wanted).max(wanted + 8).min(n)
}

/// Shift-invert subspace iteration from the block `start` (n × p), M-orthogonal to the M-orthonormal columns of
/// `deflate` (known null vectors: projected out of the block at every step, and σ < 0 so that K − σM is
/// positive definite).
fn subspace_iteration(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    wanted: usize,
    options: &ModalOptions,
    start: Mat<f64>,
    deflate: &Mat<f64>,
    cache: &mut SymbolicCache,
) -> Result<(Vec<f64>, Mat<f64>, EigenMethod)> {
    let p = start.ncols();
    let project = |y: Mat<f64>| -> Mat<f64> {
        if deflate.ncols() == 0 {
            return y;
        }
        let coefficients = deflate.transpose() * sparse_times(m, &y);
        let removed = deflate * &coefficients;
        Mat::<f64>::from_fn(y.nrows(), y.ncols(), |i, j| y[(i, j)] - removed[(i, j)])
    };
    // σ = 0 if K is positive definite, else a small negative shift on the scale of K's diagonal over M's.
    let diag = |a: &SparseColMat<usize, f64>| -> f64 {
        let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
        (0..a.ncols()).map(|j| (cp[j]..cp[j + 1]).filter(|&q| ri[q] == j).map(|q| v[q].abs()).sum::<f64>()).sum()
    };
    let ratio = diag(k) / diag(m).max(f64::MIN_POSITIVE);
    let mut factored = false;
    let shifts: &[f64] = if deflate.ncols() == 0 { &[0.0, -1e-8, -1e-4] } else { &[-1e-8, -1e-4] };
    for sigma in shifts.iter().map(|s| s * ratio) {
        // σ = 0 factorises K itself (no copy of it).
        let a = if sigma == 0.0 { Cow::Borrowed(k) } else { Cow::Owned(shifted(k, m, sigma)?) };
        if cache.cholesky(&a) {
            factored = true;
            break;
        }
    }
    if !factored {
        return Err(failure("K − σM is not positive definite for any trial shift σ ≤ 0"));
    }
    let mut x = start;
    let mut previous: Option<Vec<f64>> = None;
    for iteration in 1..=options.max_iterations {
        // Orthonormalise the block before the projection: A⁻¹ amplifies the lowest modes (a rigid mode by
        // ~1/|σ|), so the raw columns of A⁻¹ M X are nearly parallel and their projected M nearly singular.
        let y = project(project(cache.solve(&sparse_times(m, &x)))).qr().compute_thin_Q();
        let (kp, mp) = (y.transpose() * sparse_times(k, &y), y.transpose() * sparse_times(m, &y));
        let (values, phi) = dense_pairs(&kp, &mp)?;
        x = &y * &phi;
        let scale = values.iter().fold(0.0f64, |a, v| a.max(v.abs())).max(f64::MIN_POSITIVE);
        // Converged: every wanted value changes by less than the tolerance (relative, with a floor for values
        // near zero) or by round-off of the projected problem (≈ 10³ ε of its largest value).
        let converged = previous.as_ref().is_some_and(|old| {
            (0..wanted).all(|j| {
                let change = (values[j] - old[j]).abs();
                change <= options.tolerance * values[j].abs().max(1e-6 * scale) || change <= 1e3 * f64::EPSILON * scale
            })
        });
        if converged {
            return Ok((values, x, EigenMethod::SubspaceIteration { block: p, iterations: iteration }));
        }
        previous = Some(values);
    }
    Err(failure(format!("subspace iteration ({p} vectors) did not converge in {} iterations", options.max_iterations)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A chain of n equal masses m joined by springs k; `fixed`: the first spring ties mass 0 to the ground.
    fn chain(n: usize, k: f64, m: f64, fixed: bool) -> (SparseColMat<usize, f64>, SparseColMat<usize, f64>) {
        let mut kt = Vec::new();
        let mut mt = Vec::new();
        for i in 0..n {
            mt.push(Triplet::new(i, i, m));
        }
        if fixed {
            kt.push(Triplet::new(0, 0, k));
        }
        for i in 0..n - 1 {
            for (a, b, v) in [(i, i, k), (i + 1, i + 1, k), (i, i + 1, -k), (i + 1, i, -k)] {
                kt.push(Triplet::new(a, b, v));
            }
        }
        let sparse = |t: &[Triplet<usize, usize, f64>]| SparseColMat::try_new_from_triplets(n, n, t).unwrap();
        (sparse(&kt), sparse(&mt))
    }

    /// Fixed–free chain: λ_j = (4k/m) sin²((2j − 1)π / (2(2n + 1))) (the discrete string clamped at one end),
    /// both methods, relative 1e-10.
    #[test]
    fn fixed_free_chain_matches_the_closed_form_with_both_methods() {
        let (n, k, m) = (60, 3.0e4, 0.7);
        let (kk, mm) = chain(n, k, m, true);
        let exact = |j: usize| 4.0 * k / m * ((2 * j - 1) as f64 * PI / (2.0 * (2 * n + 1) as f64)).sin().powi(2);
        for dense_limit in [1000, 10] {
            let options = ModalOptions { modes: 5, dense_limit, ..ModalOptions::default() };
            let modes = lowest_modes(&kk, &mm, &options).unwrap();
            for (j, &l) in modes.eigenvalues.iter().enumerate() {
                let want = exact(j + 1);
                assert!((l - want).abs() < 1e-10 * want, "{:?} mode {j}: {l} vs {want}", modes.method);
            }
            assert_eq!(modes.zero_modes, 0);
            // M-orthonormal shapes
            for a in 0..5 {
                for b in 0..5 {
                    let dot: f64 = (0..n).map(|i| modes.shapes[a][i] * m * modes.shapes[b][i]).sum();
                    assert!((dot - f64::from(a == b)).abs() < 1e-9, "{:?}: φ{a}ᵀMφ{b} = {dot}", modes.method);
                }
            }
            println!("fixed-free chain: {:?}, f1 = {:.6} Hz", modes.method, modes.frequencies_hz()[0]);
        }
    }

    /// Free–free chain: one rigid-body mode at λ = 0 (counted), then λ_j = (4k/m) sin²(jπ/(2n)); the sparse
    /// method needs its negative shift here (K is singular).
    #[test]
    fn free_chain_has_one_zero_mode_and_the_closed_form_rest() {
        let (n, k, m) = (40, 2.0, 0.5);
        let (kk, mm) = chain(n, k, m, false);
        for dense_limit in [1000, 10] {
            let options = ModalOptions { modes: 4, dense_limit, ..ModalOptions::default() };
            let modes = lowest_modes(&kk, &mm, &options).unwrap();
            assert_eq!(modes.zero_modes, 1, "{:?}: {:?}", modes.method, modes.eigenvalues);
            assert!(modes.frequencies_hz()[0] < 1e-4);
            for j in 1..4 {
                let want = 4.0 * k / m * (j as f64 * PI / (2.0 * n as f64)).sin().powi(2);
                let l = modes.eigenvalues[j];
                assert!((l - want).abs() < 1e-9 * want, "{:?} mode {j}: {l} vs {want}", modes.method);
            }
        }
    }

    /// The free chain again with its rigid mode given as a known null vector: it comes first at exactly λ = 0,
    /// the others M-orthogonal to it at the closed form, with both methods.
    #[test]
    fn a_known_null_vector_is_deflated() {
        let (n, k, m) = (40, 2.0, 0.5);
        let (kk, mm) = chain(n, k, m, false);
        for dense_limit in [1000, 10] {
            let options = ModalOptions { modes: 4, dense_limit, ..ModalOptions::default() };
            let modes = lowest_modes_with_null(&kk, &mm, &[vec![1.0; n]], &options).unwrap();
            assert_eq!(modes.eigenvalues[0], 0.0);
            assert_eq!(modes.zero_modes, 1);
            for j in 1..4 {
                let want = 4.0 * k / m * (j as f64 * PI / (2.0 * n as f64)).sin().powi(2);
                let l = modes.eigenvalues[j];
                assert!((l - want).abs() < 1e-9 * want, "{:?} mode {j}: {l} vs {want}", modes.method);
                let dot: f64 = modes.shapes[j].iter().map(|x| x * m).sum();
                assert!(dot.abs() < 1e-10, "mode {j} is not M-orthogonal to the rigid mode: {dot}");
            }
        }
    }

    /// A bar of unit length along x, clamped at x = 0, of n linear finite elements with consistent mass
    /// (non-diagonal M); E = ρ = 1 and cross-section 1 + taper·x.
    fn bar(n: usize, taper: f64) -> (SparseColMat<usize, f64>, SparseColMat<usize, f64>) {
        let (mut kt, mut mt) = (Vec::new(), Vec::new());
        for e in 0..n {
            let area = 1.0 + taper * (e as f64 + 0.5) / n as f64;
            let (k, m) = (area * n as f64, area / (6.0 * n as f64));
            // element nodes e, e + 1; dof i = node i − 1 (node 0 is clamped)
            let dofs = [e.checked_sub(1), Some(e)];
            for (a, da) in dofs.iter().enumerate() {
                for (b, db) in dofs.iter().enumerate() {
                    if let (Some(i), Some(j)) = (da, db) {
                        kt.push(Triplet::new(*i, *j, if a == b { k } else { -k }));
                        mt.push(Triplet::new(*i, *j, if a == b { 2.0 * m } else { m }));
                    }
                }
            }
        }
        let sparse = |t: &[Triplet<usize, usize, f64>]| SparseColMat::try_new_from_triplets(n, n, t).unwrap();
        (sparse(&kt), sparse(&mt))
    }

    /// On a tapered bar (coupled M, no closed form) the sparse method equals the dense one to 1e-10; on the
    /// uniform bar the first eigenvalue is the clamped–free rod's (π/2)² E/(ρL²) to 1e-4 (the consistent-mass
    /// discretisation error at 150 elements is ≈ 1e-5).
    #[test]
    fn subspace_iteration_equals_dense_on_a_coupled_problem() {
        let n = 150;
        let (kk, mm) = bar(n, 0.5);
        let dense = lowest_modes(&kk, &mm, &ModalOptions { modes: 6, dense_limit: n, ..ModalOptions::default() });
        let sparse = lowest_modes(&kk, &mm, &ModalOptions { modes: 6, dense_limit: 1, ..ModalOptions::default() });
        let (dense, sparse) = (dense.unwrap(), sparse.unwrap());
        assert_eq!(dense.method, EigenMethod::Dense);
        println!("tapered bar: {:?}", sparse.method);
        assert!(matches!(sparse.method, EigenMethod::SubspaceIteration { .. }));
        for (a, b) in dense.eigenvalues.iter().zip(&sparse.eigenvalues) {
            assert!((a - b).abs() < 1e-10 * a.abs(), "{a} vs {b}");
        }
        let (ku, mu) = bar(n, 0.0);
        let uniform = lowest_modes(&ku, &mu, &ModalOptions { modes: 1, ..ModalOptions::default() }).unwrap();
        let exact = (std::f64::consts::PI / 2.0).powi(2);
        assert!((uniform.eigenvalues[0] / exact - 1.0).abs() < 1e-4, "{} vs {exact}", uniform.eigenvalues[0]);
    }

    #[test]
    fn a_mass_matrix_that_is_not_positive_definite_is_an_error() {
        let (kk, _) = chain(5, 1.0, 1.0, true);
        let (_, zero_mass) = chain(5, 1.0, 0.0, true);
        let err = lowest_modes(&kk, &zero_mass, &ModalOptions::default()).unwrap_err();
        assert!(err.to_string().contains("mass matrix is not positive definite"), "{err}");
    }
}
