//! Solvers in reduced coordinates: static Newton–Raphson with load stepping and step cutting.

mod linear;
mod static_newton;

pub use static_newton::{SolveTiming, StaticOptions, StaticSolution, StaticStep, solve_static};
