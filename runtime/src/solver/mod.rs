//! Solvers in reduced coordinates: static Newton–Raphson with load stepping and step cutting; the constraint
//! forces (multipliers, support reactions) at a converged state.

mod linear;
mod reactions;
mod static_newton;

pub use reactions::{constraint_multipliers, resultant};
pub use static_newton::{SolveTiming, StaticOptions, StaticSolution, StaticStep, solve_static};
