//! Names of kernel combinations: element × material × integration × layer count × reference geometry (and the
//! reference layer of a C0 column) — the shared vocabulary of the `ancf-spec` crate, which the generator uses
//! too. The material law of a [`Geometry::General`] kernel acts in the local orthonormal frame of the reference
//! gradients (see [`generic::general`](crate::kernel::generic::general)); generated kernels form the same frame
//! at every quadrature point.

pub use ancf_spec::{ElementKind, Geometry, HEAD_PARAMS, Integration, KernelKey, MaterialKind, ParamLayout};
