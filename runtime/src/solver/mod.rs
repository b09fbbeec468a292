//! Solvers in reduced coordinates: static Newton–Raphson with load stepping and step cutting, the lowest
//! eigenpairs of K φ = ω² M φ for modal analysis, and the constraint forces (multipliers, support reactions) at
//! a converged state, and the stability diagnostics (zero-energy modes, a condition estimate of the tangent). The
//! tangent solves (banded or sparse Cholesky, sparse LU fallback) live in `linear.rs` and `banded.rs`.

mod banded;
mod diagnostics;
pub mod dynamic;
mod linear;
mod modal;
mod reactions;
mod sparse_cholesky;
mod static_newton;

pub use diagnostics::{
    DIAGNOSTIC_DENSE_LIMIT, ZeroEnergyMethod, ZeroEnergyModes, condition_estimate, zero_energy_modes,
};
pub(crate) use diagnostics::{condition_estimate_cached, zero_energy_modes_cached};
pub use linear::{BANDED_MAX_BANDWIDTH, LinearSolver};
#[cfg(test)]
pub(crate) use modal::diagonal;
pub use modal::{EigenMethod, ModalOptions, Modes, lowest_modes, lowest_modes_with_null};
pub use reactions::{constraint_multipliers, resultant};
pub(crate) use sparse_cholesky::SymbolicCache;
pub use static_newton::{
    NewtonAttempt, SolveTiming, StaticOptions, StaticSolution, StaticStep, solve_static, solve_static_checked,
};
