//! Element formulations as the generator sees them: quadrature points, and at each the shape-function
//! gradients ∂S_k/∂X_α and the volume weight, with the polynomial parts evaluated to numbers and the element
//! sizes and layer bounds kept as symbols.

pub mod beam2d12;
pub mod beam3d24;
pub mod plate48;

use crate::expr::{ExprId, Graph};
use crate::spec::{Element, KernelSpec};

/// A quadrature point: numbers known at build time.
#[derive(Clone, Copy, Debug)]
pub struct Point {
    /// In-element coordinates of the point (ξ along the beam; unused entries 0).
    pub xi: [f64; 2],
    /// Through-thickness abscissa on [−1, 1] within `layer`.
    pub t: f64,
    /// Beams in 3D: abscissa across the width (z) on [−1, 1]; 0 otherwise.
    pub s: f64,
    /// Product of the numeric Gauss weights (on [0, 1] along the element, [−1, 1] through the thickness).
    pub weight: f64,
    /// Layer the point belongs to.
    pub layer: usize,
    /// Which part of the constitutive law is integrated at this point.
    pub part: LawPart,
}

/// Part of the constitutive law integrated at a point: all of it, or one half of the Poisson-locking split
/// (the ν = 0 part on the full rule, the Poisson coupling on reduced points).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LawPart {
    /// The whole law.
    Whole,
    /// S = D0 ε with D0 diagonal (the ν = 0 part).
    NuZero,
    /// S = Dv ε (the Poisson coupling).
    Poisson,
}

/// What the kernel needs at one quadrature point.
pub struct PointGeometry {
    /// `grads[k][α]` = ∂S_k/∂X_α in material coordinates.
    pub grads: Vec<Vec<ExprId>>,
    /// dV0 of the point: numeric weight × element sizes × layer thickness.
    pub weight: ExprId,
}

/// Number of shape functions (nodal vectors).
pub fn shapes(element: Element) -> usize {
    match element {
        Element::Beam2D12 => beam2d12::SHAPES,
        Element::Beam3D24 => beam3d24::SHAPES,
        Element::Plate48 => plate48::SHAPES,
    }
}

/// The quadrature points of a spec, in a fixed order (deterministic output).
pub fn points(spec: &KernelSpec) -> Vec<Point> {
    match spec.element {
        Element::Beam2D12 => beam2d12::points(spec),
        Element::Beam3D24 => beam3d24::points(spec),
        Element::Plate48 => plate48::points(spec),
    }
}

/// Gradients and weight at `pt`; the layer's bounds are `Param(layer_base)`, `Param(layer_base + 1)`.
pub fn point_geometry(g: &mut Graph, spec: &KernelSpec, pt: &Point, layer_base: usize) -> PointGeometry {
    match spec.element {
        Element::Beam2D12 => beam2d12::point_geometry(g, pt, layer_base),
        Element::Beam3D24 => beam3d24::point_geometry(g, pt, layer_base),
        Element::Plate48 => plate48::point_geometry(g, pt, layer_base),
    }
}
