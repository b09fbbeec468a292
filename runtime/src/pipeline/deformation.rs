//! Checks of the solved states that a converged Newton solve does not make by itself: no element turned inside
//! out (det F > 0 at every point of every accepted state, else [`Error::Inverted`]), strains within what St.
//! Venant–Kirchhoff represents (a notice above [`LARGE_STRAIN`]), and a residual that stalled at the model's
//! round-off floor above the tolerance (a notice naming the element aspect ratio).

use crate::error::{Error, Result};
use crate::model::{Deformation, PointPlace};
use crate::problem::checks::{clip, num};
use crate::problem::{BodyKind, Problem};
use crate::solver::StaticSolution;

/// Largest principal Green–Lagrange strain above which a notice says St. Venant–Kirchhoff is unreliable (5 %):
/// its stress is linear in E, so in compression it softens and at a stretch of 1/√3 its axial stiffness
/// vanishes; for metals the law is also far beyond yield there.
pub const LARGE_STRAIN: f64 = 0.05;

/// Relative residual (to the load) of an accepted step above which [`roundoff_notice`] speaks: a residual floor
/// this high only comes from elements far shorter than thick (a 1 m, h = 0.05 cantilever: 3.6e-6 with 1 000
/// elements, 1.2e-4 with 10 000).
pub const RESIDUAL_NOTICE: f64 = 1e-5;

/// "layer 0, element 3 at (ξ, y) = (0.5, 0.01)".
fn place(p: &PointPlace, kind: BodyKind) -> String {
    let names = match kind {
        BodyKind::Beam2d | BodyKind::Beam2d3q => "(ξ, y)",
        BodyKind::Beam3d | BodyKind::Beam3d3q => "(ξ, y, z)",
        BodyKind::Plate => "(ξ, η, z)",
    };
    let n = kind.dimension();
    let values: Vec<String> = p.point[..n].iter().map(|v| format!("{v:.4}")).collect();
    format!("layer {}, {} at {names} = ({})", p.layer, p.element, values.join(", "))
}

/// [`Error::Inverted`] when some point of the accepted state at `load_factor` has det F ≤ 0 (or not finite).
pub(super) fn check_inverted(problem: &Problem, state: &Deformation, load_factor: f64) -> Result<()> {
    let (det, at) = &state.min_det;
    if *det > 0.0 {
        return Ok(());
    }
    Err(Error::Inverted { load_factor, place: place(at, problem.body.kind), det: *det })
}

/// A notice when an SVK layer's largest principal Green–Lagrange strain exceeds [`LARGE_STRAIN`]: the largest
/// one, where, and how many SVK layers do.
pub(super) fn strain_notice(problem: &Problem, state: &Deformation) -> Option<String> {
    let layers = &problem.body.layup.layers;
    let svk = |k: usize| {
        layers.get(k).is_some_and(|l| l.material.isotropic_svk().is_some() || l.material.orthotropic_ply().is_some())
    };
    let large: Vec<&(f64, PointPlace)> =
        state.max_strain.iter().enumerate().filter(|(k, s)| svk(*k) && s.0 > LARGE_STRAIN).map(|(_, s)| s).collect();
    let worst = large.iter().max_by(|a, b| a.0.total_cmp(&b.0))?;
    let name = layers.get(worst.1.layer).map(|l| clip(&l.material.name)).unwrap_or_default();
    let others = match large.len() {
        1 => String::new(),
        n => format!(" ({n} St. Venant–Kirchhoff layers exceed it)"),
    };
    Some(format!(
        "large strain: the largest principal Green–Lagrange strain is {:.1} % in {} (material {name}), above the \
         {} % up to which the St. Venant–Kirchhoff law is reliable{others}: its stress is linear in the Green \
         strain, so it softens in compression and loses all stiffness at a stretch of 0.58; check the load \
         (magnitude, units) — for rubber-like large strains use a hyperelastic law (neo_hookean, mooney_rivlin)",
        100.0 * worst.0,
        place(&worst.1, problem.body.kind),
        num(100.0 * LARGE_STRAIN),
    ))
}

/// A notice when an accepted load step's residual stayed above [`RESIDUAL_NOTICE`] (and 10 × `tolerance`) of its
/// load (accepted at the round-off floor of the model's forces, see the solver): the relative residual reached, and the element aspect ratio,
/// whose smallness is the usual cause.
pub(super) fn roundoff_notice(
    problem: &Problem,
    solution: &StaticSolution,
    load_norm: f64,
    tolerance: f64,
) -> Option<String> {
    if !(load_norm > 0.0) {
        return None;
    }
    let worst = solution
        .steps
        .iter()
        .map(|s| s.residual / (s.load_factor * load_norm))
        .filter(|r| r.is_finite())
        .fold(0.0f64, f64::max);
    if worst <= RESIDUAL_NOTICE.max(10.0 * tolerance) {
        return None;
    }
    Some(format!(
        "equilibrium reached to a relative residual of {worst:.1e}, above the tolerance {}: the residual stalled at \
         the round-off floor of this model's element forces (element length / thickness l_e/h = {}: the short \
         elements' axial stiffness E A / l_e swamps the bending load in round-off) and was accepted there — the \
         state is an equilibrium to working precision; in the cantilever study of docs/validation.md (down to \
         l_e/h = 2e-4) the displacements stayed accurate to 1e-7",
        num(tolerance),
        num(short(crate::problem::sanity::aspect_ratio(problem)))
    ))
}

/// `v` to three significant digits (for numbers echoed in notices).
pub(crate) fn short(v: f64) -> f64 {
    format!("{v:.2e}").parse().unwrap_or(v)
}
