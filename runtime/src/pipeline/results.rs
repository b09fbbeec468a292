//! What the pipeline computes from a converged state: the support reactions (with the total applied load, for the
//! equilibrium check) and the probes' results (displacement; strain, stress and layer on request).

use nalgebra::{Matrix3, Vector3};

use super::{LayerLaw, ProbeEvaluator, scene_layers};
use crate::constraints::Reduction;
use crate::error::Result;
use crate::kernel::generic::general::gram_schmidt_upper;
use crate::material::{Plane, ply_axes};
use crate::model::{Model, raw_internal_force};
use crate::problem::{self, ProbeQuantity, Problem, Support};
use crate::report::{ProbeResult, ReactionResult, SupportAt};
use crate::solver::{constraint_multipliers, resultant};

/// The label prefix of every constraint row support `i` adds (the builders label them
/// `supports[i] (KIND at AT)…`).
fn support_prefix(i: usize) -> String {
    format!("supports[{i}] (")
}

/// Reactions of `supports` at the converged raw state `e`, and the total applied load, both along the rigid
/// translations among `rigid_modes` (named `translation along …`, in axis order).
///
/// r = Q(e) − F_ext = Cᵀλ ([`constraint_multipliers`]); support i's force along t_c is Σ λ_k (C_k · t_c) over
/// its rows ([`resultant`]), the force it exerts on the body; the applied load is t_cᵀ F_ext. They sum to zero
/// at equilibrium (to the solver's tolerance; redundant rows carry λ = 0 and their support's share goes to the
/// rows they repeat — for `every_layer` supports of type 2 laminates, the reference layer's rows and the ties).
pub(crate) fn support_reactions(
    model: &Model,
    reduction: &Reduction,
    rigid_modes: &[(String, Vec<f64>)],
    supports: &[Support],
    e: &[f64],
) -> Result<(Vec<ReactionResult>, Vec<f64>)> {
    let translations: Vec<&[f64]> = rigid_modes
        .iter()
        .filter(|(name, _)| name.starts_with("translation"))
        .map(|(_, mode)| mode.as_slice())
        .collect();
    let applied: Vec<f64> =
        translations.iter().map(|t| t.iter().zip(&model.external_force).map(|(a, b)| a * b).sum()).collect();
    if supports.is_empty() {
        return Ok((Vec::new(), applied));
    }
    let mut r = raw_internal_force(model, e)?;
    r.iter_mut().zip(&model.external_force).for_each(|(ri, f)| *ri -= f);
    let lambda = constraint_multipliers(&model.constraints, reduction, &r)?;
    let rows = &model.constraints.rows;
    let reactions = supports
        .iter()
        .enumerate()
        .map(|(i, support)| {
            let prefix = support_prefix(i);
            let mine = (0..rows.len()).filter(|&k| rows[k].label.starts_with(&prefix));
            let at = match &support.at {
                problem::SupportAt::Boundary(at) => SupportAt::Boundary(at.to_string()),
                problem::SupportAt::Point(at) => SupportAt::Point(at.clone()),
            };
            ReactionResult { at, force: resultant(&model.constraints, &lambda, mine, &translations) }
        })
        .collect();
    Ok((reactions, applied))
}

/// Every probe's result at the converged raw state `e` (`reference`: the model's reference coordinates):
/// displacement (and rotation) always; strain, stress and the layer index when `probes[i].quantities` asks for
/// them ([`strain_stress`]).
pub(crate) fn probe_results(
    problem: &Problem,
    file: &str,
    probes: &[ProbeEvaluator],
    e: &[f64],
    reference: &[f64],
) -> Result<Vec<ProbeResult>> {
    let wants = |i: usize, q: ProbeQuantity| problem.probes.get(i).is_some_and(|p| p.wants(q));
    let any = (0..probes.len()).any(|i| wants(i, ProbeQuantity::Strain) || wants(i, ProbeQuantity::Stress));
    let laws = if any { probe_laws(problem, file)? } else { Vec::new() };
    let normal = problem.body.kind.facts().normal_axis;
    let thicknesses: Vec<f64> = problem.body.layup.layers.iter().map(|l| l.thickness).collect();
    Ok(probes
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let (want_strain, want_stress) = (wants(i, ProbeQuantity::Strain), wants(i, ProbeQuantity::Stress));
            let mut result = ProbeResult {
                name: p.name.clone(),
                position: p.position.clone(),
                displacement: (p.displacement)(e),
                rotation: p.rotation.as_ref().map(|r| r(e)),
                strain: None,
                stress: None,
                layer: None,
            };
            if want_strain || want_stress {
                let layer = layer_of(&thicknesses, p.position.get(normal).copied().unwrap_or(0.0));
                let (g, g0) = ((p.gradients)(e), (p.gradients)(reference));
                let (strain, stress) = match laws.get(layer) {
                    Some(law) => strain_stress(&g, &g0, law),
                    None => ([f64::NAN; 6], [f64::NAN; 6]),
                };
                result.strain = want_strain.then(|| strain.to_vec());
                result.stress = want_stress.then(|| stress.to_vec());
                result.layer = Some(layer);
            }
            result
        })
        .collect())
}

/// Index of the layer (bottom 0) holding the laminate normal coordinate `normal` (0 = the mid-surface) of a body
/// with layer `thicknesses`: a point on an interface belongs to the lower layer (as loads and probes are
/// evaluated), within 1e-9 of the thickness.
pub(crate) fn layer_of(thicknesses: &[f64], normal: f64) -> usize {
    let total: f64 = thicknesses.iter().sum();
    let tol = 1e-9 * total;
    let mut top = -0.5 * total;
    for (k, h) in thicknesses.iter().enumerate() {
        top += h;
        if normal <= top + tol {
            return k;
        }
    }
    thicknesses.len().saturating_sub(1)
}

/// How a layer turns strain into stress, in element axes.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Law {
    /// Isotropic SVK with the 3D Lamé constants (beam3d, plate).
    Isotropic { lambda: f64, mu: f64 },
    /// A 3D stiffness in element axes (a rotated ply; beam3d, plate).
    Voigt([[f64; 6]; 6]),
    /// beam2d isotropic: the planar Lamé pair the kernel uses and the planar assumption.
    PlanarIsotropic { lambda: f64, mu: f64, plane: Plane },
    /// beam2d ply: its 3D stiffness in element axes and the planar assumption the kernel's condensed stiffness
    /// made.
    PlanarVoigt { c: [[f64; 6]; 6], plane: Plane },
    /// A hyperelastic law (beam2d: plane strain, E33 = 0 from r_z = ẑ).
    Hyper(crate::material::Hyperelastic),
}

/// The constitutive law of one layer for probe strains and stresses, and its material frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ProbeLaw {
    law: Law,
    /// The material axes (columns) in element components, `axes[i][a]` = e_i · m_a; the identity for isotropic
    /// layers.
    axes: [[f64; 3]; 3],
}

const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// Every layer's [`ProbeLaw`], bottom to top: plies turned by their `angle` about the stacking axis (beams y,
/// plates z: [`ply_axes`]), isotropic layers in element axes; beam2d layers with the planar assumption of their
/// material's `plane`.
pub(crate) fn probe_laws(problem: &Problem, file: &str) -> Result<Vec<ProbeLaw>> {
    let planar = problem.body.kind.dimension() == 2;
    let normal = problem.body.kind.facts().normal_axis;
    Ok(scene_layers(problem, file, normal)?
        .into_iter()
        .zip(&problem.body.layup.layers)
        .map(|(layer, spec)| match layer.law {
            LayerLaw::Isotropic(iso) if planar => {
                let (lambda, mu) = iso.planar_lame();
                ProbeLaw { law: Law::PlanarIsotropic { lambda, mu, plane: iso.plane }, axes: IDENTITY }
            }
            LayerLaw::Isotropic(iso) => {
                let (lambda, mu) = iso.lame();
                ProbeLaw { law: Law::Isotropic { lambda, mu }, axes: IDENTITY }
            }
            LayerLaw::Hyper { law, .. } => ProbeLaw { law: Law::Hyper(law), axes: IDENTITY },
            LayerLaw::Ply { stiffness, .. } => {
                let axes = ply_axes(normal, spec.angle_deg);
                let law = if planar {
                    Law::PlanarVoigt { c: stiffness, plane: layer.material.plane() }
                } else {
                    Law::Voigt(stiffness)
                };
                ProbeLaw { law, axes }
            }
        })
        .collect())
}

/// Green–Lagrange strain and second Piola–Kirchhoff stress at a material point from its current gradient
/// vectors `g` = [r_x, r_y(, r_z)] and the reference ones `g0`, in the layer's material frame, Voigt order
/// [11, 22, 33, 23, 13, 12]: strains with engineering shears [E11, E22, E33, 2E23, 2E13, 2E12], stresses
/// [S11, S22, S33, S23, S13, S12].
///
/// F_loc = G U⁻¹ with G0 = R0 U (Gram–Schmidt of the reference gradients, as the general-geometry kernels do:
/// the first axis along the reference r_x, the tangent; a prismatic reference has U = I), E = ½(F_locᵀF_loc − I)
/// in that local orthonormal frame (the element axes); S = C : E with the layer's full stiffness (also under
/// `poisson_split` integration, whose split is a quadrature device). beam2d (2 gradients): the in-plane E is
/// completed by the planar assumption the kernel makes — plane stress: E33, γ23, γ13 such that S33 = S23 =
/// S13 = 0 (isotropic: E33 = −λ̄/(2μ)(E11 + E22) = −ν/(1 − ν)(E11 + E22)); plane strain: they are 0 and S33 follows. Both tensors
/// are then turned into the material frame (E' = Rᵀ E R, R the ply's axes). Degenerate data gives NaN.
pub(crate) fn strain_stress(g: &[Vec<f64>], g0: &[Vec<f64>], law: &ProbeLaw) -> ([f64; 6], [f64; 6]) {
    // Columns r_x, r_y, r_z in 3D components; a planar point gets r_z = ẑ in both states.
    let column = |v: &[Vec<f64>], a: usize| -> [f64; 3] {
        match v.get(a) {
            Some(c) => std::array::from_fn(|i| c.get(i).copied().unwrap_or(0.0)),
            None if a == 2 && v.len() == 2 => [0.0, 0.0, 1.0],
            None => [f64::NAN; 3],
        }
    };
    let gm = Matrix3::from_fn(|i, a| column(g, a)[i]);
    let g0m = Matrix3::from_fn(|i, a| column(g0, a)[i]);
    let Some(u_inv) = gram_schmidt_upper(&g0m).and_then(|u| u.try_inverse()) else {
        return ([f64::NAN; 6], [f64::NAN; 6]);
    };
    let f = gm * u_inv;
    let e = 0.5 * (f.transpose() * f - Matrix3::identity());
    let mut ev = [e[(0, 0)], e[(1, 1)], e[(2, 2)], 2.0 * e[(1, 2)], 2.0 * e[(0, 2)], 2.0 * e[(0, 1)]];
    let sv: [f64; 6] = match law.law {
        Law::Isotropic { lambda, mu } => {
            let tr = ev[0] + ev[1] + ev[2];
            [
                lambda * tr + 2.0 * mu * ev[0],
                lambda * tr + 2.0 * mu * ev[1],
                lambda * tr + 2.0 * mu * ev[2],
                mu * ev[3],
                mu * ev[4],
                mu * ev[5],
            ]
        }
        Law::Voigt(c) => voigt_product(&c, &ev),
        Law::Hyper(h) => h.response(&ev, crate::material::LawPart::Whole).stress,
        Law::PlanarIsotropic { lambda, mu, plane } => {
            let tr = ev[0] + ev[1];
            let s33 = match plane {
                Plane::Stress => {
                    ev[2] = -lambda / (2.0 * mu) * tr; // λ̄/(2μ) = λ/(λ + 2μ) = ν/(1 − ν), finite at ν = ½
                    0.0
                }
                Plane::Strain => lambda * tr,
            };
            [lambda * tr + 2.0 * mu * ev[0], lambda * tr + 2.0 * mu * ev[1], s33, 0.0, 0.0, mu * ev[5]]
        }
        Law::PlanarVoigt { c, plane } => {
            if plane == Plane::Stress {
                // C_oo x = −C_oi e_i for the out-of-plane strains x = (E33, γ23, γ13).
                const OUT: [usize; 3] = [2, 3, 4];
                const IN: [usize; 3] = [0, 1, 5];
                let coo = Matrix3::from_fn(|a, b| c[OUT[a]][OUT[b]]);
                let rhs = Vector3::from_fn(|a, _| -IN.iter().map(|&j| c[OUT[a]][j] * ev[j]).sum::<f64>());
                let x = coo.try_inverse().map_or(Vector3::repeat(f64::NAN), |inv| inv * rhs);
                for (a, &o) in OUT.iter().enumerate() {
                    ev[o] = x[a];
                }
                let mut s = voigt_product(&c, &ev);
                OUT.iter().for_each(|&o| s[o] = 0.0); // zero by construction, round-off removed
                s
            } else {
                voigt_product(&c, &ev)
            }
        }
    };
    let r = Matrix3::from_fn(|i, a| law.axes[i][a]);
    let to_material = |v: &[f64; 6], shear: f64| {
        let t = Matrix3::new(
            v[0],
            v[5] / shear,
            v[4] / shear,
            v[5] / shear,
            v[1],
            v[3] / shear,
            v[4] / shear,
            v[3] / shear,
            v[2],
        );
        let m = r.transpose() * t * r;
        [m[(0, 0)], m[(1, 1)], m[(2, 2)], shear * m[(1, 2)], shear * m[(0, 2)], shear * m[(0, 1)]]
    };
    (to_material(&ev, 2.0), to_material(&sv, 1.0))
}

fn voigt_product(c: &[[f64; 6]; 6], v: &[f64; 6]) -> [f64; 6] {
    std::array::from_fn(|a| (0..6).map(|b| c[a][b] * v[b]).sum())
}
