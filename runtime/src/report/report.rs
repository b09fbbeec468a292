//! The report of one run and its two renderings: JSON (a contract, keys only ever added) and a terminal summary.

use serde_json::{Map, Value, json};

use super::{Diagnostics, DynamicResult, ModalResult};
use crate::solver::SolveTiming;

/// Which kind of element kernel a run used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KernelUsed {
    /// The build-time generated kernel of the combination.
    Generated,
    /// The generic (reference) kernel.
    Generic,
}

impl KernelUsed {
    /// `"generated"` or `"generic"`, as in the JSON.
    pub fn name(self) -> &'static str {
        match self {
            KernelUsed::Generated => "generated",
            KernelUsed::Generic => "generic",
        }
    }
}

/// Rows of the linear constraint set C e = c before elimination.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ConstraintCounts {
    /// Number of constraint rows (layer ties, assembly conditions, supports).
    pub rows: usize,
    /// Rows found redundant (consistent but linearly dependent) and dropped.
    pub redundant: usize,
}

/// The result at one probe.
#[derive(Clone, Debug, PartialEq)]
pub struct ProbeResult {
    /// Probe name (`probes[i].name`).
    pub name: String,
    /// Material point in the reference configuration, m.
    pub position: Vec<f64>,
    /// Displacement u = r − X at the converged state, m.
    pub displacement: Vec<f64>,
    /// Beams: small-rotation measure of the cross-section about x, y, z (radians), from the gradient vectors.
    pub rotation: Option<Vec<f64>>,
    /// On request (`quantities` has `"strain"`): Green–Lagrange strain at the point in the layer's material frame,
    /// Voigt order [11, 22, 33, 23, 13, 12] with engineering shear strains γ_ij = 2E_ij.
    pub strain: Option<Vec<f64>>,
    /// On request (`"stress"`): second Piola–Kirchhoff stress S = C : E in the same frame and order, Pa.
    pub stress: Option<Vec<f64>>,
    /// With strain or stress: index of the layer holding the point (bottom 0; an interface: the lower layer).
    pub layer: Option<usize>,
}

/// Where a support acts, as the scene's `supports[i].at` gives it.
#[derive(Clone, Debug, PartialEq)]
pub enum SupportAt {
    /// A boundary, e.g. `"x=0"` (the string as written in the scene).
    Boundary(String),
    /// A material point `[x, y(, z)]` in the reference configuration.
    Point(Vec<f64>),
}

/// The reaction of one support at the converged state.
#[derive(Clone, Debug, PartialEq)]
pub struct ReactionResult {
    /// The support's `at`, as in the scene.
    pub at: SupportAt,
    /// Resultant force the support exerts on the body (global x, y(, z) components), N: the constraint forces
    /// of its rows along the rigid translations.
    pub force: Vec<f64>,
}

/// Everything a run reports. Fill it in the solver driver; render it with [`to_json`](Self::to_json) and
/// [`summary`](Self::summary).
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// Scene file name as given (or the embedded default's label).
    pub scene: String,
    /// Analysis kind, `"static"`.
    pub analysis: String,
    /// Element type of the body, e.g. `"beam2d"`.
    pub element: String,
    /// Number of element columns (multi-layer elements) along x.
    pub elements: usize,
    /// Number of layers.
    pub layers: usize,
    /// Nodal coordinates before constraint elimination.
    pub raw_coordinates: usize,
    /// Constraint rows and how many were redundant.
    pub constraints: ConstraintCounts,
    /// Independent (reduced) coordinates after elimination.
    pub dofs: usize,
    /// Kernel kind used.
    pub kernel: KernelUsed,
    /// Name of the kernel combination, e.g. `beam2d12-svk-full-L1-prismatic`.
    pub kernel_name: String,
    /// Load steps requested.
    pub load_steps: usize,
    /// Step cuts made on divergence.
    pub cuts: usize,
    /// Newton iterations over all load steps.
    pub newton_iterations: usize,
    /// Whether the solve reached equilibrium at load factor 1.
    pub converged: bool,
    /// Wall time of the solve (model build to converged state), s.
    pub wall_time_s: f64,
    /// Where the time of the static solve (a part of `wall_time_s`) went: kernel, assembly, factorisation.
    pub timing: SolveTiming,
    /// Probe results, in scene order.
    pub probes: Vec<ProbeResult>,
    /// Support reactions, in scene order (`supports[i]`).
    pub reactions: Vec<ReactionResult>,
    /// Total applied load: the resultant of the external forces (point loads, gravity) at load factor 1, the
    /// external generalized force's work along each rigid translation (global x, y(, z)), N.
    pub applied_load: Vec<f64>,
    /// The relative Newton residual tolerance the solve used (`analysis.tolerance` or the solver's default):
    /// ‖residual‖ ≤ tolerance × max(‖load‖, ‖elastic force‖). JSON `tolerance`.
    pub tolerance: f64,
    /// One-line notices for the user (e.g. a combination that ran on the generic kernel and how to generate it).
    pub notices: Vec<String>,
    /// A modal analysis: frequencies, method, zero modes and per-mode probe displacements.
    pub modal: Option<ModalResult>,
    /// Stability diagnostics: zero-energy modes, tangent condition, Newton history.
    pub diagnostics: Diagnostics,
    /// A dynamic analysis: the integrator, the probes' time histories and the energy balance (`probes` then
    /// holds the final state).
    pub dynamic: Option<DynamicResult>,
}

impl Report {
    /// The JSON form: `analysis`, `dofs`, `converged`, `kernel`, `newton_iterations`, `wall_time_s`,
    /// `probes.NAME.{displacement, position}` (position: the probe's material point in the reference
    /// configuration; plus `rotation` for beam3d and, on request, `strain`, `stress` and `layer`),
    /// `reactions: [{at, force}]` (per support, scene order), `applied_load`, `constraints.{rows, redundant}`,
    /// plus `scene`, `element`, `elements`, `layers`, `raw_coordinates`, `kernel_name`, `load_steps`, `cuts`,
    /// `notices`,
    /// `timing.{kernel_s, assembly_s, factorisation_s, other_s, total_s, newton_iterations, evaluations, threads,
    /// kernel_s_per_evaluation, solve_s, linear_solver, newton_iteration}` (`solve_s` is the part of
    /// `factorisation_s` after the factorisations; `newton_iteration` the split of one Newton iteration, phase
    /// totals over the iterations: `{kernel_s, assembly_s, factorisation_s, solve_s, other_s, total_s}`, where
    /// factorisation excludes the solve),
    /// `diagnostics` ([`Diagnostics::to_json`]) and, for a modal analysis, `frequencies_hz`, `modes` and `modal`
    /// ([`ModalResult::insert_json`]).
    ///
    /// `wall_time_s` and the seconds in `timing` are the only values that change from run to run of a scene
    /// (and `timing.threads` from machine to machine); everything else is bit-identical (faer runs
    /// single-threaded in the CLI, the assembly's sums do not depend on its threads). Compare results without them.
    pub fn to_json(&self) -> Value {
        let mut probes = Map::new();
        for p in &self.probes {
            let mut probe = Map::new();
            probe.insert("displacement".into(), numbers(&p.displacement));
            probe.insert("position".into(), numbers(&p.position));
            if let Some(rotation) = &p.rotation {
                probe.insert("rotation".into(), numbers(rotation));
            }
            if let Some(strain) = &p.strain {
                probe.insert("strain".into(), numbers(strain));
            }
            if let Some(stress) = &p.stress {
                probe.insert("stress".into(), numbers(stress));
            }
            if let Some(layer) = p.layer {
                probe.insert("layer".into(), layer.into());
            }
            probes.insert(p.name.clone(), Value::Object(probe));
        }
        let mut out = json!({
            "scene": self.scene,
            "analysis": self.analysis,
            "converged": self.converged,
            "element": self.element,
            "elements": self.elements,
            "layers": self.layers,
            "raw_coordinates": self.raw_coordinates,
            "constraints": { "rows": self.constraints.rows, "redundant": self.constraints.redundant },
            "dofs": self.dofs,
            "kernel": self.kernel.name(),
            "kernel_name": self.kernel_name,
            "load_steps": self.load_steps,
            "cuts": self.cuts,
            "newton_iterations": self.newton_iterations,
            "wall_time_s": number(self.wall_time_s),
            "timing": {
                "kernel_s": number(self.timing.kernel_s),
                "assembly_s": number(self.timing.assembly_s),
                "factorisation_s": number(self.timing.factorisation_s),
                "other_s": number(self.timing.other_s),
                "total_s": number(self.timing.total_s),
                "newton_iterations": self.timing.newton_iterations,
                "evaluations": self.timing.evaluations,
                "threads": self.timing.threads,
                "kernel_s_per_evaluation": number(self.timing.kernel_s_per_evaluation()),
                "solve_s": number(self.timing.solve_s),
                "linear_solver": self.timing.linear_solver,
                "newton_iteration": newton_iteration_json(&self.timing),
            },
            "probes": probes,
            "reactions": self.reactions.iter().map(ReactionResult::to_json).collect::<Vec<_>>(),
            "applied_load": numbers(&self.applied_load),
            "tolerance": number(self.tolerance),
            "notices": self.notices,
            "diagnostics": self.diagnostics.to_json(),
        });
        if let (Some(modal), Some(map)) = (&self.modal, out.as_object_mut()) {
            modal.insert_json(map);
        }
        if let (Some(dynamic), Some(map)) = (&self.dynamic, out.as_object_mut()) {
            dynamic.insert_json(map);
        }
        out
    }

    /// A short readable report for the terminal.
    pub fn summary(&self) -> String {
        let mut s = String::new();
        let layers = if self.layers == 1 { "layer" } else { "layers" };
        s += &format!("scene        {}\n", self.scene);
        s += &format!(
            "model        {} analysis, {} × {} elements, {} {layers}\n",
            self.analysis, self.elements, self.element, self.layers
        );
        s += &format!(
            "coordinates  {} raw, {} constraint rows ({} redundant) → {} dofs\n",
            self.raw_coordinates, self.constraints.rows, self.constraints.redundant, self.dofs
        );
        s += &format!("kernel       {} ({})\n", self.kernel.name(), self.kernel_name);
        let cuts = match self.cuts {
            0 => String::new(),
            1 => ", 1 step cut".to_owned(),
            n => format!(", {n} step cuts"),
        };
        if self.dynamic.is_some() {
            // The dynamic lines below say what the integration did.
        } else if self.modal.as_ref().is_some_and(|m| !m.prestress) {
            s += &format!(
                "solve        no static solve (modes at the reference state), {}\n",
                duration(self.wall_time_s)
            );
        } else {
            s += &format!(
                "solve        {} after {} Newton iterations in {} load steps{cuts}, {}\n",
                if self.converged { "converged" } else { "NOT converged" },
                self.newton_iterations,
                self.load_steps,
                duration(self.wall_time_s)
            );
            s += &format!(
                "tolerance    {:e} (Newton: ‖residual‖ ≤ tolerance × max(‖load‖, ‖elastic force‖))\n",
                self.tolerance
            );
        }
        let t = &self.timing;
        s += &format!(
            "time         kernels {}, assembly {}, factorisation + solve {}{}, other {}\n",
            duration(t.kernel_s),
            duration(t.assembly_s),
            duration(t.factorisation_s),
            if t.linear_solver.is_empty() { String::new() } else { format!(" ({} Cholesky)", t.linear_solver) },
            duration(t.other_s)
        );
        for p in &self.probes {
            let names = ["ux", "uy", "uz"];
            let parts: Vec<String> =
                p.displacement.iter().zip(names).map(|(u, n)| format!("{n} = {u:+.6e} m")).collect();
            s += &format!("probe {:<6} at {}: {}\n", p.name, point(&p.position), parts.join(", "));
            let voigt = |v: &[f64]| -> String {
                let parts: Vec<String> = v.iter().map(|x| format!("{x:+.4e}")).collect();
                parts.join(", ")
            };
            let layer = p.layer.map_or(String::new(), |k| format!(" (layer {k})"));
            if let Some(strain) = &p.strain {
                s += &format!("      strain{layer} [11, 22, 33, 23, 13, 12]: {}\n", voigt(strain));
            }
            if let Some(stress) = &p.stress {
                s += &format!("      stress{layer} [11, 22, 33, 23, 13, 12]: {} Pa\n", voigt(stress));
            }
        }
        for r in &self.reactions {
            s += &format!("reaction     at {}: {}\n", r.at.text(), forces(&r.force));
        }
        if let Some(modal) = &self.modal {
            s += &modal.summary();
        }
        if let Some(dynamic) = &self.dynamic {
            s += &dynamic.summary();
        }
        s += &self.diagnostics.summary();
        if !self.reactions.is_empty() || self.applied_load.iter().any(|f| *f != 0.0) {
            s += &equilibrium_line(&self.applied_load, &self.reactions);
        }
        for n in &self.notices {
            s += &format!("notice: {n}\n");
        }
        s
    }
}

impl SupportAt {
    /// The JSON value: the boundary string or the point's numbers.
    pub fn to_json(&self) -> Value {
        match self {
            SupportAt::Boundary(at) => Value::String(at.clone()),
            SupportAt::Point(at) => numbers(at),
        }
    }

    fn text(&self) -> String {
        match self {
            SupportAt::Boundary(at) => at.clone(),
            SupportAt::Point(at) => point(at),
        }
    }
}

impl ReactionResult {
    /// `{"at": …, "force": [fx, fy(, fz)]}`.
    pub fn to_json(&self) -> Value {
        json!({ "at": self.at.to_json(), "force": numbers(&self.force) })
    }
}

/// Total reaction (the sum over supports) of `reactions`, `dim` components.
pub fn total_reaction(reactions: &[ReactionResult], dim: usize) -> Vec<f64> {
    let mut total = vec![0.0; dim];
    for r in reactions {
        total.iter_mut().zip(&r.force).for_each(|(t, f)| *t += f);
    }
    total
}

/// `load         applied (…) N, reactions (…) N, sum (…) N (relative 1.2e-12)`: the equilibrium check. The
/// relative residual is |applied + reactions| / |applied| (absolute when nothing is applied).
fn equilibrium_line(applied: &[f64], reactions: &[ReactionResult]) -> String {
    let total = total_reaction(reactions, applied.len());
    let sum: Vec<f64> = applied.iter().zip(&total).map(|(a, r)| a + r).collect();
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let relative = if norm(applied) > 0.0 { norm(&sum) / norm(applied) } else { norm(&sum) };
    format!(
        "load         applied {}, reactions {}, sum {} (relative {relative:.1e})\n",
        forces(applied),
        forces(&total),
        forces(&sum)
    )
}

fn forces(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:+.6e}")).collect();
    format!("({}) N", parts.join(", "))
}

/// The JSON of a failed run: `{"analysis": …, "converged": false, "error": "<message>", "scene": …}`.
/// `analysis` is `null` when the scene could not be read.
pub fn failure_json(analysis: Option<&str>, scene: &str, error: &str) -> Value {
    json!({ "scene": scene, "analysis": analysis, "converged": false, "error": error })
}

/// JSON has no NaN/∞: those become `null` rather than invalid output.
pub(crate) fn number(v: f64) -> Value {
    serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number)
}

pub(crate) fn numbers(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|x| number(*x)).collect())
}

fn point(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
    format!("({})", parts.join(", "))
}

fn duration(s: f64) -> String {
    if s < 1e-3 {
        format!("{:.1} µs", s * 1e6)
    } else if s < 1.0 {
        format!("{:.2} ms", s * 1e3)
    } else {
        format!("{s:.3} s")
    }
}

/// The split of one Newton iteration: each phase's total over the solve's Newton iterations (the assemblies
/// before the first iteration of each load step included), with the factorisation apart from the solve.
fn newton_iteration_json(t: &SolveTiming) -> Value {
    let per = |s: f64| number(s / t.newton_iterations.max(1) as f64);
    json!({
        "kernel_s": per(t.kernel_s),
        "assembly_s": per(t.assembly_s),
        "factorisation_s": per(t.factorisation_s - t.solve_s),
        "solve_s": per(t.solve_s),
        "other_s": per(t.other_s),
        "total_s": per(t.total_s),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report() -> Report {
        Report {
            scene: "s.toml".into(),
            analysis: "static".into(),
            element: "beam2d".into(),
            elements: 16,
            layers: 1,
            raw_coordinates: 192,
            constraints: ConstraintCounts { rows: 186, redundant: 0 },
            dofs: 96,
            kernel: KernelUsed::Generated,
            kernel_name: "beam2d12-svk-full-L1-prismatic".into(),
            load_steps: 10,
            cuts: 0,
            newton_iterations: 42,
            converged: true,
            wall_time_s: 0.0123,
            timing: SolveTiming {
                kernel_s: 0.004,
                assembly_s: 0.002,
                factorisation_s: 0.005,
                other_s: 0.001,
                total_s: 0.012,
                newton_iterations: 42,
                evaluations: 52,
                threads: 2,
                ..SolveTiming::default()
            },
            probes: vec![ProbeResult {
                name: "tip".into(),
                position: vec![2.0, 0.0],
                displacement: vec![-0.1, -0.5],
                rotation: None,
                strain: Some(vec![1e-3, 0.0, 0.0, 0.0, 0.0, 2e-4]),
                stress: None,
                layer: Some(0),
            }],
            reactions: vec![ReactionResult { at: SupportAt::Boundary("x=0".into()), force: vec![0.0, 0.5] }],
            applied_load: vec![0.0, -0.5],
            tolerance: 1e-9,
            notices: vec!["hello".into()],
            modal: None,
            diagnostics: Diagnostics::default(),
            dynamic: None,
        }
    }

    #[test]
    fn json_contract_keys() {
        let j = report().to_json();
        for k in ["analysis", "dofs", "converged", "kernel", "newton_iterations", "wall_time_s"] {
            assert!(j.get(k).is_some(), "{k}");
        }
        assert_eq!(j["probes"]["tip"]["displacement"].as_array().map(Vec::len), Some(2));
        assert_eq!(j["constraints"]["rows"], 186);
        assert_eq!(j["kernel"], "generated");
        assert_eq!(j["timing"]["newton_iterations"], 42);
        assert_eq!(j["timing"]["factorisation_s"], 0.005);
        // 4 ms of kernels over 52 evaluations; the Newton iteration split is phase total / 42 iterations
        assert_eq!(j["timing"]["kernel_s_per_evaluation"], 0.004 / 52.0);
        assert_eq!(j["timing"]["newton_iteration"]["kernel_s"], 0.004 / 42.0);
        assert_eq!(j["timing"]["newton_iteration"]["factorisation_s"], 0.005 / 42.0);
        assert_eq!(j["timing"]["newton_iteration"]["solve_s"], 0.0);
        assert_eq!(j["timing"]["threads"], 2);
        assert_eq!(j["probes"]["tip"]["strain"].as_array().map(Vec::len), Some(6));
        assert_eq!(j["probes"]["tip"]["layer"], 0);
        assert!(j["probes"]["tip"].get("stress").is_none() && j["probes"]["tip"].get("rotation").is_none());
        assert_eq!(j["reactions"][0]["at"], "x=0");
        assert_eq!(j["reactions"][0]["force"][1], 0.5);
        assert_eq!(j["applied_load"][1], -0.5);
        let s = report().summary();
        assert!(s.contains("tip") && s.contains("notice: hello") && s.contains("96 dofs"), "{s}");
        assert!(s.contains("reaction     at x=0") && s.contains("(relative 0.0e0)"), "{s}");
    }

    #[test]
    fn tolerance_is_reported() {
        let j = report().to_json();
        assert_eq!(j["tolerance"], 1e-9);
        let s = report().summary();
        let lines: Vec<&str> = s.lines().collect();
        let solve = lines.iter().position(|l| l.starts_with("solve ")).expect("solve line");
        assert!(lines[solve + 1].starts_with("tolerance    1e-9 "), "{s}");
    }

    #[test]
    fn failure() {
        let j = failure_json(Some("static"), "s.toml", "boom");
        assert_eq!(j["converged"], false);
        assert_eq!(j["error"], "boom");
    }
}
