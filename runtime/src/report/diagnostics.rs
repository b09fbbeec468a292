//! The stability diagnostics of a run (JSON `diagnostics`): zero-energy modes of the reduced tangent at the
//! reference state, a condition estimate of the reduced tangent at the last converged state, and the Newton
//! residual history. [`Diagnostics::notices`] turns what makes a result unreliable into notices.

use serde_json::{Value, json};

use super::report::{number, numbers};
use crate::solver::{NewtonAttempt, ZeroEnergyModes};

/// The diagnostics of one run.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Diagnostics {
    /// Zero-energy modes at the reference state beyond the free rigid-body modes (`None`: not computed, with
    /// the reason in `unavailable`).
    pub zero_energy_modes: Option<ZeroEnergyModes>,
    /// κ₁ estimate of the reduced tangent at the last converged state (∞: singular; `None`: not computed).
    pub tangent_condition: Option<f64>,
    /// Every Newton attempt of the static solve (empty for a modal analysis at the reference state).
    pub newton_history: Vec<NewtonAttempt>,
    /// Why a diagnostic could not be computed.
    pub unavailable: Vec<String>,
}

/// Beyond this condition estimate (1/ε) a solve of the tangent has no correct digit left.
pub const CONDITION_LIMIT: f64 = 1.0 / f64::EPSILON;

impl Diagnostics {
    /// The diagnostics of a static solve run with `analysis.diagnostics = false`: neither computed, and why.
    pub fn skipped() -> Self {
        Diagnostics {
            zero_energy_modes: None,
            tangent_condition: None,
            newton_history: Vec::new(),
            unavailable: vec!["not computed (analysis.diagnostics = false)".into()],
        }
    }

    /// `{zero_energy_modes, zero_energy_modes_complete, free_rigid_modes, zero_energy_method, tangent_condition,
    /// newton_history: [{load_factor, converged, residuals}]}`; a value not computed (or an infinite condition) is
    /// `null`.
    pub fn to_json(&self) -> Value {
        let z = self.zero_energy_modes.as_ref();
        json!({
            "zero_energy_modes": z.map(|z| z.count),
            "zero_energy_modes_complete": z.map(|z| z.complete),
            "free_rigid_modes": z.map(|z| z.free_rigid_modes),
            "zero_energy_method": z.map(|z| z.method.name()),
            "tangent_condition": self.tangent_condition.map_or(Value::Null, number),
            "newton_history": self
                .newton_history
                .iter()
                .map(|a| json!({
                    "load_factor": number(a.load_factor),
                    "converged": a.converged,
                    "residuals": numbers(&a.residuals),
                }))
                .collect::<Vec<_>>(),
        })
    }

    /// The notices a user must see: zero-energy modes present, a condition beyond 1/ε, a singular tangent, a
    /// diagnostic that could not be computed.
    pub fn notices(&self) -> Vec<String> {
        let mut out = Vec::new();
        if let Some(z) = &self.zero_energy_modes
            && z.count > 0
        {
            let at_least = if z.complete { "" } else { "at least " };
            out.push(format!(
                "UNRELIABLE: the reduced tangent at the reference state has {at_least}{} zero-energy mode(s) beyond the \
                 {} free rigid-body mode(s) (hourglass or spurious modes, or a mechanism the supports leave free): \
                 the solution is not unique and its numbers may be meaningless",
                z.count, z.free_rigid_modes
            ));
        }
        match self.tangent_condition {
            Some(k) if k.is_infinite() => out.push(
                "UNRELIABLE: the reduced tangent at the last converged state is singular (it could not be factorised)"
                    .into(),
            ),
            Some(k) if k > CONDITION_LIMIT => out.push(format!(
                "UNRELIABLE: the condition estimate of the reduced tangent at the last converged state is {k:.1e}, \
                 beyond 1/ε = {CONDITION_LIMIT:.1e}: solves with it have no correct digit"
            )),
            _ => {}
        }
        out.extend(self.unavailable.iter().map(|r| format!("diagnostics: {r}")));
        out
    }

    /// The summary line.
    pub fn summary(&self) -> String {
        let zero = match &self.zero_energy_modes {
            Some(z) => format!("{}{}", if z.complete { "" } else { "≥ " }, z.count),
            None => "not computed".into(),
        };
        let kappa = match self.tangent_condition {
            Some(k) if k.is_infinite() => "singular".into(),
            Some(k) => format!("{k:.2e}"),
            None => "not computed".into(),
        };
        format!("diagnostics  zero-energy modes {zero}, tangent condition (1-norm estimate) {kappa}\n")
    }
}
