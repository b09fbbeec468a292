//! The energy balance of a dynamic run (ARCHITECTURE.md §12.2), per output state:
//!
//! * kinetic T = ½ q̇ᵀ M_r q̇;
//! * strain U(e) = Σ_elements U_e, **integrated from the kernels' forces** along the straight path from the
//!   reference: U(e) = ∫₀¹ Q(e₀ + s d) · d ds, d = e − e₀ (Q = ∂U/∂e is a gradient, so the path does not matter,
//!   and Q(e₀) = 0 on the stress-free reference). For St. Venant–Kirchhoff layers Q is a cubic polynomial in e,
//!   so two Gauss–Legendre points give U exactly; other laws use six points (an approximation, stated in the
//!   report). It is a function of the state alone — not the trapezoidal sum of the internal work, which
//!   generalized-α with ρ∞ = 1 would balance by construction.
//! * potential of gravity V = −F_gᵀ (e − e₀) (F_g the constant generalized gravity force);
//! * external work of the point loads (and moments) W = Σ_steps ½ (F(t₀) + F(t₁)) · Δe, the trapezoidal rule
//!   (exact for constant loads);
//! * damping dissipation D = Σ_steps Δqᵀ C (q̇₀ + q̇₁)/2.
//!
//! T + U + V − W + D stays at its initial value up to the integrator's error (and, with ρ∞ < 1, its numerical
//! dissipation).

use faer::sparse::SparseColMat;

use super::system::{DynamicState, add_times, times};
use crate::constraints::Reduction;
use crate::error::Result;
use crate::model::{Model, raw_internal_force};
use crate::problem::TimeFunction;

/// How the strain energy is integrated along the path from the reference.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StrainEnergyRule {
    /// Two Gauss–Legendre points: exact for St. Venant–Kirchhoff laws (Q cubic in e).
    Exact,
    /// Six Gauss–Legendre points: hyperelastic laws whose forces are not polynomial in e.
    SixPoint,
}

impl StrainEnergyRule {
    /// (s, w) on [0, 1].
    fn points(self) -> Vec<(f64, f64)> {
        let (x, w): (&[f64], &[f64]) = match self {
            StrainEnergyRule::Exact => (&[-0.577_350_269_189_625_8, 0.577_350_269_189_625_8], &[1.0, 1.0]),
            StrainEnergyRule::SixPoint => (
                &[
                    -0.932_469_514_203_152_1,
                    -0.661_209_386_466_264_5,
                    -0.238_619_186_083_196_9,
                    0.238_619_186_083_196_9,
                    0.661_209_386_466_264_5,
                    0.932_469_514_203_152_1,
                ],
                &[
                    0.171_324_492_379_170_4,
                    0.360_761_573_048_138_6,
                    0.467_913_934_572_691,
                    0.467_913_934_572_691,
                    0.360_761_573_048_138_6,
                    0.171_324_492_379_170_4,
                ],
            ),
        };
        x.iter().zip(w).map(|(x, w)| (0.5 * (x + 1.0), 0.5 * w)).collect()
    }

    /// How the report names it.
    pub fn name(self) -> &'static str {
        match self {
            StrainEnergyRule::Exact => "path integral of the element forces, 2 Gauss points (exact for svk)",
            StrainEnergyRule::SixPoint => "path integral of the element forces, 6 Gauss points (approximate)",
        }
    }
}

/// The energies at one output state, J.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnergySample {
    /// t, s.
    pub time: f64,
    /// T.
    pub kinetic: f64,
    /// U.
    pub strain: f64,
    /// V (gravity).
    pub potential: f64,
    /// W (point loads, moments).
    pub external_work: f64,
    /// D (Rayleigh damping).
    pub damping: f64,
}

impl EnergySample {
    /// T + U + V − W + D: constant for an exact solution.
    pub fn total(&self) -> f64 {
        self.kinetic + self.strain + self.potential - self.external_work + self.damping
    }
}

/// Accumulates the work of the loads and the damping over the steps and evaluates the energies of a state.
pub struct EnergyMeter<'a> {
    model: &'a Model,
    reduction: &'a Reduction,
    mass: &'a SparseColMat<usize, f64>,
    /// Raw generalized gravity force F_g.
    gravity: Vec<f64>,
    /// The work-doing loads: reduced P_r = Tᵀ P and the time function.
    loads: Vec<(Vec<f64>, TimeFunction)>,
    /// Rayleigh α, β and K_r at the reference (when β > 0).
    rayleigh: (f64, f64),
    stiffness0: Option<&'a SparseColMat<usize, f64>>,
    rule: StrainEnergyRule,
    external_work: f64,
    damping: f64,
}

impl<'a> EnergyMeter<'a> {
    /// A meter for `model` seen through `reduction`, with the raw gravity force, the raw work-doing loads and
    /// their time functions, and the damping.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        model: &'a Model,
        reduction: &'a Reduction,
        mass: &'a SparseColMat<usize, f64>,
        gravity: Vec<f64>,
        loads: &[(Vec<f64>, TimeFunction)],
        rayleigh: (f64, f64),
        stiffness0: Option<&'a SparseColMat<usize, f64>>,
        rule: StrainEnergyRule,
    ) -> Self {
        let loads = loads.iter().map(|(p, f)| (reduction.reduce(p), *f)).collect();
        EnergyMeter {
            model,
            reduction,
            mass,
            gravity,
            loads,
            rayleigh,
            stiffness0,
            rule,
            external_work: 0.0,
            damping: 0.0,
        }
    }

    /// Adds one step's work of the loads and dissipation of the damping.
    pub fn step(&mut self, prev: &DynamicState, next: &DynamicState) {
        let dq: Vec<f64> = next.q.iter().zip(&prev.q).map(|(a, b)| a - b).collect();
        for (p, f) in &self.loads {
            let mean = 0.5 * (f.value(prev.time) + f.value(next.time));
            self.external_work += mean * dot(p, &dq);
        }
        let (alpha, beta) = self.rayleigh;
        if alpha > 0.0 || beta > 0.0 {
            let vm: Vec<f64> = prev.v.iter().zip(&next.v).map(|(a, b)| 0.5 * (a + b)).collect();
            let mut cv = vec![0.0; vm.len()];
            if alpha > 0.0 {
                add_times(&mut cv, alpha, self.mass, &vm);
            }
            if let Some(k0) = self.stiffness0 {
                add_times(&mut cv, beta, k0, &vm);
            }
            self.damping += dot(&dq, &cv);
        }
    }

    /// The energies at `state`.
    pub fn sample(&self, state: &DynamicState) -> Result<EnergySample> {
        let e = self.reduction.expand(&state.q);
        let d: Vec<f64> = e.iter().zip(&self.model.reference).map(|(a, b)| a - b).collect();
        Ok(EnergySample {
            time: state.time,
            kinetic: 0.5 * dot(&state.v, &times(self.mass, &state.v)),
            strain: self.strain_energy(&d)?,
            potential: 0.0 - dot(&self.gravity, &d),
            external_work: self.external_work,
            damping: self.damping,
        })
    }

    /// U at e₀ + d.
    pub fn strain_energy(&self, d: &[f64]) -> Result<f64> {
        if d.iter().all(|x| *x == 0.0) {
            return Ok(0.0);
        }
        let mut u = 0.0;
        for (s, w) in self.rule.points() {
            let e: Vec<f64> = self.model.reference.iter().zip(d).map(|(a, b)| a + s * b).collect();
            u += w * dot(&raw_internal_force(self.model, &e)?, d);
        }
        Ok(u)
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::constraints::{DEFAULT_TOLERANCE, LinearConstraints, eliminate};
    use crate::kernel::test_spring::Spring;
    use crate::model::ElementInstance;

    /// A spring T(d) = k d + c d³ has energy k d²/2 + c d⁴/4 (closed form): the two-point rule is exact for
    /// this cubic force (to round-off, 1e-14 relative); the softening spring k d/(1 + |c| d²), energy
    /// k ln(1 + |c| d²)/(2|c|), is matched by six points to 1e-6.
    #[test]
    fn strain_energy_of_a_spring_is_its_closed_form() {
        for (c, rule, tol) in [(3.0, StrainEnergyRule::Exact, 1e-14), (-2.0, StrainEnergyRule::SixPoint, 1e-6)] {
            let mut constraints = LinearConstraints::default();
            constraints.fix(0, 0.0, "support");
            let (k, l) = (5.0, 1.0);
            let model = Model {
                n_coords: 2,
                reference: vec![0.0, l],
                elements: vec![ElementInstance {
                    dofs: vec![0, 1],
                    params: vec![l, k, c, f64::INFINITY],
                    kernel: Arc::new(Spring),
                    label: "spring".into(),
                }],
                constraints,
                external_force: vec![0.0; 2],
            };
            let reduction = eliminate(2, &model.constraints, DEFAULT_TOLERANCE).unwrap();
            let mass = SparseColMat::try_new_from_triplets(1, 1, &[faer::sparse::Triplet::new(0, 0, 1.0)]).unwrap();
            let meter = EnergyMeter::new(&model, &reduction, &mass, vec![0.0; 2], &[], (0.0, 0.0), None, rule);
            let d = 0.4;
            let exact = if c > 0.0 {
                0.5 * k * d * d + 0.25 * c * d.powi(4)
            } else {
                k * (1.0 + c.abs() * d * d).ln() / (2.0 * c.abs())
            };
            let u = meter.strain_energy(&[0.0, d]).unwrap();
            assert!((u - exact).abs() <= tol * exact, "{u} vs {exact}");
        }
    }
}
