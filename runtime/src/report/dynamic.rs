//! The dynamic part of a report: the integrator and what it did, the probes' time histories and the energy
//! balance, as JSON (`probes`, `energy`, `dynamic`), a summary and CSV.

use serde_json::{Map, Value, json};

use super::report::{number, numbers};
use crate::solver::dynamic::EnergySample;

/// One probe's displacement at every output time.
#[derive(Clone, Debug, PartialEq)]
pub struct ProbeHistory {
    /// Probe name.
    pub name: String,
    /// Material point in the reference configuration, m.
    pub position: Vec<f64>,
    /// u = r − X at each output time, m.
    pub displacement: Vec<Vec<f64>>,
}

/// What a dynamic analysis reports.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicResult {
    /// `"generalized-alpha"` or `"central-difference"`.
    pub integrator: String,
    /// The nominal step and the end time, s.
    pub time_step: f64,
    /// s.
    pub end_time: f64,
    /// Generalized-α: ρ∞ and (α_m, α_f, β, γ).
    pub rho_inf: Option<f64>,
    /// α_m, α_f, β, γ.
    pub coefficients: Option<[f64; 4]>,
    /// Rayleigh α (1/s), β (s).
    pub rayleigh: (f64, f64),
    /// Central difference: the critical step 2/ω_max (with damping), s, ω_max (rad/s) and how it was found.
    pub critical_time_step: Option<(f64, f64, String)>,
    /// Accepted steps, halvings, Newton iterations, the smallest step taken (s).
    pub steps: usize,
    /// Halvings.
    pub cuts: usize,
    /// Newton iterations.
    pub newton_iterations: usize,
    /// s.
    pub smallest_step: f64,
    /// How the strain energy is computed.
    pub strain_energy: String,
    /// Output times, s.
    pub time: Vec<f64>,
    /// Probe histories, scene order.
    pub probes: Vec<ProbeHistory>,
    /// Energies at each output time.
    pub energy: Vec<EnergySample>,
}

impl DynamicResult {
    /// Adds `probes` (replacing the static form: `{NAME: {time, displacement: [[…], …], position}}`), `energy`
    /// (`time`, `kinetic`, `strain`, `potential`, `external_work`, `damping`, `total`) and `dynamic` (the
    /// integrator, its coefficients, steps, cuts, Newton iterations, critical step) to a report's JSON.
    pub fn insert_json(&self, map: &mut Map<String, Value>) {
        let mut probes = Map::new();
        for p in &self.probes {
            probes.insert(
                p.name.clone(),
                json!({
                    "time": numbers(&self.time),
                    "displacement": p.displacement.iter().map(|u| numbers(u)).collect::<Vec<_>>(),
                    "position": numbers(&p.position),
                }),
            );
        }
        map.insert("probes".into(), Value::Object(probes));
        let column = |f: fn(&EnergySample) -> f64| numbers(&self.energy.iter().map(f).collect::<Vec<_>>());
        map.insert(
            "energy".into(),
            json!({
                "time": column(|e| e.time),
                "kinetic": column(|e| e.kinetic),
                "strain": column(|e| e.strain),
                "potential": column(|e| e.potential),
                "external_work": column(|e| e.external_work),
                "damping": column(|e| e.damping),
                "total": column(|e| e.total()),
                "strain_method": self.strain_energy,
            }),
        );
        let mut dynamic = json!({
            "integrator": self.integrator,
            "time_step": number(self.time_step),
            "end_time": number(self.end_time),
            "steps": self.steps,
            "cuts": self.cuts,
            "newton_iterations": self.newton_iterations,
            "smallest_time_step": number(self.smallest_step),
            "rayleigh_alpha": number(self.rayleigh.0),
            "rayleigh_beta": number(self.rayleigh.1),
            "outputs": self.time.len(),
        });
        if let Some(obj) = dynamic.as_object_mut() {
            if let (Some(rho), Some([am, af, beta, gamma])) = (self.rho_inf, self.coefficients) {
                obj.insert("rho_inf".into(), number(rho));
                obj.insert(
                    "coefficients".into(),
                    json!({"alpha_m": number(am), "alpha_f": number(af), "beta": number(beta), "gamma": number(gamma)}),
                );
            }
            if let Some((h, omega, method)) = &self.critical_time_step {
                obj.insert("critical_time_step".into(), number(*h));
                obj.insert("omega_max".into(), number(*omega));
                obj.insert("critical_method".into(), Value::String(method.clone()));
            }
        }
        map.insert("dynamic".into(), dynamic);
    }

    /// Summary lines: the integrator, the steps, and the energy balance at the start and the end.
    pub fn summary(&self) -> String {
        let mut s = format!(
            "dynamic      {}, Δt = {:e} s to t = {:e} s: {} steps, {} halvings, {} Newton iterations\n",
            self.integrator, self.time_step, self.end_time, self.steps, self.cuts, self.newton_iterations
        );
        if let Some((h, _, method)) = &self.critical_time_step {
            s += &format!("critical Δt  {h:.6e} s (2/ω_max, {method})\n");
        }
        if let (Some(first), Some(last)) = (self.energy.first(), self.energy.last()) {
            for (label, e) in [("energy t=0", first), ("energy end", last)] {
                s += &format!(
                    "{label:<12} T {:+.6e}, U {:+.6e}, V {:+.6e}, W {:+.6e}, D {:+.6e}, T+U+V−W+D {:+.6e} J\n",
                    e.kinetic,
                    e.strain,
                    e.potential,
                    e.external_work,
                    e.damping,
                    e.total()
                );
            }
        }
        s
    }

    /// The histories as CSV: `time`, each probe's displacement components (`NAME.ux`, …) and the energies
    /// (`kinetic`, `strain`, `potential`, `external_work`, `damping`, `total`), one row per output time,
    /// numbers in shortest round-trip form.
    pub fn csv(&self) -> String {
        let axes = ["ux", "uy", "uz"];
        let mut header = vec!["time".to_string()];
        for p in &self.probes {
            let dim = p.displacement.first().map_or(0, Vec::len);
            header.extend(axes.iter().take(dim).map(|a| format!("{}.{a}", p.name)));
        }
        header.extend(["kinetic", "strain", "potential", "external_work", "damping", "total"].map(String::from));
        let mut out = header.join(",") + "\n";
        for (i, t) in self.time.iter().enumerate() {
            let mut row = vec![format!("{t:?}")];
            for p in &self.probes {
                row.extend(p.displacement[i].iter().map(|u| format!("{u:?}")));
            }
            if let Some(e) = self.energy.get(i) {
                for v in [e.kinetic, e.strain, e.potential, e.external_work, e.damping, e.total()] {
                    row.push(format!("{v:?}"));
                }
            }
            out += &(row.join(",") + "\n");
        }
        out
    }
}
