//! laminate-ancf: composite laminated ANCF beams and plates with build-time generated element kernels.
//!
//! Describe a [`Problem`] in code — a body ([`BodyKind`]: beam2d, beam3d or plate) with its size, mesh and
//! [`Layup`] of layers ([`Material`], thickness, fibre angle), connection and continuity, [`Support`]s,
//! [`Load`]s, [`Probe`]s and [`Analysis`] options — or read the same [`Problem`] from a scene file with
//! [`scene::load_file`] / [`scene::load_str`]. [`solve`] validates it and returns a [`Solution`]: the
//! [`Report`] (probe results, counts, timing, notices) and the nodal state, with the position, gradients and
//! strain of any material point. Every failure is one [`Error`], naming the key, file, element or load step.
//!
//! ```
//! use laminate_ancf::{Boundary, Material, Problem, solve};
//!
//! // A two-layer cantilever: aluminium under steel, clamped at x = 0, a tip load.
//! let steel = Material::svk("steel", 2.1e11, 0.0, 7800.0);
//! let aluminium = Material::svk("aluminium", 7.0e10, 0.0, 2700.0);
//! let problem = Problem::beam2d(1.0, 0.05, 16)
//!     .layer(0.01, aluminium)
//!     .layer(0.01, steel)
//!     .clamp(Boundary::XStart)
//!     .point_load([1.0, 0.0], [0.0, -10.0])
//!     .probe("tip", [1.0, 0.0]);
//! let solution = solve(&problem)?;
//! let tip = solution.probe("tip").expect("the problem has a probe \"tip\"");
//! assert!(tip.displacement[1] < 0.0);
//! // at the clamp a downward tip load stretches the top face and shortens the bottom one
//! let strain = solution.green_lagrange_strain_at(&[0.0, -0.01])?;
//! assert!(strain[0][0] < 0.0 && solution.green_lagrange_strain_at(&[0.0, 0.01])?[0][0] > 0.0);
//! # Ok::<(), laminate_ancf::Error>(())
//! ```
//!
//! The models, kernels, elimination and solvers underneath stay reachable as [`runtime`] for programs that
//! assemble models by hand; they are not part of this curated API.
#![deny(missing_docs)]

mod solution;
/// `ancf sweep`: a scene over a grid of model choices, its table and charts (feature `sweep`).
#[cfg(feature = "sweep")]
pub mod sweep;

pub use solution::{Solution, solve, solve_named, solve_with_progress};

pub use ancf_runtime::problem::{
    Analysis, AnalysisKind, Axis, Body, BodyKind, Boundary, Connection, Continuity, Dynamic, Elements, Initial,
    Integration, Integrator, KernelChoice, Layer, LayerElements, Layup, Load, Material, MaterialLaw, Output, Plane,
    Probe, Problem, Support, SupportAt, SupportKind, SupportLayers, TimeFunction,
};
pub use ancf_runtime::report::{
    ConstraintCounts, Diagnostics, DynamicResult, KernelUsed, ModalResult, ModeResult, ProbeHistory, ProbeResult,
    Report,
};
pub use ancf_runtime::solver::SolveTiming;
pub use ancf_runtime::{Error, KernelNeed, kernels_needed, run_scene};

/// The typed problem description ([`Problem`] and its parts, its validation and builder).
pub use ancf_runtime::problem;
/// Reports: [`Report`], its JSON and summary renderings, and the failure JSON of the command line.
pub use ancf_runtime::report;
/// Scene files: the TOML schema, [`scene::load_file`] / [`scene::load_str`] into a [`Problem`], and the one
/// lowering step [`scene::lower`].
pub use ancf_runtime::scene;
/// VTK output ([`Solution::write_vtk`]): the visualisation mesh, the sampled states and the writer.
pub use ancf_runtime::vtk;

/// The whole runtime crate (models, kernels, constraint elimination, solvers) for programs that build models
/// by hand; not part of the curated API.
pub use ancf_runtime as runtime;
