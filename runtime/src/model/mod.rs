//! The model: raw nodal coordinates, elements with their kernels and parameters, linear constraints and
//! constant external forces. Built from a laminated [`Body`] over any [`Element`](crate::element::Element);
//! consumed by elimination, assembly and the solvers.
//!
//! Laminates (ARCHITECTURE.md §7.4) in every element family and layout ([`Layout`]): the combined multi-layer element
//! (type 1 + C1, one element per cell integrating every layer), the C0 column of elements that have one, and
//! separate layer elements tied by constraint rows — connection type 1 or 2, continuity C0 or C1 — are one
//! generic [`Body`]; the tie rows are built by evaluating shape functions ([`ties`]), one mechanism for every
//! element kind.

mod assembly;
mod body;
mod colouring;
mod layout;
mod mass;
mod pattern;
mod reference_line;
pub mod ties;

pub use crate::element::Derivative;
pub use assembly::{AssemblyBuffers, ReducedModel, raw_internal_force};
pub(crate) use body::deformation_at;
pub use body::{Body, Deformation, Edge, PointPlace, Support};
pub use layout::{Laminate, Layer, LayerMaterial, Layout, SupportLayers, VectorMap, law_groups};
pub use mass::reduced_mass;
pub use reference_line::{ArcPlane, ReferenceLine};
pub use ties::{Connection, Continuity, ElementPoint};

use std::sync::Arc;

use crate::constraints::LinearConstraints;
use crate::kernel::ElementKernel;

/// One element of the model: which raw coordinates it reads, its runtime parameters and its kernel.
#[derive(Clone)]
pub struct ElementInstance {
    /// Raw coordinate index of each element coordinate, in the element's local order.
    pub dofs: Vec<usize>,
    /// Kernel runtime parameters (layout documented by the element).
    pub params: Vec<f64>,
    /// Elastic force / Jacobian kernel.
    pub kernel: Arc<dyn ElementKernel>,
    /// Human-readable place, e.g. `layer 0, element 3`.
    pub label: String,
}

/// A discretised body (or several) before constraint elimination.
#[derive(Clone)]
pub struct Model {
    /// Number of raw coordinates.
    pub n_coords: usize,
    /// Reference (stress-free) configuration e₀, length `n_coords`.
    pub reference: Vec<f64>,
    /// Elements.
    pub elements: Vec<ElementInstance>,
    /// Linear constraints C e = c (supports; later layer ties and assembly conditions).
    pub constraints: LinearConstraints,
    /// Constant external generalized force at load factor 1 (point loads + gravity), length `n_coords`.
    pub external_force: Vec<f64>,
}
