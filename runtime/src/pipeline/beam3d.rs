//! Spatial laminated beams (beam3d): layers, layout (connection, continuity, layer elements), supports, loads and
//! probes of a problem on a [`Beam3dMesh`].
//!
//! Layers stack along y (bottom first, y = 0 the laminate mid-surface), the width runs along z. Layout as for
//! beam2d ([`super::spatial_layer_layout`]): `connection = "type1"` + `continuity = "C1"` runs one combined multi-layer
//! Beam3D24 element per column by default; `layer_elements = "separate"`, C0 and type 2 run separate single-layer
//! elements tied by constraint rows ([`crate::model::LayeredMesh`]), with supports by `layer_supports`. `svk` layers use the 3D Lamé constants (`plane` does
//! not apply); `orthotropic` plies their stiffness with the fibre turned by `angle` degrees about y (the ply
//! normal). `integration = "full"` is the plain continuum on Chrono's 3 × 2 × 2 rule (Poisson locking in bending
//! when ν ≠ 0); `"poisson_split"` the remedy of [`crate::model::Beam3dBody`] (ν = 0 part fully integrated, Poisson
//! coupling at each layer's centre line, transverse shear with Cowper's κ = 10(1 + ν)/(12 + 11ν) for isotropic
//! layers and 5/6 for plies). Supports hold whole end cross-sections; loads: `point` (at [x, y, z], force
//! [fx, fy, fz]), `gravity` ([gx, gy, gz]) and `moment` (at "x=0"/"x=L", [mx, my, mz] N·m, the constant
//! generalized force of [`crate::element::beam3d24::moment_force`]); probes report 3-component displacements and
//! the cross-section's small-rotation vector ([`crate::element::beam3d24::rotation`]).
//!
//! `body.radius` makes the reference line the circular arc of curved beam2d bodies, in the x–y plane (layers
//! still stack along the normal y, the width along ẑ): [`crate::model::Beam3dMesh::with_reference_line`], on the
//! general-geometry kernel (generated where the catalogue has it), any connection type 1 layout (type 2 with one
//! layer). Points `at` are then [s, y, z] (arc length, normal offset, width offset); moments and rotation probes
//! use the section's reference frame at s, so they follow the arc.

use std::rc::Rc;

use super::{
    BuiltModel, DisplacementField, LayerLaw, ProbeEvaluator, beam_support_end, hold_point, scene_layers,
    spatial_layer_layout, value_error,
};
use crate::error::Result;
use crate::kernel::{self, Geometry, KernelKey};
use crate::model::laminate::axis_unit;
use crate::model::{
    Beam3dBody, Beam3dLayer, Beam3dMesh, Beam3dStiffness, Beam3dSupport, LayerLayout, PoissonSampling, ReferenceLine,
};
use crate::problem::{Boundary, Load, Problem, SupportAt, SupportKind};

/// Shear correction of an orthotropic ply (the ν = 0 value of Cowper's rectangle formula).
const PLY_SHEAR_CORRECTION: f64 = 5.0 / 6.0;

/// Build the model of a validated beam3d problem.
pub fn build(problem: &Problem, file: &str) -> Result<BuiltModel> {
    let body = &problem.body;
    let layers: Vec<Beam3dLayer> = scene_layers(problem, file, 1)?
        .into_iter()
        .map(|layer| match layer.law {
            LayerLaw::Isotropic(iso) => {
                let (lambda, mu) = iso.lame();
                Beam3dLayer {
                    thickness: layer.thickness,
                    stiffness: Beam3dStiffness::Isotropic { lambda, mu },
                    density: iso.density,
                    shear_correction: Beam3dLayer::cowper(iso.poisson_ratio),
                }
            }
            LayerLaw::Ply { stiffness, density } => Beam3dLayer {
                thickness: layer.thickness,
                stiffness: Beam3dStiffness::Voigt(stiffness),
                density,
                shear_correction: PLY_SHEAR_CORRECTION,
            },
        })
        .collect();
    let integration = body.integration_kind();
    let beam = Beam3dBody {
        length: body.length,
        width: body.width,
        elements: body.elements_along_x(),
        layers,
        integration,
        poisson_sampling: PoissonSampling::NeutralAxis,
    };
    let (layout, support_layers) = spatial_layer_layout(file, body)?;
    let line = ReferenceLine::from_radius(body.radius);
    let key = if layout == LayerLayout::MultiLayerElement { beam.kernel_key() } else { beam.layer_kernel_key() };
    let key = KernelKey { geometry: if line.is_curved() { Geometry::General } else { Geometry::Prismatic }, ..key };
    let (kernel, notice) = kernel::select(key, body.kernel).map_err(|m| value_error(file, "body.kernel", m))?;
    let origin = kernel.origin();
    let mut mesh = Beam3dMesh::with_reference_line(beam, layout, support_layers, kernel, line)
        .map_err(|m| value_error(file, "body.radius", m))?;

    for (i, support) in problem.supports.iter().enumerate() {
        let label = support.label(i);
        if let SupportAt::Point(at) = &support.at {
            let (x, y, z) = (at[0], at[1], at[2]);
            let load = |m: &mut Beam3dMesh, c: usize| m.point_load(x, y, z, axis_unit(c));
            hold_point(&mut mesh, |m| &mut m.model, load, &support.held_components(3), &label);
            continue;
        }
        let node = mesh.end_node(beam_support_end(file, i, support)?);
        let kind = if support.kind == SupportKind::Clamped { Beam3dSupport::Clamped } else { Beam3dSupport::Pinned };
        mesh.support(node, kind, &label);
    }
    for (i, load) in problem.loads.iter().enumerate() {
        let place = format!("loads[{i}]");
        let v3 = |v: &[f64]| match v {
            [a, b, c] => Ok([*a, *b, *c]),
            _ => Err(value_error(file, &place, "a beam3d load needs 3 components")),
        };
        match load {
            Load::Point { at, force } => {
                let [x, y, z] = v3(at)?;
                mesh.point_load(x, y, z, v3(force)?);
            }
            Load::Gravity { acceleration } => mesh.gravity(v3(acceleration)?),
            Load::Moment { at, moment } => {
                let x = match at {
                    Boundary::XStart => 0.0,
                    Boundary::XEnd => body.length,
                    _ => return Err(value_error(file, &format!("{place}.at"), "a moment acts at x=0 or x=L")),
                };
                mesh.moment(x, v3(moment)?);
            }
        }
    }

    let rigid_modes = mesh.rigid_body_modes();
    let columns = mesh.columns();
    let model = mesh.model.clone();
    let mesh = Rc::new(mesh);
    let field_mesh = mesh.clone();
    let field: DisplacementField =
        Rc::new(move |e: &[f64], at: &[f64]| field_mesh.displacement(e, at[0], at[1], at[2]).to_vec());
    let probes = problem
        .probes
        .iter()
        .map(|p| {
            let c = |i: usize| p.at.get(i).copied().unwrap_or(0.0);
            let (x, y, z) = (c(0), c(1), c(2));
            let (m1, m2, m3) = (mesh.clone(), mesh.clone(), mesh.clone());
            ProbeEvaluator {
                name: p.name.clone(),
                position: p.at.clone(),
                displacement: Box::new(move |e: &[f64]| m1.displacement(e, x, y, z).to_vec()),
                rotation: Some(Box::new(move |e: &[f64]| m2.rotation(e, x).to_vec())),
                gradients: Box::new(move |e: &[f64]| m3.gradients(e, x, y, z).iter().map(|g| g.to_vec()).collect()),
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
        field,
    })
}
