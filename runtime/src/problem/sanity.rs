//! Sanity notices about a valid problem — values a newcomer gets wrong without an error: moduli typed in the
//! wrong unit, keys that a layer's material ignores, elements far shorter than thick, and a curved body whose
//! arc overlaps itself. Each names the scene key and says what to check.

use std::collections::BTreeSet;

use super::checks::{clip, num};
use super::{Elements, MaterialLaw, Problem};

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
    out
}

/// Element length over laminate thickness, l_e / h (plates: the shorter element side).
pub fn aspect_ratio(p: &Problem) -> f64 {
    let body = &p.body;
    let l_e = match body.elements {
        Elements::Count(n) => body.length / n.max(1) as f64,
        Elements::Grid([nx, ny]) => (body.length / nx.max(1) as f64).min(body.width / ny.max(1) as f64),
    };
    l_e / body.total_thickness()
}
