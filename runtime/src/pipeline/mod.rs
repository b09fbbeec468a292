//! The one-way pipeline of a problem: problem → model → constraint elimination → kernels → reduced assembly →
//! solver → results. Each element family reads its layers and element options in its own file; the body, its
//! supports, loads and probes ([`build_body`]), solving and reporting are shared.
//! The pipeline reads the typed [`Problem`] only (a scene file is lowered into one first), after one
//! [`Problem::validate_in`].

mod beam2d;
mod beam3d;
mod deformation;
mod dynamic;
mod kernels;
pub mod memory;
mod modal;
mod plate;
mod results;

use std::rc::Rc;
use std::time::Instant;

use crate::constraints::{DEFAULT_TOLERANCE, check_supported, eliminate, free_rigid_modes};
use crate::element::{Beam2d3q, Beam2d12, Beam3d3q, Beam3d24, Element};
pub(crate) use crate::error::value_error;
use crate::error::{Error, Result};
use crate::kernel::{self, KernelKey, KernelOrigin};
use crate::material::IsotropicSvk;
use crate::model::{
    Body, Connection, Continuity, Edge, Laminate, Layout, Model, ReducedModel, Support, SupportLayers, reduced_mass,
};
use crate::problem::{self, AnalysisKind, BodyKind, Boundary, Load, Problem, SupportAt};
use crate::report::{ConstraintCounts, KernelUsed, Report};
use crate::solver::{StaticOptions, solve_static_checked};

pub use kernels::{KernelNeed, kernels_needed};

/// A material point whose displacement (and, for beams, cross-section rotation) is reported.
pub struct ProbeEvaluator {
    /// Probe name from the scene.
    pub name: String,
    /// Material point in the reference configuration.
    pub position: Vec<f64>,
    /// Displacement at raw coordinates `e`.
    pub displacement: Box<dyn Fn(&[f64]) -> Vec<f64>>,
    /// Beams: cross-section rotation (about x, y, z) at raw coordinates `e`.
    pub rotation: Option<Box<dyn Fn(&[f64]) -> Vec<f64>>>,
    /// Gradient vectors [r_x, r_y(, r_z)] (each 2 or 3 components) at the point for raw coordinates `e`; with
    /// the reference coordinates, the reference's (for strains and stresses).
    pub gradients: Box<dyn Fn(&[f64]) -> Vec<Vec<f64>>>,
}

/// What an element family's builder hands to the shared solve.
pub struct BuiltModel {
    /// The model before elimination.
    pub model: Model,
    /// Infinitesimal rigid-body modes (raw vectors) with names, for the support check.
    pub rigid_modes: Vec<(String, Vec<f64>)>,
    /// Element columns of the body (multi-layer elements).
    pub columns: usize,
    /// Kernel origin.
    pub kernel: KernelOrigin,
    /// Kernel combination name.
    pub kernel_name: String,
    /// Kernel combination.
    pub key: KernelKey,
    /// Notices for the report (e.g. a generic fallback).
    pub notices: Vec<String>,
    /// Probes.
    pub probes: Vec<ProbeEvaluator>,
    /// Displacement of any material point (reference coordinates as in the problem) at raw coordinates `e`.
    pub field: DisplacementField,
    /// det F and the strains at the elements' points for raw coordinates `e` (the checks of every accepted
    /// state).
    pub deformation: DeformationOf,
    /// Constant element mass matrices (raw coordinate indices, row-major n × n), [`Body::mass_matrices`].
    pub mass: Vec<(Vec<usize>, Vec<f64>)>,
    /// Whether the body's reference line is curved (its mass matrices use the prismatic volume element).
    pub curved: bool,
    /// Each of the problem's loads as a raw generalized force (`loads[i]` at full magnitude, in order).
    pub load_vectors: Vec<Vec<f64>>,
    /// A dynamic analysis: the initial velocity ė₀ in raw coordinates, the exact time derivative of the
    /// reference coordinates under `[initial]`'s rigid rotation about the pivot and uniform translation
    /// (positions and gradients).
    pub initial_velocity: Vec<f64>,
}

/// [`Body::deformation`] of the body a model was built from, at raw coordinates `e`.
pub type DeformationOf = Rc<dyn Fn(&[f64]) -> crate::model::Deformation>;

/// Displacement `u(e, at)` of material point `at` (the problem's coordinates: [x, y] for beam2d, [x, y, z]
/// otherwise; curved bodies arc length first) at raw coordinates `e`. The point must lie inside the body.
pub type DisplacementField = Rc<dyn Fn(&[f64], &[f64]) -> Vec<f64>>;

/// The layout of a scene's layers, the same for every element kind. Connection type 1 runs one element per
/// column unless `layer_elements = "separate"`: for C1 the combined multi-layer element, for C0 the C0 column
/// kernel where the element has one (`c0_columns`: beam2d), separate layer elements otherwise; a one-layer C0
/// body is the single-layer element. Type 2 is always separate layer elements. Supports of layers with their
/// own fields follow `layer_supports` (default `every_layer` for type 2, `reference` for type 1). A combination
/// no layout serves is an error naming its key (validation rejects it first; this guards scenes built in code).
pub(crate) fn layer_layout(file: &str, body: &problem::Body, c0_columns: bool) -> Result<(Layout, SupportLayers)> {
    let (connection, continuity) = (body.connection, body.continuity);
    let type1 = connection == Connection::Type1;
    let single = body.layup.len() == 1;
    let layers = Layout::Layers { connection, continuity };
    let one_per_column = match continuity {
        Continuity::C1 => Layout::MultiLayerElement,
        Continuity::C0 if single => Layout::MultiLayerElement,
        Continuity::C0 if c0_columns => Layout::C0Column,
        Continuity::C0 => layers,
    };
    let layout = match body.layer_elements {
        problem::LayerElements::Auto if type1 => one_per_column,
        problem::LayerElements::Auto | problem::LayerElements::Separate => layers,
        problem::LayerElements::Combined if type1 && one_per_column != layers => one_per_column,
        problem::LayerElements::Combined => {
            return Err(value_error(
                file,
                "body.layer_elements",
                "\"combined\" (one element per column) is connection \"type1\" only, with continuity \"C1\" (or \
                 \"C0\" for beam2d, the C0 column kernel)",
            ));
        }
    };
    if layout == Layout::MultiLayerElement && !single && body.layer_supports.is_some() {
        return Err(value_error(
            file,
            "body.layer_supports",
            "applies to layers with their own fields only (separate layer elements, or a beam2d C0 column)",
        ));
    }
    let support_layers = match (body.layer_supports, connection) {
        (Some(layers), _) => layers,
        (None, Connection::Type2) => SupportLayers::EveryLayer,
        (None, Connection::Type1) => SupportLayers::Reference,
    };
    Ok((layout, support_layers))
}

/// A layer's constitutive law, resolved for the elements.
pub(crate) enum LayerLaw {
    /// Isotropic St. Venant–Kirchhoff.
    Isotropic(IsotropicSvk),
    /// Orthotropic ply: its 6 × 6 stiffness in element axes (fibre turned by the layer's `angle` about the
    /// stacking axis) and density.
    Ply {
        /// Voigt stiffness in element axes.
        stiffness: [[f64; 6]; 6],
        /// ρ.
        density: f64,
    },
    /// A decoupled hyperelastic law (Neo-Hookean, Mooney–Rivlin) and its density.
    Hyper {
        /// The law.
        law: crate::material::Hyperelastic,
        /// ρ.
        density: f64,
    },
}

/// One layer of a problem: thickness, its material, its resolved law, and the key naming it.
pub(crate) struct SceneLayer<'a> {
    /// Thickness, m.
    pub thickness: f64,
    /// The material's name and constants.
    pub name: &'a str,
    pub material: &'a problem::Material,
    /// Its resolved law.
    pub law: LayerLaw,
    /// `body.layers[i].material`.
    pub key: String,
}

/// Every layer of the problem, bottom to top, its law resolved once for all elements: a singular ply stiffness
/// is an error naming `body.layers[i].material`. Plies turn about element axis `normal`, the stacking direction
/// (beams: 1 = y, plates: 2 = z).
pub(crate) fn scene_layers<'a>(problem: &'a Problem, file: &str, normal: usize) -> Result<Vec<SceneLayer<'a>>> {
    let mut out = Vec::with_capacity(problem.body.layup.len());
    for (i, layer) in problem.body.layup.layers.iter().enumerate() {
        let key = format!("body.layers[{i}].material");
        let material = &layer.material;
        let name = material.name.as_str();
        let law = match (material.isotropic_svk(), material.orthotropic_ply(), material.hyperelastic()) {
            (_, _, Some(law)) => LayerLaw::Hyper { law, density: material.density() },
            (Some(iso), _, _) => LayerLaw::Isotropic(iso),
            (None, Some(ply), None) => {
                let stiffness = ply.element_stiffness(normal, layer.angle_deg);
                if stiffness.iter().flatten().any(|v| !v.is_finite()) {
                    return Err(singular_ply(file, &key, name));
                }
                LayerLaw::Ply { stiffness, density: ply.density }
            }
            (None, None, None) => {
                return Err(value_error(
                    file,
                    &key,
                    format!("`{name}` is not an svk, orthotropic, neo-hookean or mooney-rivlin material"),
                ));
            }
        };
        out.push(SceneLayer { thickness: layer.thickness, name, material, law, key });
    }
    Ok(out)
}

/// The error of a ply whose stiffness (or its planar condensation) is singular.
pub(crate) fn singular_ply(file: &str, key: &str, name: &str) -> Error {
    value_error(file, key, format!("`{name}`: the ply stiffness is singular"))
}

/// Mesh a problem's `laminate` (its layers, layout and options already read by the element's builder) and apply
/// the problem's supports, loads and probes — the one skeleton every element family shares: kernel selection
/// (a C0 column's by its reference layer), the body, supports (material points; beams their end
/// cross-sections, plates their edges), loads (point, gravity and — where the element defines one — moment),
/// probes (displacement, and the cross-section rotation where the element defines one) and the displacement
/// field.
pub(crate) fn build_body<E: Element>(problem: &Problem, file: &str, laminate: Laminate<E>) -> Result<BuiltModel> {
    let body = &problem.body;
    let (dim, element) = (E::KIND.dim(), body.kind.name());
    laminate.check_line().map_err(|m| value_error(file, "body.radius", m))?;
    let key = laminate.kernel_key().map_err(|m| value_error(file, "body.layers", m))?;
    let (kernel, notice) = match key.column {
        Some(r) => kernel::select_column(KernelKey { column: None, ..key }, r, body.kernel),
        None => kernel::select(key, body.kernel),
    }
    .map_err(|m| value_error(file, "body.kernel", m))?;
    let origin = kernel.origin();
    // A laminate of two law families needs the other family's kernel too (selected the same way).
    let mut notices: Vec<String> = notice.into_iter().collect();
    let mut other = |key: KernelKey| {
        let (k, notice) = kernel::select(key, body.kernel)?;
        notices.extend(notice);
        Ok(k)
    };
    let mut mesh = Body::with_kernels(laminate, kernel, &mut other)?;

    for (i, support) in problem.supports.iter().enumerate() {
        let label = support.label(i);
        let boundary = match &support.at {
            SupportAt::Point(at) => {
                mesh.hold_point(at, &support.held_components(dim), &label);
                continue;
            }
            SupportAt::Boundary(boundary) => *boundary,
        };
        let at = format!("supports[{i}].at");
        let edge = match boundary {
            Boundary::XStart => Edge::XStart,
            Boundary::XEnd => Edge::XEnd,
            _ if E::SURFACE_DIMS == 1 => return Err(value_error(file, &at, "a beam is supported at x=0 or x=L")),
            Boundary::YStart => Edge::YStart,
            Boundary::YEnd => Edge::YEnd,
        };
        let kind = match support.kind {
            problem::SupportKind::Clamped => Support::Clamped,
            problem::SupportKind::Pinned => Support::Pinned,
            problem::SupportKind::SimplySupported if E::SURFACE_DIMS == 1 => {
                return Err(value_error(file, &format!("supports[{i}].kind"), "simply_supported is for plate edges"));
            }
            problem::SupportKind::SimplySupported => Support::SimplySupported,
        };
        mesh.support(edge, kind, &label);
    }
    let mut load_vectors = Vec::with_capacity(problem.loads.len());
    for (i, load) in problem.loads.iter().enumerate() {
        let before = mesh.model.external_force.clone();
        let place = format!("loads[{i}]");
        let components = |v: &[f64]| match v.len() == dim {
            true => Ok(()),
            false => Err(value_error(file, &place, format!("a {element} load needs {dim} components"))),
        };
        match load {
            Load::Point { at, force } => {
                components(at)?;
                components(force)?;
                mesh.point_load(at, force);
            }
            Load::Gravity { acceleration } => {
                components(acceleration)?;
                mesh.gravity(acceleration);
            }
            Load::Moment { at, moment } => {
                let x = match at {
                    Boundary::XStart => 0.0,
                    Boundary::XEnd => body.length,
                    _ => return Err(value_error(file, &format!("{place}.at"), "a moment acts at x=0 or x=L")),
                };
                let m = match moment.as_slice() {
                    [a, b, c] => [*a, *b, *c],
                    _ => return Err(value_error(file, &place, "a moment needs 3 components")),
                };
                if !mesh.moment(x, m) {
                    return Err(value_error(file, &place, format!("this load is not available for {element} yet")));
                }
            }
        }
        load_vectors.push(mesh.model.external_force.iter().zip(&before).map(|(a, b)| a - b).collect());
    }

    let rigid_modes = mesh.rigid_body_modes();
    // The mass matrix only serves modal and dynamic analyses (the diagnostics of a static run count
    // zero-energy modes against the identity: the count does not depend on the positive definite matrix used).
    let mass = match problem.analysis.kind {
        AnalysisKind::Modal | AnalysisKind::Dynamic => mesh.mass_matrices(),
        _ => Vec::new(),
    };
    let initial_velocity = rigid_velocity(problem, dim, &rigid_modes, mesh.model.n_coords);
    let curved = mesh.laminate.line.is_curved();
    let columns = mesh.cells();
    let model = mesh.model.clone();
    let rotation = mesh.rotation(&model.reference, 0.0).is_some();
    let mesh = Rc::new(mesh);
    let field_mesh = mesh.clone();
    let field: DisplacementField = Rc::new(move |e: &[f64], at: &[f64]| field_mesh.displacement(e, at));
    let deformation_mesh = mesh.clone();
    let deformation: DeformationOf = Rc::new(move |e: &[f64]| deformation_mesh.deformation(e));
    let probes = problem
        .probes
        .iter()
        .map(|p| {
            let (m1, m2, m3, at) = (mesh.clone(), mesh.clone(), mesh.clone(), p.at.clone());
            let x = at.first().copied().unwrap_or(0.0);
            let point = at.clone();
            ProbeEvaluator {
                name: p.name.clone(),
                position: p.at.clone(),
                displacement: Box::new(move |e: &[f64]| m1.displacement(e, &at)),
                rotation: rotation.then(|| {
                    Box::new(move |e: &[f64]| m2.rotation(e, x).unwrap_or_default().to_vec())
                        as Box<dyn Fn(&[f64]) -> Vec<f64>>
                }),
                gradients: Box::new(move |e: &[f64]| m3.gradients(e, &point)),
            }
        })
        .collect();
    Ok(BuiltModel {
        model,
        rigid_modes,
        columns,
        kernel: origin,
        kernel_name: key.to_string(),
        key,
        notices,
        probes,
        field,
        deformation,
        mass,
        curved,
        load_vectors,
        initial_velocity,
    })
}

/// ė₀ of `[initial]`: ω × (X − p) + v on the position coordinates and ω × g on the gradients, p the first point
/// support (else the origin) — a combination of the body's infinitesimal rigid-body modes (`modes`: the
/// translations along each axis, then the rotations about the origin: z for a planar body, x, y, z otherwise),
/// which move positions and gradients exactly so.
fn rigid_velocity(problem: &Problem, dim: usize, modes: &[(String, Vec<f64>)], n: usize) -> Vec<f64> {
    let mut out = vec![0.0; n];
    if problem.initial.is_rest() {
        return out;
    }
    let omega = problem.initial.omega();
    let pivot: Vec<f64> = problem
        .supports
        .iter()
        .find_map(|s| match &s.at {
            SupportAt::Point(p) => Some(p.clone()),
            SupportAt::Boundary(_) => None,
        })
        .unwrap_or_default();
    let p = |i: usize| pivot.get(i).copied().unwrap_or(0.0);
    // ω × p, subtracted from the translation so that the rotation is about p.
    let wp = [omega[1] * p(2) - omega[2] * p(1), omega[2] * p(0) - omega[0] * p(2), omega[0] * p(1) - omega[1] * p(0)];
    let mut weights: Vec<f64> =
        (0..dim).map(|c| problem.initial.velocity.get(c).copied().unwrap_or(0.0) - wp[c]).collect();
    match dim {
        2 => weights.push(omega[2]),
        _ => weights.extend(omega),
    }
    for ((_, mode), w) in modes.iter().zip(weights) {
        if w != 0.0 {
            out.iter_mut().zip(mode).for_each(|(o, m)| *o += w * m);
        }
    }
    out
}

/// Validate and run `problem` (built in code, or lowered from a scene by [`crate::scene::load_str`] /
/// [`crate::scene::load_file`]) and report its results; `source` names it in errors and the report (a scene's
/// file name, or [`problem::CODE_SOURCE`]).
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
    let built = match problem.body.kind {
        BodyKind::Beam2d => beam2d::build::<Beam2d12>(problem, source)?,
        BodyKind::Beam2d3q => beam2d::build::<Beam2d3q>(problem, source)?,
        BodyKind::Beam3d => beam3d::build::<Beam3d24>(problem, source)?,
        BodyKind::Beam3d3q => beam3d::build::<Beam3d3q>(problem, source)?,
        BodyKind::Plate => plate::build(problem, source)?,
    };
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
    let free_rigid = free_modes.len();
    let reduction = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE)?;
    let mut notices = notices;
    if let Some(first) = reduction.redundant_labels().first() {
        notices.push(redundant_notice(problem, reduction.redundant(), reduction.rows(), first));
    }
    let mut reduced = ReducedModel::new(&model, &reduction);
    if let Some(threads) = problem.analysis.threads {
        reduced = reduced.with_threads(threads);
    }
    let mut options = StaticOptions {
        load_steps: problem.analysis.load_steps,
        max_iterations: problem.analysis.max_iterations,
        ..StaticOptions::default()
    };
    if let Some(tol) = problem.analysis.tolerance {
        options.residual_tolerance = tol;
    }
    // Every accepted state: no element turned inside out (det F > 0 at every point); the last one's strains.
    let mut last = None;
    let solution = if static_solve {
        Some(solve_static_checked(&reduced, &options, &mut |q, load_factor| {
            let state = deformation_of(&reduced.raw_coordinates(q));
            deformation::check_inverted(problem, &state, load_factor)?;
            last = Some(state);
            Ok(())
        })?)
    } else {
        None
    };
    if let Some(state) = &last {
        notices.extend(deformation::strain_notice(problem, state));
    }
    if let Some(solution) = &solution {
        let load_norm = reduced.external_force().iter().map(|f| f * f).sum::<f64>().sqrt();
        notices.extend(deformation::roundoff_notice(problem, solution, load_norm, options.residual_tolerance));
    }
    let q = solution.as_ref().map_or_else(|| reduced.reference_q(), |s| s.q.clone());
    let e = reduced.raw_coordinates(&q);

    let mass_r = reduced_mass(&mass, &reduction)?;
    let massive = modal && problem.body.layup.layers.iter().all(|l| l.material.density() > 0.0);
    // The free rigid-body modes in reduced coordinates (they satisfy the homogeneous constraints: T q = δe).
    let free_reduced: Vec<Vec<f64>> =
        free_modes.iter().map(|v| reduction.independent().iter().map(|&i| v[i]).collect()).collect();
    let mut tangent = modal::TangentAnalysis::new(&reduced, &mass_r, massive, &free_reduced, &q)?;
    let modal_result = if modal {
        if let Some(i) = problem.body.layup.layers.iter().position(|l| l.material.density() <= 0.0) {
            return Err(value_error(
                file,
                &format!("body.layers[{i}].material"),
                format!(
                    "`{}` has density 0: a modal analysis needs a positive density in every layer",
                    problem.body.layup.layers[i].material.name
                ),
            ));
        }
        if free_rigid > 0 {
            notices.push(format!("free body: {free_rigid} rigid-body mode(s) ({free_names}) at ≈ 0 Hz"));
        }
        if !static_solve && !problem.loads.is_empty() {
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
        let result = tangent.modes(problem.analysis.modes, problem.analysis.prestress, &model.reference, &probes)?;
        if result.negative_modes > 0 {
            notices.push(format!(
                "UNRELIABLE: {} negative eigenvalue(s) of the tangent: the state is unstable (past buckling), its \
                 negative modes are reported at 0 Hz",
                result.negative_modes
            ));
        }
        Some(result)
    } else {
        None
    };
    let mut diagnostics = tangent.diagnostics();
    diagnostics.newton_history = solution.as_ref().map(|s| s.history.clone()).unwrap_or_default();
    let wall_time_s = start.elapsed().as_secs_f64();
    let (reactions, applied_load) = match static_solve {
        true => results::support_reactions(&model, &reduction, &rigid_modes, &problem.supports, &e)?,
        false => (Vec::new(), vec![0.0; problem.body.dimension()]),
    };
    let probe_results = results::probe_results(problem, file, &probes, &e, &model.reference)?;
    let notices: Vec<String> = notices.into_iter().chain(problem.notices()).chain(diagnostics.notices()).collect();
    let mode_shapes = tangent.take_shapes();
    let report = Report {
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
        load_steps: solution.as_ref().map_or(0, |s| s.steps.len()),
        cuts: solution.as_ref().map_or(0, |s| s.cuts),
        newton_iterations: solution.as_ref().map_or(0, |s| s.newton_iterations),
        converged: true,
        wall_time_s,
        timing: solution.as_ref().map(|s| s.timing).unwrap_or_default(),
        probes: probe_results,
        reactions,
        applied_load,
        tolerance: options.residual_tolerance,
        notices,
        modal: modal_result,
        diagnostics,
        dynamic: None,
    };
    let state =
        SolvedState { coordinates: e, reference: model.reference.clone(), field, mode_shapes, time_states: Vec::new() };
    Ok((report, state))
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
