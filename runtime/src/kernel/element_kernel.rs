//! The trait through which the runtime evaluates any element kernel, generated or generic.

use super::KernelKey;

/// Where a kernel comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KernelOrigin {
    /// Unrolled code written by build.rs from the catalogue.
    Generated,
    /// Plain loops over nodes, quadrature points and layers: the reference implementation.
    Generic,
}

impl KernelOrigin {
    /// Name used in reports and JSON (`"generated"` / `"generic"`).
    pub fn as_str(self) -> &'static str {
        match self {
            KernelOrigin::Generated => "generated",
            KernelOrigin::Generic => "generic",
        }
    }
}

/// Elastic force `Q(e) = ∂U/∂e` and its Jacobian `K = ∂Q/∂e` of one element.
///
/// `e` holds the element's nodal coordinates in its local order, `p` its runtime parameters (geometry, layer
/// bounds, material constants; the layout is documented by each element). `k` is the full n×n Jacobian in
/// row-major order. Slices must have exactly [`n_coords`](Self::n_coords), [`n_params`](Self::n_params) and
/// n² entries; the runtime guarantees it.
pub trait ElementKernel: Send + Sync {
    /// The combination this kernel evaluates.
    fn key(&self) -> KernelKey;
    /// Generated or generic.
    fn origin(&self) -> KernelOrigin;
    /// Number of element coordinates.
    fn n_coords(&self) -> usize;
    /// Number of runtime parameters.
    fn n_params(&self) -> usize;
    /// Elastic force only.
    fn force(&self, e: &[f64], p: &[f64], q: &mut [f64]);
    /// Elastic force and its Jacobian (row-major n×n, symmetric).
    fn force_jacobian(&self, e: &[f64], p: &[f64], q: &mut [f64], k: &mut [f64]);
    /// Floating-point operations of (force, force + Jacobian), where known (generated kernels count them).
    fn flops(&self) -> Option<(u64, u64)> {
        None
    }
    /// `Some(R)` for a connection-type-1, C0 column kernel (inputs: the column's independent coordinates with
    /// reference layer R); `None` for an ordinary (possibly multi-layer) element.
    fn column_reference(&self) -> Option<usize> {
        self.key().column
    }
    /// The generated catalogue entry behind this kernel, if it is one (batched evaluation looks for its
    /// `force_jacobian_x4`, [`super::batched`]).
    fn generated_entry(&self) -> Option<&'static ancf_kernels::GeneratedEntry> {
        None
    }
}
