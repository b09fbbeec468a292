//! Planar laminated beams (beam2d, beam2d3q): the scene's layers as Beam2D12 (or Beam2D3Q) layers (`svk` through its planar Lamé pair,
//! `orthotropic` plies through their plane-stress or plane-strain condensation), then the shared
//! [`super::build_body`].
//!
//! Layout from the scene ([`super::layer_layout`]): connection type 1 runs one element per column by default
//! (`layer_elements = "auto"` or `"combined"`): with `continuity = "C1"` the multi-layer element, with `"C0"` the
//! C0 column kernel on the column's own coordinates (no tie rows); `layer_elements = "separate"` builds the same
//! body from separate layer elements tied by constraint rows and eliminated (the explicit route, equal to
//! round-off). Type 2 always uses separate layer elements. `body.radius` makes the reference line a circular arc
//! ([`crate::model::ReferenceLine::Arc`]): material points are then (arc length, normal offset).
//!
//! `integration` (default `"poisson_split"`, [`crate::problem::BodyKind::default_integration`]): the Poisson
//! split of [`Beam2dOptions`], which bends with E (plane stress) or E/(1 − ν²) (plane strain); `"full"` the plain
//! continuum, which locks in bending when ν ≠ 0.

use super::{BuiltModel, LayerLaw, build_body, layer_layout, scene_layers, singular_ply};
use crate::element::{Beam2dOptions, Element};
use crate::error::Result;
use crate::material::{Plane, planar_stiffness};
use crate::model::{Laminate, Layer, LayerMaterial, ReferenceLine};
use crate::problem::Problem;

/// Build the model of a validated planar beam problem with element `E` (Beam2D12 or Beam2D3Q: the same layers,
/// options and layouts; C0 column kernels where the element has them).
pub fn build<E: Element<Options = Beam2dOptions>>(problem: &Problem, file: &str) -> Result<BuiltModel> {
    let body = &problem.body;
    let mut layers = Vec::with_capacity(body.layup.len());
    for layer in scene_layers(problem, file, 1)? {
        match layer.law {
            LayerLaw::Isotropic(iso) => {
                let (lambda, mu) = iso.planar_lame();
                layers.push(Layer::isotropic(layer.thickness, lambda, mu, iso.density));
            }
            LayerLaw::Ply { stiffness, density } => {
                let plane: Plane = layer.material.plane();
                let c = planar_stiffness(&stiffness, plane);
                if c.iter().flatten().any(|v| !v.is_finite()) {
                    return Err(singular_ply(file, &layer.key, layer.name));
                }
                let material = LayerMaterial::Planar(c);
                layers.push(Layer { thickness: layer.thickness, material, density, shear_correction: 1.0 });
            }
            LayerLaw::Hyper { law, density } => {
                let material = LayerMaterial::Hyperelastic(law);
                layers.push(Layer { thickness: layer.thickness, material, density, shear_correction: 1.0 });
            }
        }
    }
    let (layout, support_layers) = layer_layout(file, body, E::KIND.has_c0_columns())?;
    let laminate = Laminate::<E> {
        options: Beam2dOptions { integration: body.integration_kind() },
        support_layers,
        line: ReferenceLine::from_radius(body.radius),
        ..Laminate::new(body.length, body.width, [body.elements_along_x(), 1], layers, layout)
    };
    build_body(problem, file, laminate)
}
