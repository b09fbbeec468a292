//! Planar laminated beams (beam2d): layers, layout (connection, continuity, layer elements), supports, loads and
//! probes of a problem on a [`Beam2dMesh`].
//!
//! Layout from the scene ([`super::layer_layout`], shared with beam3d and plate): connection type 1 runs one
//! element per column by default (`layer_elements = "auto"` or `"combined"`): with `continuity = "C1"` the
//! multi-layer element, with `"C0"` the C0 column kernel on the column's own coordinates (no tie rows);
//! `layer_elements = "separate"` builds the same body from separate layer elements tied by constraint rows and
//! eliminated (the explicit route, equal to round-off). Type 2 always uses separate layer elements. Supports of
//! layers with their own fields follow `layer_supports` (default `every_layer` for type 2 — the naive choice,
//! whose rows that repeat the ties are reported as redundant — and `reference` for type 1).
//!
//! `body.radius` makes the reference line a circular arc ([`ReferenceLine::Arc`]): the elements run on the
//! general-geometry kernel (generated where the catalogue has it), material points are (arc length, normal offset).

use std::rc::Rc;

use super::{
    BuiltModel, DisplacementField, LayerLaw, ProbeEvaluator, SceneLayout, beam_support_end, hold_point, layer_layout,
    scene_layers, singular_ply, value_error,
};
use crate::error::Result;
use crate::kernel::{self, ElementKind, Geometry, Integration, KernelKey};
use crate::material::{Plane, planar_stiffness};
use crate::model::laminate::axis_unit;
use crate::model::{Beam2dBody, Beam2dLayer, Beam2dLayout, Beam2dMesh, Beam2dStiffness, Beam2dSupport, ReferenceLine};
use crate::problem::{Load, Problem, SupportAt, SupportKind};

/// Build the model of a validated beam2d problem.
pub fn build(problem: &Problem, file: &str) -> Result<BuiltModel> {
    let body = &problem.body;
    let mut layers = Vec::with_capacity(body.layup.len());
    for layer in scene_layers(problem, file, 1)? {
        match layer.law {
            LayerLaw::Isotropic(iso) => {
                let (lambda, mu) = iso.planar_lame();
                layers.push(Beam2dLayer::isotropic(layer.thickness, lambda, mu, iso.density));
            }
            LayerLaw::Ply { stiffness, density } => {
                let plane: Plane = layer.material.plane();
                let c = planar_stiffness(&stiffness, plane);
                if c.iter().flatten().any(|v| !v.is_finite()) {
                    return Err(singular_ply(file, &layer.key, layer.name));
                }
                layers.push(Beam2dLayer { thickness: layer.thickness, stiffness: Beam2dStiffness::Voigt(c), density });
            }
        }
    }
    let (layout, support_layers) = layer_layout(file, body, true)?;
    let layout = match layout {
        SceneLayout::MultiLayerElement => Beam2dLayout::MultiLayerElement,
        SceneLayout::C0Column => Beam2dLayout::C0Column,
        SceneLayout::Layers { connection, continuity } => Beam2dLayout::Layers { connection, continuity },
    };
    let beam = Beam2dBody {
        length: body.length,
        width: body.width,
        elements: body.elements_along_x(),
        layers,
        layout,
        support_layers,
    };
    let key = KernelKey {
        element: ElementKind::Beam2D12,
        material: beam.material_kind(),
        integration: Integration::Full,
        layers: beam.kernel_layers(),
        geometry: if body.radius.is_some() { Geometry::General } else { Geometry::Prismatic },
        column: None,
    };
    let choice = body.kernel;
    let (kernel, notice) = match layout {
        Beam2dLayout::C0Column => kernel::select_column(key, beam.reference_layer(), choice),
        _ => kernel::select(key, choice),
    }
    .map_err(|m| value_error(file, "body.kernel", m))?;
    let origin = kernel.origin();
    // The name the catalogue gives the kernel (a C0 column: `…-c0r{R}`, R its reference layer).
    let kernel_name = match kernel.column_reference() {
        Some(r) => format!("{key}-c0r{r}"),
        None => key.to_string(),
    };
    let line = ReferenceLine::from_radius(body.radius);
    let mut mesh =
        Beam2dMesh::with_reference_line(beam, kernel, line).map_err(|m| value_error(file, "body.radius", m))?;

    for (i, support) in problem.supports.iter().enumerate() {
        let label = support.label(i);
        if let SupportAt::Point(at) = &support.at {
            let (x, y) = (at[0], at[1]);
            let load = |m: &mut Beam2dMesh, c: usize| m.point_load(x, y, axis_unit(c));
            hold_point(&mut mesh, |m| &mut m.model, load, &support.held_components(2), &label);
            continue;
        }
        let node = mesh.end_node(beam_support_end(file, i, support)?);
        let kind = if support.kind == SupportKind::Clamped { Beam2dSupport::Clamped } else { Beam2dSupport::Pinned };
        mesh.support(node, kind, &label);
    }
    for (i, load) in problem.loads.iter().enumerate() {
        match load {
            Load::Point { at, force } => mesh.point_load(at[0], at[1], [force[0], force[1]]),
            Load::Gravity { acceleration } => mesh.gravity([acceleration[0], acceleration[1]]),
            _ => return Err(value_error(file, &format!("loads[{i}]"), "this load is not available for beam2d yet")),
        }
    }

    let rigid_modes = mesh.rigid_body_modes();
    let columns = mesh.body.elements;
    let mesh = Rc::new(mesh);
    let field_mesh = mesh.clone();
    let field: DisplacementField =
        Rc::new(move |e: &[f64], at: &[f64]| field_mesh.displacement(e, at[0], at[1]).to_vec());
    let probes = problem
        .probes
        .iter()
        .map(|p| {
            let (mesh, at) = (mesh.clone(), p.at.clone());
            let (m2, (x, y)) = (mesh.clone(), (at[0], at[1]));
            ProbeEvaluator {
                name: p.name.clone(),
                position: p.at.clone(),
                displacement: Box::new(move |e: &[f64]| mesh.displacement(e, at[0], at[1]).to_vec()),
                rotation: None,
                gradients: Box::new(move |e: &[f64]| m2.gradients(e, x, y).iter().map(|g| g.to_vec()).collect()),
            }
        })
        .collect();
    let model = mesh.model.clone();
    Ok(BuiltModel {
        model,
        rigid_modes,
        columns,
        kernel: origin,
        kernel_name,
        notices: notice.into_iter().collect(),
        probes,
        field,
    })
}
