//! Problem → model, the same for every element: the problem's layers read for the element ([`layers`]), the
//! layout of its layers ([`layer_layout`]), and one generic [`build`] over the [`Element`] trait that meshes the
//! laminated [`Body`], applies supports, loads and probes and hands a [`BuiltModel`] to the solve. The element
//! is chosen once, by [`BodyKind::dispatch`](crate::element::BodyKind::dispatch) ([`build_model`]).
//!
//! Layout from the problem ([`layer_layout`]): connection type 1 runs one element per column by default
//! (`layer_elements = "auto"` or `"combined"`): with `continuity = "C1"` the multi-layer element, with `"C0"` the
//! C0 column kernel where the element has one (Beam2D12; no tie rows); `layer_elements = "separate"` builds the
//! same body from separate layer elements tied by constraint rows and eliminated (the explicit route, equal to
//! round-off). Type 2 always uses separate layer elements. `body.radius` makes the reference line a circular
//! arc ([`ReferenceLine::from_radius`]): material points are then (arc length, normal offset[, width]); a plate
//! becomes a cylindrical panel curved along x.

use std::rc::Rc;

use crate::element::{Element, ElementFn};
use crate::error::{Error, Result, value_error};
use crate::kernel::{self, KernelKey, KernelOrigin};
use crate::material::{IsotropicSvk, planar_stiffness};
use crate::model::{
    Body, Connection, Continuity, Edge, Laminate, Layer, LayerMaterial, Layout, Model, ReferenceLine, Support,
    SupportLayers,
};
use crate::problem::{self, AnalysisKind, Boundary, Elements, Load, Problem, SupportAt};

/// The model of a validated `problem` with the element its body names.
pub(crate) fn build_model(problem: &Problem, file: &str) -> Result<BuiltModel> {
    struct Build<'a>(&'a Problem, &'a str);
    impl ElementFn for Build<'_> {
        type Output = Result<BuiltModel>;
        fn call<E: Element>(self) -> Result<BuiltModel> {
            build::<E>(self.0, self.1)
        }
    }
    problem.body.kind.dispatch(Build(problem, file))
}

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

/// What [`build`] hands to the solve.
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
pub type DeformationOf = Rc<dyn Fn(&[f64], bool) -> crate::model::Deformation>;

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

/// The problem's layers as layers of element `E`: `svk` through its Lamé constants (a planar element: its
/// plane-stress or plane-strain pair), `orthotropic` plies through their stiffness turned about the stacking
/// axis (planar: condensed to plane stress or strain), hyperelastic laws as they are; SVK layers carry `E`'s
/// shear correction ([`Element::shear_correction`]).
fn layers<E: Element>(problem: &Problem, file: &str) -> Result<Vec<Layer>> {
    let planar = E::KIND.dim() == 2;
    let mut out = Vec::with_capacity(problem.body.layup.len());
    for layer in scene_layers(problem, file, E::NORMAL_AXIS)? {
        let (material, density, shear_correction) = match layer.law {
            LayerLaw::Isotropic(iso) => {
                let (lambda, mu) = if planar { iso.planar_lame() } else { iso.lame() };
                let kappa = E::shear_correction(Some(iso.poisson_ratio));
                (LayerMaterial::Isotropic { lambda, mu }, iso.density, kappa)
            }
            LayerLaw::Ply { stiffness, density } if planar => {
                let c = planar_stiffness(&stiffness, layer.material.plane());
                if c.iter().flatten().any(|v| !v.is_finite()) {
                    return Err(singular_ply(file, &layer.key, layer.name));
                }
                (LayerMaterial::Planar(c), density, E::shear_correction(None))
            }
            LayerLaw::Ply { stiffness, density } => {
                (LayerMaterial::Spatial(stiffness), density, E::shear_correction(None))
            }
            LayerLaw::Hyper { law, density } => (LayerMaterial::Hyperelastic(law), density, 1.0),
        };
        out.push(Layer { thickness: layer.thickness, material, density, shear_correction });
    }
    Ok(out)
}

/// The error of a ply whose stiffness (or its planar condensation) is singular.
pub(crate) fn singular_ply(file: &str, key: &str, name: &str) -> Error {
    value_error(file, key, format!("`{name}`: the ply stiffness is singular"))
}

/// The model of a validated problem meshed with element `E`: the laminate ([`laminate`]); then kernel
/// selection (a C0 column's by its reference layer), the body, supports ([`add_supports`]), loads
/// ([`add_loads`]), probes ([`probe_evaluators`]) and the displacement field.
pub(crate) fn build<E: Element>(problem: &Problem, file: &str) -> Result<BuiltModel> {
    let laminate = laminate::<E>(problem, file)?;
    let key = laminate.kernel_key().map_err(|m| value_error(file, "body.layers", m))?;
    let choice = problem.body.kernel;
    let (kernel, notice) = match key.column {
        Some(r) => kernel::select_column(KernelKey { column: None, ..key }, r, choice),
        None => kernel::select(key, choice),
    }
    .map_err(|m| value_error(file, "body.kernel", m))?;
    let origin = kernel.origin();
    // A laminate of two law families needs the other family's kernel too (selected the same way).
    let mut notices: Vec<String> = notice.into_iter().collect();
    let mut other = |key: KernelKey| {
        let (k, notice) = kernel::select(key, choice)?;
        notices.extend(notice);
        Ok(k)
    };
    let mut mesh = Body::with_kernels(laminate, kernel, &mut other)?;
    add_supports(&mut mesh, problem, file)?;
    let load_vectors = add_loads(&mut mesh, problem, file)?;

    let rigid_modes = mesh.rigid_body_modes();
    // The mass matrix only serves modal and dynamic analyses (the diagnostics of a static run count
    // zero-energy modes against the identity: the count does not depend on the positive definite matrix used).
    let mass = match problem.analysis.kind {
        AnalysisKind::Modal | AnalysisKind::Dynamic => mesh.mass_matrices(),
        _ => Vec::new(),
    };
    let initial_velocity = rigid_velocity(problem, E::KIND.dim(), &rigid_modes, mesh.model.n_coords);
    let curved = mesh.laminate.line.is_curved();
    let columns = mesh.cells();
    let model = mesh.model.clone();
    let mesh = Rc::new(mesh);
    let probes = probe_evaluators(&mesh, problem);
    let field_mesh = mesh.clone();
    let field: DisplacementField = Rc::new(move |e: &[f64], at: &[f64]| field_mesh.displacement(e, at));
    let deformation: DeformationOf = Rc::new(move |e: &[f64], strains: bool| mesh.deformation(e, strains));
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

/// The laminate of a validated problem for element `E`: the layers ([`layers`]), the cells (beams: the count
/// along x; plates: [nx, ny]), the layout ([`layer_layout`]), `E`'s options for the problem's integration and
/// the reference line.
fn laminate<E: Element>(problem: &Problem, file: &str) -> Result<Laminate<E>> {
    let body = &problem.body;
    let layers = layers::<E>(problem, file)?;
    let cells = match (E::SURFACE_DIMS, body.elements) {
        (1, _) => [body.elements_along_x(), 1],
        (_, Elements::Grid(grid)) => grid,
        (_, Elements::Count(_)) => {
            return Err(value_error(file, "body.elements", format!("a {} takes [nx, ny]", body.kind.name())));
        }
    };
    let (layout, support_layers) = layer_layout(file, body, E::KIND.has_c0_columns())?;
    let laminate = Laminate::<E> {
        options: E::options(body.integration_kind()),
        support_layers,
        line: ReferenceLine::from_radius(body.radius),
        ..Laminate::new(body.length, body.width, cells, layers, layout)
    };
    laminate.check_line().map_err(|m| value_error(file, "body.radius", m))?;
    Ok(laminate)
}

/// The problem's supports on `mesh`, in order: material points hold their components; boundaries (beams their
/// end cross-sections, plates their edges) by their kind.
fn add_supports<E: Element>(mesh: &mut Body<E>, problem: &Problem, file: &str) -> Result<()> {
    for (i, support) in problem.supports.iter().enumerate() {
        let label = support.label(i);
        let boundary = match &support.at {
            SupportAt::Point(at) => {
                mesh.hold_point(at, &support.held_components(E::KIND.dim()), &label);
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
    Ok(())
}

/// The problem's loads on `mesh` (point, gravity and — where the element defines one — moment), each also
/// returned as its own raw generalized force (the external force it added), in order.
fn add_loads<E: Element>(mesh: &mut Body<E>, problem: &Problem, file: &str) -> Result<Vec<Vec<f64>>> {
    let (dim, element) = (E::KIND.dim(), problem.body.kind.name());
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
                    Boundary::XEnd => problem.body.length,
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
    Ok(load_vectors)
}

/// The problem's probes on `mesh`: displacement and gradients at each material point, and the cross-section
/// rotation where the element defines one.
fn probe_evaluators<E: Element>(mesh: &Rc<Body<E>>, problem: &Problem) -> Vec<ProbeEvaluator> {
    let rotation = mesh.rotation(&mesh.model.reference, 0.0).is_some();
    let probe = |p: &problem::Probe| {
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
    };
    problem.probes.iter().map(probe).collect()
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
