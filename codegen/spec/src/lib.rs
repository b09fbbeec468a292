//! The one vocabulary of laminate-ancf's kernel generator and runtime: which element, material law,
//! integration scheme, reference geometry and layer count a kernel serves ([`KernelKey`]), and the layout of
//! its runtime parameter vector ([`ParamLayout`]). No dependencies: the generator (a build dependency) and the
//! runtime both use these types, so neither re-declares them and nothing is bridged through source strings.
//!
//! Everything here is known at build time. Geometry values, material constants and layer thicknesses are not:
//! they are runtime parameters, so one kernel serves every model of its shape.
#![warn(missing_docs)]

mod key;
mod kinds;
mod params;

pub use key::KernelKey;
pub use kinds::{ElementKind, Geometry, Integration, MaterialKind, ParseError};
pub use params::{HEAD_PARAMS, ParamLayout, SplitLayout, column_coords, voigt_size};
