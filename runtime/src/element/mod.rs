//! Element formulations: shape functions, reference configurations, parameter layouts and the constant
//! element matrices (mass, gravity, point loads). Elastic forces live in the kernels (`crate::kernel`).

pub mod beam2d12;
pub mod beam3d24;
pub mod plate48;
