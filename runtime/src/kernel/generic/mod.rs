//! Generic reference kernels: plain loops over layers and Gauss points, any layer count, analytic Jacobian.
//! They define the numbers the generated kernels must reproduce (to 1e-12) and the baseline they are timed against.

mod beam2d12_svk;
mod beam3d24_svk;
#[cfg(test)]
mod checks;
pub mod column;
pub mod continuum;
pub mod general;
mod plate48_svk;

pub use beam2d12_svk::GenericBeam2D12Svk;
pub use beam3d24_svk::{Beam3dLayout, GenericBeam3D24Svk};
pub use column::GenericColumn;
pub use continuum::GenericContinuum;
pub use plate48_svk::GenericPlate48Svk;

/// Strain energy of the generic kernel for `key` (tests: force = energy gradient on any geometry).
#[cfg(test)]
pub(crate) fn energy(key: &crate::kernel::KernelKey, e: &[f64], p: &[f64]) -> Option<f64> {
    use crate::kernel::{ElementKind, Integration, MaterialKind};
    if let Some(k) = GenericContinuum::for_key(key) {
        return Some(k.energy(e, p));
    }
    match (key.element, key.material, key.integration) {
        (ElementKind::Beam2D12, material, Integration::Full) => {
            Some(GenericBeam2D12Svk::full(key.layers).with_material(material).with_geometry(key.geometry).energy(e, p))
        }
        (ElementKind::Beam2D12, MaterialKind::SvkAnisotropic, Integration::PoissonSplit) => {
            Some(GenericBeam2D12Svk::poisson_split(key.layers).with_geometry(key.geometry).energy(e, p))
        }
        (ElementKind::Beam3D24, _, _) => GenericBeam3D24Svk::for_key(key).map(|k| k.energy(e, p)),
        (ElementKind::Plate48, material, integration) => GenericPlate48Svk::new(key.layers, material, integration)
            .map(|k| k.with_geometry(key.geometry).energy(e, p)),
        _ => None,
    }
}
