//! Solvers in reduced coordinates: static Newton–Raphson with load stepping and step cutting, and the lowest
//! eigenpairs of K φ = ω² M φ for modal analysis.

mod linear;
mod modal;
mod static_newton;

pub use modal::{EigenMethod, ModalOptions, Modes, lowest_modes};
pub use static_newton::{SolveTiming, StaticOptions, StaticSolution, StaticStep, solve_static};
