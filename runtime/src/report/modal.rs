//! The modal part of a report: frequencies, the eigen method, zero-frequency modes and, per mode, the probes'
//! mode-shape displacements. JSON `frequencies_hz`, `modes` and `modal`.

use serde_json::{Map, Value, json};

use super::report::{number, numbers};

/// One mode of a modal analysis.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeResult {
    /// f = ω / 2π, Hz (0 for a zero or negative eigenvalue).
    pub frequency_hz: f64,
    /// λ = ω², rad²/s² (≈ 0 for a rigid-body mode, negative past buckling).
    pub eigenvalue: f64,
    /// Displacement of each probe's material point in the mode shape (probe name, displacement), the shape
    /// M-orthonormal (φᵀ M_r φ = 1) with its largest coordinate positive.
    pub probes: Vec<(String, Vec<f64>)>,
}

/// The result of a modal analysis.
#[derive(Clone, Debug, PartialEq)]
pub struct ModalResult {
    /// The modes, ascending in eigenvalue.
    pub modes: Vec<ModeResult>,
    /// `"dense"` or `"shift-invert subspace iteration"`.
    pub method: String,
    /// Subspace iteration: vectors in the block and iterations to convergence.
    pub subspace: Option<(usize, usize)>,
    /// Modes with λ ≈ 0 (rigid-body modes of a free body, mechanisms), counted among `modes`.
    pub zero_modes: usize,
    /// Modes with λ < 0 (an unstable prestressed state).
    pub negative_modes: usize,
    /// Whether the modes are those about the static equilibrium of the loads (`analysis.prestress`).
    pub prestress: bool,
}

impl ModalResult {
    /// The frequencies in Hz, ascending.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.modes.iter().map(|m| m.frequency_hz).collect()
    }

    /// JSON entries: `frequencies_hz`, `modes: [{frequency_hz, eigenvalue, probes: {NAME: [..]}}]` and
    /// `modal: {method, block, iterations, zero_modes, negative_modes, prestress}`.
    pub fn insert_json(&self, out: &mut Map<String, Value>) {
        out.insert("frequencies_hz".into(), numbers(&self.frequencies_hz()));
        let modes: Vec<Value> = self
            .modes
            .iter()
            .map(|m| {
                let probes: Map<String, Value> = m.probes.iter().map(|(n, u)| (n.clone(), numbers(u))).collect();
                json!({ "frequency_hz": number(m.frequency_hz), "eigenvalue": number(m.eigenvalue), "probes": probes })
            })
            .collect();
        out.insert("modes".into(), Value::Array(modes));
        let (block, iterations) = match self.subspace {
            Some((b, i)) => (Value::from(b), Value::from(i)),
            None => (Value::Null, Value::Null),
        };
        out.insert(
            "modal".into(),
            json!({
                "method": self.method,
                "block": block,
                "iterations": iterations,
                "zero_modes": self.zero_modes,
                "negative_modes": self.negative_modes,
                "prestress": self.prestress,
            }),
        );
    }

    /// Summary lines: the method, the zero-mode count and one line per mode.
    pub fn summary(&self) -> String {
        let method = match self.subspace {
            Some((block, iterations)) => format!("{} ({block} vectors, {iterations} iterations)", self.method),
            None => self.method.clone(),
        };
        let state = if self.prestress { "about the static equilibrium" } else { "at the reference state" };
        let mut s =
            format!("modes        {} lowest {state}, {method}; {} zero-frequency", self.modes.len(), self.zero_modes);
        if self.negative_modes > 0 {
            s += &format!(", {} negative (unstable)", self.negative_modes);
        }
        s += "\n";
        for (i, m) in self.modes.iter().enumerate() {
            s += &format!("mode {:<7} {:.6e} Hz  (ω² = {:+.6e} rad²/s²)\n", i + 1, m.frequency_hz, m.eigenvalue);
        }
        s
    }
}
