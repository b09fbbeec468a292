//! The kernels build.rs generated from the catalogue (`runtime/kernels.toml`), behind [`ElementKernel`].

#[allow(unused_imports)] // the catalogue may be trimmed to nothing
use super::{ElementKernel, ElementKind, Geometry, Integration, KernelKey, KernelOrigin, MaterialKind};

/// One generated kernel: its key, cost and entry points (slices are converted to the fixed-size arrays the
/// generated code takes; the runtime guarantees the lengths).
pub struct GeneratedEntry {
    /// The combination.
    pub key: KernelKey,
    /// `Some(R)`: a type-1, C0 column kernel with reference layer R (inputs: the column's coordinates).
    pub column: Option<usize>,
    /// Generated module name.
    pub name: &'static str,
    /// Element coordinates.
    pub n_coords: usize,
    /// Runtime parameters.
    pub n_params: usize,
    /// Flops of one force evaluation.
    pub flops_force: u64,
    /// Flops of one force + Jacobian evaluation.
    pub flops_jacobian: u64,
    /// Force entry point.
    pub force: fn(&[f64], &[f64], &mut [f64]),
    /// Force + Jacobian entry point.
    pub force_jacobian: fn(&[f64], &[f64], &mut [f64], &mut [f64]),
}

/// A slice as a fixed-size array; the length is a runtime invariant (a mismatch is a bug, not user input).
fn fixed<const N: usize>(s: &[f64]) -> &[f64; N] {
    s.try_into().expect("generated kernel called with a slice of the wrong length")
}

/// Mutable variant of [`fixed`].
fn fixed_mut<const N: usize>(s: &mut [f64]) -> &mut [f64; N] {
    s.try_into().expect("generated kernel called with a slice of the wrong length")
}

include!(concat!(env!("OUT_DIR"), "/generated_kernels.rs"));

/// The generated (single-element) kernel for `key`, if the catalogue has it.
pub fn find(key: &KernelKey) -> Option<&'static GeneratedEntry> {
    CATALOGUE.iter().find(|entry| entry.key == *key && entry.column.is_none())
}

/// The generated C0 column kernel for `key` with reference layer `reference`, if the catalogue has it.
pub fn find_column(key: &KernelKey, reference: usize) -> Option<&'static GeneratedEntry> {
    CATALOGUE.iter().find(|entry| entry.key == *key && entry.column == Some(reference))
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
    fn column_reference(&self) -> Option<usize> {
        self.column
    }
}
