//! A dynamic analysis of a built model, shared by every element family (ARCHITECTURE.md §12.2): elimination
//! (no support check: a free body may move), the reduced mass, the loads split into gravity (a potential) and
//! work-doing loads with their time functions, the initial velocity in reduced coordinates, the integrator, and
//! the outputs — probe histories, energies and the states at the output times.

use std::time::Instant;

use super::{BuiltModel, ProbeEvaluator, SolvedState, results};
use crate::constraints::free_rigid_modes;
use crate::error::{Result, value_error};
use crate::model::{ReducedModel, reduced_mass};
use crate::problem::{Integrator, Load, Problem, TimeFunction};
use crate::report::{DynamicResult, ProbeHistory, Report};
use crate::solver::dynamic::{
    AlphaCoefficients, DynamicObserver, DynamicOptions, DynamicState, DynamicSystem, EnergyMeter, EnergySample,
    StrainEnergyRule, critical_time_step, integrate_central_difference, integrate_generalized_alpha,
};
use crate::solver::{SolveTiming, StaticOptions};

/// Largest record of output states a run may keep, bytes (4 GiB; less where the memory left is less).
const MAX_RECORD_BYTES: f64 = 4.0 * 1024.0 * 1024.0 * 1024.0;

/// Records the outputs of a run and reports progress.
struct Recorder<'a> {
    meter: EnergyMeter<'a>,
    reduced: &'a ReducedModel<'a>,
    probes: &'a [ProbeEvaluator],
    time: Vec<f64>,
    displacements: Vec<Vec<Vec<f64>>>,
    energy: Vec<EnergySample>,
    states: Vec<(f64, Vec<f64>)>,
    progress: &'a mut dyn FnMut(f64, f64),
    end_time: f64,
}

impl DynamicObserver for Recorder<'_> {
    fn step(&mut self, prev: &DynamicState, next: &DynamicState) -> Result<()> {
        self.meter.step(prev, next);
        (self.progress)(next.time, self.end_time);
        Ok(())
    }

    fn output(&mut self, state: &DynamicState) -> Result<()> {
        let e = self.reduced.raw_coordinates(&state.q);
        for (p, history) in self.probes.iter().zip(&mut self.displacements) {
            history.push((p.displacement)(&e));
        }
        self.energy.push(self.meter.sample(state)?);
        self.time.push(state.time);
        self.states.push((state.time, e));
        Ok(())
    }
}

/// Runs the dynamic analysis of `problem` on its built model; `progress(t, end)` after every step.
pub(super) fn solve(
    problem: &Problem,
    file: &str,
    built: BuiltModel,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<(Report, SolvedState)> {
    let start = Instant::now();
    let BuiltModel {
        model,
        rigid_modes,
        columns,
        kernel,
        kernel_name,
        notices,
        probes,
        field,
        mass,
        load_vectors,
        initial_velocity,
        ..
    } = built;
    let mut notices = notices;
    let reduction = super::eliminate_rows(problem, &model, &mut notices)?;
    let reduced = super::reduced_model(problem, &model, &reduction);
    let mass_r = reduced_mass(&mass, &reduction)?;
    let d = problem.analysis.dynamic;

    // Gravity is a potential; point loads (with their time functions) and moments do work.
    let n_raw = model.n_coords;
    let mut gravity = vec![0.0; n_raw];
    let mut working: Vec<(Vec<f64>, TimeFunction)> = Vec::new();
    for (i, (load, vector)) in problem.loads.iter().zip(&load_vectors).enumerate() {
        match load {
            Load::Gravity { .. } => gravity.iter_mut().zip(vector).for_each(|(g, v)| *g += v),
            _ => working.push((vector.clone(), problem.time_functions.get(&i).copied().unwrap_or_default())),
        }
    }
    let gravity_r = reduction.reduce(&gravity);
    let working_r: Vec<(Vec<f64>, TimeFunction)> = working.iter().map(|(p, f)| (reduction.reduce(p), *f)).collect();
    let force = move |t: f64| -> Vec<f64> {
        let mut f = gravity_r.clone();
        for (p, tf) in &working_r {
            let s = tf.value(t);
            f.iter_mut().zip(p).for_each(|(a, b)| *a += s * b);
        }
        f
    };

    // The initial velocity must move only what the constraints leave free (T q̇₀ = ė₀).
    let v0 = reduction.project(&initial_velocity);
    let moved: Vec<f64> = reduction.expand(&v0).iter().zip(reduction.particular()).map(|(a, b)| a - b).collect();
    let size = initial_velocity.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mismatch = moved.iter().zip(&initial_velocity).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    if mismatch > 1e-9 * size {
        return Err(value_error(
            file,
            "initial",
            format!(
                "the initial velocity moves coordinates that the supports or layer ties hold (by up to {mismatch:.3e} \
                 of {size:.3e}): a body held at a point can only turn about it (the rotation is about the first \
                 point support), and one held on a boundary cannot start moving rigidly"
            ),
        ));
    }
    // The states at the output times are kept (for writers): refuse a run whose record would not fit, in 4 GiB
    // or in what the machine's memory (or the process's limit) leaves beside the model.
    let outputs = (d.end_time / d.time_step).ceil() / d.output_every as f64 + 2.0;
    let bytes = outputs * (n_raw + 8 * (probes.len() + 1)) as f64 * 8.0;
    let free = super::memory::machine_memory().0 - super::memory::estimate(problem, problem.body.layup.len()).bytes;
    let allowed = MAX_RECORD_BYTES.min(free);
    if bytes > allowed {
        return Err(value_error(
            file,
            "analysis.output_every",
            format!(
                "recording {outputs:.0} output states of {n_raw} coordinates would need {:.1} GiB, more than the \
                 {:.1} GiB allowed; record less often (a larger output_every) or simulate a shorter end_time",
                bytes / f64::powi(1024.0, 3),
                allowed.max(0.0) / f64::powi(1024.0, 3)
            ),
        ));
    }
    let q0 = reduced.reference_q();
    let rayleigh = (d.rayleigh_alpha, d.rayleigh_beta);
    let system = DynamicSystem { reduced: &reduced, mass: &mass_r, force: &force, rayleigh };
    let options = DynamicOptions {
        end_time: d.end_time,
        time_step: d.time_step,
        output_every: d.output_every,
        rho_inf: d.rho_inf,
        max_iterations: problem.analysis.max_iterations,
        tolerance: problem.analysis.tolerance.unwrap_or_else(|| StaticOptions::default().residual_tolerance),
        max_cuts: d.max_cuts,
    };
    let needs_k0 = rayleigh.1 > 0.0 || d.integrator == Integrator::CentralDifference;
    let k0 = if needs_k0 { Some(super::modal::tangent_at(&reduced, &q0)?) } else { None };
    let critical = match (&k0, d.integrator) {
        (Some(k), Integrator::CentralDifference) => {
            let c = critical_time_step(k, &mass_r, rayleigh)?;
            if d.time_step > c.time_step {
                return Err(value_error(
                    file,
                    "analysis.time_step",
                    format!(
                        "central difference is unstable with time_step = {:e} s: it exceeds the critical step \
                         2/ω_max = {:.6e} s (ω_max = {:.6e} rad/s, the highest eigenfrequency of the reduced model at \
                         the reference state, {}{}); use time_step ≤ {:.3e} s or integrator = \"generalized-alpha\"",
                        d.time_step,
                        c.time_step,
                        c.omega_max,
                        c.method,
                        if rayleigh != (0.0, 0.0) { ", with the Rayleigh damping" } else { "" },
                        c.time_step
                    ),
                ));
            }
            Some(c)
        }
        _ => None,
    };
    let hyperelastic = problem.body.layup.layers.iter().any(|l| l.material.hyperelastic().is_some());
    let rule = if hyperelastic { StrainEnergyRule::SixPoint } else { StrainEnergyRule::Exact };
    let stiffness0 = if rayleigh.1 > 0.0 { k0.as_ref() } else { None };
    let meter = EnergyMeter::new(&model, &reduction, &mass_r, gravity, &working, rayleigh, stiffness0, rule);
    let mut recorder = Recorder {
        meter,
        reduced: &reduced,
        probes: &probes,
        time: Vec::new(),
        displacements: vec![Vec::new(); probes.len()],
        energy: Vec::new(),
        states: Vec::new(),
        progress,
        end_time: d.end_time,
    };
    let stats = match d.integrator {
        Integrator::GeneralizedAlpha => integrate_generalized_alpha(&system, &q0, &v0, &options, &mut recorder)?,
        Integrator::CentralDifference => integrate_central_difference(&system, &q0, &v0, &options, &mut recorder)?,
    };
    let Recorder { time, displacements, energy, states, .. } = recorder;
    let e = states.last().map_or_else(|| model.reference.clone(), |(_, e)| e.clone());
    let probe_results = results::probe_results(problem, file, &probes, &e, &model.reference)?;
    if hyperelastic {
        notices.push(format!("strain energy: {}", rule.name()));
    }
    let coefficients = AlphaCoefficients::from_rho_inf(d.rho_inf);
    let generalized_alpha = d.integrator == Integrator::GeneralizedAlpha;
    let dynamic = DynamicResult {
        integrator: d.integrator.name().to_string(),
        time_step: d.time_step,
        end_time: d.end_time,
        rho_inf: generalized_alpha.then_some(d.rho_inf),
        coefficients: generalized_alpha.then_some([
            coefficients.alpha_m,
            coefficients.alpha_f,
            coefficients.beta,
            coefficients.gamma,
        ]),
        rayleigh,
        critical_time_step: critical.map(|c| (c.time_step, c.omega_max, c.method.to_string())),
        steps: stats.steps,
        cuts: stats.cuts,
        newton_iterations: stats.newton_iterations,
        smallest_step: stats.smallest_step,
        strain_energy: rule.name().to_string(),
        time,
        probes: probes
            .iter()
            .zip(displacements)
            .map(|(p, displacement)| ProbeHistory { name: p.name.clone(), position: p.position.clone(), displacement })
            .collect(),
        energy,
    };
    // The stability diagnostics of every run: zero-energy modes at the reference state (the free rigid-body
    // modes of an unsupported body deflated), the tangent's condition at the final state.
    let (free_modes, _) = free_rigid_modes(model.n_coords, &model.constraints, &rigid_modes)?;
    let free_reduced: Vec<Vec<f64>> = free_modes.iter().map(|v| reduction.project(v)).collect();
    let q_end = reduction.project(&e);
    let mut diagnostics =
        super::modal::TangentAnalysis::new(&reduced, &mass_r, true, &free_reduced, &q_end)?.diagnostics();
    if !free_modes.is_empty() {
        // K_r of a body with free rigid-body modes is singular by them; the dynamic iteration matrix is not.
        diagnostics.tangent_condition = None;
        diagnostics.unavailable.push(
            "tangent condition not computed: the body has free rigid-body modes, which make K_r singular (the \
             dynamic iteration matrix, with its mass term, is not)"
                .into(),
        );
    }
    let notices: Vec<String> = notices.into_iter().chain(problem.notices()).chain(diagnostics.notices()).collect();
    let timing = SolveTiming { threads: reduced.threads(), ..stats.timing };
    let report = Report {
        cuts: stats.cuts,
        newton_iterations: stats.newton_iterations,
        wall_time_s: start.elapsed().as_secs_f64(),
        timing,
        probes: probe_results,
        tolerance: options.tolerance,
        notices,
        diagnostics,
        dynamic: Some(dynamic),
        ..super::report_header(problem, file, &model, &reduction, columns, kernel, kernel_name)
    };
    let state = SolvedState {
        coordinates: e,
        reference: model.reference.clone(),
        field,
        mode_shapes: Vec::new(),
        time_states: states,
    };
    Ok((report, state))
}
