//! Linear constraints C e = c and their elimination into e = T q + e_p, plus the rigid-body support check.

mod elimination;
mod rigid_body;
mod terms;

pub use elimination::{ConstraintRow, DEFAULT_TOLERANCE, LinearConstraints, Reduction, eliminate};
pub use rigid_body::{check_supported, free_rigid_modes};
pub use terms::canonical_terms;
