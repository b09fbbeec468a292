//! Sanity notices about a valid problem — values a newcomer gets wrong without an error: moduli typed in the
//! wrong unit, keys that a layer's material ignores, elements far shorter than thick, a curved body whose arc
//! overlaps itself, and a nearly incompressible laminate on a model that locks (or is too soft) in bending. Each
//! names the scene key and says what to check.

use std::collections::BTreeSet;

use super::checks::{clip, num};
use super::{Continuity, Elements, Integration, MaterialLaw, Problem};

/// Young's moduli (and shear moduli) outside this range, in Pa, get a notice: below 10⁵ Pa is softer than a
/// foam (a modulus typed in GPa or MPa: `youngs_modulus = 210` for steel), above 2 × 10¹² Pa stiffer than
/// diamond (≈ 1.2 × 10¹²).
pub const PLAUSIBLE_MODULUS: (f64, f64) = (1e5, 2e12);

/// Densities above this, in kg/m³, get a notice (osmium, the densest element, is 22 590 kg/m³).
pub const MAX_PLAUSIBLE_DENSITY: f64 = 3e4;

/// Element length over laminate thickness below which a notice says that Newton's residual stops at a round-off
/// floor above the tolerance (docs/validation.md, "Limits of the element range": a beam2d cantilever converges
/// with l_e/h = 0.002 … 2e-4 to relative residuals 1e-4 … 4e-3, its deflection still accurate to 1e-7).
pub const MIN_ASPECT_RATIO: f64 = 0.01;

/// Bulk over shear modulus κ/μ from which a hyperelastic layer counts as nearly incompressible for
/// [`incompressibility_notice`] (ν ≥ 0.495). The README's study at κ/μ = 100: `full` on four C0 layers gives 40%
/// of the converged deflection, `sri` 87%.
pub const NEARLY_INCOMPRESSIBLE: f64 = 100.0;

/// The sanity notices of `p` (see the module documentation), one line each.
pub(crate) fn notices(p: &Problem) -> Vec<String> {
    let mut out = Vec::new();
    let mut seen = BTreeSet::new();
    for layer in &p.body.layup.layers {
        let m = &layer.material;
        if !seen.insert(m.name.as_str()) {
            continue;
        }
        let key = format!("materials.{}", clip(&m.name));
        let moduli: Vec<(String, f64)> = match &m.law {
            MaterialLaw::Svk { youngs_modulus, .. } => vec![(format!("{key}.youngs_modulus"), *youngs_modulus)],
            MaterialLaw::Orthotropic { youngs_modulus, shear_modulus, .. } => (youngs_modulus.iter().enumerate())
                .map(|(i, v)| (format!("{key}.youngs_modulus[{i}]"), *v))
                .chain(shear_modulus.iter().enumerate().map(|(i, v)| (format!("{key}.shear_modulus[{i}]"), *v)))
                .collect(),
            #[allow(unreachable_patterns)]
            _ => Vec::new(),
        };
        if let Some((k, v)) = moduli.iter().find(|(_, v)| *v < PLAUSIBLE_MODULUS.0) {
            out.push(format!(
                "`{k}` = {} Pa is softer than any structural material (foams start near 1e5 Pa): moduli are in \
                 Pa (steel 2.1e11, aluminium 7e10) — was it typed in GPa or MPa?",
                num(*v)
            ));
        } else if let Some((k, v)) = moduli.iter().find(|(_, v)| *v > PLAUSIBLE_MODULUS.1) {
            out.push(format!(
                "`{k}` = {} Pa is stiffer than diamond (1.2e12 Pa): moduli are in Pa (steel 2.1e11) — check the \
                 exponent",
                num(*v)
            ));
        }
        if m.density() > MAX_PLAUSIBLE_DENSITY {
            out.push(format!(
                "`{key}.density` = {} kg/m³ is denser than any material (osmium 22 590 kg/m³): densities are in \
                 kg/m³ (steel 7800) — check the unit",
                num(m.density())
            ));
        }
    }
    for (i, layer) in p.body.layup.layers.iter().enumerate() {
        if layer.angle_deg != 0.0 && layer.material.isotropic_svk().is_some() {
            out.push(format!(
                "`body.layers[{i}].angle` = {} is ignored: material {} is isotropic, so a fibre angle changes \
                 nothing (angle turns an orthotropic ply)",
                num(layer.angle_deg),
                clip(&layer.material.name)
            ));
        }
    }
    let ratio = aspect_ratio(p);
    if ratio < MIN_ASPECT_RATIO {
        out.push(format!(
            "`body.elements`: the elements are {}× shorter than the laminate is thick (l_e/h = {}); below l_e/h = \
             {} round-off in their axial stiffness (E A / l_e) puts a floor under the Newton residual above the \
             tolerance, which the solver then accepts (docs/validation.md, limits of the element range), and the \
             run costs more than the mesh needs: about l_e/h ≥ {} gives the same deflection to 1e-6",
            num((1.0 / ratio).round()),
            num(format!("{ratio:.2e}").parse().unwrap_or(ratio)),
            num(MIN_ASPECT_RATIO),
            num(MIN_ASPECT_RATIO)
        ));
    }
    out.extend(incompressibility_notice(p));
    if let Some(radius) = p.body.radius {
        let turns = p.body.length / (2.0 * std::f64::consts::PI * radius);
        if turns > 1.0 {
            out.push(format!(
                "`body.radius` = {} m with length {} m: the reference arc turns {:.2} times around its centre and \
                 overlaps itself; the body passes through itself without contact (contact is not modelled) — \
                 check the radius or the length",
                num(radius),
                num(p.body.length),
                turns
            ));
        }
    }
    if let Some(tol) = p.analysis.tolerance
        && tol < MIN_RESOLVED_TOLERANCE
    {
        out.push(format!(
            "`analysis.tolerance` = {}: double precision resolves residuals down to about {} of the forces, so \
             Newton stops at the round-off floor of the model's forces instead (the JSON's newton_history shows \
             where)",
            num(tol),
            num(MIN_RESOLVED_TOLERANCE)
        ));
    }
    out
}

/// The smallest relative Newton tolerance double precision can meet (≈ 100 ε); below it the solver accepts the
/// residual's round-off floor, and says so.
const MIN_RESOLVED_TOLERANCE: f64 = 1e-14;

/// Element length over laminate thickness, l_e / h (plates: the shorter element side).
pub fn aspect_ratio(p: &Problem) -> f64 {
    let body = &p.body;
    let l_e = match body.elements {
        Elements::Count(n) => body.length / n.max(1) as f64,
        Elements::Grid([nx, ny]) => (body.length / nx.max(1) as f64).min(body.width / ny.max(1) as f64),
    };
    l_e / body.total_thickness()
}

/// The notice for a nearly incompressible laminate (hyperelastic layers only, one with κ/μ ≥
/// [`NEARLY_INCOMPRESSIBLE`]) on a model that cannot bend it: a bent nearly incompressible layer must contract
/// through its thickness as it stretches along the axis, and layer by layer (each layer's normal gradient r_y,
/// the plate's r_z, carries its thickness stretch). C1 ties every layer's normal gradient, and one layer has one: the element has one
/// thickness stretch for the whole section. The numbers quoted are measured on the README's BE24 cantilever
/// (κ/μ = 500, `tests/incompressible_failures.rs`): a locked answer is a converged, wrong number, so the run
/// says so beforehand.
fn incompressibility_notice(p: &Problem) -> Option<String> {
    let layers = &p.body.layup.layers;
    // A laminate with stiff (SVK, orthotropic) faces bends the faces, its soft core mostly shears (J ≈ 1): not
    // the case measured here.
    if layers.iter().any(|l| l.material.hyperelastic().is_none()) {
        return None;
    }
    let (ratio, name) = layers
        .iter()
        .filter_map(|l| {
            let (mu, kappa) = match l.material.law {
                MaterialLaw::NeoHookean { shear_modulus, bulk_modulus, .. } => (shear_modulus, bulk_modulus),
                MaterialLaw::MooneyRivlin { c10, c01, bulk_modulus, .. } => (2.0 * (c10 + c01), bulk_modulus),
                MaterialLaw::Svk { .. } | MaterialLaw::Orthotropic { .. } => return None,
            };
            Some((kappa / mu, l.material.name.as_str()))
        })
        .fold(None, |best: Option<(f64, &str)>, c| if best.is_some_and(|b| b.0 >= c.0) { best } else { Some(c) })?;
    if ratio < NEARLY_INCOMPRESSIBLE {
        return None;
    }
    let what = format!("the nearly incompressible material `{}` (κ/μ = {})", clip(name), num(ratio.round()));
    let fix = "use continuity = \"C0\" with three or more layers and integration = \"fbar\"";
    let integration = p.body.integration_kind();
    if layers.len() > 1 && p.body.continuity == Continuity::C1 {
        return Some(format!(
            "UNRELIABLE: `body.continuity` = \"C1\" with {what}: C1 ties every layer's normal gradient, so the \
             section has one thickness stretch per element and cannot contract layer by layer as bending of a \
             nearly incompressible material needs; the laminate locks volumetrically whatever the integration \
             (the README's cantilever, 4 layers: 2.4% of the converged deflection with full, sri and fbar \
             alike) — the result is far too stiff; {fix}"
        ));
    }
    if layers.len() == 1 {
        return Some(format!(
            "UNRELIABLE: `body.layers` has one layer of {what}: one thickness stretch per element cannot contract \
             through the thickness as bending needs, so `full` locks (the README's cantilever: 2.4% of the \
             converged deflection) and `sri` and `fbar` are too soft (+84%); split the layer into equal layers of \
             the same material and {fix}"
        ));
    }
    match integration {
        Integration::Full => Some(format!(
            "UNRELIABLE: `body.integration` = \"full\" with {what}: the full rule locks volumetrically in bending \
             (the README's cantilever, 4 layers: 13% of the converged deflection); use integration = \"fbar\""
        )),
        Integration::Sri => Some(format!(
            "`body.integration` = \"sri\" with {what}: SRI samples the volumetric energy at every station of the \
             full rule, more constraints per layer element than the layer has thickness-stretch unknowns, and locks \
             partially in bending (the README's cantilever, 4 layers: 31% too stiff); integration = \"fbar\" \
             converges with three or more layers"
        )),
        _ => None,
    }
}
