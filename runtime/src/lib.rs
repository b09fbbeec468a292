//! Runtime of laminate-ancf: generic kernels, the model, constraint elimination, reduced assembly, solvers,
//! scene files and reports.
//!
//! Data flows one way: scene → model → constraint elimination → kernels → reduced assembly → solver → results.
#![warn(missing_docs)]

pub mod constraints;
pub mod element;
pub mod error;
pub mod interpolation;
pub mod kernel;
pub mod material;
pub mod model;
mod pipeline;
pub mod problem;
pub mod quadrature;
pub mod report;
pub mod scene;
pub mod solver;
pub mod vtk;

pub use error::Error;
/// The memory estimate and the machine's memory (`runtime/src/pipeline/memory.rs`).
pub use pipeline::memory;
pub use pipeline::{
    DisplacementField, KernelNeed, SolvedState, kernels_needed, run, run_scene, run_scene_with_progress,
    run_with_progress, run_with_state,
};
