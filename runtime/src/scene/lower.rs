//! The one lowering step: a parsed [`Scene`] (the serde schema, strings and all) becomes a validated
//! [`Problem`]. This is the only place scene strings become types: material names are resolved into the layers
//! that name them, boundary names (`"x=L"`) and component names (`"y"`) are parsed, the selector-dependent keys
//! of materials and loads are checked against their `model`/`kind`, and announced-but-unavailable values are
//! rejected. The typed checks then run once, in [`Problem::validate_in`]; nothing downstream re-checks.

use std::collections::BTreeMap;

use super::boundary::parse_boundary;
use super::schema::{self, Scene};
use super::values::{Constants, LoadAt};
use crate::error::Error;
use crate::problem::checks::{bad_component, clip, positive, quoted, value_error};
use crate::problem::{
    self, Analysis, AnalysisKind, Axis, Body, BodyKind, Connection, Continuity, Integration, KernelChoice, Layer,
    LayerElements, Layup, Load, Material, MaterialLaw, Probe, ProbeQuantity, Problem, Support, SupportAt,
    SupportLayers,
};

/// Lowers and validates `scene`; `file` names it in errors (every error is [`Error::SceneValue`] with the key).
pub fn lower(scene: &Scene, file: &str) -> Result<Problem, Error> {
    let analysis = analysis(&scene.analysis, file)?;
    let kind = scene.body.element;
    let mut materials = BTreeMap::new();
    for (name, m) in &scene.materials {
        materials.insert(name.as_str(), material(name, m, file)?);
    }
    let body = body(&scene.body, kind, &materials, file)?;
    let supports = scene
        .supports
        .iter()
        .enumerate()
        .map(|(i, s)| support(s, &format!("supports[{i}]"), &scene.body, file))
        .collect::<Result<_, _>>()?;
    let loads = scene
        .loads
        .iter()
        .enumerate()
        .map(|(i, l)| load(l, &format!("loads[{i}]"), &scene.body, file))
        .collect::<Result<_, _>>()?;
    let probes = scene.probes.iter().enumerate().map(|(i, p)| probe(p, i, file)).collect::<Result<_, _>>()?;
    let output = output(scene.output.as_ref(), file)?;
    let (initial, time_functions) = dynamic_inputs(scene, file)?;
    let problem = Problem { body, supports, loads, probes, analysis, output, initial, time_functions };
    problem.validate_in(file)?;
    // Tables no layer names are checked too (the problem holds only the materials its layers use).
    for m in materials.values() {
        if !problem.body.layup.layers.iter().any(|l| l.material.name == m.name) {
            problem::validate_material(m, kind, file)?;
        }
    }
    Ok(problem)
}

/// A probe, its `quantities` names parsed (an unknown name is an error naming `probes[i].quantities[j]`).
fn probe(p: &schema::Probe, i: usize, file: &str) -> Result<Probe, Error> {
    let mut quantities = Vec::new();
    for (j, name) in p.quantities.iter().flatten().enumerate() {
        let q = ProbeQuantity::from_name(name).ok_or_else(|| {
            let accepted: Vec<String> = ProbeQuantity::ALL.iter().map(|q| format!("{:?}", q.name())).collect();
            value_error(
                file,
                &format!("probes[{i}].quantities[{j}]"),
                format!("unknown probe quantity {name:?} (accepted: {})", accepted.join(", ")),
            )
        })?;
        quantities.push(q);
    }
    Ok(Probe::new(p.name.clone(), p.at.clone()).with_quantities(quantities))
}

fn analysis(a: &schema::Analysis, file: &str) -> Result<Analysis, Error> {
    let kind = match a.kind {
        schema::AnalysisKind::Static => AnalysisKind::Static,
        schema::AnalysisKind::Modal => AnalysisKind::Modal,
        schema::AnalysisKind::Dynamic => AnalysisKind::Dynamic,
    };
    let dynamic_keys = [
        ("analysis.end_time", a.end_time.is_some()),
        ("analysis.time_step", a.time_step.is_some()),
        ("analysis.integrator", a.integrator.is_some()),
        ("analysis.rho_inf", a.rho_inf.is_some()),
        ("analysis.output_every", a.output_every.is_some()),
        ("analysis.rayleigh_alpha", a.rayleigh_alpha.is_some()),
        ("analysis.rayleigh_beta", a.rayleigh_beta.is_some()),
        ("analysis.max_cuts", a.max_cuts.is_some()),
    ];
    if kind != AnalysisKind::Dynamic {
        if let Some((key, _)) = dynamic_keys.iter().find(|(_, given)| *given) {
            return Err(value_error(file, key, "applies to kind = \"dynamic\" only"));
        }
    } else {
        for (key, given) in &dynamic_keys[..2] {
            if !given {
                return Err(value_error(file, key, "missing: a dynamic analysis needs end_time and time_step (s)"));
            }
        }
    }
    let d = problem::Dynamic::default();
    let dynamic = problem::Dynamic {
        end_time: a.end_time.unwrap_or(d.end_time),
        time_step: a.time_step.unwrap_or(d.time_step),
        integrator: match a.integrator {
            None | Some(schema::IntegratorKind::GeneralizedAlpha) => problem::Integrator::GeneralizedAlpha,
            Some(schema::IntegratorKind::CentralDifference) => problem::Integrator::CentralDifference,
        },
        rho_inf: a.rho_inf.unwrap_or(d.rho_inf),
        output_every: a.output_every.unwrap_or(d.output_every),
        rayleigh_alpha: a.rayleigh_alpha.unwrap_or(d.rayleigh_alpha),
        rayleigh_beta: a.rayleigh_beta.unwrap_or(d.rayleigh_beta),
        max_cuts: a.max_cuts.unwrap_or(d.max_cuts),
    };
    if kind != AnalysisKind::Modal {
        for (key, given) in [("analysis.modes", a.modes.is_some()), ("analysis.prestress", a.prestress.is_some())] {
            if given {
                return Err(value_error(file, key, "applies to kind = \"modal\" only"));
            }
        }
    }
    let defaults = Analysis::default();
    Ok(Analysis {
        kind,
        load_steps: a.load_steps,
        max_iterations: a.max_iterations,
        tolerance: a.tolerance,
        reuse_tangent: a.reuse_tangent.unwrap_or(defaults.reuse_tangent),
        threads: a.threads,
        diagnostics: a.diagnostics.unwrap_or(defaults.diagnostics),
        modes: a.modes.unwrap_or(defaults.modes),
        prestress: a.prestress.unwrap_or(defaults.prestress),
        dynamic,
    })
}

/// `[initial]` and the loads' `time_function` keys (their ranges and where they apply are checked by the
/// problem's validation).
fn dynamic_inputs(
    scene: &Scene,
    file: &str,
) -> Result<(problem::Initial, BTreeMap<usize, problem::TimeFunction>), Error> {
    let initial = scene
        .initial
        .as_ref()
        .map(|i| problem::Initial {
            angular_velocity: i.angular_velocity.clone().unwrap_or_default(),
            velocity: i.velocity.clone().unwrap_or_default(),
        })
        .unwrap_or_default();
    let mut functions = BTreeMap::new();
    for (i, l) in scene.loads.iter().enumerate() {
        let key = |k: &str| format!("loads[{i}].{k}");
        use schema::TimeFunctionKind as K;
        let wanted: &[&str] = match l.time_function {
            None | Some(K::Constant) => &[],
            Some(K::Ramp) => &["ramp_time"],
            Some(K::Sine) => &["frequency", "phase"],
        };
        for (name, given) in
            [("ramp_time", l.ramp_time.is_some()), ("frequency", l.frequency.is_some()), ("phase", l.phase.is_some())]
        {
            if given && !wanted.contains(&name) {
                return Err(value_error(
                    file,
                    &key(name),
                    format!(
                        "is not used by time_function = {:?} (ramp: ramp_time; sine: frequency, phase)",
                        l.time_function.map_or("constant", |k| match k {
                            K::Constant => "constant",
                            K::Ramp => "ramp",
                            K::Sine => "sine",
                        })
                    ),
                ));
            }
        }
        let function = match l.time_function {
            None => continue,
            Some(K::Constant) => problem::TimeFunction::Constant,
            Some(K::Ramp) => problem::TimeFunction::Ramp {
                ramp_time: l
                    .ramp_time
                    .ok_or_else(|| value_error(file, &key("ramp_time"), "missing: a ramp needs ramp_time (s)"))?,
            },
            Some(K::Sine) => problem::TimeFunction::Sine {
                frequency: l
                    .frequency
                    .ok_or_else(|| value_error(file, &key("frequency"), "missing: a sine needs frequency (Hz)"))?,
                phase: l.phase.unwrap_or(0.0),
            },
        };
        functions.insert(i, function);
    }
    Ok((initial, functions))
}

fn body(b: &schema::Body, kind: BodyKind, materials: &BTreeMap<&str, Material>, file: &str) -> Result<Body, Error> {
    let integration = match b.integration {
        None => None,
        Some(schema::IntegrationKind::Full) => Some(Integration::Full),
        Some(schema::IntegrationKind::PoissonSplit) => Some(Integration::PoissonSplit),
        Some(schema::IntegrationKind::Reduced) => Some(Integration::Reduced),
        Some(schema::IntegrationKind::Sri) => Some(Integration::Sri),
        Some(schema::IntegrationKind::Fbar) => Some(Integration::Fbar),
    };
    let mut layers = Vec::with_capacity(b.layers.len());
    for (i, layer) in b.layers.iter().enumerate() {
        let Some(material) = materials.get(layer.material.as_str()) else {
            const LISTED: usize = 10;
            let mut defined: Vec<String> = materials.keys().take(LISTED).map(|k| quoted(k)).collect();
            if materials.len() > LISTED {
                defined.push(format!("and {} more", materials.len() - LISTED));
            }
            let defined = if defined.is_empty() {
                "no [materials.NAME] table is defined".to_owned()
            } else {
                format!("defined: {}", defined.join(", "))
            };
            return Err(value_error(
                file,
                &format!("body.layers[{i}].material"),
                format!("no material {} in [materials] ({defined})", quoted(&layer.material)),
            ));
        };
        layers.push(Layer { thickness: layer.thickness, material: material.clone(), angle_deg: layer.angle });
    }
    Ok(Body {
        kind,
        length: b.length,
        width: b.width,
        radius: b.radius,
        elements: b.elements,
        integration,
        kernel: match b.kernel {
            schema::KernelChoice::Auto => KernelChoice::Auto,
            schema::KernelChoice::Generated => KernelChoice::Generated,
            schema::KernelChoice::Generic => KernelChoice::Generic,
        },
        connection: match b.connection {
            schema::Connection::Type1 => Connection::Type1,
            schema::Connection::Type2 => Connection::Type2,
        },
        continuity: match b.continuity {
            schema::Continuity::C0 => Continuity::C0,
            schema::Continuity::C1 => Continuity::C1,
        },
        layer_elements: match b.layer_elements {
            schema::LayerElements::Auto => LayerElements::Auto,
            schema::LayerElements::Combined => LayerElements::Combined,
            schema::LayerElements::Separate => LayerElements::Separate,
        },
        layer_supports: b.layer_supports.map(|s| match s {
            schema::LayerSupports::EveryLayer => SupportLayers::EveryLayer,
            schema::LayerSupports::Reference => SupportLayers::Reference,
        }),
        layup: Layup { layers },
    })
}

const SVK_KEYS: &str = "model, youngs_modulus, poisson_ratio, density, plane (beam2d only)";
const ORTHO_KEYS: &str = "model, youngs_modulus, poisson_ratio, shear_modulus, density, plane (beam2d only)";
const NEO_HOOKEAN_KEYS: &str =
    "model, shear_modulus + bulk_modulus or youngs_modulus + poisson_ratio, density, plane = \"strain\" (beam2d)";
const MOONEY_RIVLIN_KEYS: &str = "model, c10, c01, bulk_modulus, density, plane = \"strain\" (beam2d)";

/// `[materials.NAME]`: the constants' shapes for `model` (one number, or 3-vectors for orthotropic plies); a
/// missing key or one the model does not use is an error naming it.
fn material(name: &str, m: &schema::Material, file: &str) -> Result<Material, Error> {
    let key = format!("materials.{}", clip(name));
    let plane = m.plane.map(Into::into);
    let at = |k: &str| format!("{key}.{k}");
    let unused = |k: &str, keys: &str| {
        value_error(file, &at(k), format!("is not used with model = \"{}\" (keys: {keys})", m.model.name()))
    };
    let missing = |k: &str, what: &str| value_error(file, &at(k), format!("missing: {what}"));
    let given = [
        ("youngs_modulus", m.youngs_modulus.is_some()),
        ("poisson_ratio", m.poisson_ratio.is_some()),
        ("shear_modulus", m.shear_modulus.is_some()),
        ("bulk_modulus", m.bulk_modulus.is_some()),
        ("c10", m.c10.is_some()),
        ("c01", m.c01.is_some()),
    ];
    let only = |allowed: &[&str], keys: &str| -> Result<(), Error> {
        match given.iter().find(|(k, g)| *g && !allowed.contains(k)) {
            Some((k, _)) => Err(unused(k, keys)),
            None => Ok(()),
        }
    };
    let law = match m.model {
        schema::MaterialModel::Svk => {
            only(&["youngs_modulus", "poisson_ratio"], SVK_KEYS)?;
            let e = m.youngs_modulus.as_ref().ok_or_else(|| missing("youngs_modulus", "E (Pa)"))?;
            let nu = m.poisson_ratio.as_ref().ok_or_else(|| missing("poisson_ratio", "ν"))?;
            let youngs_modulus = scalar(e, &at("youngs_modulus"), file)?;
            let poisson_ratio = scalar(nu, &at("poisson_ratio"), file)?;
            MaterialLaw::Svk { youngs_modulus, poisson_ratio, density: m.density, plane }
        }
        schema::MaterialModel::Orthotropic => {
            only(&["youngs_modulus", "poisson_ratio", "shear_modulus"], ORTHO_KEYS)?;
            let e = m.youngs_modulus.as_ref().ok_or_else(|| missing("youngs_modulus", "[E1, E2, E3] (Pa)"))?;
            let youngs_modulus = triple(e, &at("youngs_modulus"), file)?;
            let Some(g) = &m.shear_modulus else {
                return Err(missing("shear_modulus", "an orthotropic material needs [G12, G13, G23] (Pa)"));
            };
            let shear_modulus = triple(g, &at("shear_modulus"), file)?;
            let nu = m.poisson_ratio.as_ref().ok_or_else(|| missing("poisson_ratio", "[ν12, ν13, ν23]"))?;
            let poisson_ratio = triple(nu, &at("poisson_ratio"), file)?;
            MaterialLaw::Orthotropic { youngs_modulus, poisson_ratio, shear_modulus, density: m.density, plane }
        }
        schema::MaterialModel::NeoHookean => {
            only(&["youngs_modulus", "poisson_ratio", "shear_modulus", "bulk_modulus"], NEO_HOOKEAN_KEYS)?;
            hyperelastic_plane(m, &at("plane"), file)?;
            let (shear_modulus, bulk_modulus) =
                match (&m.shear_modulus, m.bulk_modulus, &m.youngs_modulus, &m.poisson_ratio) {
                    (Some(g), Some(k), None, None) => (scalar(g, &at("shear_modulus"), file)?, k),
                    (None, None, Some(e), Some(nu)) => {
                        let e = scalar(e, &at("youngs_modulus"), file)?;
                        let nu = scalar(nu, &at("poisson_ratio"), file)?;
                        crate::problem::checks::positive(file, &at("youngs_modulus"), e)?;
                        if !(nu > -1.0 && nu < 0.5) {
                            return Err(value_error(
                                file,
                                &at("poisson_ratio"),
                                format!("must lie in (−1, 0.5) for a neo-hookean law (κ = E/3(1 − 2ν) > 0), got {nu}"),
                            ));
                        }
                        crate::material::Hyperelastic::moduli_from_youngs(e, nu)
                    }
                    (Some(_), None, _, _) => return Err(missing("bulk_modulus", "κ (Pa), with shear_modulus")),
                    (None, Some(_), _, _) => return Err(missing("shear_modulus", "μ (Pa), with bulk_modulus")),
                    (Some(_), Some(_), _, _) => {
                        let k = if m.youngs_modulus.is_some() { "youngs_modulus" } else { "poisson_ratio" };
                        return Err(value_error(
                            file,
                            &at(k),
                            "give either shear_modulus + bulk_modulus or youngs_modulus + poisson_ratio, not both",
                        ));
                    }
                    (None, None, None, _) => {
                        return Err(missing(
                            "shear_modulus",
                            "μ and bulk_modulus κ (Pa), or youngs_modulus + poisson_ratio",
                        ));
                    }
                    (None, None, Some(_), None) => return Err(missing("poisson_ratio", "ν, with youngs_modulus")),
                };
            MaterialLaw::NeoHookean { shear_modulus, bulk_modulus, density: m.density }
        }
        schema::MaterialModel::MooneyRivlin => {
            only(&["c10", "c01", "bulk_modulus"], MOONEY_RIVLIN_KEYS)?;
            hyperelastic_plane(m, &at("plane"), file)?;
            let c10 = m.c10.ok_or_else(|| missing("c10", "c10 (Pa)"))?;
            let c01 = m.c01.ok_or_else(|| missing("c01", "c01 (Pa)"))?;
            let bulk_modulus = m.bulk_modulus.ok_or_else(|| missing("bulk_modulus", "κ (Pa)"))?;
            MaterialLaw::MooneyRivlin { c10, c01, bulk_modulus, density: m.density }
        }
    };
    Ok(Material { name: name.to_owned(), law })
}

/// A hyperelastic law is plane strain in beam2d (F33 = 1): `plane = "stress"` is an error naming the key.
fn hyperelastic_plane(m: &schema::Material, key: &str, file: &str) -> Result<(), Error> {
    match m.plane {
        Some(schema::Plane::Stress) => Err(value_error(
            file,
            key,
            format!(
                "a {} material is plane strain in beam2d (F33 = 1); plane = \"stress\" is not available for \
                 hyperelastic laws",
                m.model.name()
            ),
        )),
        _ => Ok(()),
    }
}

fn scalar(c: &Constants, key: &str, file: &str) -> Result<f64, Error> {
    match c {
        Constants::Scalar(v) => Ok(*v),
        Constants::Vector(_) => Err(value_error(
            file,
            key,
            "an isotropic material takes one number; arrays are for model = \"orthotropic\"",
        )),
    }
}

fn triple(c: &Constants, key: &str, file: &str) -> Result<[f64; 3], Error> {
    match c {
        Constants::Vector(v) if v.len() == 3 => Ok([v[0], v[1], v[2]]),
        _ => Err(value_error(file, key, "an orthotropic material takes an array of 3 numbers here")),
    }
}

fn support(s: &schema::Support, key: &str, body: &schema::Body, file: &str) -> Result<Support, Error> {
    let at = match &s.at {
        LoadAt::Point(p) => SupportAt::Point(p.clone()),
        LoadAt::Boundary(at) => {
            // A boundary name is read against the body's size: a size that is not a positive number (NaN, inf)
            // is named first, not blamed on the support.
            positive(file, "body.length", body.length)?;
            positive(file, "body.width", body.width)?;
            SupportAt::Boundary(
                parse_boundary(at, body.length, body.width).map_err(|m| value_error(file, &format!("{key}.at"), m))?,
            )
        }
    };
    let kind = s.kind;
    let dim = body.element.dimension();
    let components = match &s.components {
        None => None,
        Some(names) => Some(
            names
                .iter()
                .enumerate()
                .map(|(j, c)| match c.as_str() {
                    "x" => Ok(Axis::X),
                    "y" => Ok(Axis::Y),
                    "z" => Ok(Axis::Z),
                    other => Err(bad_component(file, key, j, other, dim)),
                })
                .collect::<Result<Vec<_>, _>>()?,
        ),
    };
    Ok(Support { at, kind, components })
}

fn load(l: &schema::Load, key: &str, body: &schema::Body, file: &str) -> Result<Load, Error> {
    use schema::LoadKind;
    let (allowed, keys): (&[&str], &str) = match l.kind {
        LoadKind::Point => (&["at", "force"], "kind, at = [x, y], force = [fx, fy]"),
        LoadKind::Gravity => (&["acceleration"], "kind, acceleration = [gx, gy]"),
        LoadKind::Moment => (&["at", "moment"], "kind, at = \"x=L\", moment = [mx, my, mz]"),
    };
    let present = [
        ("at", l.at.is_some()),
        ("force", l.force.is_some()),
        ("acceleration", l.acceleration.is_some()),
        ("moment", l.moment.is_some()),
    ];
    for (name, is_set) in present {
        let k = format!("{key}.{name}");
        let wanted = allowed.contains(&name);
        if is_set && !wanted {
            return Err(value_error(file, &k, format!("is not used by a {} load (keys: {keys})", l.kind.name())));
        }
        if !is_set && wanted {
            return Err(value_error(file, &k, format!("missing: a {} load needs {keys}", l.kind.name())));
        }
    }
    let vector = |v: &Option<Vec<f64>>| v.clone().unwrap_or_default();
    match (l.kind, &l.at) {
        (LoadKind::Point, Some(LoadAt::Point(at))) => Ok(Load::Point { at: at.clone(), force: vector(&l.force) }),
        (LoadKind::Point, _) => {
            Err(value_error(file, &format!("{key}.at"), "a point load takes a material point [x, y]"))
        }
        (LoadKind::Gravity, _) => Ok(Load::Gravity { acceleration: vector(&l.acceleration) }),
        (LoadKind::Moment, Some(LoadAt::Boundary(at))) => {
            let at =
                parse_boundary(at, body.length, body.width).map_err(|m| value_error(file, &format!("{key}.at"), m))?;
            Ok(Load::Moment { at, moment: vector(&l.moment) })
        }
        (LoadKind::Moment, _) => {
            Err(value_error(file, &format!("{key}.at"), "a moment acts on a cross-section: at = \"x=0\" or \"x=L\""))
        }
    }
}

/// `[output]`: `vtk` must name a directory (a non-empty path); whether it can be written is checked when the
/// run starts ([`crate::vtk::prepare_directory`]).
fn output(output: Option<&schema::Output>, file: &str) -> Result<problem::Output, Error> {
    let Some(output) = output else { return Ok(problem::Output::default()) };
    let vtk = match output.vtk.as_deref() {
        None => None,
        Some(dir) if dir.trim().is_empty() => {
            return Err(value_error(file, "output.vtk", "an empty path: name a directory to write the VTK files into"));
        }
        Some(dir) => Some(std::path::PathBuf::from(dir)),
    };
    Ok(problem::Output { vtk })
}
