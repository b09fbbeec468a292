//! laminate-ancf: composite laminated ANCF beams and plates with build-time generated element kernels.
//!
//! This facade re-exports the runtime ([`ancf_runtime`]): read a scene with [`scene::load_file`] /
//! [`scene::load_str`], solve it with `run_scene`, and render the [`report::Report`] as JSON or a summary.
#![warn(missing_docs)]

pub use ancf_runtime::*;
