//! Static equilibrium Q_r(q) = λ F_r by Newton–Raphson in reduced coordinates, with load stepping and step
//! cutting.
//!
//! The load factor λ goes from 0 to 1 in `load_steps` equal increments (the grid λ_i = i / load_steps is always
//! hit exactly). Each increment is a Newton solve of R(q, λ) = Q_r(q) − λ F_r = 0 from the last converged state
//! with the sparse tangent K_r (Cholesky, sparse LU when Cholesky fails). A diverging attempt restores the last
//! converged state and halves the increment (at most `max_cuts` halvings below the nominal increment); after two
//! successes at a reduced increment it is doubled again.
//!
//! The solve times itself ([`SolveTiming`]): element kernel calls, assembly, factorisation + solve of the tangent
//! system, and the rest, with a few clock reads per Newton iteration (none per element), so that a user sees
//! where the time of a solve goes without a profiler.

use std::time::Instant;

use faer::sparse::SparseColMatRef;

use super::linear::{LinearSolver, SolveFailure, TangentSolver};
use crate::error::Error;
use crate::model::{AssemblyBuffers, ReducedModel};

/// Options of [`solve_static`].
#[derive(Clone, Debug)]
pub struct StaticOptions {
    /// Number of equal load increments from λ = 0 to 1 (≥ 1; default 10, as `analysis.load_steps` in scenes).
    pub load_steps: usize,
    /// Newton iterations allowed per increment before it counts as diverged (default 25).
    pub max_iterations: usize,
    /// Residual test ‖R‖ ≤ tol · max(‖λ F_r‖, ‖Q_r‖, tiny) (default 1e-9).
    pub residual_tolerance: f64,
    /// Increment test ‖Δq‖ ≤ tol · ‖q − q_ref‖ + round-off floor (default 1e-10).
    pub increment_tolerance: f64,
    /// Halvings of a load increment allowed before giving up (default 8: down to 1/256 of the nominal).
    pub max_cuts: usize,
    /// Cholesky backend of the tangent solves (default [`LinearSolver::Auto`]: banded for narrow bands).
    pub linear_solver: LinearSolver,
    /// Start each load step's Newton iteration from the secant extrapolation of the last two converged states,
    /// q_n + (λ − λ_n)/(λ_n − λ_{n−1}) (q_n − q_{n−1}), instead of q_n (default true: the start guess does not
    /// change what equilibrium is accepted, only how many iterations reach it; docs/performance.md, "Iteration
    /// count", has what it saves).
    pub extrapolate: bool,
    /// Modified Newton: keep the factorised tangent for the next correction while an iteration reduces the
    /// residual to at most this fraction of the previous one (‖R_{k+1}‖ ≤ ρ ‖R_k‖), evaluating only the element
    /// forces meanwhile; otherwise, and at the start of every load step, a fresh tangent is evaluated and
    /// factorised. 0 (default) is full Newton: force and tangent in every iteration. In [0, 1); docs/performance.md
    /// ("Modified Newton") has what it saves where.
    pub reuse_tangent: f64,
}

impl Default for StaticOptions {
    fn default() -> Self {
        Self {
            load_steps: 10,
            max_iterations: 25,
            residual_tolerance: 1e-9,
            increment_tolerance: 1e-10,
            max_cuts: 8,
            linear_solver: LinearSolver::Auto,
            extrapolate: true,
            reuse_tangent: 0.0,
        }
    }
}

/// One converged load increment.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticStep {
    /// Load factor λ reached.
    pub load_factor: f64,
    /// Newton iterations of the successful attempt.
    pub iterations: usize,
    /// Final residual ‖Q_r − λ F_r‖₂ (absolute, force units).
    pub residual: f64,
}

/// One Newton attempt of a load increment, for the `newton_history` diagnostic: the residual norms
/// ‖Q_r − λ F_r‖₂ at the start and after every iteration (absolute, force units).
#[derive(Clone, Debug, PartialEq)]
pub struct NewtonAttempt {
    /// Load factor λ the attempt aimed at.
    pub load_factor: f64,
    /// ‖R‖ at the start of the attempt, then after each Newton iteration.
    pub residuals: Vec<f64>,
    /// Whether the attempt converged (a failed one was followed by a halved increment).
    pub converged: bool,
}

/// Where the wall time of one [`solve_static`] call went, in seconds. The phases are disjoint and
/// `kernel_s + assembly_s + factorisation_s + other_s = total_s`. Measured with `Instant` around whole blocks
/// (an assembly pass, a batch of kernel calls, a linear solve); the only non-deterministic part of a solution.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolveTiming {
    /// Element kernel calls: elastic force + Jacobian of every element.
    pub kernel_s: f64,
    /// Reduced assembly around the kernel calls: e = T q + e_p, gathering element coordinates, checking element
    /// results, reducing (Tᵀ f, T_eᵀ K_e T_e) and scattering them into Q_r and K_r.
    pub assembly_s: f64,
    /// Tangent solves: banded or sparse Cholesky (ordering and symbolic analysis once, numeric every iteration)
    /// or the LU fallback, triangular solves, iterative refinement and the backward-error check.
    pub factorisation_s: f64,
    /// The part of `factorisation_s` after the factorisations: triangular solves, iterative refinement and the
    /// backward-error check.
    pub solve_s: f64,
    /// The rest: residuals and norms, convergence tests, load stepping, copies.
    pub other_s: f64,
    /// The whole solve.
    pub total_s: f64,
    /// Newton iterations (= tangent solves attempted), as [`StaticSolution::newton_iterations`].
    pub newton_iterations: usize,
    /// Assemblies (force + tangent): one per Newton iteration plus one at the start of every attempt (a load
    /// step or a retry after a cut); with [`StaticOptions::reuse_tangent`], one per fresh tangent.
    pub evaluations: usize,
    /// Force-only assemblies (modified Newton, [`StaticOptions::reuse_tangent`]; 0 in full Newton). Their kernel
    /// and assembly time is in `kernel_s` and `assembly_s`.
    pub force_evaluations: usize,
    /// Factorisations of the tangent (Cholesky and LU); fewer than the iterations under modified Newton.
    pub factorisations: usize,
    /// Newton iterations that reused the last factorisation (modified Newton).
    pub reused_factorisations: usize,
    /// Threads the element assembly was split between at most (results do not depend on it).
    pub threads: usize,
    /// The Cholesky backend that factorised the tangent: `banded` or `sparse`, with `+lu` when the sparse LU
    /// fallback ran (an indefinite tangent); empty when nothing was solved.
    pub linear_solver: &'static str,
    /// Half-bandwidth of the banded Cholesky after its ordering (0 for the sparse one).
    pub bandwidth: usize,
}

impl SolveTiming {
    /// Kernel seconds per assembly (force + tangent of every element once).
    pub fn kernel_s_per_evaluation(&self) -> f64 {
        self.kernel_s / self.evaluations.max(1) as f64
    }
}

/// Result of [`solve_static`].
#[derive(Clone, Debug)]
pub struct StaticSolution {
    /// Equilibrium reduced coordinates at λ = 1 (raw: `ReducedModel::raw_coordinates`).
    pub q: Vec<f64>,
    /// Newton iterations in total, including those of failed (cut) attempts.
    pub newton_iterations: usize,
    /// Converged increments in order (cut increments appear as extra, smaller steps).
    pub steps: Vec<StaticStep>,
    /// Number of increment halvings performed.
    pub cuts: usize,
    /// Every Newton attempt in order, converged and cut ones, with its residual norms.
    pub history: Vec<NewtonAttempt>,
    /// Where the time went.
    pub timing: SolveTiming,
}

/// Running totals of the timed phases of a solve (kernel, assembly, factorisation + solve).
#[derive(Default)]
struct Clock {
    kernel_s: f64,
    assembly_s: f64,
    factorisation_s: f64,
    evaluations: usize,
    force_evaluations: usize,
    /// Iterations whose correction reused the last factorisation.
    reused: usize,
}

/// Why one Newton attempt failed.
struct Failure {
    iterations: usize,
    reason: String,
    /// No point in cutting (singular tangent at the reference state, invalid model).
    fatal: Option<Error>,
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// The round-off floor of a residual at `q` with tangent `k`: ε ‖ |K| |q| ‖₂. The element forces are sums of
/// terms of the size of K q (stiffness times coordinates, positions included), so they cannot be computed more
/// accurately than this; a residual below it is equilibrium to working precision (the state is an exact
/// equilibrium of a load perturbed by less than the floor). Thin or short elements (l_e/h ≪ 1: axial
/// stiffness E A / l_e against a bending load) raise it far above `tol · ‖F‖`.
fn roundoff_floor(k: SparseColMatRef<'_, usize, f64>, q: &[f64]) -> f64 {
    let (ri, v) = (k.symbolic().row_idx(), k.val());
    let mut row = vec![0.0f64; k.nrows()];
    for (c, qj) in k.symbolic().col_ptr().windows(2).zip(q) {
        for (&i, &kij) in ri[c[0]..c[1]].iter().zip(&v[c[0]..c[1]]) {
            row[i] += (kij * qj).abs();
        }
    }
    f64::EPSILON * norm(&row)
}

/// Solves Q_r(q) = F_r (λ = 1) from the reference configuration.
///
/// Convergence of an increment: the residual test **and** the increment test (see [`StaticOptions`]); once the
/// Newton correction is at round-off level (‖Δq‖ ≤ 100 ε ‖q‖) the residual test is waived, since the residual
/// cannot be computed more accurately than that (tiny loads on stiff models).
///
/// Errors: [`Error::NoConvergence`] with the load factor of the failed attempt and the reason (iteration limit
/// with the residual history, divergence, singular tangent, non-finite element forces; once the step cuts are
/// exhausted, also the last converged load factor);
/// "tangent stiffness is singular at load factor 0 (is the model supported?)" when the reference tangent is
/// singular; [`Error::InvalidModel`] for inconsistent input.
pub fn solve_static(model: &ReducedModel, options: &StaticOptions) -> Result<StaticSolution, Error> {
    solve_static_checked(model, options, &mut |_, _| Ok(()))
}

/// [`solve_static`], calling `accept(q, λ)` on every converged increment (reduced coordinates, load factor):
/// an error it returns ends the solve (the pipeline's det F > 0 check of every accepted state).
pub fn solve_static_checked(
    model: &ReducedModel,
    options: &StaticOptions,
    accept: &mut dyn FnMut(&[f64], f64) -> Result<(), Error>,
) -> Result<StaticSolution, Error> {
    let opt = options;
    if opt.load_steps == 0 || opt.max_iterations == 0 {
        return Err(Error::InvalidModel {
            place: "static options".into(),
            message: "load_steps and max_iterations must be ≥ 1".into(),
        });
    }
    if !(0.0..1.0).contains(&opt.reuse_tangent) {
        return Err(Error::InvalidModel {
            place: "static options".into(),
            message: format!("reuse_tangent must be in [0, 1), got {}", opt.reuse_tangent),
        });
    }
    if !(opt.residual_tolerance > 0.0 && opt.increment_tolerance > 0.0) {
        return Err(Error::InvalidModel {
            place: "static options".into(),
            message: "tolerances must be positive".into(),
        });
    }
    let start = Instant::now();
    let mut clock = Clock::default();
    let q_ref = model.reference_q();
    let mut q = q_ref.clone();
    // The last converged state before `q` and its load factor (for `extrapolate`).
    let mut previous: Option<(Vec<f64>, f64)> = None;
    let mut lambda = 0.0f64;
    let n_steps = opt.load_steps as f64;
    let mut level = 0usize;
    let mut successes_at_level = 0usize;
    let mut solver = TangentSolver::new(opt.linear_solver);
    let mut buffers = model.buffers();
    let mut solution = StaticSolution {
        q: Vec::new(),
        newton_iterations: 0,
        steps: Vec::new(),
        cuts: 0,
        history: Vec::new(),
        timing: SolveTiming::default(),
    };
    while lambda < 1.0 {
        // Next grid point above λ, and the (possibly cut) increment.
        let next_grid = ((lambda * n_steps + 1e-9).floor() + 1.0) / n_steps;
        let increment = 1.0 / n_steps / (1u64 << level.min(62)) as f64;
        let mut target = lambda + increment;
        if target >= next_grid - 1e-9 * increment {
            target = next_grid;
        }
        let target = target.min(1.0);
        solver.reset_preference();
        let at_reference = lambda == 0.0 && level == 0 && solution.steps.is_empty();
        let mut residuals = Vec::new();
        let start = match &previous {
            Some((q_prev, lambda_prev)) if opt.extrapolate && lambda > *lambda_prev => {
                let s = (target - lambda) / (lambda - lambda_prev);
                q.iter().zip(q_prev).map(|(a, b)| a + s * (a - b)).collect()
            }
            _ => q.clone(),
        };
        let mut work = Work { solver: &mut solver, buffers: &mut buffers, clock: &mut clock };
        let attempt = newton(model, &mut work, &start, &q_ref, lambda, target, at_reference, opt, &mut residuals);
        solution.history.push(NewtonAttempt { load_factor: target, residuals, converged: attempt.is_ok() });
        match attempt {
            Ok((q_new, iterations, residual)) => {
                accept(&q_new, target)?;
                solution.newton_iterations += iterations;
                solution.steps.push(StaticStep { load_factor: target, iterations, residual });
                previous = Some((std::mem::replace(&mut q, q_new), lambda));
                lambda = target;
                if level > 0 {
                    successes_at_level += 1;
                    if successes_at_level >= 2 {
                        level -= 1;
                        successes_at_level = 0;
                    }
                }
            }
            Err(f) => {
                solution.newton_iterations += f.iterations;
                if let Some(e) = f.fatal {
                    return Err(e);
                }
                if level >= opt.max_cuts {
                    let reason = if opt.max_cuts > 0 {
                        format!("{} (after {} halvings of the load increment)", f.reason, level)
                    } else {
                        f.reason
                    };
                    // Where the solve got to: what a user needs to judge the failed load (too large, or a limit
                    // point of the structure between the last converged factor and the failed one).
                    let reason = format!(
                        "{reason}; the last converged load factor is {lambda:.6} ({:.1}% of the load carried)",
                        100.0 * lambda
                    );
                    return Err(Error::NoConvergence { load_factor: target, reason });
                }
                level += 1;
                successes_at_level = 0;
                solution.cuts += 1;
            }
        }
    }
    solution.q = q;
    let total_s = start.elapsed().as_secs_f64();
    let timed = clock.kernel_s + clock.assembly_s + clock.factorisation_s;
    let linear_solver = match (solver.backend(), solver.factorisations.1 > 0) {
        ("none", false) => "",
        ("none", true) => "lu",
        ("banded", true) => "banded+lu",
        ("sparse", true) => "sparse+lu",
        (backend, _) => backend,
    };
    solution.timing = SolveTiming {
        kernel_s: clock.kernel_s,
        assembly_s: clock.assembly_s,
        factorisation_s: clock.factorisation_s,
        solve_s: solver.seconds.1.min(clock.factorisation_s),
        other_s: (total_s - timed).max(0.0),
        total_s: total_s.max(timed),
        newton_iterations: solution.newton_iterations,
        evaluations: clock.evaluations,
        force_evaluations: clock.force_evaluations,
        factorisations: solver.factorisations.0 + solver.factorisations.1,
        reused_factorisations: clock.reused,
        threads: model.threads(),
        linear_solver,
        bandwidth: solver.bandwidth(),
    };
    Ok(solution)
}

/// What the Newton attempts of one solve share: the tangent solver (its ordering and analysis), the assembly
/// buffers and the clock.
struct Work<'w> {
    solver: &'w mut TangentSolver,
    buffers: &'w mut AssemblyBuffers,
    clock: &'w mut Clock,
}

/// One Newton attempt from `q0` (the state converged at load `lambda0`, or its extrapolation) to load `lambda`.
/// Ok((q, iterations, residual norm)); every residual norm evaluated is appended to `residuals`.
#[allow(clippy::too_many_arguments)]
fn newton(
    model: &ReducedModel,
    work: &mut Work,
    q0: &[f64],
    q_ref: &[f64],
    lambda0: f64,
    lambda: f64,
    at_reference: bool,
    opt: &StaticOptions,
    residuals: &mut Vec<f64>,
) -> Result<(Vec<f64>, usize, f64), Failure> {
    let f_ext = model.external_force();
    let load_norm = lambda * norm(f_ext);
    let scale_q = max_abs(q_ref).max(max_abs(q0));
    let mut q = q0.to_vec();
    let fail = |iterations: usize, reason: String| Failure { iterations, reason, fatal: None };
    // (residual R, ‖R‖, ‖Q_r‖); the tangent (when evaluated) stays in the buffers.
    type State = (Vec<f64>, f64, f64);
    let evaluate = |q: &[f64], tangent: bool, iterations: usize, work: &mut Work| -> Result<State, Failure> {
        let start = Instant::now();
        let mut kernel_s = 0.0;
        let evaluated = model.evaluate_into(q, tangent, work.buffers, &mut kernel_s);
        work.clock.kernel_s += kernel_s;
        work.clock.assembly_s += (start.elapsed().as_secs_f64() - kernel_s).max(0.0);
        if tangent {
            work.clock.evaluations += 1;
        } else {
            work.clock.force_evaluations += 1;
        }
        match evaluated {
            Ok(()) => {
                let qr = work.buffers.force();
                let qn = norm(qr);
                let r: Vec<f64> = qr.iter().zip(f_ext).map(|(a, f)| a - lambda * f).collect();
                let rn = norm(&r);
                if !rn.is_finite() {
                    return Err(fail(iterations, "non-finite residual".into()));
                }
                Ok((r, rn, qn))
            }
            Err(e @ Error::NonFinite { .. }) => Err(fail(iterations, e.to_string())),
            Err(e) => Err(Failure { iterations, reason: e.to_string(), fatal: Some(e) }),
        }
    };
    let (mut r, mut rn, qn) = evaluate(&q, true, 0, work)?;
    residuals.push(rn);
    let tiny = f64::MIN_POSITIVE;
    if rn <= opt.residual_tolerance * load_norm.max(qn).max(tiny) {
        return Ok((q, 0, rn));
    }
    let r_first = rn;
    let mut growth_streak = 0usize;
    let (mut last_correction, mut needed) = (f64::NAN, f64::NAN);
    // Modified Newton: the factor of the last tangent serves the next correction (set when the last iteration
    // contracted the residual by `reuse_tangent` or better).
    let reuse = opt.reuse_tangent > 0.0;
    let mut reuse_next = false;
    for it in 1..=opt.max_iterations {
        let mut rhs: Vec<f64> = r.iter().map(|x| -x).collect();
        let state_lambda = if it == 1 { lambda0 } else { lambda };
        let singular = |detail: &str| {
            if at_reference && it == 1 {
                let reason = format!(
                    "tangent stiffness is singular at load factor {state_lambda} (is the model supported? the \
                     tangent of the unloaded reference does not depend on the load)"
                );
                Failure {
                    iterations: it,
                    reason: reason.clone(),
                    fatal: Some(Error::NoConvergence {
                        load_factor: state_lambda,
                        reason: format!("{reason}; {detail}"),
                    }),
                }
            } else {
                fail(
                    it,
                    format!(
                        "tangent stiffness is singular ({detail}) in Newton iteration {it} at load factor \
                         {state_lambda}: a limit or bifurcation point (buckling, snap-through) or a load too large \
                         for the model"
                    ),
                )
            }
        };
        let reused = if reuse_next {
            let solve_start = Instant::now();
            let x = work.solver.solve_reused(model.tangent(work.buffers), &rhs);
            work.clock.factorisation_s += solve_start.elapsed().as_secs_f64();
            if x.is_some() {
                work.clock.reused += 1;
            } else {
                // No usable factor (the last solve fell back to LU, or the check failed): a fresh tangent at q.
                (r, rn, _) = evaluate(&q, true, it, work)?;
                rhs.iter_mut().zip(&r).for_each(|(b, x)| *b = -x);
            }
            x
        } else {
            None
        };
        let solved = match reused {
            Some(dq) => Ok(dq),
            None => {
                let solve_start = Instant::now();
                let solved = work.solver.solve_ref(model.tangent(work.buffers), &rhs);
                work.clock.factorisation_s += solve_start.elapsed().as_secs_f64();
                solved
            }
        };
        let dq = match solved {
            Ok(dq) => dq,
            Err(SolveFailure::Singular(detail)) => return Err(singular(&detail)),
        };
        // A correction many orders of magnitude larger than the model itself only comes from a (numerically)
        // singular tangent: zero-energy modes resolved by round-off.
        let step = max_abs(&dq);
        if scale_q > 0.0 && step > 1e8 * scale_q {
            let detail = format!("Newton correction {step:.1e} against coordinates of size {scale_q:.1e}");
            if at_reference && it == 1 {
                // The reference tangent factorised: either a zero-energy mode the support check did not see, or
                // a load so large that the first (linear) step throws the model 10⁸ times its own size away.
                let reason = format!(
                    "the first Newton correction at load factor {lambda} is {:.1e} times the model's size ({detail}): \
                     either the model is not fully supported (a free motion: check [[supports]]) or the load \
                     (‖λ F‖ = {:.3e} in reduced coordinates) is far too large for the model (check its magnitude and units)",
                    step / scale_q,
                    load_norm,
                );
                return Err(Failure {
                    iterations: it,
                    reason: reason.clone(),
                    fatal: Some(Error::NoConvergence { load_factor: lambda, reason }),
                });
            }
            return Err(singular(&detail));
        }
        q.iter_mut().zip(&dq).for_each(|(a, d)| *a += d);
        // Full Newton evaluates force and tangent at the new state; modified Newton the force first, and the
        // tangent only when the residual did not contract enough to keep the factor.
        let (mut r_new, mut rn_new, qn_new) = evaluate(&q, !reuse, it, work)?;
        reuse_next = reuse && rn_new <= opt.reuse_tangent * rn;
        residuals.push(rn_new);
        let res_ok = rn_new <= opt.residual_tolerance * load_norm.max(qn_new).max(tiny);
        let dq_norm = norm(&dq);
        let u: Vec<f64> = q.iter().zip(q_ref).map(|(a, b)| a - b).collect();
        let roundoff = 100.0 * f64::EPSILON * norm(&q) + tiny;
        let inc_ok = dq_norm <= opt.increment_tolerance * norm(&u) + roundoff;
        // Ill-conditioned models (thin beams: EA/EI ~ (L/h)²) have a residual floor set by round-off in the
        // element forces, above the relative residual tolerance. A tiny increment whose residual no longer falls
        // (Newton would halve it at least) is that floor: accept it.
        let at_floor = rn_new >= 0.5 * rn;
        if inc_ok && (res_ok || dq_norm <= roundoff || at_floor) {
            return Ok((q, it, rn_new));
        }
        // A residual at the round-off floor that stopped falling is equilibrium to working precision even when
        // the increment test cannot pass: the corrections are then round-off amplified by the tangent's
        // condition number (ARCHITECTURE.md §12, docs/validation.md "limits").
        if at_floor && rn_new <= roundoff_floor(model.tangent(work.buffers), &q) {
            return Ok((q, it, rn_new));
        }
        last_correction = dq_norm / norm(&u).max(tiny);
        needed = opt.residual_tolerance * load_norm.max(qn_new).max(tiny);
        if rn_new > 2.0 * rn {
            growth_streak += 1;
        } else {
            growth_streak = 0;
        }
        if growth_streak >= 4 || rn_new > 1e10 * r_first {
            return Err(fail(
                it,
                format!(
                    "Newton diverged in iteration {it}: the residual grew from {r_first:.1e} to {rn_new:.1e} \
                     (diverging)"
                ),
            ));
        }
        if reuse && !reuse_next {
            // The residual did not contract enough: a fresh tangent at q for the next correction.
            (r_new, rn_new, _) = evaluate(&q, true, it, work)?;
        }
        r = r_new;
        rn = rn_new;
    }
    let trend = if rn > r_first { "diverging: the residual grew" } else { "not converging" };
    Err(fail(
        opt.max_iterations,
        format!(
            "Newton did not converge in {} iterations (residual {r_first:.1e} → {rn:.1e}, {trend}): equilibrium \
             needs a residual ≤ {needed:.1e} (tolerance {:e} × the larger of the applied load and the elastic \
             force) and a last correction ≤ {:e} of the displacement; the last correction was {last_correction:.1e}",
            opt.max_iterations, opt.residual_tolerance, opt.increment_tolerance,
        ),
    ))
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::constraints::{DEFAULT_TOLERANCE, LinearConstraints, eliminate};
    use crate::kernel::test_spring::Spring;
    use crate::model::{ElementInstance, Model};

    /// Chain of springs (k_i, c) along x, node 0 fixed (if `supported`), tip load P.
    fn chain(ks: &[f64], c: f64, load: f64, supported: bool, break_at: f64) -> Model {
        let n = ks.len() + 1;
        let mut constraints = LinearConstraints::default();
        if supported {
            constraints.fix(0, 0.0, "support: node 0");
        }
        let mut external_force = vec![0.0; n];
        external_force[n - 1] = load;
        Model {
            n_coords: n,
            reference: (0..n).map(|i| i as f64).collect(),
            elements: ks
                .iter()
                .enumerate()
                .map(|(i, &k)| ElementInstance {
                    dofs: vec![i, i + 1],
                    params: vec![1.0, k, c, break_at],
                    kernel: Arc::new(Spring),
                    label: format!("spring {i}"),
                })
                .collect(),
            constraints,
            external_force,
        }
    }

    /// Root of k d + c d³ = t by bisection (monotone branch).
    fn stretch(k: f64, c: f64, t: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, 1e3);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if k * mid + c * mid * mid * mid > t {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    }

    fn solve(model: &Model, opt: &StaticOptions) -> Result<StaticSolution, Error> {
        let red = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE)?;
        let rm = ReducedModel::new(model, &red);
        solve_static(&rm, opt).map(|mut s| {
            s.q = rm.raw_coordinates(&s.q);
            s
        })
    }

    #[test]
    fn converges_to_the_analytic_answer() {
        let ks = [1.0, 2.0, 3.0, 4.0, 5.0];
        let (c, p) = (0.5, 3.0);
        let model = chain(&ks, c, p, true, f64::INFINITY);
        let opt = StaticOptions { load_steps: 4, ..Default::default() };
        let sol = solve(&model, &opt).unwrap();
        let mut x = 0.0;
        for (i, &k) in ks.iter().enumerate() {
            x += 1.0 + stretch(k, c, p);
            assert!((sol.q[i + 1] - x).abs() < 1e-10, "node {}: {} vs {x}", i + 1, sol.q[i + 1]);
        }
        let lf: Vec<f64> = sol.steps.iter().map(|s| s.load_factor).collect();
        assert_eq!(lf, vec![0.25, 0.5, 0.75, 1.0]);
        assert_eq!(sol.cuts, 0);
        assert!(sol.steps.iter().all(|s| s.iterations >= 1 && s.iterations <= 8), "{:?}", sol.steps);
        assert_eq!(sol.newton_iterations, sol.steps.iter().map(|s| s.iterations).sum::<usize>());
        // newton_history: one converged attempt per step, a start residual plus one per iteration, falling
        assert_eq!(sol.history.len(), 4);
        for (attempt, step) in sol.history.iter().zip(&sol.steps) {
            assert!(attempt.converged && attempt.load_factor == step.load_factor);
            assert_eq!(attempt.residuals.len(), step.iterations + 1);
            assert_eq!(attempt.residuals.last(), Some(&step.residual));
            assert!(attempt.residuals[0] > 1e6 * step.residual, "{attempt:?}");
        }
    }

    #[test]
    fn timing_phases_add_up() {
        let ks: Vec<f64> = (0..200).map(|i| 1.0 + (i % 5) as f64).collect();
        let model = chain(&ks, 0.5, 3.0, true, f64::INFINITY);
        let sol = solve(&model, &StaticOptions { load_steps: 3, ..Default::default() }).unwrap();
        let t = sol.timing;
        let phases = [t.kernel_s, t.assembly_s, t.factorisation_s, t.other_s];
        assert!(phases.iter().all(|&p| p >= 0.0 && p.is_finite()), "{t:?}");
        let timed = t.kernel_s + t.assembly_s + t.factorisation_s;
        assert!(timed <= t.total_s, "{t:?}");
        assert!((timed + t.other_s - t.total_s).abs() <= 1e-12 * t.total_s.max(1.0), "{t:?}");
        assert_eq!(t.newton_iterations, sol.newton_iterations);
        // one assembly per iteration plus one at the start of each of the 3 load steps
        assert_eq!(t.evaluations, sol.newton_iterations + 3);
    }

    #[test]
    fn zero_load_converges_immediately() {
        let model = chain(&[1.0, 1.0], 0.5, 0.0, true, f64::INFINITY);
        let sol = solve(&model, &StaticOptions::default()).unwrap();
        assert_eq!(sol.newton_iterations, 0);
        assert_eq!(sol.q, vec![0.0, 1.0, 2.0]);
    }

    #[test]
    fn softening_spring_fails_below_full_load() {
        // T(d) = d / (1 + d²) peaks at d = 1 with T_max = 0.5; P = 0.6 → λ* = 5/6.
        let model = chain(&[1.0], -1.0, 0.6, true, f64::INFINITY);
        let opt = StaticOptions { load_steps: 5, ..Default::default() };
        let lambda_star = 0.5 / 0.6;
        match solve(&model, &opt) {
            Err(Error::NoConvergence { load_factor, reason }) => {
                eprintln!("softening: failed at {load_factor}: {reason}");
                assert!(load_factor < 1.0 && load_factor > lambda_star - 1e-9, "{load_factor}");
                assert!(load_factor < lambda_star + 0.2 / 256.0 + 1e-9, "{load_factor}");
                // The reason names the last converged load factor: one increment (0.2 / 256) below the failed one.
                let reached = format!("the last converged load factor is {:.6}", load_factor - 0.2 / 256.0);
                assert!(reason.contains(&reached), "{reason}");
            }
            other => panic!("expected NoConvergence, got {other:?}"),
        }
    }

    #[test]
    fn step_cutting_recovers() {
        // Strongly stiffening spring: from d = 0, Newton at full load needs many iterations (it overshoots to
        // d = P/k and shrinks by ~2/3 per iteration); small increments converge quickly.
        let (k, c, p) = (1.0, 1.0, 100.0);
        let model = chain(&[k], c, p, true, f64::INFINITY);
        let opt = StaticOptions { load_steps: 1, max_iterations: 6, ..Default::default() };
        let sol = solve(&model, &opt).unwrap();
        assert!(sol.cuts > 0);
        assert!(sol.steps.len() > 1);
        assert_eq!(sol.steps.last().map(|s| s.load_factor), Some(1.0));
        assert!((sol.q[1] - 1.0 - stretch(k, c, p)).abs() < 1e-10);
        assert!(sol.newton_iterations > sol.steps.iter().map(|s| s.iterations).sum::<usize>());
        // the cut attempts are in the history, marked as failed, with at most max_iterations + 1 residuals
        assert_eq!(sol.history.iter().filter(|a| !a.converged).count(), sol.cuts);
        let failed = sol.history.iter().filter(|a| !a.converged);
        assert!(failed.clone().all(|a| (2..=7).contains(&a.residuals.len())), "{:?}", sol.history);
        assert_eq!(sol.history.iter().filter(|a| a.converged).count(), sol.steps.len());
        eprintln!("cutting: {} cuts, {} steps, {} iterations", sol.cuts, sol.steps.len(), sol.newton_iterations);
        // Without cuts the same problem fails at load factor 1.
        let opt = StaticOptions { max_cuts: 0, ..opt };
        match solve(&model, &opt) {
            Err(Error::NoConvergence { load_factor, reason }) => {
                assert_eq!(load_factor, 1.0);
                assert!(reason.contains("did not converge in 6 iterations"), "{reason}");
            }
            other => panic!("expected NoConvergence, got {other:?}"),
        }
    }

    #[test]
    fn unsupported_model_reports_singular_tangent() {
        // The free chain's tangent factorises in round-off; its first correction is then ~1e16 times the model's
        // size, which names both causes (a free motion or a far too large load) at the first increment.
        let model = chain(&[1.0, 2.0], 0.0, 1.0, false, f64::INFINITY);
        match solve(&model, &StaticOptions::default()) {
            Err(Error::NoConvergence { load_factor, reason }) => {
                let singular =
                    reason.contains("tangent stiffness is singular at load factor 0 (is the model supported?");
                let huge = reason.contains("not fully supported") && reason.contains("far too large");
                assert!(singular || huge, "{reason}");
                assert_eq!(load_factor, if singular { 0.0 } else { 0.1 }, "{reason}");
            }
            other => panic!("expected NoConvergence, got {other:?}"),
        }
    }

    #[test]
    fn non_finite_force_names_the_element() {
        // Linear springs that break (NaN) beyond d = 0.55; the load needs d = 1 in spring 1.
        let model = chain(&[4.0, 1.0], 0.0, 1.0, true, 0.55);
        match solve(&model, &StaticOptions { load_steps: 2, ..Default::default() }) {
            Err(Error::NoConvergence { load_factor, reason }) => {
                assert!(load_factor > 0.55 && load_factor <= 0.55 + 0.5 / 256.0 + 1e-12, "{load_factor}");
                assert!(reason.contains("non-finite elastic force in spring 1"), "{reason}");
            }
            other => panic!("expected NoConvergence, got {other:?}"),
        }
    }

    #[test]
    fn prescribed_displacement_without_load() {
        // Tip pulled to x = 2.5 (reference 2): both springs share the stretch 0.5 in proportion to compliance.
        let mut model = chain(&[1.0, 3.0], 0.0, 0.0, true, f64::INFINITY);
        model.constraints.fix(2, 2.5, "prescribed tip");
        let sol = solve(&model, &StaticOptions::default()).unwrap();
        // Series springs: force t = 0.5 / (1/1 + 1/3) = 0.375 → d0 = 0.375, d1 = 0.125.
        assert!((sol.q[1] - 1.375).abs() < 1e-12, "{}", sol.q[1]);
    }

    #[test]
    fn long_chain_is_fast() {
        let ks: Vec<f64> = (0..20_000).map(|i| 1.0 + (i % 7) as f64).collect();
        let model = chain(&ks, 0.3, 2.0, true, f64::INFINITY);
        let t0 = std::time::Instant::now();
        let sol = solve(&model, &StaticOptions { load_steps: 2, ..Default::default() }).unwrap();
        eprintln!("20k-spring chain: {:?}, {} iterations", t0.elapsed(), sol.newton_iterations);
        let tip: f64 = ks.iter().map(|&k| 1.0 + stretch(k, 0.3, 2.0)).sum();
        assert!((sol.q[ks.len()] - tip).abs() < 1e-8 * tip);
    }
}
