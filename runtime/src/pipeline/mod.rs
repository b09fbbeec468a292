//! The one-way pipeline of a scene: scene → model → constraint elimination → kernels → reduced assembly →
//! solver → results. Each element family builds its model in its own file; solving and reporting are shared.

mod beam2d;
mod beam3d;
mod plate;

use std::time::Instant;

use crate::constraints::{DEFAULT_TOLERANCE, check_supported, eliminate};
use crate::error::{Error, Result};
use crate::kernel::{KernelChoice, KernelOrigin};
use crate::model::{Connection, Continuity, LayerLayout, Model, ReducedModel, SupportLayers};
use crate::report::{ConstraintCounts, KernelUsed, ProbeResult, Report};
use crate::scene::{self, ElementType, Scene};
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
}

/// A `SceneValue` error.
pub(crate) fn value_error(file: &str, key: &str, message: impl Into<String>) -> Error {
    Error::SceneValue { file: file.into(), key: key.into(), message: message.into() }
}

/// A beam support's cross-section end (`true` for x = L), checked: beams hold whole cross-sections at x = 0 or
/// x = L, clamped or pinned. Shared by the beam2d and beam3d builders.
pub(crate) fn beam_support_end(file: &str, body: &scene::Body, i: usize, support: &scene::Support) -> Result<bool> {
    let boundary = support
        .boundary(body)
        .ok_or_else(|| value_error(file, &format!("supports[{i}].at"), format!("invalid `{}`", support.at)))?;
    let at_end = match boundary {
        scene::Boundary::XStart => false,
        scene::Boundary::XEnd => true,
        _ => return Err(value_error(file, &format!("supports[{i}].at"), "a beam is supported at x=0 or x=L")),
    };
    if support.kind == scene::SupportKind::SimplySupported {
        return Err(value_error(file, &format!("supports[{i}].kind"), "simply_supported is for plate edges"));
    }
    Ok(at_end)
}

/// The layout of a beam3d or plate scene's layers, exactly as beam2d reads it: `connection = "type1"` +
/// `continuity = "C1"` is the combined multi-layer element unless `layer_elements = "separate"`; every other
/// combination is separate layer elements. Supports of separate layers follow `layer_supports` (default
/// `every_layer` for type 2, `reference` for type 1). A combination no layout serves is an error naming its key
/// (validation rejects it first; this guards scenes built in code).
pub(crate) fn layer_layout(file: &str, body: &scene::Body) -> Result<(LayerLayout, SupportLayers)> {
    let connection = match body.connection {
        scene::Connection::Type1 => Connection::Type1,
        scene::Connection::Type2 => Connection::Type2,
    };
    let continuity = match body.continuity {
        scene::Continuity::C0 => Continuity::C0,
        scene::Continuity::C1 => Continuity::C1,
    };
    let type1_c1 = connection == Connection::Type1 && continuity == Continuity::C1;
    let combined = match body.layer_elements {
        scene::LayerElements::Auto => type1_c1,
        scene::LayerElements::Combined if type1_c1 => true,
        scene::LayerElements::Combined => {
            return Err(value_error(
                file,
                "body.layer_elements",
                "\"combined\" (one element integrating every layer) is connection \"type1\" with continuity \"C1\" only",
            ));
        }
        scene::LayerElements::Separate => false,
    };
    if combined && body.layer_supports.is_some() {
        return Err(value_error(file, "body.layer_supports", "applies to separate layer elements only"));
    }
    let support_layers = match (body.layer_supports, connection) {
        (Some(scene::LayerSupports::EveryLayer), _) | (None, Connection::Type2) => SupportLayers::EveryLayer,
        (Some(scene::LayerSupports::Reference), _) | (None, Connection::Type1) => SupportLayers::Reference,
    };
    let layout = if combined { LayerLayout::MultiLayerElement } else { LayerLayout::Layers { connection, continuity } };
    Ok((layout, support_layers))
}

/// The scene's kernel choice in the runtime's terms.
pub(crate) fn kernel_choice(choice: scene::KernelChoice) -> KernelChoice {
    match choice {
        scene::KernelChoice::Auto => KernelChoice::Auto,
        scene::KernelChoice::Generated => KernelChoice::Generated,
        scene::KernelChoice::Generic => KernelChoice::Generic,
    }
}

/// Run a validated scene (from [`scene::load_str`] / [`scene::load_file`]) and report its results.
pub fn run_scene(scene: &Scene, file: &str) -> Result<Report> {
    let built = match scene.body.element {
        ElementType::Beam2d => beam2d::build(scene, file)?,
        ElementType::Beam3d => beam3d::build(scene, file)?,
        ElementType::Plate => plate::build(scene, file)?,
    };
    solve(scene, file, built)
}

/// Support check, elimination, static solve and report — shared by every element family.
fn solve(scene: &Scene, file: &str, built: BuiltModel) -> Result<Report> {
    let BuiltModel { model, rigid_modes, columns, kernel, kernel_name, notices, probes } = built;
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
    let reduced = ReducedModel::new(&model, &reduction);
    let mut options = StaticOptions {
        load_steps: scene.analysis.load_steps,
        max_iterations: scene.analysis.max_iterations,
        ..StaticOptions::default()
    };
    if let Some(tol) = scene.analysis.tolerance {
        options.residual_tolerance = tol;
    }
    let solution = solve_static(&reduced, &options)?;
    let wall_time_s = start.elapsed().as_secs_f64();
    let e = reduced.raw_coordinates(&solution.q);
    let probes = probes
        .iter()
        .map(|p| ProbeResult {
            name: p.name.clone(),
            position: p.position.clone(),
            displacement: (p.displacement)(&e),
            rotation: p.rotation.as_ref().map(|r| r(&e)),
        })
        .collect();
    Ok(Report {
        scene: file.to_string(),
        analysis: scene.analysis.kind.name().to_string(),
        element: scene.body.element.name().to_string(),
        elements: columns,
        layers: scene.body.layers.len(),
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
        probes,
        notices,
    })
}
