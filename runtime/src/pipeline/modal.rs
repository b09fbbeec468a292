//! The analyses of the reduced tangent a run needs after (or instead of) its static solve: the modes of a modal
//! analysis, K_r φ = ω² M_r φ with the reduced mass M_r = Tᵀ M T of the same elimination, at the reference state
//! or about the static equilibrium (`prestress`), and the stability diagnostics (zero-energy modes at the
//! reference state, a condition estimate of the tangent at the last converged state).
//!
//! A modal analysis at the reference state already computes the lowest eigenvalues the zero-energy count needs;
//! they are reused when a nonzero mode is among them (so every zero mode is).

use faer::sparse::SparseColMat;

use super::ProbeEvaluator;
use crate::error::{Error, Result, value_error};
use crate::model::ReducedModel;
use crate::problem::Problem;
use crate::report::{Diagnostics, ModalResult, ModeResult};
use crate::solver::{
    EigenMethod, ModalOptions, SymbolicCache, ZeroEnergyMethod, ZeroEnergyModes, condition_estimate_cached,
    lowest_modes_with_null, zero_energy_modes_cached,
};

/// The reduced tangent at the state of a run and what is computed from it.
pub(super) struct TangentAnalysis<'a> {
    reduced: &'a ReducedModel<'a>,
    mass: &'a SparseColMat<usize, f64>,
    /// Every layer has a positive density (M_r positive definite); else the diagnostics use the identity.
    massive: bool,
    free_rigid: usize,
    /// The free rigid-body modes in reduced coordinates (exact null vectors of K_r at the reference state).
    free_modes: &'a [Vec<f64>],
    /// K_r at the run's state q.
    tangent: SparseColMat<usize, f64>,
    /// q is the reference state.
    at_reference: bool,
    zero: Option<ZeroEnergyModes>,
    shapes: Vec<Vec<f64>>,
}

/// K_r at `q` (an assembly that returns no tangent is an error naming the reduced assembly).
pub(super) fn tangent_at(reduced: &ReducedModel, q: &[f64]) -> Result<SparseColMat<usize, f64>> {
    reduced
        .evaluate(q, true)?
        .1
        .ok_or_else(|| Error::InvalidModel { place: "reduced assembly".into(), message: "no tangent returned".into() })
}

impl<'a> TangentAnalysis<'a> {
    /// Assembles K_r at `q` (the converged state, or the reference state of a modal analysis without prestress).
    pub(super) fn new(
        reduced: &'a ReducedModel<'a>,
        mass: &'a SparseColMat<usize, f64>,
        massive: bool,
        free_modes: &'a [Vec<f64>],
        q: &[f64],
    ) -> Result<Self> {
        let tangent = tangent_at(reduced, q)?;
        let at_reference = q == reduced.reference_q().as_slice();
        let free_rigid = free_modes.len();
        Ok(TangentAnalysis {
            reduced,
            mass,
            massive,
            free_rigid,
            free_modes,
            tangent,
            at_reference,
            zero: None,
            shapes: Vec::new(),
        })
    }

    /// The `count` lowest modes of the tangent against M_r, with each probe's displacement in each mode shape
    /// (probes evaluated on the raw shape δe = T φ, the reference coordinates `reference` + δe).
    pub(super) fn modes(
        &mut self,
        count: usize,
        prestress: bool,
        reference: &[f64],
        probes: &[ProbeEvaluator],
    ) -> Result<ModalResult> {
        let options = ModalOptions { modes: count, ..ModalOptions::default() };
        // The free rigid-body modes are exact null vectors at the reference state: deflated, reported at 0 Hz.
        let null = if self.at_reference { self.free_modes } else { &[] };
        let modes = lowest_modes_with_null(&self.tangent, self.mass, null, &options)?;
        let zero = modes.zero_modes + modes.negative_modes;
        if self.at_reference && zero < modes.eigenvalues.len() {
            self.zero = Some(ZeroEnergyModes {
                count: zero.saturating_sub(self.free_rigid),
                complete: true,
                free_rigid_modes: self.free_rigid,
                method: ZeroEnergyMethod::Eigenvalues(modes.method),
            });
        }
        let frequencies = modes.frequencies_hz();
        let reduction = self.reduced.reduction();
        let mut results = Vec::with_capacity(frequencies.len());
        for (i, phi) in modes.shapes.iter().enumerate() {
            // A deterministic sign: the largest coordinate (the first of equals) positive.
            let big = phi.iter().enumerate().fold(0, |b, (j, v)| if v.abs() > phi[b].abs() { j } else { b });
            let sign = if phi.get(big).is_some_and(|v| *v < 0.0) { -1.0 } else { 1.0 };
            let raw: Vec<f64> = (0..reduction.n_raw())
                .map(|r| reduction.raw_row(r).iter().map(|&(j, t)| sign * t * phi[j]).sum())
                .collect();
            let shifted: Vec<f64> = reference.iter().zip(&raw).map(|(a, b)| a + b).collect();
            let probes = probes.iter().map(|p| (p.name.clone(), (p.displacement)(&shifted))).collect();
            results.push(ModeResult { frequency_hz: frequencies[i], eigenvalue: modes.eigenvalues[i], probes });
            self.shapes.push(raw);
        }
        let subspace = match modes.method {
            EigenMethod::Dense => None,
            EigenMethod::SubspaceIteration { block, iterations } => Some((block, iterations)),
        };
        Ok(ModalResult {
            modes: results,
            method: modes.method.name().to_string(),
            subspace,
            zero_modes: modes.zero_modes,
            negative_modes: modes.negative_modes,
            prestress,
        })
    }

    /// A modal analysis: [`modes`](Self::modes) for `analysis.modes` and `prestress`, after refusing a layer of
    /// density 0 (M_r would be singular), with its notices — the free rigid-body modes (`free_names`) at ≈ 0 Hz,
    /// loads that a modal analysis without prestress does not apply, the prismatic mass of a `curved` body, and
    /// negative eigenvalues (an unstable state).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn modal(
        &mut self,
        problem: &Problem,
        file: &str,
        reference: &[f64],
        probes: &[ProbeEvaluator],
        free_names: &str,
        curved: bool,
        notices: &mut Vec<String>,
    ) -> Result<ModalResult> {
        let layers = &problem.body.layup.layers;
        if let Some(i) = layers.iter().position(|l| l.material.density() <= 0.0) {
            return Err(value_error(
                file,
                &format!("body.layers[{i}].material"),
                format!(
                    "`{}` has density 0: a modal analysis needs a positive density in every layer",
                    layers[i].material.name
                ),
            ));
        }
        let free_rigid = self.free_rigid;
        if free_rigid > 0 {
            notices.push(format!("free body: {free_rigid} rigid-body mode(s) ({free_names}) at ≈ 0 Hz"));
        }
        if !problem.analysis.prestress && !problem.loads.is_empty() {
            notices.push(
                "the loads are not applied: these are the modes at the reference state (analysis.prestress = true \
                 gives the modes about the static equilibrium of the loads)"
                    .into(),
            );
        }
        if curved {
            notices.push(
                "curved body: the mass matrix integrates over the prismatic volume element (det J0 = 1), so the \
                 frequencies carry an error of the order of the section's thickness over the radius"
                    .into(),
            );
        }
        let result = self.modes(problem.analysis.modes, problem.analysis.prestress, reference, probes)?;
        if result.modes.len() < problem.analysis.modes {
            notices.push(format!(
                "analysis.modes = {} asks for more modes than the model has free dofs: all {} are reported",
                problem.analysis.modes,
                result.modes.len()
            ));
        }
        if result.negative_modes > 0 {
            notices.push(format!(
                "UNRELIABLE: {} negative eigenvalue(s) of the tangent: the state is unstable (past buckling), its \
                 negative modes are reported at 0 Hz",
                result.negative_modes
            ));
        }
        Ok(result)
    }

    /// The raw mode shapes of [`modes`](Self::modes) (empty before it).
    pub(super) fn take_shapes(&mut self) -> Vec<Vec<f64>> {
        std::mem::take(&mut self.shapes)
    }

    /// Zero-energy modes at the reference state (reused from the modes when they tell) and the condition
    /// estimate of the tangent at the run's state. A diagnostic that cannot be computed is reported as such,
    /// never as a number.
    pub(super) fn diagnostics(&self) -> Diagnostics {
        let mut unavailable = Vec::new();
        // Both factorisations below are of K_r's pattern: one symbolic analysis serves them.
        let mut cache = SymbolicCache::default();
        let zero = match self.zero {
            Some(z) => Some(z),
            None => {
                let reference = if self.at_reference {
                    Ok(self.tangent.clone())
                } else {
                    tangent_at(self.reduced, &self.reduced.reference_q())
                };
                let mass = self.massive.then_some(self.mass);
                match reference.and_then(|k| zero_energy_modes_cached(&k, mass, self.free_rigid, &mut cache)) {
                    Ok(z) => Some(z),
                    Err(e) => {
                        unavailable.push(format!("zero-energy modes not computed: {e}"));
                        None
                    }
                }
            }
        };
        Diagnostics {
            zero_energy_modes: zero,
            tangent_condition: Some(condition_estimate_cached(&self.tangent, &mut cache)),
            newton_history: Vec::new(),
            unavailable,
        }
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::constraints::{DEFAULT_TOLERANCE, LinearConstraints, eliminate};
    use crate::kernel::test_spring::Spring;
    use crate::model::{ElementInstance, Model, reduced_mass};

    /// A chain of unit point masses joined by springs of stiffness `ks` along x, node 0 fixed.
    fn chain(ks: &[f64]) -> (Model, Vec<(Vec<usize>, Vec<f64>)>) {
        let n = ks.len() + 1;
        let mut constraints = LinearConstraints::default();
        constraints.fix(0, 0.0, "support: node 0");
        let elements = ks
            .iter()
            .enumerate()
            .map(|(i, &k)| ElementInstance {
                dofs: vec![i, i + 1],
                params: vec![1.0, k, 0.0, f64::INFINITY],
                kernel: Arc::new(Spring),
                label: format!("spring {i}"),
            })
            .collect();
        let model = Model {
            n_coords: n,
            reference: (0..n).map(|i| i as f64).collect(),
            elements,
            constraints,
            external_force: vec![0.0; n],
        };
        let mass = (0..n).map(|i| (vec![i], vec![1.0])).collect();
        (model, mass)
    }

    /// A broken (zero-stiffness) spring in a supported chain is a mechanism the rigid-body check cannot see: the
    /// diagnostics count one zero-energy mode, the tangent is singular, and both are notices saying UNRELIABLE;
    /// an intact chain has none. The modes of the intact chain are the fixed–free chain's closed form
    /// λ_j = 4 sin²((2j − 1)π / (2(2n + 1))) (unit masses and springs).
    #[test]
    fn a_mechanism_is_counted_and_reported() {
        for (ks, expected) in [(vec![1.0; 6], 0), (vec![1.0, 1.0, 0.0, 1.0, 1.0, 1.0], 1)] {
            let (model, mass) = chain(&ks);
            let reduction = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).unwrap();
            let reduced = ReducedModel::new(&model, &reduction);
            let m = reduced_mass(&mass, &reduction).unwrap();
            let mut tangent = TangentAnalysis::new(&reduced, &m, true, &[], &reduced.reference_q()).unwrap();
            let modal = tangent.modes(3, false, &model.reference, &[]).unwrap();
            let diagnostics = tangent.diagnostics();
            let z = diagnostics.zero_energy_modes.expect("computed");
            assert_eq!((z.count, z.complete), (expected, true), "{ks:?}");
            let notices = diagnostics.notices();
            assert_eq!(notices.iter().any(|n| n.contains("UNRELIABLE") && n.contains("zero-energy")), expected > 0);
            let kappa = diagnostics.tangent_condition.unwrap();
            if expected == 0 {
                let n = ks.len();
                for (j, mode) in modal.modes.iter().enumerate() {
                    let exact =
                        4.0 * ((2 * j + 1) as f64 * std::f64::consts::PI / (2.0 * (2 * n + 1) as f64)).sin().powi(2);
                    assert!((mode.eigenvalue - exact).abs() < 1e-12, "{} vs {exact}", mode.eigenvalue);
                }
                assert!(kappa.is_finite() && kappa < 1e3, "{kappa}");
            } else {
                assert_eq!(modal.zero_modes, 1);
                assert!(kappa > crate::report::CONDITION_LIMIT, "{kappa}");
                assert!(notices.iter().any(|n| n.contains("UNRELIABLE") && n.contains("tangent")), "{notices:?}");
            }
            assert_eq!(tangent.take_shapes().len(), 3);
        }
    }
}
