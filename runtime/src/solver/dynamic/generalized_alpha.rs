//! Implicit generalized-α (Chung & Hulbert 1993, J. Appl. Mech. 60:371) for the nonlinear reduced equations,
//! with the elastic and external forces averaged (ARCHITECTURE.md §12.2):
//!
//! M [(1−α_m) a₁ + α_m a₀] + C [(1−α_f) v₁ + α_f v₀] + (1−α_f) Q(q₁) + α_f Q(q₀) = (1−α_f) F(t₁) + α_f F(t₀),
//! q₁ = q₀ + h v₀ + h² [(½ − β) a₀ + β a₁],   v₁ = v₀ + h [(1−γ) a₀ + γ a₁],
//!
//! α_m = (2ρ∞ − 1)/(ρ∞ + 1), α_f = ρ∞/(ρ∞ + 1), γ = ½ − α_m + α_f, β = ¼ (1 − α_m + α_f)². Newton in q₁ with
//! the iteration matrix S = (1−α_m)/(β h²) M + (1−α_f) γ/(β h) C + (1−α_f) K(q₁), assembled into one fixed
//! pattern (K's ∪ M's) so that the sparse Cholesky's symbolic analysis is done once for the whole run. With
//! ρ∞ = 1 (α_m = α_f = ½, β = ¼, γ = ½) this is the trapezoidal rule, which conserves the energy of a linear
//! system and satisfies ΔT + ½(Q₀ + Q₁)·Δq = ½(F₀ + F₁)·Δq exactly for a nonlinear one.

use faer::sparse::{SparseColMat, Triplet};

use super::system::{DynamicOptions, DynamicState, DynamicStats, Parts, StepFailure, Stepper, norm, times};
use crate::error::{Error, Result};
use crate::solver::linear::TangentSolver;

/// α_m, α_f, β, γ of generalized-α for a spectral radius ρ∞ at infinite frequency.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlphaCoefficients {
    /// α_m.
    pub alpha_m: f64,
    /// α_f.
    pub alpha_f: f64,
    /// β.
    pub beta: f64,
    /// γ.
    pub gamma: f64,
}

impl AlphaCoefficients {
    /// Chung & Hulbert's optimal choice for `rho_inf` (0 ≤ ρ∞ ≤ 1): second order, unconditionally stable,
    /// high-frequency dissipation maximal for the given low-frequency dissipation.
    pub fn from_rho_inf(rho_inf: f64) -> Self {
        let alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
        let alpha_f = rho_inf / (rho_inf + 1.0);
        let gamma = 0.5 - alpha_m + alpha_f;
        let beta = 0.25 * (1.0 - alpha_m + alpha_f).powi(2);
        AlphaCoefficients { alpha_m, alpha_f, beta, gamma }
    }
}

/// The stepper: coefficients, the union pattern of S with the positions of K's and M's entries in it, and the
/// reused sparse solver.
pub(super) struct GeneralizedAlpha<'a> {
    parts: Parts<'a>,
    c: AlphaCoefficients,
    options: DynamicOptions,
    /// S's pattern (values overwritten every iteration).
    s: SparseColMat<usize, f64>,
    /// Position in `s` of each stored entry of K_r, of M_r and of K_r(reference).
    k_pos: Vec<usize>,
    m_pos: Vec<usize>,
    solver: TangentSolver,
}

/// The positions of `a`'s stored entries in `s` (whose pattern contains `a`'s).
fn positions(s: &SparseColMat<usize, f64>, a: &SparseColMat<usize, f64>) -> Vec<usize> {
    let (scp, sri) = (s.symbolic().col_ptr(), s.symbolic().row_idx());
    let (cp, ri) = (a.symbolic().col_ptr(), a.symbolic().row_idx());
    let mut out = Vec::with_capacity(ri.len());
    for j in 0..a.ncols() {
        let rows = &sri[scp[j]..scp[j + 1]];
        for &r in &ri[cp[j]..cp[j + 1]] {
            out.push(scp[j] + rows.binary_search(&r).unwrap_or(0)); // present: s is the union pattern
        }
    }
    out
}

impl<'a> GeneralizedAlpha<'a> {
    pub(super) fn new(parts: Parts<'a>, options: &DynamicOptions) -> Result<Self> {
        let reduced = parts.system.reduced;
        let k = reduced.evaluate(&reduced.reference_q(), true)?.1.ok_or_else(|| Error::InvalidModel {
            place: "reduced assembly".into(),
            message: "no tangent returned".into(),
        })?;
        let m = parts.system.mass;
        let mut triplets = Vec::with_capacity(k.val().len() + m.val().len());
        for a in [&k, m] {
            let (cp, ri) = (a.symbolic().col_ptr(), a.symbolic().row_idx());
            for j in 0..a.ncols() {
                for &r in &ri[cp[j]..cp[j + 1]] {
                    triplets.push(Triplet::new(r, j, 1.0));
                }
            }
        }
        let s = SparseColMat::try_new_from_triplets(k.nrows(), k.ncols(), &triplets)
            .map_err(|e| Error::InvalidModel { place: "iteration matrix".into(), message: format!("{e:?}") })?;
        let (k_pos, m_pos) = (positions(&s, &k), positions(&s, m));
        Ok(GeneralizedAlpha {
            parts,
            c: AlphaCoefficients::from_rho_inf(options.rho_inf),
            options: *options,
            s,
            k_pos,
            m_pos,
            solver: TangentSolver::default(),
        })
    }

    /// S = cm M + cc C + ck K into `self.s` (C = α M + β K0: K0 shares K's pattern).
    fn iteration_matrix(&mut self, k: &SparseColMat<usize, f64>, cm: f64, cc: f64, ck: f64) {
        let (alpha, beta) = self.parts.system.rayleigh;
        let values = self.s.val_mut();
        values.iter_mut().for_each(|v| *v = 0.0);
        for (&p, &v) in self.k_pos.iter().zip(k.val()) {
            values[p] += ck * v;
        }
        for (&p, &v) in self.m_pos.iter().zip(self.parts.system.mass.val()) {
            values[p] += (cm + cc * alpha) * v;
        }
        if let Some(k0) = &self.parts.stiffness0 {
            for (&p, &v) in self.k_pos.iter().zip(k0.val()) {
                values[p] += cc * beta * v;
            }
        }
    }
}

impl Stepper for GeneralizedAlpha<'_> {
    fn step(&mut self, s0: &DynamicState, h: f64, stats: &mut DynamicStats) -> Result<DynamicState, StepFailure> {
        let AlphaCoefficients { alpha_m: am, alpha_f: af, beta, gamma } = self.c;
        let n = s0.q.len();
        let external = (self.parts.system.force)(s0.time + h);
        let fbar: Vec<f64> = (0..n).map(|i| (1.0 - af) * external[i] + af * s0.external[i]).collect();
        // Predictor: constant acceleration.
        let mut a1 = s0.a.clone();
        let mut q1: Vec<f64> = (0..n).map(|i| s0.q[i] + h * s0.v[i] + 0.5 * h * h * s0.a[i]).collect();
        let m = self.parts.system.mass;
        let (cm, cc) = ((1.0 - am) / (beta * h * h), (1.0 - af) * gamma / (beta * h));
        let mut first = None;
        for iteration in 0..=self.options.max_iterations {
            let v1: Vec<f64> = (0..n).map(|i| s0.v[i] + h * ((1.0 - gamma) * s0.a[i] + gamma * a1[i])).collect();
            let (internal, k) = match self.parts.evaluate(&q1, true, stats) {
                Ok((f, Some(k))) => (f, k),
                Ok((_, None)) => return Err(StepFailure("no tangent returned".into())),
                Err(e) => return Err(StepFailure(e.to_string())),
            };
            let abar: Vec<f64> = (0..n).map(|i| (1.0 - am) * a1[i] + am * s0.a[i]).collect();
            let vbar: Vec<f64> = (0..n).map(|i| (1.0 - af) * v1[i] + af * s0.v[i]).collect();
            let inertia = times(m, &abar);
            let damping = self.parts.damping_times(&vbar);
            let qbar: Vec<f64> = (0..n).map(|i| (1.0 - af) * internal[i] + af * s0.internal[i]).collect();
            let residual: Vec<f64> = (0..n).map(|i| inertia[i] + damping[i] + qbar[i] - fbar[i]).collect();
            let r = norm(&residual);
            if !r.is_finite() {
                return Err(StepFailure("non-finite residual".into()));
            }
            let scale = norm(&inertia).max(norm(&qbar)).max(norm(&fbar)).max(norm(&damping)).max(f64::MIN_POSITIVE);
            // The round-off floor of the elastic force: ε ‖ |K| |q| ‖ (as the static solver's).
            let mut row = vec![0.0f64; n];
            add_times_abs(&mut row, &k, &q1);
            let floor = 16.0 * f64::EPSILON * (1.0 - af) * norm(&row);
            if r <= self.options.tolerance * scale || r <= floor {
                return Ok(DynamicState { time: s0.time + h, q: q1, v: v1, a: a1, internal, external });
            }
            let r0 = *first.get_or_insert(r);
            if iteration == self.options.max_iterations {
                return Err(StepFailure(format!(
                    "Newton did not converge in {} iterations (residual {r:.3e}, needed {:.3e})",
                    self.options.max_iterations,
                    self.options.tolerance * scale
                )));
            }
            if r > 1e8 * r0 {
                return Err(StepFailure(format!("Newton diverged (residual {r:.3e} from {r0:.3e})")));
            }
            self.iteration_matrix(&k, cm, cc, 1.0 - af);
            let rhs: Vec<f64> = residual.iter().map(|x| -x).collect();
            let start = std::time::Instant::now();
            self.solver.reset_preference();
            let solved = self.solver.solve(&self.s, &rhs);
            stats.timing.factorisation_s += start.elapsed().as_secs_f64();
            stats.newton_iterations += 1;
            stats.timing.newton_iterations += 1;
            let delta = match solved {
                Ok(d) => d,
                Err(crate::solver::linear::SolveFailure::Singular(why)) => {
                    return Err(StepFailure(format!("singular iteration matrix: {why}")));
                }
            };
            for i in 0..n {
                q1[i] += delta[i];
                a1[i] += delta[i] / (beta * h * h);
            }
        }
        Err(StepFailure("Newton did not converge".into()))
    }
}

/// out += |A| |x|.
fn add_times_abs(out: &mut [f64], a: &SparseColMat<usize, f64>, x: &[f64]) {
    let (cp, ri, v) = (a.symbolic().col_ptr(), a.symbolic().row_idx(), a.val());
    for (j, &xj) in x.iter().enumerate().take(a.ncols()) {
        for p in cp[j]..cp[j + 1] {
            out[ri[p]] += (v[p] * xj).abs();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Chung & Hulbert (1993) eq. (25): ρ∞ = 1 is the trapezoidal rule; ρ∞ = 0 annihilates the highest mode
    /// (α_m = −1, α_f = 0, γ = 3/2, β = 1).
    #[test]
    fn coefficients_of_the_limits() {
        let c = AlphaCoefficients::from_rho_inf(1.0);
        assert_eq!((c.alpha_m, c.alpha_f, c.beta, c.gamma), (0.5, 0.5, 0.25, 0.5));
        let c = AlphaCoefficients::from_rho_inf(0.0);
        assert_eq!((c.alpha_m, c.alpha_f, c.beta, c.gamma), (-1.0, 0.0, 1.0, 1.5));
    }
}
