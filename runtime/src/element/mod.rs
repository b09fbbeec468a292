//! Element formulations: shape functions, reference configurations, parameter layouts and the constant
//! element matrices (mass, gravity, point loads). Elastic forces live in the kernels (`crate::kernel`).

pub mod beam2d12;
