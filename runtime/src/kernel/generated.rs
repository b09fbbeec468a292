//! The kernels generated from the catalogue (`runtime/kernels.toml`, crate `ancf-kernels`), behind
//! [`ElementKernel`].

pub use ancf_kernels::{CATALOGUE, GeneratedEntry};

use super::{ElementKernel, KernelKey, KernelOrigin};

/// The generated kernel for `key` (a C0 column key names its reference layer), if the catalogue has it.
pub fn find(key: &KernelKey) -> Option<&'static GeneratedEntry> {
    ancf_kernels::find(key)
}

impl ElementKernel for &'static GeneratedEntry {
    fn key(&self) -> KernelKey {
        self.key
    }
    fn origin(&self) -> KernelOrigin {
        KernelOrigin::Generated
    }
    fn n_coords(&self) -> usize {
        self.n_coords
    }
    fn n_params(&self) -> usize {
        self.n_params
    }
    fn force(&self, e: &[f64], p: &[f64], q: &mut [f64]) {
        (self.force)(e, p, q)
    }
    fn force_jacobian(&self, e: &[f64], p: &[f64], q: &mut [f64], k: &mut [f64]) {
        (self.force_jacobian)(e, p, q, k)
    }
    fn flops(&self) -> Option<(u64, u64)> {
        Some((self.flops_force, self.flops_jacobian))
    }
    fn generated_entry(&self) -> Option<&'static GeneratedEntry> {
        Some(*self)
    }
}

/// The catalogue entry (`[[kernel]]` TOML lines, to paste into a catalogue file) that generates `key`; for a C0
/// column whose reference layer is not the one the generator uses (⌊L/2⌋), the entry of the closest it can
/// make, followed by a `#` comment saying why `key` itself stays generic.
pub fn catalogue_entry(key: &KernelKey) -> String {
    let mut entry = format!(
        "[[kernel]]\nelement = \"{}\"\nmaterial = \"{}\"\nintegration = \"{}\"\ngeometry = \"{}\"\nlayers = [{}]\n",
        key.element, key.material, key.integration, key.geometry, key.layers
    );
    if let Some(reference) = key.column {
        entry.push_str("c0_columns = true\n");
        if reference != key.layers / 2 {
            entry.push_str(&format!(
                "# generates the column with reference layer {}, not {reference}: this layup's column stays generic\n",
                key.layers / 2
            ));
        }
    }
    entry
}
