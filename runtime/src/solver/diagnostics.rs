//! Stability diagnostics of a solve: zero-energy modes of the reduced tangent at the reference state and a
//! condition estimate of the reduced tangent at the last converged state (the Newton residual history is
//! recorded by the static solver itself, [`NewtonAttempt`](super::NewtonAttempt)).
//!
//! Both are bounded in cost, whatever the model's size:
//!
//! * **Zero-energy modes** — the eigenvalues of K_r φ = λ M_r φ with λ ≤ τ = 10⁻¹⁰ λ_max (λ_max estimated from
//!   below by max K_ii/M_ii, a Rayleigh quotient): hourglass and spurious modes, mechanisms, and rigid-body modes
//!   the supports leave free, which are then subtracted. A static run uses the identity for M (no mass matrix is
//!   built); any positive definite M gives the same count of exact zeros.
//!   - Up to [`DIAGNOSTIC_DENSE_LIMIT`] dofs the count is the **inertia** of K_r − τM_r: by Sylvester's law of
//!     inertia the number of eigenvalues below τ equals the number of negative eigenvalues of the congruent block
//!     diagonal B of a pivoted L B Lᵀ factorisation (Bunch–Kaufman; 1 × 1 and 2 × 2 blocks). One dense
//!     factorisation, n³/3 flops, and the count is exact — no eigenvalue is computed. A backward-stable
//!     factorisation counts the eigenvalues of K − τM + δK with ‖δK‖ ~ nε‖K‖, far below τ's 10⁻¹⁰.
//!   - Beyond, the few lowest eigenvalues ([`lowest_modes`](super::lowest_modes)): one sparse factorisation of K_r − σM_r and a
//!     shift-invert subspace iteration on a block of ≈ 10 vectors to a relative tolerance of 1e-4; the count is
//!     then a lower bound when every computed eigenvalue is zero.
//! * **Condition estimate** — κ₁(K_r) = ‖K_r‖₁ ‖K_r⁻¹‖₁ with ‖K_r⁻¹‖₁ from Hager's estimator as refined by Higham
//!   (LAPACK's `dlacon`): one sparse factorisation (Cholesky, LU for an indefinite tangent) and at most ten
//!   solves. It is a lower bound of κ₁, usually within a factor of a few; K_r is taken as assembled (positions
//!   in metres, gradients dimensionless), so κ carries those scales.

use faer::prelude::*;
use faer::sparse::SparseColMat;
use faer::sparse::Triplet;
use faer::{Mat, Side};

use super::modal::{EigenMethod, ModalOptions, largest_diagonal_ratio, lowest_modes_cached, to_dense};
use super::sparse_cholesky::SymbolicCache;
use crate::error::{Error, Result};

/// Models up to this many dofs count zero-energy modes by the inertia of a dense factorisation, larger ones with
/// the sparse subspace iteration (kept low so that the diagnostic stays cheap next to the solve).
pub const DIAGNOSTIC_DENSE_LIMIT: usize = 300;

/// Modes computed beyond the free rigid-body ones when the subspace iteration counts zero-energy modes.
const EXTRA_MODES: usize = 2;

/// λ ≤ ZERO_TOLERANCE · λ_max counts as a zero eigenvalue (the eigensolver's default zero tolerance).
const ZERO_TOLERANCE: f64 = 1e-10;

/// How the zero-energy modes were counted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ZeroEnergyMethod {
    /// The inertia of a dense L B Lᵀ factorisation of K − τM (exact count).
    Inertia,
    /// The lowest eigenvalues, computed (or reused from a modal analysis).
    Eigenvalues(EigenMethod),
}

impl ZeroEnergyMethod {
    /// Name used in reports and JSON (`zero_energy_method`).
    pub fn name(&self) -> &'static str {
        match self {
            ZeroEnergyMethod::Inertia => "inertia",
            ZeroEnergyMethod::Eigenvalues(method) => method.name(),
        }
    }
}

/// Zero-energy modes of a reduced tangent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZeroEnergyModes {
    /// Zero (or negative) eigenvalues beyond the free rigid-body modes (hourglass, spurious modes, mechanisms).
    pub count: usize,
    /// False when every computed eigenvalue was zero: `count` is then a lower bound (never with the inertia).
    pub complete: bool,
    /// Rigid-body modes the supports leave free (subtracted).
    pub free_rigid_modes: usize,
    /// How they were counted.
    pub method: ZeroEnergyMethod,
}

/// Counts the zero-energy modes of tangent `k` (n × n, symmetric) against the mass `m` (`None`: identity), with
/// `free_rigid_modes` rigid-body modes expected to be free.
pub fn zero_energy_modes(
    k: &SparseColMat<usize, f64>,
    m: Option<&SparseColMat<usize, f64>>,
    free_rigid_modes: usize,
) -> Result<ZeroEnergyModes> {
    zero_energy_modes_cached(k, m, free_rigid_modes, &mut SymbolicCache::default())
}

/// [`zero_energy_modes`], a sparse factorisation reusing `cache`'s symbolic analysis of the same pattern.
pub(crate) fn zero_energy_modes_cached(
    k: &SparseColMat<usize, f64>,
    m: Option<&SparseColMat<usize, f64>>,
    free_rigid_modes: usize,
    cache: &mut SymbolicCache,
) -> Result<ZeroEnergyModes> {
    let n = k.nrows();
    let identity;
    let m = match m {
        Some(m) => m,
        None => {
            let t: Vec<Triplet<usize, usize, f64>> = (0..n).map(|i| Triplet::new(i, i, 1.0)).collect();
            identity = SparseColMat::try_new_from_triplets(n, n, &t)
                .map_err(|e| Error::InvalidModel { place: "diagnostics".into(), message: format!("{e:?}") })?;
            &identity
        }
    };
    if n <= DIAGNOSTIC_DENSE_LIMIT {
        let zero = eigenvalues_below_threshold(k, m)?;
        return Ok(ZeroEnergyModes {
            count: zero.saturating_sub(free_rigid_modes),
            complete: true,
            free_rigid_modes,
            method: ZeroEnergyMethod::Inertia,
        });
    }
    let wanted = (free_rigid_modes + EXTRA_MODES).min(n);
    let options = ModalOptions {
        modes: wanted,
        dense_limit: DIAGNOSTIC_DENSE_LIMIT,
        // Only zero or not is asked: a loose tolerance (a zero eigenvalue converges first, amplified by 1/|σ|).
        tolerance: 1e-4,
        max_iterations: 50,
        zero_tolerance: ZERO_TOLERANCE,
    };
    let modes = lowest_modes_cached(k, m, &[], &options, cache)?;
    let zero = modes.zero_modes + modes.negative_modes;
    Ok(ZeroEnergyModes {
        count: zero.saturating_sub(free_rigid_modes),
        complete: zero < wanted || wanted == n,
        free_rigid_modes,
        method: ZeroEnergyMethod::Eigenvalues(modes.method),
    })
}

/// The number of eigenvalues λ ≤ τ of K φ = λ M φ, τ = [`ZERO_TOLERANCE`] · max K_ii/M_ii: the non-positive
/// eigenvalues of the block diagonal of K − τM = P L B Lᵀ Pᵀ (Sylvester's law of inertia).
fn eigenvalues_below_threshold(k: &SparseColMat<usize, f64>, m: &SparseColMat<usize, f64>) -> Result<usize> {
    if [k, m].iter().any(|a| a.val().iter().any(|v| !v.is_finite())) {
        return Err(Error::NonFinite { place: "stiffness or mass matrix of the zero-energy count".into() });
    }
    let tau = ZERO_TOLERANCE * largest_diagonal_ratio(k, m);
    let (k, m) = (to_dense(k), to_dense(m));
    let shifted = Mat::<f64>::from_fn(k.nrows(), k.ncols(), |i, j| k[(i, j)] - tau * m[(i, j)]);
    let lblt = shifted.lblt(Side::Lower);
    let (d, s) = (lblt.B_diag(), lblt.B_subdiag());
    let n = k.nrows();
    let (mut count, mut i) = (0, 0);
    while i < n {
        if s[i] == 0.0 || i + 1 == n {
            count += usize::from(d[i] <= 0.0);
            i += 1;
        } else {
            count += non_positive_eigenvalues_2x2(d[i], s[i], d[i + 1]);
            i += 2;
        }
    }
    Ok(count)
}

/// The non-positive eigenvalues of the symmetric [[a, b], [b, c]]: their product is the determinant, their sum
/// the trace.
fn non_positive_eigenvalues_2x2(a: f64, b: f64, c: f64) -> usize {
    let (det, trace) = (a * c - b * b, a + c);
    if det < 0.0 {
        1
    } else if det == 0.0 {
        1 + usize::from(trace <= 0.0)
    } else if trace < 0.0 {
        2
    } else {
        0
    }
}

/// An estimate of the 1-norm condition number κ₁(K) = ‖K‖₁ ‖K⁻¹‖₁ (see the module documentation);
/// `f64::INFINITY` if K cannot be factorised (singular).
pub fn condition_estimate(k: &SparseColMat<usize, f64>) -> f64 {
    condition_estimate_cached(k, &mut SymbolicCache::default())
}

/// [`condition_estimate`], its Cholesky factorisation reusing `cache`'s symbolic analysis of the same pattern.
pub(crate) fn condition_estimate_cached(k: &SparseColMat<usize, f64>, cache: &mut SymbolicCache) -> f64 {
    let n = k.nrows();
    if n == 0 {
        return 1.0;
    }
    let (cp, v) = (k.symbolic().col_ptr(), k.val());
    let norm: f64 = (0..n).map(|j| v[cp[j]..cp[j + 1]].iter().map(|x| x.abs()).sum::<f64>()).fold(0.0, f64::max);
    if !norm.is_finite() {
        return f64::INFINITY;
    }
    let inverse_norm = match cache.cholesky(k) {
        true => inverse_norm_estimate(n, |x| cache.solve(x)),
        false => match k.sp_lu() {
            Ok(lu) => inverse_norm_estimate(n, |x| lu.solve(x)),
            Err(_) => return f64::INFINITY,
        },
    };
    let kappa = norm * inverse_norm;
    if kappa.is_finite() { kappa } else { f64::INFINITY }
}

/// ‖A⁻¹‖₁ of a symmetric A by Hager's method with Higham's safeguards, `solve(x)` = A⁻¹ x.
fn inverse_norm_estimate(n: usize, mut solve: impl FnMut(&Mat<f64>) -> Mat<f64>) -> f64 {
    let one_norm = |y: &Mat<f64>| (0..n).map(|i| y[(i, 0)].abs()).sum::<f64>();
    let mut x = Mat::<f64>::from_fn(n, 1, |_, _| 1.0 / n as f64);
    let mut estimate = 0.0f64;
    let mut last_j = usize::MAX;
    for _ in 0..5 {
        let y = solve(&x);
        let gamma = one_norm(&y);
        if !gamma.is_finite() {
            return f64::INFINITY;
        }
        if gamma <= estimate {
            break;
        }
        estimate = gamma;
        let sign = Mat::<f64>::from_fn(n, 1, |i, _| if y[(i, 0)] >= 0.0 { 1.0 } else { -1.0 });
        let z = solve(&sign); // Aᵀ = A
        let (j, zj) = (0..n).map(|i| (i, z[(i, 0)].abs())).fold((0, -1.0), |b, c| if c.1 > b.1 { c } else { b });
        let ztx: f64 = (0..n).map(|i| z[(i, 0)] * x[(i, 0)]).sum();
        if zj <= ztx || j == last_j {
            break;
        }
        last_j = j;
        x = Mat::<f64>::zeros(n, 1);
        x[(j, 0)] = 1.0;
    }
    // Higham's alternative vector catches the cases where the iteration stalls.
    let alt = Mat::<f64>::from_fn(n, 1, |i, _| {
        let s = if i % 2 == 0 { 1.0 } else { -1.0 };
        s * (1.0 + i as f64 / (n.max(2) - 1) as f64)
    });
    let alternative = 2.0 * one_norm(&solve(&alt)) / (3.0 * n as f64);
    estimate.max(alternative)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sparse(n: usize, entries: &[(usize, usize, f64)]) -> SparseColMat<usize, f64> {
        let t: Vec<_> = entries.iter().map(|&(i, j, v)| Triplet::new(i, j, v)).collect();
        SparseColMat::try_new_from_triplets(n, n, &t).unwrap()
    }

    /// The spring chain stiffness (n masses, unit springs; `fixed`: mass 0 tied to the ground).
    fn chain(n: usize, fixed: bool, broken: Option<usize>) -> SparseColMat<usize, f64> {
        let mut e = Vec::new();
        if fixed {
            e.push((0, 0, 1.0));
        }
        for i in 0..n - 1 {
            let k = if broken == Some(i) { 0.0 } else { 1.0 };
            e.extend([(i, i, k), (i + 1, i + 1, k), (i, i + 1, -k), (i + 1, i, -k)]);
        }
        sparse(n, &e)
    }

    /// κ₁ of the fixed chain, exactly: K⁻¹_ij = min(i, j) + 1, so ‖K⁻¹‖₁ = Σ_i (min(i, n−1) + 1) = n(n+1)/2 for
    /// the last column; ‖K‖₁ = 4. Hager's estimate finds it exactly here (a monotone inverse).
    #[test]
    fn condition_of_the_fixed_chain_is_exact() {
        for n in [5, 40, 400] {
            let kappa = condition_estimate(&chain(n, true, None));
            let exact = 4.0 * (n * (n + 1) / 2) as f64;
            assert!((kappa - exact).abs() <= 1e-9 * exact, "n = {n}: {kappa} vs {exact}");
        }
        // a diagonal matrix: max/min
        let d = sparse(3, &[(0, 0, 2.0), (1, 1, 1e-6), (2, 2, 5.0)]);
        assert!((condition_estimate(&d) / 5e6 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_singular_tangent_has_infinite_or_huge_condition() {
        let kappa = condition_estimate(&chain(10, false, None));
        assert!(kappa > 1e15, "{kappa}");
    }

    /// A free chain has one rigid mode: expected free, no zero-energy mode; a fixed chain with a broken spring
    /// has one mechanism; both with the dense and the sparse method, with and without mass.
    #[test]
    fn zero_energy_modes_count_mechanisms_not_free_rigid_modes() {
        for n in [20, 400] {
            let free = zero_energy_modes(&chain(n, false, None), None, 1).unwrap();
            assert_eq!((free.count, free.complete, free.free_rigid_modes), (0, true, 1), "n = {n}: {free:?}");
            let broken = zero_energy_modes(&chain(n, true, Some(n / 2)), None, 0).unwrap();
            assert_eq!((broken.count, broken.complete), (1, true), "n = {n}: {broken:?}");
            let mass = sparse(n, &(0..n).map(|i| (i, i, 2.5)).collect::<Vec<_>>());
            let broken = zero_energy_modes(&chain(n, true, Some(3)), Some(&mass), 0).unwrap();
            assert_eq!(broken.count, 1, "n = {n}: {broken:?}");
            let sound = zero_energy_modes(&chain(n, true, None), Some(&mass), 0).unwrap();
            assert_eq!((sound.count, sound.complete), (0, true), "n = {n}: {sound:?}");
            let expected = if n <= DIAGNOSTIC_DENSE_LIMIT { "inertia" } else { "shift-invert subspace iteration" };
            assert_eq!(sound.method.name(), expected);
        }
    }

    /// The inertia count against a spectrum known by construction: K = Q Λ Qᵀ with Q a Householder reflection
    /// (dense, so the factorisation pivots and forms 2 × 2 blocks), Λ holding exact zeros, negative eigenvalues
    /// (an unstable state counts too) and positive ones just above and below τ = 10⁻¹⁰ max K_ii. Exact count:
    /// the eigenvalues ≤ τ. A second Q and the mass M = 2.5 I (τ scales with 1/2.5, λ with 1/2.5: the same
    /// count) check that the count does not hinge on one factorisation's pivots.
    #[test]
    fn inertia_counts_the_eigenvalues_below_the_threshold() {
        let n = 40;
        let spectrum = |below: &[f64]| -> Vec<f64> {
            let mut l: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
            l[..below.len()].copy_from_slice(below);
            l
        };
        for (seed, m_scale) in [(1.0, 1.0), (3.7, 2.5)] {
            let v: Vec<f64> = (0..n).map(|i| (seed * (i as f64 + 1.0)).sin() + 0.3).collect();
            let vv: f64 = v.iter().map(|x| x * x).sum();
            let q = |i: usize, j: usize| f64::from(u8::from(i == j)) - 2.0 * v[i] * v[j] / vv;
            for (lambda, expected) in [
                (spectrum(&[0.0, 0.0, 0.0]), 3),
                (spectrum(&[-5.0, 0.0, -1e-3]), 3),
                (spectrum(&[-2.0, 1e-3]), 1),
                (spectrum(&[1e-13]), 1),
                (spectrum(&[]), 0),
            ] {
                let k: Vec<(usize, usize, f64)> = (0..n)
                    .flat_map(|i| (0..n).map(move |j| (i, j)))
                    .map(|(i, j)| (i, j, (0..n).map(|p| q(i, p) * lambda[p] * q(j, p)).sum::<f64>()))
                    .collect();
                let k = sparse(n, &k);
                let m = sparse(n, &(0..n).map(|i| (i, i, m_scale)).collect::<Vec<_>>());
                let tau = ZERO_TOLERANCE * largest_diagonal_ratio(&k, &m);
                assert!(1e-13 / m_scale < tau && tau < 1e-3 / m_scale, "τ = {tau}");
                let counted = zero_energy_modes(&k, Some(&m), 0).unwrap();
                assert_eq!((counted.count, counted.complete), (expected, true), "{:?}", &lambda[..3]);
                assert_eq!(counted.method, ZeroEnergyMethod::Inertia);
            }
        }
    }

    #[test]
    fn a_two_by_two_block_counts_by_determinant_and_trace() {
        assert_eq!(non_positive_eigenvalues_2x2(1.0, 2.0, 1.0), 1); // eigenvalues 3, −1
        assert_eq!(non_positive_eigenvalues_2x2(-1.0, 0.5, -1.0), 2);
        assert_eq!(non_positive_eigenvalues_2x2(1.0, 0.5, 1.0), 0);
        assert_eq!(non_positive_eigenvalues_2x2(1.0, 1.0, 1.0), 1); // 2, 0
        assert_eq!(non_positive_eigenvalues_2x2(-1.0, 1.0, -1.0), 2); // −2, 0
    }
}
