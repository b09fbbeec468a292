//! Planar laminated beams (beam2d): layers, supports, loads and probes of a scene on a [`Beam2dMesh`].

use std::rc::Rc;

use super::{BuiltModel, ProbeEvaluator, kernel_choice, value_error};
use crate::error::Result;
use crate::kernel::{self, ElementKind, Geometry, Integration, KernelKey, MaterialKind};
use crate::model::{Beam2dBody, Beam2dLayer, Beam2dMesh, Beam2dSupport};
use crate::scene::{Boundary, LoadSpec, Scene, SupportKind};

/// Build the model of a validated beam2d scene.
pub fn build(scene: &Scene, file: &str) -> Result<BuiltModel> {
    let body = &scene.body;
    let mut layers = Vec::with_capacity(body.layers.len());
    for (i, layer) in body.layers.iter().enumerate() {
        let key = format!("body.layers[{i}].material");
        let material =
            scene.materials.get(&layer.material).and_then(|m| m.isotropic_svk()).ok_or_else(|| {
                value_error(file, &key, format!("`{}` is not an isotropic svk material", layer.material))
            })?;
        let (lambda, mu) = material.planar_lame();
        layers.push(Beam2dLayer { thickness: layer.thickness, lambda, mu, density: material.density });
    }
    let key = KernelKey {
        element: ElementKind::Beam2D12,
        material: MaterialKind::SvkIsotropic,
        integration: Integration::Full,
        layers: layers.len(),
        geometry: Geometry::Prismatic,
    };
    let (kernel, notice) =
        kernel::select(key, kernel_choice(body.kernel)).map_err(|m| value_error(file, "body.kernel", m))?;
    let origin = kernel.origin();
    let beam = Beam2dBody { length: body.length, width: body.width, elements: body.elements_along_x(), layers };
    let mut mesh = Beam2dMesh::new(beam, kernel);

    for (i, support) in scene.supports.iter().enumerate() {
        let boundary = support
            .boundary(body)
            .ok_or_else(|| value_error(file, &format!("supports[{i}].at"), format!("invalid `{}`", support.at)))?;
        let node = match boundary {
            Boundary::XStart => mesh.end_node(false),
            Boundary::XEnd => mesh.end_node(true),
            _ => return Err(value_error(file, &format!("supports[{i}].at"), "a beam is supported at x=0 or x=L")),
        };
        let kind = match support.kind {
            SupportKind::Clamped => Beam2dSupport::Clamped,
            SupportKind::Pinned => Beam2dSupport::Pinned,
            SupportKind::SimplySupported => {
                return Err(value_error(file, &format!("supports[{i}].kind"), "simply_supported is for plate edges"));
            }
        };
        mesh.support(node, kind, &format!("supports[{i}] ({} at {})", support.kind.name(), support.at));
    }
    for (i, load) in scene.loads.iter().enumerate() {
        match load.spec() {
            Some(LoadSpec::Point { at, force }) => mesh.point_load(at[0], at[1], [force[0], force[1]]),
            Some(LoadSpec::Gravity { acceleration }) => mesh.gravity([acceleration[0], acceleration[1]]),
            _ => return Err(value_error(file, &format!("loads[{i}]"), "this load is not available for beam2d yet")),
        }
    }

    let rigid_modes = mesh.rigid_body_modes();
    let columns = mesh.body.elements;
    let mesh = Rc::new(mesh);
    let probes = scene
        .probes
        .iter()
        .map(|p| {
            let (mesh, at) = (mesh.clone(), p.at.clone());
            ProbeEvaluator {
                name: p.name.clone(),
                position: p.at.clone(),
                displacement: Box::new(move |e: &[f64]| mesh.displacement(e, at[0], at[1]).to_vec()),
                rotation: None,
            }
        })
        .collect();
    let model = mesh.model.clone();
    Ok(BuiltModel {
        model,
        rigid_modes,
        columns,
        kernel: origin,
        kernel_name: key.to_string(),
        notices: notice.into_iter().collect(),
        probes,
    })
}
