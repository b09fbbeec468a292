//! The one-way pipeline of a scene: scene → model → constraint elimination → kernels → reduced assembly →
//! solver → results.

use std::time::Instant;

use crate::constraints::{DEFAULT_TOLERANCE, check_supported, eliminate};
use crate::error::{Error, Result};
use crate::kernel::{self, ElementKind, Geometry, Integration, KernelChoice, KernelKey, KernelOrigin, MaterialKind};
use crate::model::{Beam2dBody, Beam2dLayer, Beam2dMesh, Beam2dSupport, ReducedModel};
use crate::report::{ConstraintCounts, KernelUsed, ProbeResult, Report};
use crate::scene::{self, Boundary, LoadSpec, Scene, SupportKind};
use crate::solver::{StaticOptions, solve_static};

fn value_error(file: &str, key: &str, message: impl Into<String>) -> Error {
    Error::SceneValue { file: file.into(), key: key.into(), message: message.into() }
}

/// Run a validated scene (from [`scene::load_str`] / [`scene::load_file`]) and report its results.
pub fn run_scene(scene: &Scene, file: &str) -> Result<Report> {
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
    let choice = match body.kernel {
        scene::KernelChoice::Auto => KernelChoice::Auto,
        scene::KernelChoice::Generated => KernelChoice::Generated,
        scene::KernelChoice::Generic => KernelChoice::Generic,
    };
    let (kernel, notice) = kernel::select(key, choice).map_err(|m| value_error(file, "body.kernel", m))?;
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

    let start = Instant::now();
    let modes = mesh.rigid_body_modes();
    check_supported(mesh.model.n_coords, &mesh.model.constraints, &modes)?;
    let reduction = eliminate(mesh.model.n_coords, &mesh.model.constraints, DEFAULT_TOLERANCE)?;
    let reduced = ReducedModel::new(&mesh.model, &reduction);
    let options = StaticOptions {
        load_steps: scene.analysis.load_steps,
        max_iterations: scene.analysis.max_iterations,
        ..StaticOptions::default()
    };
    let options = match scene.analysis.tolerance {
        Some(tol) => StaticOptions { residual_tolerance: tol, ..options },
        None => options,
    };
    let solution = solve_static(&reduced, &options)?;
    let wall_time_s = start.elapsed().as_secs_f64();
    let e = reduced.raw_coordinates(&solution.q);
    let probes = scene
        .probes
        .iter()
        .map(|p| ProbeResult {
            name: p.name.clone(),
            position: p.at.clone(),
            displacement: mesh.displacement(&e, p.at[0], p.at[1]).to_vec(),
        })
        .collect();
    Ok(Report {
        scene: file.to_string(),
        analysis: scene.analysis.kind.name().to_string(),
        element: body.element.name().to_string(),
        elements: mesh.model.elements.len(),
        layers: body.layers.len(),
        raw_coordinates: mesh.model.n_coords,
        constraints: ConstraintCounts { rows: reduction.rows(), redundant: reduction.redundant() },
        dofs: reduction.n_reduced(),
        kernel: match origin {
            KernelOrigin::Generated => KernelUsed::Generated,
            KernelOrigin::Generic => KernelUsed::Generic,
        },
        kernel_name: key.to_string(),
        load_steps: solution.steps.len(),
        cuts: solution.cuts,
        newton_iterations: solution.newton_iterations,
        converged: true,
        wall_time_s,
        probes,
        notices: notice.into_iter().collect(),
    })
}
