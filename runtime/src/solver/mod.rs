//! Solvers in reduced coordinates: static Newton–Raphson with load stepping and step cutting, the lowest
//! eigenpairs of K φ = ω² M φ for modal analysis, and the constraint forces (multipliers, support reactions) at
//! a converged state.

mod linear;
mod modal;
mod reactions;
mod static_newton;

pub use modal::{EigenMethod, ModalOptions, Modes, lowest_modes};
pub use reactions::{constraint_multipliers, resultant};
pub use static_newton::{SolveTiming, StaticOptions, StaticSolution, StaticStep, solve_static, solve_static_checked};
