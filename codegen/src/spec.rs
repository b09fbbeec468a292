//! `KernelSpec`: everything about a kernel that is known at build time — the shared vocabulary of the
//! `ancf-spec` crate, under the generator's names. Geometry values, material constants and layer bounds are
//! not part of it: they stay runtime parameters, so one kernel serves every model of that shape.

pub use ancf_spec::{Geometry, HEAD_PARAMS, Integration, ParamLayout};

/// Element formulation ([`ancf_spec::ElementKind`]).
pub type Element = ancf_spec::ElementKind;

/// Constitutive model ([`ancf_spec::MaterialKind`]).
pub type Material = ancf_spec::MaterialKind;

/// One kernel combination ([`ancf_spec::KernelKey`]).
pub type KernelSpec = ancf_spec::KernelKey;
