//! Element kernels: the one trait the runtime knows them by, the keys that name a combination, the generated
//! kernels (from build.rs) and the generic reference kernels, and the choice between them.

pub mod batched;
mod element_kernel;
pub mod generated;
pub mod generic;
mod key;
pub mod samples;
mod select;
#[cfg(test)]
pub(crate) mod test_spring;

pub use element_kernel::{ElementKernel, KernelOrigin};
pub use key::{ElementKind, Geometry, HEAD_PARAMS, Integration, KernelKey, MaterialKind, ParamLayout};
pub use select::{KernelChoice, catalogue_hint, generic, generic_column, select, select_column};
