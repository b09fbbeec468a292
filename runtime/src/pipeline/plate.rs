//! Rectangular laminated plates (plate): layers, layout (connection, continuity, layer elements), supports, loads
//! and probes of a problem on a [`PlateMesh`].
//!
//! Layers stack along z (bottom first, z = 0 the laminate mid-surface). Layout as for beam2d
//! ([`super::spatial_layer_layout`]): `connection = "type1"` + `continuity = "C1"` integrates every layer inside one
//! multi-layer Plate48 element per cell by default; `layer_elements = "separate"`, C0 and type 2 run separate
//! single-layer elements tied by constraint rows ([`crate::model::LayeredMesh`]), with supports by
//! `layer_supports`. `svk` layers use the 3D Lamé constants; `orthotropic`
//! plies their stiffness turned by `angle` degrees about z (fibre from x towards +y). `integration = "full"`
//! is the 4 × 4 × 2-per-layer rule (locks in bending when ν ≠ 0), `"poisson_split"` the plane-stress split
//! remedy ([`crate::element::plate48::plane_stress_split`]). Supports act on whole edges (see
//! [`crate::model::PlateMesh`] for the coordinates each kind holds); loads: `point` (at [x, y, z], force
//! [fx, fy, fz]) and `gravity` (acceleration [gx, gy, gz]); probes report 3-component displacements.
//!
//! `body.radius` makes the plate a cylindrical panel curved along x ([`crate::model::PlateMesh::with_reference_line`]:
//! the x-lines are arcs in the x–z plane bending towards +z, `length` their arc length), on the general-geometry
//! kernel, any connection type 1 layout (type 2 with one layer); points `at` are [s, y, z] (z along the surface normal) and
//! `simply_supported` edges are refused (their held components are a flat plate's transverse ones).

use std::rc::Rc;

use super::{
    BuiltModel, DisplacementField, LayerLaw, ProbeEvaluator, hold_point, scene_layers, spatial_layer_layout,
    value_error,
};
use crate::error::Result;
use crate::kernel::{self, Geometry, Integration, KernelKey};
use crate::model::laminate::axis_unit;
use crate::model::{
    LayerLayout, PlateBody, PlateEdge, PlateIntegration, PlateLayer, PlateMesh, PlateStiffness, PlateSupport,
    ReferenceLine,
};
use crate::problem::{Boundary, Elements, Load, Problem, SupportAt, SupportKind};

/// Build the model of a validated plate problem.
pub fn build(problem: &Problem, file: &str) -> Result<BuiltModel> {
    let body = &problem.body;
    let layers: Vec<PlateLayer> = scene_layers(problem, file, 2)?
        .into_iter()
        .map(|layer| {
            let (stiffness, density) = match layer.law {
                LayerLaw::Isotropic(iso) => {
                    let (lambda, mu) = iso.lame();
                    (PlateStiffness::Isotropic { lambda, mu }, iso.density)
                }
                LayerLaw::Ply { stiffness, density } => (PlateStiffness::Anisotropic(stiffness), density),
            };
            PlateLayer { thickness: layer.thickness, stiffness, density }
        })
        .collect();
    let elements = match body.elements {
        Elements::Grid(g) => g,
        Elements::Count(_) => return Err(value_error(file, "body.elements", "a plate takes [nx, ny]")),
    };
    let integration = match body.integration_kind() {
        Integration::Full => PlateIntegration::Full,
        Integration::PoissonSplit => PlateIntegration::PoissonSplit,
    };
    let plate = PlateBody { length: body.length, width: body.width, elements, layers, integration };
    let (layout, support_layers) = spatial_layer_layout(file, body)?;
    let line = ReferenceLine::from_radius(body.radius);
    let key = if layout == LayerLayout::MultiLayerElement { plate.kernel_key() } else { plate.layer_kernel_key() };
    let key = KernelKey { geometry: if line.is_curved() { Geometry::General } else { Geometry::Prismatic }, ..key };
    let (kernel, notice) = kernel::select(key, body.kernel).map_err(|m| value_error(file, "body.kernel", m))?;
    let origin = kernel.origin();
    let mut mesh = PlateMesh::with_reference_line(plate, layout, support_layers, kernel, line)?;

    for (i, support) in problem.supports.iter().enumerate() {
        let label = support.label(i);
        if let SupportAt::Point(at) = &support.at {
            let (x, y, z) = (at[0], at[1], at[2]);
            let load = |m: &mut PlateMesh, c: usize| m.point_load(x, y, z, axis_unit(c));
            hold_point(&mut mesh, |m| &mut m.model, load, &support.held_components(3), &label);
            continue;
        }
        let SupportAt::Boundary(boundary) = support.at else { continue };
        let edge = match boundary {
            Boundary::XStart => PlateEdge::XStart,
            Boundary::XEnd => PlateEdge::XEnd,
            Boundary::YStart => PlateEdge::YStart,
            Boundary::YEnd => PlateEdge::YEnd,
        };
        let kind = match support.kind {
            SupportKind::Clamped => PlateSupport::Clamped,
            SupportKind::Pinned => PlateSupport::Pinned,
            SupportKind::SimplySupported => PlateSupport::SimplySupported,
        };
        mesh.support(edge, kind, &label);
    }
    for (i, load) in problem.loads.iter().enumerate() {
        let v3 = |v: &[f64]| [v.first().copied(), v.get(1).copied(), v.get(2).copied()];
        match load {
            Load::Point { at, force } => match (v3(at), v3(force)) {
                ([Some(x), Some(y), Some(z)], [Some(fx), Some(fy), Some(fz)]) => mesh.point_load(x, y, z, [fx, fy, fz]),
                _ => return Err(value_error(file, &format!("loads[{i}]"), "a plate point load needs 3 components")),
            },
            Load::Gravity { acceleration } => match v3(acceleration) {
                [Some(gx), Some(gy), Some(gz)] => mesh.gravity([gx, gy, gz]),
                _ => return Err(value_error(file, &format!("loads[{i}]"), "plate gravity needs 3 components")),
            },
            _ => return Err(value_error(file, &format!("loads[{i}]"), "this load is not available for plates yet")),
        }
    }

    let rigid_modes = mesh.rigid_body_modes();
    let columns = mesh.body.elements[0] * mesh.body.elements[1];
    let model = mesh.model.clone();
    let mesh = Rc::new(mesh);
    let field_mesh = mesh.clone();
    let field: DisplacementField =
        Rc::new(move |e: &[f64], at: &[f64]| field_mesh.displacement(e, at[0], at[1], at[2]).to_vec());
    let probes = problem
        .probes
        .iter()
        .map(|p| {
            let (mesh, at) = (mesh.clone(), p.at.clone());
            let c = |i: usize| at.get(i).copied().unwrap_or(0.0);
            let (x, y, z) = (c(0), c(1), c(2));
            let m2 = mesh.clone();
            ProbeEvaluator {
                name: p.name.clone(),
                position: p.at.clone(),
                displacement: Box::new(move |e: &[f64]| mesh.displacement(e, x, y, z).to_vec()),
                rotation: None,
                gradients: Box::new(move |e: &[f64]| m2.gradients(e, x, y, z).iter().map(|g| g.to_vec()).collect()),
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
