//! Spatial laminated beams (beam3d, beam3d3q): the scene's layers as BE24 (or Beam3D3Q) layers, then the shared
//! [`super::build_body`].
//!
//! Layers stack along y (bottom first, y = 0 the laminate mid-surface), the width runs along z. Layout as for
//! beam2d ([`super::layer_layout`], no C0 column kernels). `svk` layers use the 3D Lamé constants (`plane` does
//! not apply); `orthotropic` plies their stiffness with the fibre turned by `angle` degrees about y (the ply
//! normal). `integration = "full"` is the plain continuum on Chrono's 3 × 2 × 2 rule (Poisson locking in bending
//! when ν ≠ 0); `"poisson_split"` the remedy of [`crate::element::Beam3dOptions`] (ν = 0 part fully integrated,
//! Poisson coupling on the neutral axis, transverse shear with Cowper's κ = 10(1 + ν)/(12 + 11ν) for isotropic
//! layers and 5/6 for plies). Loads: `point`, `gravity` and `moment` (at "x=0"/"x=L", [mx, my, mz] N·m, the
//! constant generalized force of [`crate::element::beam3d24::moment_force`]); probes report 3-component
//! displacements and the cross-section's small-rotation vector ([`crate::element::beam3d24::rotation`]).
//!
//! `body.radius` makes the reference line the circular arc of curved beam2d bodies, in the x–y plane (layers
//! still stack along the normal y, the width along ẑ), on the general-geometry kernel; points `at` are then
//! [s, y, z] (arc length, normal offset, width offset); moments and rotation probes follow the arc.

use super::{BuiltModel, LayerLaw, build_body, layer_layout, scene_layers};
use crate::element::{Beam3dOptions, Element, PoissonSampling, beam3d24};
use crate::error::Result;
use crate::model::{Laminate, Layer, LayerMaterial, ReferenceLine};
use crate::problem::Problem;

/// Shear correction of an orthotropic ply (the ν = 0 value of Cowper's rectangle formula).
const PLY_SHEAR_CORRECTION: f64 = 5.0 / 6.0;

/// Build the model of a validated spatial beam problem with element `E` (BE24 or Beam3D3Q: the same layers,
/// options and layouts).
pub fn build<E: Element<Options = Beam3dOptions>>(problem: &Problem, file: &str) -> Result<BuiltModel> {
    let body = &problem.body;
    let layers: Vec<Layer> = scene_layers(problem, file, 1)?
        .into_iter()
        .map(|layer| match layer.law {
            LayerLaw::Isotropic(iso) => {
                let (lambda, mu) = iso.lame();
                let shear_correction = beam3d24::cowper(iso.poisson_ratio);
                Layer { shear_correction, ..Layer::isotropic(layer.thickness, lambda, mu, iso.density) }
            }
            LayerLaw::Ply { stiffness, density } => Layer {
                thickness: layer.thickness,
                material: LayerMaterial::Spatial(stiffness),
                density,
                shear_correction: PLY_SHEAR_CORRECTION,
            },
            LayerLaw::Hyper { law, density } => Layer {
                thickness: layer.thickness,
                material: LayerMaterial::Hyperelastic(law),
                density,
                shear_correction: 1.0,
            },
        })
        .collect();
    let integration = body.integration_kind();
    let (layout, support_layers) = layer_layout(file, body, false)?;
    let laminate = Laminate::<E> {
        options: Beam3dOptions { integration, poisson_sampling: PoissonSampling::NeutralAxis },
        support_layers,
        line: ReferenceLine::from_radius(body.radius),
        ..Laminate::new(body.length, body.width, [body.elements_along_x(), 1], layers, layout)
    };
    build_body(problem, file, laminate)
}
