//! Scene validation: ranges, references between tables, keys that a `model`/`kind` does not take, and features
//! that are announced but not available yet. The first problem found is returned as [`Error::SceneValue`] with
//! its dotted key path (`body.layers[1].thickness`).

use std::collections::BTreeMap;

use super::boundary::parse_boundary;
use super::checks::{
    beam3d_inside, beam3d_moment, count_in, finite, finite_vector, names, non_negative, not_available, plate_inside,
    point, positive, spatial_body, value_error,
};
use super::schema::{
    Analysis, AnalysisKind, Body, Boundary, Connection, Continuity, ElementType, IntegrationKind, LayerElements, Load,
    LoadKind, Material, MaterialModel, Probe, Scene, Support, SupportKind,
};
use super::values::{Constants, Elements, LoadAt};
use crate::error::Error;

/// Largest accepted element count along one direction (and load steps, iterations).
pub const MAX_COUNT: usize = 1_000_000;

/// Relative slack (to the body's size) when checking that probes and point loads lie inside the body.
pub const INSIDE_TOLERANCE: f64 = 1e-9;

/// Checks a parsed scene. `file` names it in errors.
pub fn validate(scene: &Scene, file: &str) -> Result<(), Error> {
    analysis(&scene.analysis, file)?;
    body(&scene.body, file)?;
    for (name, m) in &scene.materials {
        material(m, &format!("materials.{name}"), &scene.body, file)?;
    }
    layer_materials(scene, file)?;
    for (i, s) in scene.supports.iter().enumerate() {
        support(s, &format!("supports[{i}]"), &scene.body, file)?;
    }
    for (i, l) in scene.loads.iter().enumerate() {
        load(l, &format!("loads[{i}]"), &scene.body, file)?;
    }
    probes(&scene.probes, &scene.body, file)
}

fn analysis(a: &Analysis, file: &str) -> Result<(), Error> {
    if a.kind != AnalysisKind::Static {
        return Err(not_available(file, "analysis.kind", &format!("analysis {:?}", a.kind.name()), "\"static\""));
    }
    count_in(file, "analysis.load_steps", a.load_steps, 1, MAX_COUNT)?;
    count_in(file, "analysis.max_iterations", a.max_iterations, 1, MAX_COUNT)?;
    if let Some(threads) = a.threads {
        count_in(file, "analysis.threads", threads, 1, 1024)?;
    }
    if let Some(tol) = a.tolerance
        && !(tol.is_finite() && tol > 0.0 && tol < 1.0)
    {
        return Err(value_error(
            file,
            "analysis.tolerance",
            format!("must be a number between 0 and 1 (exclusive), got {tol}"),
        ));
    }
    Ok(())
}

fn body(b: &Body, file: &str) -> Result<(), Error> {
    if !matches!(b.element, ElementType::Beam2d | ElementType::Beam3d | ElementType::Plate) {
        return Err(not_available(
            file,
            "body.element",
            &format!("element {:?}", b.element.name()),
            "\"beam2d\", \"beam3d\", \"plate\"",
        ));
    }
    positive(file, "body.length", b.length)?;
    positive(file, "body.width", b.width)?;
    match b.elements {
        Elements::Grid([nx, ny]) if b.element == ElementType::Plate => {
            count_in(file, "body.elements[0]", nx, 1, MAX_COUNT)?;
            count_in(file, "body.elements[1]", ny, 1, MAX_COUNT)?;
        }
        Elements::Count(_) if b.element == ElementType::Plate => {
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
    if matches!(b.element, ElementType::Plate | ElementType::Beam3d) {
        spatial_body(b, file)?;
    } else if b.integration_kind() != IntegrationKind::Full {
        return Err(not_available(
            file,
            "body.integration",
            &format!("integration {:?}", b.integration_kind().name()),
            "\"full\"",
        ));
    }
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
        && b.element != ElementType::Beam2d
        && b.layers.len() > 1
    {
        return Err(value_error(
            file,
            "body.layer_elements",
            format!(
                "\"combined\" with continuity \"C0\" is the C0 column kernel, which exists for beam2d only; a {} C0 \
                 laminate uses \"separate\" (or \"auto\") layer elements",
                b.element.name()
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
    if b.layers.is_empty() {
        return Err(value_error(
            file,
            "body.layers",
            "at least one layer is needed: add a [[body.layers]] table with thickness and material",
        ));
    }
    for (i, layer) in b.layers.iter().enumerate() {
        positive(file, &format!("body.layers[{i}].thickness"), layer.thickness)?;
        finite(file, &format!("body.layers[{i}].angle"), layer.angle)?;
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
            format!("{radius} m must exceed half the laminate thickness ({} m): the inner face would fold", 0.5 * h),
        ));
    }
    if b.layers.len() > 1 && b.connection == Connection::Type2 {
        return Err(value_error(
            file,
            "body.radius",
            "a curved laminate takes connection \"type1\" (any continuity and layer_elements); connection \
             \"type2\" with more than one layer is not available curved",
        ));
    }
    Ok(())
}

fn layer_materials(scene: &Scene, file: &str) -> Result<(), Error> {
    for (i, layer) in scene.body.layers.iter().enumerate() {
        if !scene.materials.contains_key(&layer.material) {
            let defined: Vec<String> = scene.materials.keys().map(|k| format!("{k:?}")).collect();
            let defined = if defined.is_empty() {
                "no [materials.NAME] table is defined".to_owned()
            } else {
                format!("defined: {}", defined.join(", "))
            };
            return Err(value_error(
                file,
                &format!("body.layers[{i}].material"),
                format!("no material {:?} in [materials] ({defined})", layer.material),
            ));
        }
    }
    Ok(())
}

fn material(m: &Material, key: &str, body: &Body, file: &str) -> Result<(), Error> {
    non_negative(file, &format!("{key}.density"), m.density)?;
    match m.model {
        MaterialModel::Svk => {
            let e = scalar(&m.youngs_modulus, &format!("{key}.youngs_modulus"), file)?;
            let nu = scalar(&m.poisson_ratio, &format!("{key}.poisson_ratio"), file)?;
            positive(file, &format!("{key}.youngs_modulus"), e)?;
            poisson(nu, &format!("{key}.poisson_ratio"), file)?;
            if m.shear_modulus.is_some() {
                return Err(unused_key(file, &format!("{key}.shear_modulus"), "model = \"svk\"", SVK_KEYS));
            }
            if m.plane.is_some() && body.element != ElementType::Beam2d {
                return Err(unused_key(file, &format!("{key}.plane"), "a 3D element", SVK_KEYS));
            }
            Ok(())
        }
        MaterialModel::Orthotropic => {
            for (name, c) in [("youngs_modulus", Some(&m.youngs_modulus)), ("shear_modulus", m.shear_modulus.as_ref())]
            {
                let k = format!("{key}.{name}");
                let Some(c) = c else {
                    return Err(value_error(file, &k, "missing: an orthotropic material needs [G12, G13, G23] (Pa)"));
                };
                for (i, v) in triple(c, &k, file)?.iter().enumerate() {
                    positive(file, &format!("{k}[{i}]"), *v)?;
                }
            }
            let k = format!("{key}.poisson_ratio");
            for (i, v) in triple(&m.poisson_ratio, &k, file)?.iter().enumerate() {
                finite(file, &format!("{k}[{i}]"), *v)?;
            }
            if m.plane.is_some() && body.element != ElementType::Beam2d {
                return Err(unused_key(file, &format!("{key}.plane"), "a 3D element", ORTHO_KEYS));
            }
            match m.orthotropic_ply().map(|ply| ply.check()) {
                Some(Ok(())) => Ok(()),
                Some(Err(message)) => Err(value_error(file, &format!("{key}.poisson_ratio"), message)),
                None => Err(value_error(file, &format!("{key}.model"), "an orthotropic material needs 3-vectors")),
            }
        }
    }
}

const SVK_KEYS: &str = "model, youngs_modulus, poisson_ratio, density, plane (beam2d only)";
const ORTHO_KEYS: &str = "model, youngs_modulus, poisson_ratio, shear_modulus, density, plane (beam2d only)";

fn unused_key(file: &str, key: &str, context: &str, keys: &str) -> Error {
    value_error(file, key, format!("is not used with {context} (keys: {keys})"))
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

fn triple<'c>(c: &'c Constants, key: &str, file: &str) -> Result<&'c [f64], Error> {
    match c {
        Constants::Vector(v) if v.len() == 3 => Ok(v),
        _ => Err(value_error(file, key, "an orthotropic material takes an array of 3 numbers here")),
    }
}

fn poisson(nu: f64, key: &str, file: &str) -> Result<(), Error> {
    if nu.is_finite() && nu > -1.0 && nu < 0.5 {
        Ok(())
    } else {
        Err(value_error(file, key, format!("must satisfy −1 < ν < 0.5, got {nu}")))
    }
}

fn support(s: &Support, key: &str, body: &Body, file: &str) -> Result<(), Error> {
    let at = match &s.at {
        LoadAt::Point(point) => return point_support(s, point, key, body, file),
        LoadAt::Boundary(at) => at,
    };
    if s.components.is_some() {
        return Err(value_error(
            file,
            &format!("{key}.components"),
            "is for point supports (at = a material point); a boundary support holds its kind's coordinates",
        ));
    }
    let name = at;
    let at = parse_boundary(at, body.length, body.width).map_err(|m| value_error(file, &format!("{key}.at"), m))?;
    if matches!(at, Boundary::YStart | Boundary::YEnd) && body.element != ElementType::Plate {
        return Err(value_error(
            file,
            &format!("{key}.at"),
            format!("{name:?} is a plate edge; a {} is supported at its ends \"x=0\" or \"x=L\"", body.element.name()),
        ));
    }
    if s.kind == SupportKind::SimplySupported && body.element != ElementType::Plate {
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
    finite_vector(file, &format!("{key}.at"), point, dim, what, body.element.name())?;
    inside(point, &format!("{key}.at"), &format!("point support {key}"), body, file)?;
    if let Some(components) = &s.components {
        let axes = &["x", "y", "z"][..dim];
        let mut seen = Vec::new();
        for (j, c) in components.iter().enumerate() {
            if !axes.contains(&c.as_str()) || seen.contains(&c) {
                return Err(value_error(
                    file,
                    &format!("{key}.components[{j}]"),
                    format!("{c:?} is not one of {axes:?} or is repeated"),
                ));
            }
            seen.push(c);
        }
        if components.is_empty() {
            return Err(value_error(file, &format!("{key}.components"), format!("hold at least one of {axes:?}")));
        }
    }
    Ok(())
}

fn load(l: &Load, key: &str, body: &Body, file: &str) -> Result<(), Error> {
    let dim = body.dimension();
    let element = body.element.name();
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
    match l.kind {
        LoadKind::Point => {
            let Some(LoadAt::Point(at)) = &l.at else {
                return Err(value_error(file, &format!("{key}.at"), "a point load takes a material point [x, y]"));
            };
            finite_vector(file, &format!("{key}.at"), at, dim, names(dim, "(x, y)", "(x, y, z)"), element)?;
            let force = l.force.as_deref().unwrap_or_default();
            finite_vector(file, &format!("{key}.force"), force, dim, names(dim, "(fx, fy)", "(fx, fy, fz)"), element)?;
            inside(at, &format!("{key}.at"), &format!("point load {key}"), body, file)
        }
        LoadKind::Gravity => {
            let g = l.acceleration.as_deref().unwrap_or_default();
            finite_vector(file, &format!("{key}.acceleration"), g, dim, names(dim, "(gx, gy)", "(gx, gy, gz)"), element)
        }
        LoadKind::Moment if body.element == ElementType::Beam3d => beam3d_moment(l, key, body, file),
        LoadKind::Moment => Err(not_available(
            file,
            &format!("{key}.kind"),
            &format!("load \"moment\" for {element}"),
            "\"point\", \"gravity\" (moments: beam3d)",
        )),
    }
}

fn probes(probes: &[Probe], body: &Body, file: &str) -> Result<(), Error> {
    let mut seen: BTreeMap<&str, usize> = BTreeMap::new();
    for (i, p) in probes.iter().enumerate() {
        let key = format!("probes[{i}]");
        if p.name.trim().is_empty() {
            return Err(value_error(file, &format!("{key}.name"), "a probe needs a non-empty name"));
        }
        if let Some(j) = seen.insert(&p.name, i) {
            return Err(value_error(
                file,
                &format!("{key}.name"),
                format!("duplicate probe name {:?} (also probes[{j}])", p.name),
            ));
        }
        let what = names(body.dimension(), "(x, y)", "(x, y, z)");
        finite_vector(file, &format!("{key}.at"), &p.at, body.dimension(), what, body.element.name())?;
        inside(&p.at, &format!("{key}.at"), &format!("probe {:?}", p.name), body, file)?;
        for (j, q) in p.quantities.iter().flatten().enumerate() {
            let known = super::schema::PROBE_QUANTITIES.contains(&q.as_str());
            if !known || (q == "rotation" && body.element != ElementType::Beam3d) {
                let accepted = if body.element == ElementType::Beam3d {
                    "\"displacement\", \"rotation\", \"strain\", \"stress\""
                } else {
                    "\"displacement\", \"strain\", \"stress\" (\"rotation\": beam3d)"
                };
                return Err(value_error(
                    file,
                    &format!("{key}.quantities[{j}]"),
                    format!("unknown probe quantity {q:?} (accepted: {accepted})"),
                ));
            }
        }
    }
    Ok(())
}

/// A beam2d material point must satisfy 0 ≤ x ≤ L, −H/2 ≤ y ≤ H/2 (with [`INSIDE_TOLERANCE`] relative slack).
fn inside(at: &[f64], key: &str, what: &str, body: &Body, file: &str) -> Result<(), Error> {
    if body.element == ElementType::Plate {
        return plate_inside(at, key, what, body, file);
    }
    if body.element == ElementType::Beam3d {
        return beam3d_inside(at, key, what, body, file);
    }
    let (l, h) = (body.length, body.total_thickness());
    let (x, y) = (at.first().copied().unwrap_or(0.0), at.get(1).copied().unwrap_or(0.0));
    let (sx, sy) = (INSIDE_TOLERANCE * l, INSIDE_TOLERANCE * h);
    if x >= -sx && x <= l + sx && y.abs() <= 0.5 * h + sy {
        Ok(())
    } else {
        Err(value_error(
            file,
            key,
            format!(
                "{what} at {} is outside the body, which spans 0 ≤ x ≤ {l} and {} ≤ y ≤ {} (y = 0 is the mid-surface)",
                point(at),
                -0.5 * h,
                0.5 * h
            ),
        ))
    }
}
