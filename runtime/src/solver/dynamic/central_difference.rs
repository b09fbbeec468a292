//! Explicit central difference (velocity form, ARCHITECTURE.md §12.2) with the consistent reduced mass
//! factorised once:
//!
//! v_{½} = v₀ + ½ h a₀,  q₁ = q₀ + h v_{½},  M a₁ = F(t₁) − Q(q₁) − C v_{½},  v₁ = v_{½} + ½ h a₁.
//!
//! Stable for h ≤ h_cr = (2/ω_max)(√(1 + ζ²) − ζ), ζ = ½(α/ω_max + β ω_max) the Rayleigh damping ratio of the
//! highest mode ([`critical_time_step`]: ω_max² the largest eigenvalue of (K_r, M_r) at the reference state —
//! dense up to [`DENSE_LIMIT`] dofs, power iteration beyond). The tangent stiffens as the body deforms (tension,
//! geometric stiffness), so the run also watches for blow-up: a kinetic energy above [`BLOW_UP_FACTOR`] times
//! the most the initial state and the loads can have supplied, T₀ + U₀ + ∫|F·q̇| dt, is an error naming the time
//! step, before any value becomes non-finite.

use faer::Side;
use faer::sparse::SparseColMat;

use super::system::{DynamicState, DynamicStats, Parts, StepFailure, Stepper, times};
use crate::error::{Error, Result};

/// Models with at most this many dofs get the exact largest eigenvalue (dense); larger ones a power iteration.
pub const DENSE_LIMIT: usize = 800;

/// A kinetic energy this many times the energy the initial state and the loads can have supplied is a blow-up.
pub const BLOW_UP_FACTOR: f64 = 100.0;

/// The critical step of central difference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CriticalStep {
    /// ω_max, rad/s.
    pub omega_max: f64,
    /// h_cr, s.
    pub time_step: f64,
    /// How ω_max was found: `"dense"` (exact) or `"power iteration"` (an estimate from below of ω_max, so h_cr
    /// may be slightly optimistic).
    pub method: &'static str,
}

/// h_cr of central difference for K_r (at the reference state), M_r and Rayleigh (α, β).
pub fn critical_time_step(
    k: &SparseColMat<usize, f64>,
    m: &SparseColMat<usize, f64>,
    rayleigh: (f64, f64),
) -> Result<CriticalStep> {
    let n = k.nrows();
    let (lambda, method) = if n <= DENSE_LIMIT {
        let (values, _) =
            crate::solver::modal::dense_pairs(&crate::solver::modal::to_dense(k), &crate::solver::modal::to_dense(m))?;
        (values.last().copied().unwrap_or(0.0), "dense")
    } else {
        (power_iteration(k, m)?, "power iteration")
    };
    let omega = lambda.max(0.0).sqrt();
    let zeta = 0.5 * (rayleigh.0 / omega + rayleigh.1 * omega);
    let time_step = if omega > 0.0 { 2.0 / omega * ((1.0 + zeta * zeta).sqrt() - zeta) } else { f64::INFINITY };
    Ok(CriticalStep { omega_max: omega, time_step, method })
}

/// The largest eigenvalue of (K, M) by power iteration on M⁻¹ K with the Rayleigh quotient, to a relative change
/// of 1e-10 or 5000 iterations.
fn power_iteration(k: &SparseColMat<usize, f64>, m: &SparseColMat<usize, f64>) -> Result<f64> {
    let llt = m.sp_cholesky(Side::Lower).map_err(|e| Error::LinearAlgebra {
        context: "critical time step".into(),
        message: format!("the reduced mass matrix is not positive definite ({e:?})"),
    })?;
    let n = k.nrows();
    let mut x: Vec<f64> = (0..n).map(|i| 1.0 + 0.1 * ((i * 7919) % 1013) as f64 / 1013.0).collect();
    let mut lambda = 0.0;
    for _ in 0..5000 {
        let kx = times(k, &x);
        let mx = times(m, &x);
        let rq = dot(&x, &kx) / dot(&x, &mx);
        let mut y = kx;
        faer::prelude::Solve::solve_in_place(&llt, faer::MatMut::from_column_major_slice_mut(&mut y, n, 1));
        let scale = y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if !(scale.is_finite() && scale > 0.0) {
            break;
        }
        x = y.iter().map(|v| v / scale).collect();
        let converged = (rq - lambda).abs() <= 1e-10 * rq.abs();
        lambda = rq;
        if converged {
            break;
        }
    }
    Ok(lambda)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The stepper, with the blow-up test's energy budget.
pub(super) struct CentralDifference<'a> {
    parts: Parts<'a>,
    /// T₀ + ∫|F·q̇| dt so far (U₀ = 0: the run starts at the reference).
    budget: f64,
}

impl<'a> CentralDifference<'a> {
    pub(super) fn new(parts: Parts<'a>, s0: &DynamicState) -> Self {
        let budget = 0.5 * dot(&s0.v, &times(parts.system.mass, &s0.v));
        CentralDifference { parts, budget }
    }
}

impl Stepper for CentralDifference<'_> {
    fn step(&mut self, s0: &DynamicState, h: f64, stats: &mut DynamicStats) -> Result<DynamicState, StepFailure> {
        let n = s0.q.len();
        let half: Vec<f64> = (0..n).map(|i| s0.v[i] + 0.5 * h * s0.a[i]).collect();
        let q1: Vec<f64> = (0..n).map(|i| s0.q[i] + h * half[i]).collect();
        let internal = self.parts.evaluate(&q1, false, stats).map_err(|e| StepFailure(e.to_string()))?.0;
        let external = (self.parts.system.force)(s0.time + h);
        let damping = self.parts.damping_times(&half);
        let rhs: Vec<f64> = (0..n).map(|i| external[i] - internal[i] - damping[i]).collect();
        let start = std::time::Instant::now();
        let a1 = self.parts.solve_mass(&rhs);
        stats.timing.factorisation_s += start.elapsed().as_secs_f64();
        let v1: Vec<f64> = (0..n).map(|i| half[i] + 0.5 * h * a1[i]).collect();
        self.budget += 0.5 * h * (dot(&s0.external, &s0.v).abs() + dot(&external, &v1).abs());
        let kinetic = 0.5 * dot(&v1, &times(self.parts.system.mass, &v1));
        if !kinetic.is_finite() || kinetic > BLOW_UP_FACTOR * self.budget.max(f64::MIN_POSITIVE) {
            return Err(StepFailure(format!(
                "central difference is unstable: the kinetic energy {kinetic:.3e} J exceeds {BLOW_UP_FACTOR} × the \
                 {:.3e} J the initial state and the loads can have supplied (the step is above the critical step \
                 of the deformed state; use a smaller analysis.time_step or integrator = \"generalized-alpha\")",
                self.budget
            )));
        }
        Ok(DynamicState { time: s0.time + h, q: q1, v: v1, a: a1, internal, external })
    }
}
