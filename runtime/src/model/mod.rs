//! The model: raw nodal coordinates, elements with their kernels and parameters, linear constraints and
//! constant external forces. Built from a scene; consumed by elimination, assembly and the solvers.
//!
//! Laminates (design §4) in every element family: the combined multi-layer element (type 1 + C1, one element per
//! column integrating every layer) and separate layer elements tied by constraint rows — connection type 1 or 2,
//! continuity C0 or C1 — for the planar beam ([`Beam2dMesh`]) and, through the shared [`LayeredMesh`], the spatial
//! beam ([`Beam3dMesh`]) and the plate ([`PlateMesh`]). The tie rows are built by evaluating shape functions
//! ([`laminate`]), one mechanism for every element kind.

mod assembly;
mod beam2d;
mod beam3d;
mod c0_column;
mod colouring;
pub mod laminate;
mod layered;
mod plate;
mod reference_line;

pub use assembly::{ReducedModel, raw_internal_force};
pub use beam2d::{Beam2dBody, Beam2dLayer, Beam2dLayout, Beam2dMesh, Beam2dStiffness, Beam2dSupport, SupportLayers};
pub use beam3d::{Beam3dBody, Beam3dLayer, Beam3dMesh, Beam3dStiffness, Beam3dSupport, PoissonSampling};
pub use c0_column::ColumnLayerShape;
pub use laminate::{
    Beam2d12Shape, Beam3d24Shape, Connection, Continuity, Derivative, ElementPoint, Plate48Shape, ShapeEvaluator,
};
pub use layered::{LayerLayout, LayeredMesh};
pub use plate::{PlateBody, PlateEdge, PlateIntegration, PlateLayer, PlateMesh, PlateStiffness, PlateSupport};
pub use reference_line::{ArcPlane, ReferenceLine};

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
