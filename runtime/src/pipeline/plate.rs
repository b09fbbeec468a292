//! Rectangular laminated plates (plate): the scene's layers as Plate48 layers, then the shared
//! [`super::build_body`].
//!
//! Layers stack along z (bottom first, z = 0 the laminate mid-surface). Layout as for beam2d
//! ([`super::layer_layout`], no C0 column kernels). `svk` layers use the 3D Lamé constants; `orthotropic` plies
//! their stiffness turned by `angle` degrees about z (fibre from x towards +y). `integration = "full"` is the
//! 4 × 4 × 2-per-layer rule (locks in bending when ν ≠ 0), `"poisson_split"` the plane-stress split remedy
//! ([`crate::element::plate48::plane_stress_split`]). Supports act on whole edges (see
//! [`crate::model::Body::support`]); loads: `point` and `gravity`; probes report 3-component displacements.
//!
//! `body.radius` makes the plate a cylindrical panel curved along x (the x-lines are arcs in the x–z plane
//! bending towards +z, `length` their arc length), on the general-geometry kernel, any connection type 1 layout
//! (type 2 with one layer); points `at` are [s, y, z] (z along the surface normal).

use super::{BuiltModel, LayerLaw, build_body, layer_layout, scene_layers, value_error};
use crate::element::{Plate48, PlateIntegration};
use crate::error::Result;
use crate::kernel::Integration;
use crate::model::{Laminate, Layer, LayerMaterial, ReferenceLine};
use crate::problem::{Elements, Problem};

/// Build the model of a validated plate problem.
pub fn build(problem: &Problem, file: &str) -> Result<BuiltModel> {
    let body = &problem.body;
    let layers: Vec<Layer> = scene_layers(problem, file, 2)?
        .into_iter()
        .map(|layer| match layer.law {
            LayerLaw::Isotropic(iso) => {
                let (lambda, mu) = iso.lame();
                Layer::isotropic(layer.thickness, lambda, mu, iso.density)
            }
            LayerLaw::Ply { stiffness, density } => Layer {
                thickness: layer.thickness,
                material: LayerMaterial::Spatial(stiffness),
                density,
                shear_correction: 1.0,
            },
            LayerLaw::Hyper { law, density } => Layer {
                thickness: layer.thickness,
                material: LayerMaterial::Hyperelastic(law),
                density,
                shear_correction: 1.0,
            },
        })
        .collect();
    let elements = match body.elements {
        Elements::Grid(g) => g,
        Elements::Count(_) => return Err(value_error(file, "body.elements", "a plate takes [nx, ny]")),
    };
    let integration = match body.integration_kind() {
        Integration::Full => PlateIntegration::Full,
        Integration::PoissonSplit => PlateIntegration::PoissonSplit,
        Integration::Reduced => PlateIntegration::Reduced,
        Integration::Sri => PlateIntegration::Sri,
        Integration::Fbar => PlateIntegration::Fbar,
    };
    let (layout, support_layers) = layer_layout(file, body, false)?;
    let laminate = Laminate::<Plate48> {
        options: integration,
        support_layers,
        line: ReferenceLine::from_radius(body.radius),
        ..Laminate::new(body.length, body.width, elements, layers, layout)
    };
    build_body(problem, file, laminate)
}
