//! The one-way pipeline of a problem: problem → model → constraint elimination → kernels → reduced assembly →
//! solver → results. Each element family builds its model in its own file; solving and reporting are shared.
//! The pipeline reads the typed [`Problem`] only (a scene file is lowered into one first), after one
//! [`Problem::validate_in`].

mod beam2d;
mod beam3d;
mod plate;
mod results;

use std::rc::Rc;
use std::time::Instant;

use crate::constraints::{DEFAULT_TOLERANCE, check_supported, eliminate};
pub(crate) use crate::error::value_error;
use crate::error::{Error, Result};
use crate::kernel::KernelOrigin;
use crate::material::IsotropicSvk;
use crate::model::{Connection, Continuity, LayerLayout, Model, ReducedModel, SupportLayers};
use crate::problem::{self, BodyKind, Boundary, Problem, SupportAt};
use crate::report::{ConstraintCounts, KernelUsed, Report};
use crate::solver::{StaticOptions, solve_static};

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
    /// Notices for the report (e.g. a generic fallback).
    pub notices: Vec<String>,
    /// Probes.
    pub probes: Vec<ProbeEvaluator>,
    /// Displacement of any material point (reference coordinates as in the problem) at raw coordinates `e`.
    pub field: DisplacementField,
}

/// Displacement `u(e, at)` of material point `at` (the problem's coordinates: [x, y] for beam2d, [x, y, z]
/// otherwise; curved bodies arc length first) at raw coordinates `e`. The point must lie inside the body.
pub type DisplacementField = Rc<dyn Fn(&[f64], &[f64]) -> Vec<f64>>;

/// A beam support's cross-section end (`true` for x = L): beams hold whole cross-sections at x = 0 or x = L,
/// clamped or pinned (validated; the errors only keep the match total). Shared by the beam2d and beam3d builders.
pub(crate) fn beam_support_end(file: &str, i: usize, support: &problem::Support) -> Result<bool> {
    let at_end = match support.at {
        SupportAt::Boundary(Boundary::XStart) => false,
        SupportAt::Boundary(Boundary::XEnd) => true,
        _ => return Err(value_error(file, &format!("supports[{i}].at"), "a beam is supported at x=0 or x=L")),
    };
    if support.kind == problem::SupportKind::SimplySupported {
        return Err(value_error(file, &format!("supports[{i}].kind"), "simply_supported is for plate edges"));
    }
    Ok(at_end)
}

/// Hold the displacement components `components` (axis indices) of a material point at their reference values,
/// one constraint row each. The row of r_c(P) is ∂r_c(P)/∂e, which is the generalized force of a unit force
/// along c at P (its virtual work is δr_c(P)): `unit_load(model_of(mesh), c)` applies that force through the
/// mesh's own point load, so the rows are right for every element and layout the point load handles (the layer
/// holding the point, C0 column coordinates, curved references). `model_of` gives the mesh's model.
pub(crate) fn hold_point<M>(
    mesh: &mut M,
    model_of: impl Fn(&mut M) -> &mut crate::model::Model,
    mut unit_load: impl FnMut(&mut M, usize),
    components: &[usize],
    label: &str,
) {
    for &c in components {
        let n = model_of(mesh).n_coords;
        let saved = std::mem::replace(&mut model_of(mesh).external_force, vec![0.0; n]);
        unit_load(mesh, c);
        let model = model_of(mesh);
        let row = std::mem::replace(&mut model.external_force, saved);
        let terms: Vec<(usize, f64)> =
            row.iter().enumerate().filter(|(_, v)| **v != 0.0).map(|(i, &v)| (i, v)).collect();
        let rhs = terms.iter().map(|&(i, v)| v * model.reference[i]).sum();
        model.constraints.push(crate::constraints::ConstraintRow {
            terms,
            rhs,
            label: format!("{label}, u.{}", ["x", "y", "z"][c]),
        });
    }
}

/// How a scene's layers become elements, before an element kind builds them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SceneLayout {
    /// One multi-layer element per column integrating every layer (type 1 + C1).
    MultiLayerElement,
    /// One C0 column kernel per column on the column's own coordinates (type 1 + C0; beam2d only).
    C0Column,
    /// Separate layer elements tied by constraint rows.
    Layers {
        /// Connection type.
        connection: Connection,
        /// Continuity between neighbouring layers.
        continuity: Continuity,
    },
}

/// The layout of a scene's layers, the same for every element kind. Connection type 1 runs one element per
/// column unless `layer_elements = "separate"`: for C1 the combined multi-layer element, for C0 the C0 column
/// kernel where the element has one (`c0_columns`: beam2d), separate layer elements otherwise; a one-layer C0
/// body is the single-layer element. Type 2 is always separate layer elements. Supports of layers with their
/// own fields follow `layer_supports` (default `every_layer` for type 2, `reference` for type 1). A combination
/// no layout serves is an error naming its key (validation rejects it first; this guards scenes built in code).
pub(crate) fn layer_layout(file: &str, body: &problem::Body, c0_columns: bool) -> Result<(SceneLayout, SupportLayers)> {
    let (connection, continuity) = (body.connection, body.continuity);
    let type1 = connection == Connection::Type1;
    let single = body.layup.len() == 1;
    let layers = SceneLayout::Layers { connection, continuity };
    let one_per_column = match continuity {
        Continuity::C1 => SceneLayout::MultiLayerElement,
        Continuity::C0 if single => SceneLayout::MultiLayerElement,
        Continuity::C0 if c0_columns => SceneLayout::C0Column,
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
    if layout == SceneLayout::MultiLayerElement && !single && body.layer_supports.is_some() {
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

/// [`layer_layout`] for the 3D elements, which have no C0 column kernels: the model's [`LayerLayout`].
pub(crate) fn spatial_layer_layout(file: &str, body: &problem::Body) -> Result<(LayerLayout, SupportLayers)> {
    let (layout, support_layers) = layer_layout(file, body, false)?;
    let layout = match layout {
        SceneLayout::MultiLayerElement => LayerLayout::MultiLayerElement,
        SceneLayout::Layers { connection, continuity } => LayerLayout::Layers { connection, continuity },
        SceneLayout::C0Column => {
            return Err(value_error(file, "body.layer_elements", "C0 column kernels exist for beam2d only"));
        }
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
        let law = match (material.isotropic_svk(), material.orthotropic_ply()) {
            (Some(iso), _) => LayerLaw::Isotropic(iso),
            (None, Some(ply)) => {
                let stiffness = ply.element_stiffness(normal, layer.angle_deg);
                if stiffness.iter().flatten().any(|v| !v.is_finite()) {
                    return Err(singular_ply(file, &key, name));
                }
                LayerLaw::Ply { stiffness, density: ply.density }
            }
            (None, None) => {
                return Err(value_error(file, &key, format!("`{name}` is not an svk or orthotropic material")));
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

/// Validate and run `problem` (built in code, or lowered from a scene by [`crate::scene::load_str`] /
/// [`crate::scene::load_file`]) and report its results; `source` names it in errors and the report (a scene's
/// file name, or [`problem::CODE_SOURCE`]).
pub fn run(problem: &Problem, source: &str) -> Result<Report> {
    run_with_state(problem, source).map(|(report, _)| report)
}

/// [`run`] under the name the command line and the tests use for scenes.
pub fn run_scene(problem: &Problem, file: &str) -> Result<Report> {
    run(problem, file)
}

/// [`run`], also handing back the solved state and the displacement field of any material point.
pub fn run_with_state(problem: &Problem, source: &str) -> Result<(Report, SolvedState)> {
    problem.validate_in(source)?;
    let built = match problem.body.kind {
        BodyKind::Beam2d => beam2d::build(problem, source)?,
        BodyKind::Beam3d => beam3d::build(problem, source)?,
        BodyKind::Plate => plate::build(problem, source)?,
    };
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
}

/// Support check, elimination, static solve and report — shared by every element family.
fn solve(problem: &Problem, file: &str, built: BuiltModel) -> Result<(Report, SolvedState)> {
    let BuiltModel { model, rigid_modes, columns, kernel, kernel_name, notices, probes, field } = built;
    let start = Instant::now();
    check_supported(model.n_coords, &model.constraints, &rigid_modes)?;
    let reduction = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE)?;
    let mut notices = notices;
    if let Some(first) = reduction.redundant_labels().first() {
        notices.push(format!(
            "{} of {} constraint rows were redundant (implied by the others) and dropped, first: {first}",
            reduction.redundant(),
            reduction.rows()
        ));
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
    let solution = solve_static(&reduced, &options)?;
    let wall_time_s = start.elapsed().as_secs_f64();
    let e = reduced.raw_coordinates(&solution.q);
    let (reactions, applied_load) =
        results::support_reactions(&model, &reduction, &rigid_modes, &problem.supports, &e)?;
    let probes = results::probe_results(problem, file, &probes, &e, &model.reference)?;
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
        load_steps: solution.steps.len(),
        cuts: solution.cuts,
        newton_iterations: solution.newton_iterations,
        converged: true,
        wall_time_s,
        timing: solution.timing,
        probes,
        reactions,
        applied_load,
        tolerance: options.residual_tolerance,
        notices: notices.into_iter().chain(problem.notices()).collect(),
    };
    Ok((report, SolvedState { coordinates: e, reference: model.reference.clone(), field }))
}
