//! The element kernels build.rs generated from the kernel catalogue (`runtime/kernels.toml`, or the file named
//! by the `ANCF_KERNELS` environment variable): one module per kernel and the registry table [`CATALOGUE`].
//!
//! A crate of its own so that the generated code (≈ 157 k `let`s for the default catalogue) compiles once and
//! is not recompiled when the runtime changes. It knows nothing of the runtime: entries are plain function
//! pointers named by the shared vocabulary ([`ancf_spec::KernelKey`]); the runtime wraps them in its kernel
//! trait. Set `ANCF_DUMP_KERNELS=<dir>` at build time to also write each module there for review.
#![warn(missing_docs)]

pub use ancf_spec::KernelKey;

pub mod lanes;

/// A batched entry point: force and packed upper Jacobian of [`lanes::LANES`] elements in structure-of-arrays
/// form (`e[i][lane]`, `p[i][lane]` → `q[i][lane]`, `upper[packed(i, j)][lane]` for j ≥ i, row-major). Unsafe:
/// call it only when [`lanes::available`] holds (it runs AVX2 + FMA code).
pub type BatchedFn =
    unsafe fn(&[[f64; lanes::LANES]], &[[f64; lanes::LANES]], &mut [[f64; lanes::LANES]], &mut [[f64; lanes::LANES]]);

/// A batched force-only entry point: the elastic force of [`lanes::LANES`] elements in structure-of-arrays form
/// (`e[i][lane]`, `p[i][lane]` → `q[i][lane]`). Unsafe: call it only when [`lanes::available`] holds (it runs
/// AVX2 + FMA code).
pub type BatchedForceFn = unsafe fn(&[[f64; lanes::LANES]], &[[f64; lanes::LANES]], &mut [[f64; lanes::LANES]]);

/// One generated kernel: its key, cost and entry points. Entry points take slices and convert them to the
/// fixed-size arrays the generated code takes; the lengths are [`n_coords`](Self::n_coords),
/// [`n_params`](Self::n_params) and n² (a mismatch is a bug of the caller, not user input).
pub struct GeneratedEntry {
    /// The combination (with the reference layer of a C0 column).
    pub key: KernelKey,
    /// Generated module name.
    pub name: &'static str,
    /// Kernel inputs (element or column coordinates).
    pub n_coords: usize,
    /// Runtime parameters.
    pub n_params: usize,
    /// Flops of one force evaluation.
    pub flops_force: u64,
    /// Flops of one force + Jacobian evaluation.
    pub flops_jacobian: u64,
    /// Elastic force `q = Q(e)`.
    pub force: fn(&[f64], &[f64], &mut [f64]),
    /// Elastic force and Jacobian `k = ∂Q/∂e` (row-major, symmetric).
    pub force_jacobian: fn(&[f64], &[f64], &mut [f64], &mut [f64]),
    /// Force and Jacobian of four elements at once, for entries generated with `batched = true` (x86-64 only);
    /// equal per lane to [`force_jacobian`](Self::force_jacobian) to rounding (fused multiply–adds).
    pub force_jacobian_x4: Option<BatchedFn>,
    /// Force of four elements at once, for the same entries (x86-64 only); equal per lane to
    /// [`force`](Self::force) to rounding (fused multiply–adds).
    pub force_x4: Option<BatchedForceFn>,
}

/// A slice as a fixed-size array; the length is a caller invariant.
#[allow(dead_code)] // the catalogue may be trimmed to nothing
fn fixed<T, const N: usize>(s: &[T]) -> &[T; N] {
    s.try_into().expect("generated kernel called with a slice of the wrong length")
}

/// Mutable variant of [`fixed`].
#[allow(dead_code)]
fn fixed_mut<T, const N: usize>(s: &mut [T]) -> &mut [T; N] {
    s.try_into().expect("generated kernel called with a slice of the wrong length")
}

include!(concat!(env!("OUT_DIR"), "/generated_kernels.rs"));

/// The generated kernel for `key` (a column key names its reference layer), if the catalogue has it.
pub fn find(key: &KernelKey) -> Option<&'static GeneratedEntry> {
    CATALOGUE.iter().find(|entry| entry.key == *key)
}
