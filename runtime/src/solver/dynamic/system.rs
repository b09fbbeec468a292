//! The system a time integrator advances, its options and state, and the stepping driver shared by both
//! integrators: nominal steps t_k = k Δt (the last one shortened to end at `end_time`), halved substeps after a
//! failed step, outputs every `output_every` nominal steps.

use std::time::Instant;

use faer::prelude::*;
use faer::sparse::SparseColMat;
use faer::sparse::linalg::solvers::Llt;
use faer::{MatMut, Side};

use crate::error::{Error, Result};
use crate::model::ReducedModel;
use crate::solver::SolveTiming;

/// M_r q̈ + C q̇ + Q_r(q) = F_r(t) in the reduced coordinates of a [`ReducedModel`]: the constant reduced mass,
/// Rayleigh damping C = α M_r + β K_r(q_ref) and the external force as a function of time.
pub struct DynamicSystem<'a> {
    /// The elastic force Q_r and tangent K_r.
    pub reduced: &'a ReducedModel<'a>,
    /// M_r = Tᵀ M T (positive definite).
    pub mass: &'a SparseColMat<usize, f64>,
    /// F_r(t) = Tᵀ F(t).
    pub force: &'a dyn Fn(f64) -> Vec<f64>,
    /// Rayleigh α (1/s) and β (s).
    pub rayleigh: (f64, f64),
}

/// Options of the integrators.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicOptions {
    /// Simulated time, s.
    pub end_time: f64,
    /// Nominal step, s.
    pub time_step: f64,
    /// Outputs every this many nominal steps (and at 0 and at the end).
    pub output_every: usize,
    /// Generalized-α spectral radius at infinite frequency.
    pub rho_inf: f64,
    /// Newton iterations per step before it is halved (generalized-α).
    pub max_iterations: usize,
    /// Relative residual tolerance of a step's Newton iteration.
    pub tolerance: f64,
    /// Halvings of a failing step before the run gives up (generalized-α).
    pub max_cuts: usize,
}

impl Default for DynamicOptions {
    fn default() -> Self {
        DynamicOptions {
            end_time: 1.0,
            time_step: 1e-3,
            output_every: 1,
            rho_inf: 0.8,
            max_iterations: 25,
            tolerance: 1e-9,
            max_cuts: 10,
        }
    }
}

/// The state at one time: coordinates, velocity, (algorithmic) acceleration, and the elastic and external
/// forces there (generalized-α averages them).
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicState {
    /// t, s.
    pub time: f64,
    /// q.
    pub q: Vec<f64>,
    /// q̇.
    pub v: Vec<f64>,
    /// q̈ (generalized-α: the algorithmic acceleration).
    pub a: Vec<f64>,
    /// Q_r(q).
    pub internal: Vec<f64>,
    /// F_r(t).
    pub external: Vec<f64>,
}

/// What a run did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DynamicStats {
    /// Accepted steps (substeps of halved steps counted one by one).
    pub steps: usize,
    /// Halvings of a step after a failed Newton iteration.
    pub cuts: usize,
    /// Newton iterations (tangent solves) in total, including failed attempts.
    pub newton_iterations: usize,
    /// The smallest step taken, s.
    pub smallest_step: f64,
    /// Where the time went (kernel, assembly, factorisation + solve, other).
    pub timing: SolveTiming,
}

/// Called by the driver: on every accepted step (`prev` → `next`, for the work of the loads and a progress
/// display) and on every output state. An error ends the run.
pub trait DynamicObserver {
    /// An accepted step from `prev` to `next`.
    fn step(&mut self, prev: &DynamicState, next: &DynamicState) -> Result<()>;
    /// An output state (t = 0, every `output_every` nominal steps, the end).
    fn output(&mut self, state: &DynamicState) -> Result<()>;
}

/// Why one step failed (the driver halves it, or gives up).
pub(super) struct StepFailure(pub(super) String);

/// A one-step method: advances `state` by `h`.
pub(super) trait Stepper {
    /// The state after one step of length `h`, or why it failed.
    fn step(&mut self, state: &DynamicState, h: f64, stats: &mut DynamicStats) -> Result<DynamicState, StepFailure>;
}

/// Generalized-α (Chung & Hulbert 1993) from q0, q̇0 with Newton per step; see
/// `generalized_alpha`.
pub fn integrate_generalized_alpha(
    system: &DynamicSystem,
    q0: &[f64],
    v0: &[f64],
    options: &DynamicOptions,
    observer: &mut dyn DynamicObserver,
) -> Result<DynamicStats> {
    integrate(system, q0, v0, options, options.max_cuts, observer, |parts, _| {
        super::generalized_alpha::GeneralizedAlpha::new(parts, options)
    })
}

/// Central difference from q0, q̇0 with the consistent reduced mass; `budget_factor` is the blow-up test (see
/// `central_difference`). The caller checks the critical step first
/// ([`critical_time_step`](super::critical_time_step)).
pub fn integrate_central_difference(
    system: &DynamicSystem,
    q0: &[f64],
    v0: &[f64],
    options: &DynamicOptions,
    observer: &mut dyn DynamicObserver,
) -> Result<DynamicStats> {
    integrate(system, q0, v0, options, 0, observer, |parts, state| {
        Ok(super::central_difference::CentralDifference::new(parts, state))
    })
}

/// The run of either method: its parts and initial state, the stepper `method` makes of them, the march with up
/// to `max_cuts` halvings of a failed step, and the timing.
fn integrate<'a, S: Stepper>(
    system: &'a DynamicSystem<'a>,
    q0: &[f64],
    v0: &[f64],
    options: &DynamicOptions,
    max_cuts: usize,
    observer: &mut dyn DynamicObserver,
    method: impl FnOnce(Parts<'a>, &DynamicState) -> Result<S>,
) -> Result<DynamicStats> {
    let start = Instant::now();
    let mut stats = DynamicStats::default();
    let mut parts = Parts::new(system)?;
    let state = parts.initial_state(q0, v0, &mut stats)?;
    let mut stepper = method(parts, &state)?;
    march(&mut stepper, state, options, max_cuts, observer, &mut stats)?;
    stats.timing.total_s = start.elapsed().as_secs_f64();
    stats.timing.other_s =
        (stats.timing.total_s - stats.timing.kernel_s - stats.timing.assembly_s - stats.timing.factorisation_s)
            .max(0.0);
    Ok(stats)
}

/// What both integrators share: the system, the factorised mass, K_r at the reference (Rayleigh β), and the
/// timed evaluation of Q_r (and K_r).
pub(super) struct Parts<'a> {
    pub(super) system: &'a DynamicSystem<'a>,
    mass_factor: Llt<usize, f64>,
    /// K_r at the reference state when β > 0.
    pub(super) stiffness0: Option<SparseColMat<usize, f64>>,
}

impl<'a> Parts<'a> {
    fn new(system: &'a DynamicSystem<'a>) -> Result<Self> {
        let mass_factor = system.mass.sp_cholesky(Side::Lower).map_err(|e| Error::LinearAlgebra {
            context: "reduced mass matrix".into(),
            message: format!("not positive definite ({e:?}): every layer needs a positive density"),
        })?;
        let stiffness0 = if system.rayleigh.1 > 0.0 {
            Some(system.reduced.evaluate(&system.reduced.reference_q(), true)?.1.ok_or_else(|| {
                Error::InvalidModel { place: "reduced assembly".into(), message: "no tangent returned".into() }
            })?)
        } else {
            None
        };
        Ok(Parts { system, mass_factor, stiffness0 })
    }

    /// M_r⁻¹ b.
    pub(super) fn solve_mass(&self, b: &[f64]) -> Vec<f64> {
        let mut x = b.to_vec();
        let n = x.len();
        if n > 0 {
            self.mass_factor.solve_in_place(MatMut::from_column_major_slice_mut(&mut x, n, 1));
        }
        x
    }

    /// C v = α M v + β K0 v.
    pub(super) fn damping_times(&self, v: &[f64]) -> Vec<f64> {
        let (alpha, beta) = self.system.rayleigh;
        let mut out = vec![0.0; v.len()];
        if alpha > 0.0 {
            add_times(&mut out, alpha, self.system.mass, v);
        }
        if let Some(k0) = &self.stiffness0 {
            add_times(&mut out, beta, k0, v);
        }
        out
    }

    /// Q_r (and K_r) at q, timed into `stats`.
    pub(super) fn evaluate(
        &self,
        q: &[f64],
        tangent: bool,
        stats: &mut DynamicStats,
    ) -> Result<(Vec<f64>, Option<SparseColMat<usize, f64>>)> {
        let start = Instant::now();
        let mut kernel_s = 0.0;
        let out = self.system.reduced.evaluate_timed(q, tangent, &mut kernel_s);
        stats.timing.kernel_s += kernel_s;
        stats.timing.assembly_s += (start.elapsed().as_secs_f64() - kernel_s).max(0.0);
        stats.timing.evaluations += 1;
        out
    }

    /// The state at t = 0: q0, q̇0 and the acceleration of M q̈0 = F(0) − Q(q0) − C q̇0.
    fn initial_state(&mut self, q0: &[f64], v0: &[f64], stats: &mut DynamicStats) -> Result<DynamicState> {
        let internal = self.evaluate(q0, false, stats)?.0;
        let external = (self.system.force)(0.0);
        let damping = self.damping_times(v0);
        let rhs: Vec<f64> = (0..q0.len()).map(|i| external[i] - internal[i] - damping[i]).collect();
        let a = self.solve_mass(&rhs);
        if a.iter().any(|x| !x.is_finite()) {
            return Err(Error::NonFinite { place: "initial acceleration M⁻¹ (F(0) − Q(q0) − C q̇0)".into() });
        }
        Ok(DynamicState { time: 0.0, q: q0.to_vec(), v: v0.to_vec(), a, internal, external })
    }
}

/// out += c A x.
pub(super) fn add_times(out: &mut [f64], c: f64, a: &SparseColMat<usize, f64>, x: &[f64]) {
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    for (j, &xj) in x.iter().enumerate().take(a.ncols()) {
        if xj != 0.0 {
            for p in cp[j]..cp[j + 1] {
                out[ri[p]] += c * v[p] * xj;
            }
        }
    }
}

/// A x.
pub(super) fn times(a: &SparseColMat<usize, f64>, x: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.nrows()];
    add_times(&mut out, 1.0, a, x);
    out
}

/// Euclidean norm.
pub(super) fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// Runs nominal steps from t = 0 to `end_time`. A failed step is halved and retried from the last accepted
/// state, down to 2^-max_cuts of the nominal step; after two successes at a reduced step it is doubled again
/// (when that lands on the grid of the larger step). Every nominal grid time is hit exactly.
fn march(
    stepper: &mut dyn Stepper,
    mut state: DynamicState,
    options: &DynamicOptions,
    max_cuts: usize,
    observer: &mut dyn DynamicObserver,
    stats: &mut DynamicStats,
) -> Result<()> {
    let (end, dt) = (options.end_time, options.time_step);
    let ratio = end / dt;
    let nominal = if (ratio - ratio.round()).abs() <= 1e-9 * ratio.max(1.0) { ratio.round() } else { ratio.ceil() };
    let nominal = (nominal as usize).max(1);
    let grid = |k: usize| if k >= nominal { end } else { k as f64 * dt };
    stats.smallest_step = f64::INFINITY;
    observer.output(&state)?;
    let ticks = 1u64 << max_cuts;
    let mut level = 0usize;
    for k in 1..=nominal {
        let (t0, t1) = (grid(k - 1), grid(k));
        let h_nominal = t1 - t0;
        let mut done = 0u64;
        let mut successes = 0usize;
        while done < ticks {
            let size = (ticks >> level).min(ticks - done);
            let t_end = if done + size == ticks { t1 } else { t0 + h_nominal * ((done + size) as f64 / ticks as f64) };
            let h = t_end - state.time;
            match stepper.step(&state, h, stats) {
                Ok(mut next) => {
                    next.time = t_end;
                    observer.step(&state, &next)?;
                    state = next;
                    stats.steps += 1;
                    stats.smallest_step = stats.smallest_step.min(h);
                    done += size;
                    successes += 1;
                    if level > 0 && successes >= 2 && done % (ticks >> (level - 1)) == 0 {
                        level -= 1;
                        successes = 0;
                    }
                }
                Err(StepFailure(reason)) => {
                    if level >= max_cuts {
                        let reason = if max_cuts == 0 {
                            reason
                        } else {
                            format!(
                                "{reason} (the step was halved {max_cuts} times, down to {:.3e} s; analysis.max_cuts)",
                                h
                            )
                        };
                        return Err(Error::DynamicFailure { time: state.time, step: k, time_step: h, reason });
                    }
                    level += 1;
                    successes = 0;
                    stats.cuts += 1;
                }
            }
        }
        if k % options.output_every == 0 || k == nominal {
            observer.output(&state)?;
        }
    }
    Ok(())
}
