//! The one-way pipeline of a problem: problem → model → constraint elimination → kernels → reduced assembly →
//! solver → results. The model is built once for every element, generic over the [`Element`](crate::element::Element)
//! trait ([`build`], dispatched by the body's kind); the support check, elimination, solve
//! ([`solve`], [`dynamic`] for a dynamic analysis) and the report are shared. The pipeline reads the typed
//! [`Problem`] only (a scene file is lowered into one first), after one [`Problem::validate_in`].

mod build;
mod deformation;
mod dynamic;
mod kernels;
pub mod memory;
mod modal;
mod results;

use std::time::Instant;

use crate::constraints::{DEFAULT_TOLERANCE, Reduction, check_supported, eliminate, free_rigid_modes};
use crate::error::Result;
pub(crate) use crate::error::value_error;
use crate::kernel::KernelOrigin;
use crate::model::{Connection, Model, ReducedModel, SupportLayers, reduced_mass};
use crate::problem::{AnalysisKind, Problem};
use crate::report::{ConstraintCounts, Diagnostics, KernelUsed, Report};
use crate::solver::{StaticOptions, solve_static_checked};
use build::build_model;
pub use build::{BuiltModel, DisplacementField, ProbeEvaluator};
pub(crate) use build::{LayerLaw, scene_layers};

pub use kernels::{KernelNeed, kernels_needed};

/// Validate and run `problem` (built in code, or lowered from a scene by [`crate::scene::load_str`] /
/// [`crate::scene::load_file`]) and report its results; `source` names it in errors and the report (a scene's
/// file name, or [`crate::problem::CODE_SOURCE`]).
pub fn run(problem: &Problem, source: &str) -> Result<Report> {
    run_with_state(problem, source).map(|(report, _)| report)
}

/// [`run`] under the name the command line and the tests use for scenes, also writing the files the problem's
/// `[output]` asks for (`vtk`: [`crate::vtk`]; its directory is checked before the solve starts, and the
/// report's notices name the collection written).
pub fn run_scene(problem: &Problem, file: &str) -> Result<Report> {
    run_scene_with_progress(problem, file, &mut |_, _| {})
}

/// [`run_scene`], calling `progress(t, end_time)` after every accepted step of a dynamic analysis
/// ([`run_with_progress`]).
pub fn run_scene_with_progress(problem: &Problem, file: &str, progress: &mut dyn FnMut(f64, f64)) -> Result<Report> {
    let Some(dir) = &problem.output.vtk else {
        return run_with_progress(problem, file, progress).map(|(report, _)| report);
    };
    problem.validate_in(file)?;
    crate::vtk::prepare_directory(dir, file)?;
    let (mut report, state) = run_with_progress(problem, file, progress)?;
    let writer = crate::vtk::VtkWriter::new(&problem.body, state.field.clone(), state.reference.len(), file);
    let frequencies = report.modal.as_ref().map(|m| m.frequencies_hz()).unwrap_or_default();
    let files = writer.write_run(
        dir,
        problem.analysis.kind,
        &state.reference,
        &state.coordinates,
        &state.mode_shapes,
        &frequencies,
        &state.time_states,
    )?;
    report.notices.push(format!(
        "VTK output: {} ({} datasets; open the .pvd in ParaView)",
        files.collection.display(),
        files.datasets.len()
    ));
    Ok(report)
}

/// [`run`], also handing back the solved state and the displacement field of any material point.
pub fn run_with_state(problem: &Problem, source: &str) -> Result<(Report, SolvedState)> {
    run_with_progress(problem, source, &mut |_, _| {})
}

/// [`run_with_state`], calling `progress(t, end_time)` after every accepted step of a dynamic analysis (for a
/// progress display; static and modal analyses do not call it).
pub fn run_with_progress(
    problem: &Problem,
    source: &str,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<(Report, SolvedState)> {
    problem.validate_in(source)?;
    memory::check(problem, source)?;
    let built = build_model(problem, source)?;
    if problem.analysis.kind == AnalysisKind::Dynamic {
        return dynamic::solve(problem, source, built, progress);
    }
    solve(problem, source, built)
}

/// The solved nodal state of a run: raw coordinates e (current) and e0 (reference), and the displacement field.
pub struct SolvedState {
    /// Current raw coordinates e.
    pub coordinates: Vec<f64>,
    /// Reference raw coordinates e0.
    pub reference: Vec<f64>,
    /// Displacement of any material point at raw coordinates e.
    pub field: DisplacementField,
    /// A modal analysis: each mode shape as raw nodal coordinates δe = T φ (every layer's nodes, in the layout
    /// of `coordinates`), ascending in frequency, M-orthonormal.
    pub mode_shapes: Vec<Vec<f64>>,
    /// A dynamic analysis: (t, raw coordinates e) at every output time, for writers of time series (the last
    /// is `coordinates`).
    pub time_states: Vec<(f64, Vec<f64>)>,
}

/// Support check, elimination, static solve (a modal analysis: the modes, at the reference state or about the
/// static equilibrium), diagnostics and report — shared by every element family.
fn solve(problem: &Problem, file: &str, built: BuiltModel) -> Result<(Report, SolvedState)> {
    let BuiltModel {
        model,
        rigid_modes,
        columns,
        kernel,
        kernel_name,
        notices,
        probes,
        field,
        deformation: deformation_of,
        mass,
        curved,
        ..
    } = built;
    let start = Instant::now();
    let modal = problem.analysis.kind == AnalysisKind::Modal;
    let static_solve = !modal || problem.analysis.prestress;
    // A static solve needs every rigid-body mode held; modes at the reference state may leave some free
    // (a free body): they come out at ≈ 0 Hz and are counted.
    let (free_modes, free_names) = if static_solve {
        check_supported(model.n_coords, &model.constraints, &rigid_modes)?;
        (Vec::new(), String::new())
    } else {
        free_rigid_modes(model.n_coords, &model.constraints, &rigid_modes)?
    };
    let mut notices = notices;
    let reduction = eliminate_rows(problem, &model, &mut notices)?;
    let reduced = reduced_model(problem, &model, &reduction);
    let mut options = StaticOptions {
        load_steps: problem.analysis.load_steps,
        max_iterations: problem.analysis.max_iterations,
        reuse_tangent: problem.analysis.reuse_tangent,
        ..StaticOptions::default()
    };
    if let Some(tol) = problem.analysis.tolerance {
        options.residual_tolerance = tol;
    }
    // Every accepted state: no element turned inside out (det F > 0 at every point); the last one's strains.
    let mut last = None;
    let solution = if static_solve {
        Some(solve_static_checked(&reduced, &options, &mut |q, load_factor| {
            let raw = reduced.raw_coordinates(q);
            deformation::check_inverted(problem, &deformation_of(&raw, false), load_factor)?;
            last = Some(raw);
            Ok(())
        })?)
    } else {
        None
    };
    if let Some(raw) = &last {
        notices.extend(deformation::strain_notice(problem, &deformation_of(raw, true)));
    }
    if let Some(solution) = &solution {
        let load_norm = reduced.external_force().iter().map(|f| f * f).sum::<f64>().sqrt();
        notices.extend(deformation::roundoff_notice(problem, solution, load_norm, options.residual_tolerance));
    }
    let q = solution.as_ref().map_or_else(|| reduced.reference_q(), |s| s.q.clone());
    let e = reduced.raw_coordinates(&q);

    // The tangent at the run's state, for the modes and the diagnostics (unless `analysis.diagnostics = false`),
    // with the reduced mass they take.
    let mass_r = match modal || problem.analysis.diagnostics {
        true => Some(reduced_mass(&mass, &reduction)?),
        false => None,
    };
    let massive = modal && problem.body.layup.layers.iter().all(|l| l.material.density() > 0.0);
    // The free rigid-body modes in reduced coordinates (they satisfy the homogeneous constraints: T q = δe).
    let free_reduced: Vec<Vec<f64>> =
        free_modes.iter().map(|v| reduction.independent().iter().map(|&i| v[i]).collect()).collect();
    let mut tangent = match &mass_r {
        Some(mass_r) => Some(modal::TangentAnalysis::new(&reduced, mass_r, massive, &free_reduced, &q)?),
        None => None,
    };
    let modal_result = match (modal, tangent.as_mut()) {
        (true, Some(t)) => {
            Some(t.modal(problem, file, &model.reference, &probes, &free_names, curved, &mut notices)?)
        }
        _ => None,
    };
    let mut diagnostics = tangent.as_ref().map_or_else(Diagnostics::skipped, |t| t.diagnostics());
    diagnostics.newton_history = solution.as_ref().map(|s| s.history.clone()).unwrap_or_default();
    let wall_time_s = start.elapsed().as_secs_f64();
    let (reactions, applied_load) = match static_solve {
        true => results::support_reactions(&model, &reduction, &rigid_modes, &problem.supports, &e)?,
        false => (Vec::new(), vec![0.0; problem.body.dimension()]),
    };
    let probe_results = results::probe_results(problem, file, &probes, &e, &model.reference)?;
    let notices: Vec<String> = notices.into_iter().chain(problem.notices()).chain(diagnostics.notices()).collect();
    let mode_shapes = tangent.as_mut().map(|t| t.take_shapes()).unwrap_or_default();
    let report = Report {
        load_steps: solution.as_ref().map_or(0, |s| s.steps.len()),
        cuts: solution.as_ref().map_or(0, |s| s.cuts),
        newton_iterations: solution.as_ref().map_or(0, |s| s.newton_iterations),
        wall_time_s,
        timing: solution.as_ref().map(|s| s.timing).unwrap_or_default(),
        probes: probe_results,
        reactions,
        applied_load,
        tolerance: options.residual_tolerance,
        notices,
        modal: modal_result,
        diagnostics,
        ..report_header(problem, file, &model, &reduction, columns, kernel, kernel_name)
    };
    let state =
        SolvedState { coordinates: e, reference: model.reference.clone(), field, mode_shapes, time_states: Vec::new() };
    Ok((report, state))
}

/// The elimination of `model`'s constraint rows, with a notice of the redundant ones ([`redundant_notice`]).
fn eliminate_rows(problem: &Problem, model: &Model, notices: &mut Vec<String>) -> Result<Reduction> {
    let reduction = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE)?;
    if let Some(first) = reduction.redundant_labels().first() {
        notices.push(redundant_notice(problem, reduction.redundant(), reduction.rows(), first));
    }
    Ok(reduction)
}

/// The reduced model of `model` under `reduction`, assembling on `analysis.threads` threads where given.
fn reduced_model<'a>(problem: &Problem, model: &'a Model, reduction: &'a Reduction) -> ReducedModel<'a> {
    let reduced = ReducedModel::new(model, reduction);
    match problem.analysis.threads {
        Some(threads) => reduced.with_threads(threads),
        None => reduced,
    }
}

/// The notice of redundant constraint rows: calm when they are the rows `layer_supports = "every_layer"` (the
/// connection type 2 default) is known to repeat — each layer's support rows that the layer ties already imply —
/// and a warning otherwise (supports that repeat each other, or a hand-built model).
fn redundant_notice(problem: &Problem, redundant: usize, rows: usize, first: &str) -> String {
    let body = &problem.body;
    let every_layer = match body.layer_supports {
        Some(layers) => layers == SupportLayers::EveryLayer,
        None => body.connection == Connection::Type2,
    };
    if every_layer && body.layup.len() > 1 {
        format!(
            "{redundant} of {rows} constraint rows repeat what the layer ties already hold at the supports and were \
             dropped (redundant; expected with layer_supports = \"every_layer\", the connection type 2 default)"
        )
    } else {
        format!(
            "{redundant} of {rows} constraint rows were redundant (implied by the others) and dropped, first: {first}"
        )
    }
}

/// The report of a run with the fields every analysis fills alike (scene, body, counts, kernel) and the others
/// empty (no steps, probes, reactions or notices; zero applied load), for the analysis to set.
fn report_header(
    problem: &Problem,
    file: &str,
    model: &Model,
    reduction: &Reduction,
    columns: usize,
    kernel: KernelOrigin,
    kernel_name: String,
) -> Report {
    Report {
        scene: file.to_string(),
        analysis: problem.analysis.kind.name().to_string(),
        element: problem.body.kind.name().to_string(),
        elements: columns,
        layers: problem.body.layup.len(),
        raw_coordinates: model.n_coords,
        constraints: ConstraintCounts { rows: reduction.rows(), redundant: reduction.redundant() },
        dofs: reduction.n_reduced(),
        kernel: match kernel {
            KernelOrigin::Generated => KernelUsed::Generated,
            KernelOrigin::Generic => KernelUsed::Generic,
        },
        kernel_name,
        load_steps: 0,
        cuts: 0,
        newton_iterations: 0,
        converged: true,
        wall_time_s: 0.0,
        timing: Default::default(),
        probes: Vec::new(),
        reactions: Vec::new(),
        applied_load: vec![0.0; problem.body.dimension()],
        tolerance: 0.0,
        notices: Vec::new(),
        modal: None,
        diagnostics: Diagnostics::default(),
        dynamic: None,
    }
}
