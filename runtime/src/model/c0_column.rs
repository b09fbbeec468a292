//! Shape functions of one layer of a Beam2D12 connection-type-1 C0 column in the column's own independent
//! coordinates (the inputs of the C0 column kernels, see [`crate::kernel::generic::column`]).
//!
//! Layer k's field in the laminate's y is r_k(ξ, y) = Σ_a S_a(ξ, y) ê_{k,a} with ê_k = T̃_k q (vector blocks), so
//! in the column's vectors q_v it is r_k = Σ_v S̃_v q_v with S̃_v = Σ_a S_a T̃_{k,a v}: an ordinary
//! [`ShapeEvaluator`] with n/2 shape functions. Ties, supports, loads and probes then reuse the element-agnostic
//! machinery of [`super::laminate`] unchanged.

use crate::kernel::generic::column::LayerMap;

use super::laminate::{Beam2d12Shape, Derivative, ShapeEvaluator};

/// Layer field of a C0 column: Beam2D12 shape functions composed with the layer's map T̃_k. The local point is
/// (ξ, y) with y the laminate's y.
#[derive(Clone, Debug, PartialEq)]
pub struct ColumnLayerShape {
    /// The Beam2D12 element (its length).
    pub element: Beam2d12Shape,
    /// T̃_k of the layer.
    pub map: LayerMap,
    /// Column vectors (half the column's coordinates).
    pub vectors: usize,
}

impl ShapeEvaluator for ColumnLayerShape {
    fn n_shape(&self) -> usize {
        self.vectors
    }

    fn dim(&self) -> usize {
        2
    }

    fn shape(&self, point: &[f64], derivative: Derivative) -> Vec<f64> {
        let s = self.element.shape(point, derivative);
        let mut out = vec![0.0; self.vectors];
        for (a, row) in self.map.blocks.iter().enumerate() {
            for &(v, w) in row {
                if let Some(o) = out.get_mut(v) {
                    *o += w * s[a];
                }
            }
        }
        out
    }

    fn normal(&self) -> Derivative {
        self.element.normal()
    }

    fn tangents(&self) -> &'static [Derivative] {
        self.element.tangents()
    }
}
