//! The one-way pipeline of a scene: scene → model → constraint elimination → kernels → reduced assembly →
//! solver → results. Each element family builds its model in its own file; solving and reporting are shared.

mod beam2d;
mod beam3d;
mod plate;

use std::rc::Rc;
use std::time::Instant;

use crate::constraints::{DEFAULT_TOLERANCE, check_supported, eliminate};
use crate::element::Element;
use crate::error::{Error, Result};
use crate::kernel::{self, KernelChoice, KernelKey, KernelOrigin};
use crate::material::IsotropicSvk;
use crate::model::{Body, Connection, Continuity, Edge, Laminate, Layout, Model, ReducedModel, Support, SupportLayers};
use crate::report::{ConstraintCounts, KernelUsed, ProbeResult, Report};
use crate::scene::{self, ElementType, LoadSpec, Scene};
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

/// The layout of a scene's layers, the same for every element kind. Connection type 1 runs one element per
/// column unless `layer_elements = "separate"`: for C1 the combined multi-layer element, for C0 the C0 column
/// kernel where the element has one (`c0_columns`: beam2d), separate layer elements otherwise; a one-layer C0
/// body is the single-layer element. Type 2 is always separate layer elements. Supports of layers with their
/// own fields follow `layer_supports` (default `every_layer` for type 2, `reference` for type 1). A combination
/// no layout serves is an error naming its key (validation rejects it first; this guards scenes built in code).
pub(crate) fn layer_layout(file: &str, body: &scene::Body, c0_columns: bool) -> Result<(Layout, SupportLayers)> {
    let connection = match body.connection {
        scene::Connection::Type1 => Connection::Type1,
        scene::Connection::Type2 => Connection::Type2,
    };
    let continuity = match body.continuity {
        scene::Continuity::C0 => Continuity::C0,
        scene::Continuity::C1 => Continuity::C1,
    };
    let type1 = connection == Connection::Type1;
    let single = body.layers.len() == 1;
    let layers = Layout::Layers { connection, continuity };
    let one_per_column = match continuity {
        Continuity::C1 => Layout::MultiLayerElement,
        Continuity::C0 if single => Layout::MultiLayerElement,
        Continuity::C0 if c0_columns => Layout::C0Column,
        Continuity::C0 => layers,
    };
    let layout = match body.layer_elements {
        scene::LayerElements::Auto if type1 => one_per_column,
        scene::LayerElements::Auto | scene::LayerElements::Separate => layers,
        scene::LayerElements::Combined if type1 && one_per_column != layers => one_per_column,
        scene::LayerElements::Combined => {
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
        (Some(scene::LayerSupports::EveryLayer), _) | (None, Connection::Type2) => SupportLayers::EveryLayer,
        (Some(scene::LayerSupports::Reference), _) | (None, Connection::Type1) => SupportLayers::Reference,
    };
    Ok((layout, support_layers))
}

/// A layer's constitutive law as the scene gives it, checked.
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

/// One layer of a scene: thickness, its `[materials.NAME]` table, its checked law, and the key naming it.
pub(crate) struct SceneLayer<'a> {
    /// Thickness, m.
    pub thickness: f64,
    /// The material's name and table.
    pub name: &'a str,
    pub material: &'a scene::Material,
    /// Its checked law.
    pub law: LayerLaw,
    /// `body.layers[i].material`.
    pub key: String,
}

/// Every layer of the scene, bottom to top, its law resolved once for all elements: an unknown material, an
/// invalid ply or a singular ply stiffness is an error naming `body.layers[i].material`. Plies turn about element
/// axis `normal`, the stacking direction (beams: 1 = y, plates: 2 = z).
pub(crate) fn scene_layers<'a>(scene: &'a Scene, file: &str, normal: usize) -> Result<Vec<SceneLayer<'a>>> {
    let mut out = Vec::with_capacity(scene.body.layers.len());
    for (i, layer) in scene.body.layers.iter().enumerate() {
        let key = format!("body.layers[{i}].material");
        let name = &layer.material;
        let material =
            scene.materials.get(name).ok_or_else(|| value_error(file, &key, format!("no material `{name}`")))?;
        let law = if let Some(iso) = material.isotropic_svk() {
            LayerLaw::Isotropic(iso)
        } else if let Some(ply) = material.orthotropic_ply() {
            ply.check().map_err(|m| value_error(file, &key, format!("`{name}`: {m}")))?;
            let stiffness = ply.element_stiffness(normal, layer.angle);
            if stiffness.iter().flatten().any(|v| !v.is_finite()) {
                return Err(singular_ply(file, &key, name));
            }
            LayerLaw::Ply { stiffness, density: ply.density }
        } else {
            return Err(value_error(file, &key, format!("`{name}` is not an svk or orthotropic material")));
        };
        out.push(SceneLayer { thickness: layer.thickness, name, material, law, key });
    }
    Ok(out)
}

/// The error of a ply whose stiffness (or its planar condensation) is singular.
pub(crate) fn singular_ply(file: &str, key: &str, name: &str) -> Error {
    value_error(file, key, format!("`{name}`: the ply stiffness is singular"))
}

/// The scene's kernel choice in the runtime's terms.
pub(crate) fn kernel_choice(choice: scene::KernelChoice) -> KernelChoice {
    match choice {
        scene::KernelChoice::Auto => KernelChoice::Auto,
        scene::KernelChoice::Generated => KernelChoice::Generated,
        scene::KernelChoice::Generic => KernelChoice::Generic,
    }
}

/// Mesh a scene's `laminate` (its layers, layout and options already read by the element's builder) and apply
/// the scene's supports, loads and probes — the one skeleton every element family shares: kernel selection
/// (a C0 column's by its reference layer), the body, supports (material points; beams their end cross-sections,
/// plates their edges), loads (point, gravity and — where the element defines one — moment), probes
/// (displacement, and the cross-section rotation where the element defines one).
pub(crate) fn build_body<E: Element>(scene: &Scene, file: &str, laminate: Laminate<E>) -> Result<BuiltModel> {
    let body = &scene.body;
    let (dim, element) = (E::KIND.dim(), body.element.name());
    laminate.check_line().map_err(|m| value_error(file, "body.radius", m))?;
    let key = laminate.kernel_key().map_err(|m| value_error(file, "body.layers", m))?;
    let choice = kernel_choice(body.kernel);
    let (kernel, notice) = match key.column {
        Some(r) => kernel::select_column(KernelKey { column: None, ..key }, r, choice),
        None => kernel::select(key, choice),
    }
    .map_err(|m| value_error(file, "body.kernel", m))?;
    let origin = kernel.origin();
    let mut mesh = Body::new(laminate, kernel)?;

    for (i, support) in scene.supports.iter().enumerate() {
        let label = format!("supports[{i}] ({} at {})", support.kind.name(), support.at);
        if let Some(at) = support.point() {
            mesh.hold_point(at, &support.held_components(dim), &label);
            continue;
        }
        let at = format!("supports[{i}].at");
        let boundary =
            support.boundary(body).ok_or_else(|| value_error(file, &at, format!("invalid `{}`", support.at)))?;
        let edge = match boundary {
            scene::Boundary::XStart => Edge::XStart,
            scene::Boundary::XEnd => Edge::XEnd,
            _ if E::SURFACE_DIMS == 1 => return Err(value_error(file, &at, "a beam is supported at x=0 or x=L")),
            scene::Boundary::YStart => Edge::YStart,
            scene::Boundary::YEnd => Edge::YEnd,
        };
        let kind = match support.kind {
            scene::SupportKind::Clamped => Support::Clamped,
            scene::SupportKind::Pinned => Support::Pinned,
            scene::SupportKind::SimplySupported if E::SURFACE_DIMS == 1 => {
                return Err(value_error(file, &format!("supports[{i}].kind"), "simply_supported is for plate edges"));
            }
            scene::SupportKind::SimplySupported => Support::SimplySupported,
        };
        mesh.support(edge, kind, &label);
    }
    for (i, load) in scene.loads.iter().enumerate() {
        let place = format!("loads[{i}]");
        let components = |v: &[f64]| {
            (v.len() >= dim).then_some(()).ok_or_else(|| value_error(file, &place, format!("a {element} load needs {dim} components")))
        };
        match load.spec() {
            Some(LoadSpec::Point { at, force }) => {
                components(at)?;
                components(force)?;
                mesh.point_load(at, force);
            }
            Some(LoadSpec::Gravity { acceleration }) => {
                components(acceleration)?;
                mesh.gravity(acceleration);
            }
            Some(LoadSpec::Moment { at, moment }) => {
                let x = match scene::parse_boundary(at, body.length, body.width) {
                    Ok(scene::Boundary::XStart) => 0.0,
                    Ok(scene::Boundary::XEnd) => body.length,
                    _ => return Err(value_error(file, &format!("{place}.at"), "a moment acts at x=0 or x=L")),
                };
                components(moment)?;
                if !mesh.moment(x, [moment[0], moment[1], moment.get(2).copied().unwrap_or(0.0)]) {
                    return Err(value_error(file, &place, format!("this load is not available for {element} yet")));
                }
            }
            None => return Err(value_error(file, &place, "invalid load")),
        }
    }

    let rigid_modes = mesh.rigid_body_modes();
    let columns = mesh.cells();
    let model = mesh.model.clone();
    let rotation = mesh.rotation(&model.reference, 0.0).is_some();
    let mesh = Rc::new(mesh);
    let probes = scene
        .probes
        .iter()
        .map(|p| {
            let (m1, m2, at) = (mesh.clone(), mesh.clone(), p.at.clone());
            let x = at.first().copied().unwrap_or(0.0);
            ProbeEvaluator {
                name: p.name.clone(),
                position: p.at.clone(),
                displacement: Box::new(move |e: &[f64]| m1.displacement(e, &at)),
                rotation: rotation.then(|| {
                    Box::new(move |e: &[f64]| m2.rotation(e, x).unwrap_or_default().to_vec())
                        as Box<dyn Fn(&[f64]) -> Vec<f64>>
                }),
            }
        })
        .collect();
    Ok(BuiltModel {
        model,
        rigid_modes,
        columns,
        kernel: origin,
        kernel_name: key.to_string(),
        notices: notice.into_iter().collect(),
        probes,
    })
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
    let mut reduced = ReducedModel::new(&model, &reduction);
    if let Some(threads) = scene.analysis.threads {
        reduced = reduced.with_threads(threads);
    }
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
        timing: solution.timing,
        probes,
        notices,
    })
}
