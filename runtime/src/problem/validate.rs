//! The problem's validation: ranges, points inside the body, and choices one element family or layout does
//! not take. The first problem found is returned as [`Error::SceneValue`] naming its scene key
//! (`body.layers[1].thickness`); the scene lowering reports the shapes the types cannot hold (a number where an
//! array is needed, an unknown material name) and then runs this.

use std::collections::BTreeSet;

use super::checks::{
    bad_component, clip, count_in, finite, finite_vector, names, non_negative, not_available, num, point, positive,
    quoted, value_error,
};
use super::{
    Analysis, Body, BodyKind, Boundary, Connection, Continuity, Elements, Integration, LayerElements, Load, Material,
    MaterialLaw, Probe, Problem, Support, SupportAt, SupportKind,
};
use crate::element::BodyShape;
use crate::error::Error;

/// Largest accepted element count along one direction (and load steps, iterations).
pub const MAX_COUNT: usize = 1_000_000;

/// Loosest accepted `analysis.tolerance`. Newton stops once the residual is below tolerance ×
/// max(‖applied load‖, ‖elastic force‖) (reduced coordinates); a looser test accepts states visibly out of
/// equilibrium (at 0.999999 a cantilever returns half its deflection), so larger values are an error.
pub const MAX_TOLERANCE: f64 = 1e-3;

/// Relative slack (to the body's size) when checking that probes, point loads and point supports lie inside
/// the body.
pub const INSIDE_TOLERANCE: f64 = 1e-9;

impl Body {
    /// Checks that `at` is a material point of this body: [x, y] for beam2d, [x, y, z] otherwise, finite and
    /// inside (with [`INSIDE_TOLERANCE`] relative slack). Errors name `key` (e.g. `point`).
    pub fn check_point(&self, at: &[f64], key: &str) -> Result<(), Error> {
        let dim = self.dimension();
        finite_vector(super::CODE_SOURCE, key, at, dim, names(dim, "(x, y)", "(x, y, z)"), self.kind.name())?;
        inside(at, key, "the point", self, super::CODE_SOURCE)
    }
}

/// Checks a problem; `file` names it in errors.
pub(crate) fn problem(p: &Problem, file: &str) -> Result<(), Error> {
    analysis(&p.analysis, file)?;
    body(&p.body, file)?;
    let mut seen = BTreeSet::new();
    for layer in &p.body.layup.layers {
        if seen.insert(layer.material.name.as_str()) {
            material(&layer.material, p.body.kind, file)?;
        }
    }
    for (i, s) in p.supports.iter().enumerate() {
        support(s, &format!("supports[{i}]"), &p.body, file)?;
    }
    for (i, l) in p.loads.iter().enumerate() {
        load(l, &format!("loads[{i}]"), &p.body, file)?;
    }
    probes(&p.probes, &p.body, file)?;
    dynamic(p, file)
}

/// Most time steps a dynamic analysis may take (`analysis.end_time / analysis.time_step`).
pub const MAX_TIME_STEPS: f64 = 1e8;

/// The keys of a dynamic analysis: the integration options, `[initial]` and the loads' time functions (these
/// two only with `kind = "dynamic"`).
fn dynamic(p: &Problem, file: &str) -> Result<(), Error> {
    let dim = p.body.dimension();
    if p.analysis.kind != super::AnalysisKind::Dynamic {
        if !p.initial.is_rest() || !p.initial.angular_velocity.is_empty() || !p.initial.velocity.is_empty() {
            return Err(value_error(file, "initial", "applies to analysis kind = \"dynamic\" only"));
        }
        if let Some(i) = p.time_functions.keys().next() {
            return Err(value_error(
                file,
                &format!("loads[{i}].time_function"),
                "applies to analysis kind = \"dynamic\" only",
            ));
        }
        return Ok(());
    }
    let d = &p.analysis.dynamic;
    positive(file, "analysis.end_time", d.end_time)?;
    positive(file, "analysis.time_step", d.time_step)?;
    if d.time_step > d.end_time {
        return Err(value_error(
            file,
            "analysis.time_step",
            format!("{} s is longer than analysis.end_time = {} s", num(d.time_step), num(d.end_time)),
        ));
    }
    if d.end_time / d.time_step > MAX_TIME_STEPS {
        return Err(value_error(
            file,
            "analysis.time_step",
            format!(
                "end_time / time_step = {} steps; at most {} are allowed",
                num(d.end_time / d.time_step),
                num(MAX_TIME_STEPS)
            ),
        ));
    }
    if !(d.rho_inf.is_finite() && (0.0..=1.0).contains(&d.rho_inf)) {
        return Err(value_error(
            file,
            "analysis.rho_inf",
            format!("must satisfy 0 ≤ rho_inf ≤ 1, got {}", num(d.rho_inf)),
        ));
    }
    count_in(file, "analysis.output_every", d.output_every, 1, MAX_COUNT)?;
    count_in(file, "analysis.max_cuts", d.max_cuts, 0, 30)?;
    non_negative(file, "analysis.rayleigh_alpha", d.rayleigh_alpha)?;
    non_negative(file, "analysis.rayleigh_beta", d.rayleigh_beta)?;
    if let Some(i) = p.body.layup.layers.iter().position(|l| !(l.material.density() > 0.0)) {
        return Err(value_error(
            file,
            &format!("body.layers[{i}].material"),
            format!(
                "`{}` has density 0: a dynamic analysis needs a positive density in every layer",
                p.body.layup.layers[i].material.name
            ),
        ));
    }
    let omega = &p.initial.angular_velocity;
    match (dim, omega.len()) {
        (_, 0) | (_, 3) | (2, 1) => {}
        _ => {
            return Err(value_error(
                file,
                "initial.angular_velocity",
                format!("must have 3 components [wx, wy, wz] (beam2d: [wz] or [0, 0, wz]), got {}", omega.len()),
            ));
        }
    }
    for (i, w) in omega.iter().enumerate() {
        finite(file, &format!("initial.angular_velocity[{i}]"), *w)?;
    }
    if dim == 2 && omega.len() == 3 && (omega[0] != 0.0 || omega[1] != 0.0) {
        return Err(value_error(
            file,
            "initial.angular_velocity",
            "a beam2d body turns about z only: the x and y components must be 0",
        ));
    }
    if !p.initial.velocity.is_empty() {
        finite_vector(
            file,
            "initial.velocity",
            &p.initial.velocity,
            dim,
            names(dim, "(x, y)", "(x, y, z)"),
            p.body.kind.name(),
        )?;
    }
    for (&i, f) in &p.time_functions {
        let key = format!("loads[{i}].time_function");
        match p.loads.get(i) {
            Some(Load::Point { .. }) => {}
            Some(other) => {
                return Err(value_error(
                    file,
                    &key,
                    format!("applies to point loads only, not to a {} load", other.kind_name()),
                ));
            }
            None => return Err(value_error(file, &key, format!("there is no loads[{i}]"))),
        }
        match *f {
            super::TimeFunction::Constant => {}
            super::TimeFunction::Ramp { ramp_time } => positive(file, &format!("loads[{i}].ramp_time"), ramp_time)?,
            super::TimeFunction::Sine { frequency, phase } => {
                positive(file, &format!("loads[{i}].frequency"), frequency)?;
                finite(file, &format!("loads[{i}].phase"), phase)?;
            }
        }
    }
    Ok(())
}

fn analysis(a: &Analysis, file: &str) -> Result<(), Error> {
    count_in(file, "analysis.load_steps", a.load_steps, 1, MAX_COUNT)?;
    count_in(file, "analysis.max_iterations", a.max_iterations, 1, MAX_COUNT)?;
    if let Some(threads) = a.threads {
        count_in(file, "analysis.threads", threads, 1, 1024)?;
    }
    if a.kind == super::AnalysisKind::Modal {
        count_in(file, "analysis.modes", a.modes, 1, super::MAX_MODES)?;
    }
    if !(a.reuse_tangent.is_finite() && (0.0..1.0).contains(&a.reuse_tangent)) {
        return Err(value_error(
            file,
            "analysis.reuse_tangent",
            format!(
                "must satisfy 0 ≤ reuse_tangent < 1, got {}: the factorised tangent is reused while each Newton \
                 iteration shrinks the residual to reuse_tangent times the previous one (0: full Newton)",
                num(a.reuse_tangent)
            ),
        ));
    }
    if let Some(tol) = a.tolerance
        && !(tol.is_finite() && tol > 0.0 && tol <= MAX_TOLERANCE)
    {
        return Err(value_error(
            file,
            "analysis.tolerance",
            format!(
                "must satisfy 0 < tolerance ≤ {}, got {}: Newton stops once the residual is below tolerance × \
                 max(‖applied load‖, ‖elastic force‖), so a looser test returns a state that is not in equilibrium \
                 (leave the key out for the default 1e-9)",
                num(MAX_TOLERANCE),
                num(tol)
            ),
        ));
    }
    Ok(())
}

fn body(b: &Body, file: &str) -> Result<(), Error> {
    positive(file, "body.length", b.length)?;
    positive(file, "body.width", b.width)?;
    match b.elements {
        Elements::Grid([nx, ny]) if b.kind.facts().surface_dims == 2 => {
            count_in(file, "body.elements[0]", nx, 1, MAX_COUNT)?;
            count_in(file, "body.elements[1]", ny, 1, MAX_COUNT)?;
        }
        Elements::Count(_) if b.kind.facts().surface_dims == 2 => {
            return Err(value_error(file, "body.elements", "a plate takes a grid [nx, ny] (elements along x and y)"));
        }
        Elements::Count(n) => count_in(file, "body.elements", n, 1, MAX_COUNT)?,
        Elements::Grid(_) => {
            return Err(value_error(
                file,
                "body.elements",
                "a grid [nx, ny] is for plates; a beam takes one element count along x",
            ));
        }
    }
    integration(b, file)?;
    // One element per column (the multi-layer element for C1, the C0 column kernel for C0) is connection type 1.
    let combined_possible = b.connection == Connection::Type1;
    if b.layer_elements == LayerElements::Combined && !combined_possible {
        return Err(value_error(
            file,
            "body.layer_elements",
            "\"combined\" (one element per column: the multi-layer element for C1, the C0 column for C0) is \
             connection \"type1\" only; use \"separate\" or \"auto\"",
        ));
    }
    if b.layer_elements == LayerElements::Combined
        && b.continuity == Continuity::C0
        && !b.kind.facts().c0_columns
        && b.layup.len() > 1
    {
        return Err(value_error(
            file,
            "body.layer_elements",
            format!(
                "\"combined\" with continuity \"C0\" is the C0 column kernel, which exists for {} only; a {} C0 \
                 laminate uses \"separate\" (or \"auto\") layer elements",
                BodyKind::names_with(|f| f.c0_columns),
                b.kind.name()
            ),
        ));
    }
    // Layers keep their own fields unless they are one multi-layer (C1) element.
    let own_fields =
        b.layer_elements == LayerElements::Separate || !combined_possible || b.continuity == Continuity::C0;
    if b.layer_supports.is_some() && !own_fields {
        return Err(value_error(
            file,
            "body.layer_supports",
            "applies to layers with their own fields (layer_elements = \"separate\", connection \"type2\" or \
             continuity \"C0\"); a combined multi-layer element has one node per cross-section",
        ));
    }
    if b.layup.is_empty() {
        return Err(value_error(
            file,
            "body.layers",
            "at least one layer is needed: add a [[body.layers]] table with thickness and material",
        ));
    }
    for (i, layer) in b.layup.layers.iter().enumerate() {
        positive(file, &format!("body.layers[{i}].thickness"), layer.thickness)?;
        finite(file, &format!("body.layers[{i}].angle"), layer.angle_deg)?;
    }
    if let Some(radius) = b.radius {
        curved_body(b, radius, file)?;
    }
    Ok(())
}

/// A curved body (`body.radius`, every element family): R > H/2 (the inner face keeps a positive reference
/// volume), and a single layer or connection type 1 (type 2 laminates are not available curved).
fn curved_body(b: &Body, radius: f64, file: &str) -> Result<(), Error> {
    positive(file, "body.radius", radius)?;
    let h = b.total_thickness();
    if radius <= 0.5 * h {
        return Err(value_error(
            file,
            "body.radius",
            format!(
                "{} m must exceed half the laminate thickness ({} m): the inner face would fold",
                num(radius),
                num(0.5 * h)
            ),
        ));
    }
    if b.layup.len() > 1 && b.connection == Connection::Type2 {
        return Err(value_error(
            file,
            "body.radius",
            "a curved laminate takes connection \"type1\" (any continuity and layer_elements); connection \
             \"type2\" with more than one layer is not available curved",
        ));
    }
    Ok(())
}

const SVK_KEYS: &str = "model, youngs_modulus, poisson_ratio, density, plane (beam2d only)";
const ORTHO_KEYS: &str = "model, youngs_modulus, poisson_ratio, shear_modulus, density, plane (beam2d only)";

/// The checks of one material (`materials.NAME`) used by a body of `kind`.
pub(crate) fn material(m: &Material, kind: BodyKind, file: &str) -> Result<(), Error> {
    let key = format!("materials.{}", clip(&m.name));
    non_negative(file, &format!("{key}.density"), m.density())?;
    let unused_plane = |keys: &str| {
        value_error(file, &format!("{key}.plane"), format!("is not used with a 3D element (keys: {keys})"))
    };
    match m.law {
        MaterialLaw::Svk { youngs_modulus, poisson_ratio, plane, .. } => {
            positive(file, &format!("{key}.youngs_modulus"), youngs_modulus)?;
            poisson(poisson_ratio, &format!("{key}.poisson_ratio"), file)?;
            if plane.is_some() && kind.dimension() != 2 {
                return Err(unused_plane(SVK_KEYS));
            }
            Ok(())
        }
        MaterialLaw::Orthotropic { youngs_modulus, poisson_ratio, shear_modulus, plane, .. } => {
            for (name, v) in [("youngs_modulus", youngs_modulus), ("shear_modulus", shear_modulus)] {
                for (i, x) in v.iter().enumerate() {
                    positive(file, &format!("{key}.{name}[{i}]"), *x)?;
                }
            }
            for (i, x) in poisson_ratio.iter().enumerate() {
                finite(file, &format!("{key}.poisson_ratio[{i}]"), *x)?;
            }
            if plane.is_some() && kind.dimension() != 2 {
                return Err(unused_plane(ORTHO_KEYS));
            }
            match m.orthotropic_ply().map(|ply| ply.check()) {
                Some(Err(message)) => Err(value_error(file, &format!("{key}.poisson_ratio"), message)),
                _ => Ok(()),
            }
        }
        MaterialLaw::NeoHookean { shear_modulus, bulk_modulus, .. } => {
            positive(file, &format!("{key}.shear_modulus"), shear_modulus)?;
            positive(file, &format!("{key}.bulk_modulus"), bulk_modulus)
        }
        MaterialLaw::MooneyRivlin { c10, c01, bulk_modulus, .. } => {
            finite(file, &format!("{key}.c10"), c10)?;
            finite(file, &format!("{key}.c01"), c01)?;
            if !(c10 + c01 > 0.0) {
                return Err(value_error(
                    file,
                    &format!("{key}.c10"),
                    format!(
                        "c10 + c01 must be > 0 (the shear modulus is 2(c10 + c01)); got {} + {}",
                        num(c10),
                        num(c01)
                    ),
                ));
            }
            positive(file, &format!("{key}.bulk_modulus"), bulk_modulus)
        }
    }
}

/// Which layers `body.integration` serves: `poisson_split` SVK layers of beam3d and plate (beam2d condenses ν
/// into its planar law), `sri` and `fbar` hyperelastic layers (they split the volumetric energy; an SVK layer
/// has none), `full` and `reduced` every law.
fn integration(b: &Body, file: &str) -> Result<(), Error> {
    let integration = b.integration_kind();
    let first =
        |hyper: bool| b.layup.layers.iter().enumerate().find(|(_, l)| l.material.hyperelastic().is_some() == hyper);
    match integration {
        Integration::PoissonSplit => match first(true) {
            Some((i, l)) => Err(value_error(
                file,
                "body.integration",
                format!(
                    "\"poisson_split\" is the SVK remedy for Poisson locking; body.layers[{i}] is {}                      (materials.{}): hyperelastic layers take \"sri\" or \"fbar\" (or \"full\", \"reduced\")",
                    l.material.model_name(),
                    clip(&l.material.name)
                ),
            )),
            None => Ok(()),
        },
        Integration::Sri | Integration::Fbar => match first(false) {
            Some((i, l)) => Err(value_error(
                file,
                "body.integration",
                format!(
                    "{} integrates the volumetric energy of a hyperelastic law on its own points; body.layers[{i}] \
                     is {} (materials.{}), which has no volumetric split: use \"full\" or \"reduced\"{}",
                    quoted(integration.name()),
                    l.material.model_name(),
                    clip(&l.material.name),
                    ", or \"poisson_split\" for SVK layers only"
                ),
            )),
            None => Ok(()),
        },
        Integration::Full | Integration::Reduced => Ok(()),
    }
}

/// Ratio of an isotropic SVK layer's stiffest to softest constitutive mode above which a notice says it is
/// near-singular: bulk over shear as ν → 0.5 (nearly incompressible), shear over bulk as ν → −1.
pub const NEAR_SINGULAR_RATIO: f64 = 1e3;

/// Notices (not errors) about a valid problem: isotropic SVK layers whose Poisson ratio is so close to −1 or 0.5
/// that their stiffness is near-singular, naming the layers and the material key, and what to use instead.
pub(crate) fn notices(p: &Problem) -> Vec<String> {
    let mut out = Vec::new();
    let mut seen = BTreeSet::new();
    for layer in &p.body.layup.layers {
        let m = &layer.material;
        let MaterialLaw::Svk { poisson_ratio: nu, .. } = m.law else { continue };
        if !seen.insert(m.name.as_str()) {
            continue;
        }
        let layers: Vec<String> = (p.body.layup.layers.iter().enumerate())
            .filter(|(_, l)| l.material.name == m.name)
            .map(|(i, _)| format!("body.layers[{i}]"))
            .collect();
        let place = format!("{} (materials.{}.poisson_ratio = {})", layers.join(", "), clip(&m.name), num(nu));
        // Eigenvalues of the isotropic stiffness: 3K = E/(1−2ν) and 2G = E/(1+ν) in 3D (and plane strain); plane
        // stress condenses σ33 = 0 to E/(1−ν) and E/(1+ν), which stays regular as ν → 0.5.
        let plane_stress = p.body.kind.dimension() == 2 && m.plane() == super::Plane::Stress;
        let volumetric = if plane_stress { 1.0 - nu } else { 1.0 - 2.0 * nu };
        let (bulk_over_shear, shear_over_bulk) = ((1.0 + nu) / volumetric, volumetric / (1.0 + nu));
        let bulk_3d = (1.0 + nu) / (1.0 - 2.0 * nu);
        if plane_stress && bulk_3d > NEAR_SINGULAR_RATIO {
            out.push(format!(
                "{place}: the SVK layer is nearly incompressible (3D bulk stiffness {bulk_3d:.1e} × its shear \
                 stiffness); this plane-stress beam2d layer stays regular, but plane = \"strain\", beam3d and plate \
                 would be near-singular and lock; use poisson_ratio ≤ 0.49 there — SVK is a compressible law"
            ));
        } else if bulk_over_shear > NEAR_SINGULAR_RATIO {
            out.push(format!(
                "{place}: the SVK layer is nearly incompressible (bulk stiffness {:.1e} × its shear stiffness), \
                 so its tangent is near-singular and the elements lock (too stiff, or Newton stalls); use \
                 poisson_ratio ≤ 0.49 — SVK is a compressible law",
                bulk_over_shear
            ));
        } else if shear_over_bulk > NEAR_SINGULAR_RATIO {
            out.push(format!(
                "{place}: the SVK layer is near-singular as ν → −1 (shear stiffness {:.1e} × its bulk stiffness), \
                 so Newton may stall or return round-off; check the value (most materials have 0 ≤ ν < 0.5) or \
                 use poisson_ratio ≥ −0.99",
                shear_over_bulk
            ));
        }
    }
    out
}

fn poisson(nu: f64, key: &str, file: &str) -> Result<(), Error> {
    if nu.is_finite() && nu > -1.0 && nu < 0.5 {
        Ok(())
    } else {
        Err(value_error(file, key, format!("must satisfy −1 < ν < 0.5, got {}", num(nu))))
    }
}

fn support(s: &Support, key: &str, body: &Body, file: &str) -> Result<(), Error> {
    let at = match &s.at {
        SupportAt::Point(point) => return point_support(s, point, key, body, file),
        SupportAt::Boundary(at) => *at,
    };
    if s.components.is_some() {
        return Err(value_error(
            file,
            &format!("{key}.components"),
            "is for point supports (at = a material point); a boundary support holds its kind's coordinates",
        ));
    }
    if matches!(at, Boundary::YStart | Boundary::YEnd) && body.kind.facts().surface_dims != 2 {
        return Err(value_error(
            file,
            &format!("{key}.at"),
            format!(
                "{} is a plate edge; a {} is supported at its ends \"x=0\" or \"x=L\"",
                quoted(&at.to_string()),
                body.kind.name()
            ),
        ));
    }
    if s.kind == SupportKind::SimplySupported && body.kind.facts().surface_dims != 2 {
        return Err(not_available(
            file,
            &format!("{key}.kind"),
            "support \"simply_supported\"",
            "\"clamped\", \"pinned\"",
        ));
    }
    Ok(())
}

/// A point support: `pinned` only, a finite material point inside the body, and distinct known components.
fn point_support(s: &Support, point: &[f64], key: &str, body: &Body, file: &str) -> Result<(), Error> {
    let dim = body.dimension();
    if s.kind != SupportKind::Pinned {
        return Err(value_error(
            file,
            &format!("{key}.kind"),
            format!(
                "a support at a material point holds its displacement: use \"pinned\" (\"{}\" acts on a boundary such as \"x=0\")",
                s.kind.name()
            ),
        ));
    }
    let what = names(dim, "(x, y)", "(x, y, z)");
    finite_vector(file, &format!("{key}.at"), point, dim, what, body.kind.name())?;
    inside(point, &format!("{key}.at"), &format!("point support {key}"), body, file)?;
    if let Some(components) = &s.components {
        let mut seen = Vec::new();
        for (j, c) in components.iter().enumerate() {
            if c.index() >= dim || seen.contains(c) {
                return Err(bad_component(file, key, j, c.name(), dim));
            }
            seen.push(*c);
        }
        if components.is_empty() {
            let axes = &["x", "y", "z"][..dim];
            return Err(value_error(file, &format!("{key}.components"), format!("hold at least one of {axes:?}")));
        }
    }
    Ok(())
}

fn load(l: &Load, key: &str, body: &Body, file: &str) -> Result<(), Error> {
    let dim = body.dimension();
    let element = body.kind.name();
    match l {
        Load::Point { at, force } => {
            finite_vector(file, &format!("{key}.at"), at, dim, names(dim, "(x, y)", "(x, y, z)"), element)?;
            finite_vector(file, &format!("{key}.force"), force, dim, names(dim, "(fx, fy)", "(fx, fy, fz)"), element)?;
            inside(at, &format!("{key}.at"), &format!("point load {key}"), body, file)
        }
        Load::Gravity { acceleration } => finite_vector(
            file,
            &format!("{key}.acceleration"),
            acceleration,
            dim,
            names(dim, "(gx, gy)", "(gx, gy, gz)"),
            element,
        ),
        Load::Moment { at, moment } if body.kind.facts().section_moments => {
            if !matches!(at, Boundary::XStart | Boundary::XEnd) {
                return Err(value_error(
                    file,
                    &format!("{key}.at"),
                    format!("{}: a beam moment acts at \"x=0\" or \"x=L\"", quoted(&at.to_string())),
                ));
            }
            finite_vector(file, &format!("{key}.moment"), moment, 3, "(mx, my, mz)", element)
        }
        Load::Moment { .. } => Err(not_available(
            file,
            &format!("{key}.kind"),
            &format!("load \"moment\" for {element}"),
            &format!("\"point\", \"gravity\" (moments: {})", BodyKind::names_with(|f| f.section_moments)),
        )),
    }
}

fn probes(probes: &[Probe], body: &Body, file: &str) -> Result<(), Error> {
    let mut seen: std::collections::BTreeMap<&str, usize> = std::collections::BTreeMap::new();
    for (i, p) in probes.iter().enumerate() {
        let key = format!("probes[{i}]");
        if p.name.trim().is_empty() {
            return Err(value_error(file, &format!("{key}.name"), "a probe needs a non-empty name"));
        }
        if let Some(j) = seen.insert(&p.name, i) {
            return Err(value_error(
                file,
                &format!("{key}.name"),
                format!("duplicate probe name {} (also probes[{j}])", quoted(&p.name)),
            ));
        }
        let what = names(body.dimension(), "(x, y)", "(x, y, z)");
        finite_vector(file, &format!("{key}.at"), &p.at, body.dimension(), what, body.kind.name())?;
        inside(&p.at, &format!("{key}.at"), &format!("probe {}", quoted(&p.name)), body, file)?;
        for (j, q) in p.quantities.iter().enumerate() {
            if *q == super::ProbeQuantity::Rotation && !body.kind.facts().section_moments {
                return Err(value_error(
                    file,
                    &format!("{key}.quantities[{j}]"),
                    format!(
                        "\"rotation\" is a {} probe quantity, not one of {}",
                        BodyKind::names_with(|f| f.section_moments),
                        body.kind.name()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// A material point must lie inside the body (with [`INSIDE_TOLERANCE`] relative slack): a planar beam
/// 0 ≤ x ≤ L, −H/2 ≤ y ≤ H/2; a spatial beam also −W/2 ≤ z ≤ W/2; a plate (two surface directions)
/// 0 ≤ x ≤ L, 0 ≤ y ≤ W, −H/2 ≤ z ≤ H/2.
fn inside(at: &[f64], key: &str, what: &str, body: &Body, file: &str) -> Result<(), Error> {
    let (l, w, h) = (body.length, body.width, body.total_thickness());
    let (ln, wn, lo, hi) = (num(l), num(w), num(-0.5 * h), num(0.5 * h));
    let c = |i: usize| at.get(i).copied().unwrap_or(0.0);
    let tol = INSIDE_TOLERANCE;
    let (ok, spans) = match body.kind.facts().shape() {
        BodyShape::PlanarBeam => {
            let (x, y) = (c(0), c(1));
            let (sx, sy) = (tol * l, tol * h);
            (
                x >= -sx && x <= l + sx && y.abs() <= 0.5 * h + sy,
                format!("the body, which spans 0 ≤ x ≤ {ln} and {lo} ≤ y ≤ {hi} (y = 0 is the mid-surface)"),
            )
        }
        BodyShape::Plate => {
            let (x, y, z) = (c(0), c(1), c(2));
            (
                x >= -tol * l
                    && x <= l * (1.0 + tol)
                    && y >= -tol * w
                    && y <= w * (1.0 + tol)
                    && z.abs() <= 0.5 * h * (1.0 + tol),
                format!(
                    "the plate, which spans 0 ≤ x ≤ {ln}, 0 ≤ y ≤ {wn} and {lo} ≤ z ≤ {hi} (z = 0 is the mid-surface)"
                ),
            )
        }
        BodyShape::SpatialBeam => {
            let (x, y, z) = (c(0), c(1), c(2));
            (
                x >= -tol * l
                    && x <= l * (1.0 + tol)
                    && y.abs() <= 0.5 * h * (1.0 + tol)
                    && z.abs() <= 0.5 * w * (1.0 + tol),
                format!(
                    "the beam, which spans 0 ≤ x ≤ {ln}, {lo} ≤ y ≤ {hi} and {} ≤ z ≤ {} (y = 0 is the laminate \
                     mid-surface, z = 0 the width centre)",
                    num(-0.5 * w),
                    num(0.5 * w)
                ),
            )
        }
    };
    if ok { Ok(()) } else { Err(value_error(file, key, format!("{what} at {} is outside {spans}", point(at)))) }
}
