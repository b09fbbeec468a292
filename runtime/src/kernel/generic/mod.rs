//! Generic reference kernels: plain loops over layers and Gauss points, any layer count, analytic Jacobian.
//! They define the numbers the generated kernels must reproduce (to 1e-12) and the baseline they are timed against.

mod beam2d12_svk;
mod beam3d24_svk;
#[cfg(test)]
mod checks;
pub mod column;
mod plate48_svk;

pub use beam2d12_svk::GenericBeam2D12Svk;
pub use beam3d24_svk::{Beam3dLayout, GenericBeam3D24Svk};
pub use column::GenericColumn;
pub use plate48_svk::GenericPlate48Svk;
