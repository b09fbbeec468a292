//! Connection type 1 with C0 continuity, generically: a column of L Beam2D12 layer elements tied at their
//! interfaces, evaluated as L single-layer kernels plus the map to the column's independent coordinates,
//! Q_col = Σ_k T_kᵀ Q_k(T_k q), K_col = Σ_k T_kᵀ K_k T_k.
//!
//! Column inputs, node-major (A then B), per node: the reference surface's r, r_x, r_y (the field of layer R at
//! y = 0), then r_y of every other layer in ascending order — 6 + 2(L − 1) per node. Layer k is written in the
//! laminate's y: ê_k = [â^A, â_x^A, r_y,k^A, â^B, â_x^B, r_y,k^B] with r_k(x, y) = â_k(x) + y b_k(ξ). Equal
//! position and r_x at each interface y_i (both ends) give, with Δr_y = r_y^B − r_y^A,
//! â_{k±1} = â_k + y_i (r_y,k − r_y,k±1),   â_{k±1,x} = â_{k,x} + y_i (Δr_y,k − Δr_y,k±1)/l.
//! The generated column kernels (codegen/src/column.rs) expand the same map symbolically.
//!
//! The map acts on whole vectors (both components alike): T_k = T̃_k ⊗ I₂, with T̃_k a 6 × (n/2) matrix whose
//! rows hold 1 + 2|k − R| (positions) or 1 + 4|k − R| (slopes) non-zeros. [`layer_maps`] keeps exactly those
//! ([`LayerMap`]), so the transform costs O(nnz) per layer instead of the dense 12 × n products.
//!
//! On a general (curved) reference (key geometry `general`) the parameters are followed by the column's reference
//! coordinates q0, and layer k's general kernel gets its own reference T_k q0 after its layer block. Both
//! parameter vectors follow [`ParamLayout`]: the column's is the column key's, each layer's is written by
//! [`ParamLayout::write`] from the column's head, the layer's block and T_k q0.

use std::sync::Arc;

use crate::constraints::canonical_terms;
use crate::kernel::{ElementKernel, Geometry, KernelKey, KernelOrigin, ParamLayout};

/// Independent coordinates of a Beam2D12 C0 column with `layers` layers.
pub fn column_coords(layers: usize) -> usize {
    2 * (6 + 2 * (layers - 1))
}

/// T̃_k of one layer: element vector block a (r^A, r_x^A, r_y^A, r^B, r_x^B, r_y^B) = Σ w · column vector v over
/// `blocks[a]` = [(v, w)]; column vector v holds inputs 2v, 2v + 1.
#[derive(Clone, Debug, PartialEq)]
pub struct LayerMap {
    /// Sparse rows of T̃_k, one per element vector block.
    pub blocks: [Vec<(usize, f64)>; 6],
}

impl LayerMap {
    /// Element coordinates ê_k = T_k q of the layer for column coordinates `q`.
    pub fn element_coordinates(&self, q: &[f64], e: &mut [f64; 12]) {
        for (a, row) in self.blocks.iter().enumerate() {
            for c in 0..2 {
                e[2 * a + c] = row.iter().map(|&(v, w)| w * q[2 * v + c]).sum();
            }
        }
    }

    /// Adds T_kᵀ f for an element-space vector `f` (a force) to the column vector `out`.
    pub fn add_transposed(&self, f: &[f64], out: &mut [f64]) {
        for (a, row) in self.blocks.iter().enumerate() {
            for &(v, w) in row {
                out[2 * v] += w * f[2 * a];
                out[2 * v + 1] += w * f[2 * a + 1];
            }
        }
    }

    /// Adds T_kᵀ K T_k for a 12 × 12 row-major element matrix to the n × n row-major `out`.
    pub fn add_congruent(&self, k: &[f64], n: usize, out: &mut [f64]) {
        for (a, row_a) in self.blocks.iter().enumerate() {
            for (b, row_b) in self.blocks.iter().enumerate() {
                for c in 0..2 {
                    for d in 0..2 {
                        let kab = k[(2 * a + c) * 12 + 2 * b + d];
                        if kab == 0.0 {
                            continue;
                        }
                        for &(v, w) in row_a {
                            let base = (2 * v + c) * n + d;
                            for &(u, x) in row_b {
                                out[base + 2 * u] += w * x * kab;
                            }
                        }
                    }
                }
            }
        }
    }
}

/// T̃_k of every layer for element length `l`, layer bounds (y_bot, y_top) in the laminate's y, and reference
/// layer `reference`.
pub fn layer_maps(l: f64, bounds: &[(f64, f64)], reference: usize) -> Vec<LayerMap> {
    let layers = bounds.len();
    let per_node = 3 + layers.saturating_sub(1); // vectors per node: r, r_x, r_y of R, r_y of the others
    let ry_slot = |k: usize| match k.cmp(&reference) {
        std::cmp::Ordering::Equal => 2,
        std::cmp::Ordering::Less => 3 + k,
        std::cmp::Ordering::Greater => 2 + k,
    };
    let ry = |k: usize, node: usize| node * per_node + ry_slot(k);
    // a[k][node], ax[k][node]: dense-by-list combinations (merged at the end).
    let mut a: Vec<[Vec<(usize, f64)>; 2]> = vec![[Vec::new(), Vec::new()]; layers];
    let mut ax = a.clone();
    for node in 0..2 {
        a[reference][node] = vec![(node * per_node, 1.0)];
        ax[reference][node] = vec![(node * per_node + 1, 1.0)];
    }
    let step =
        |a: &mut Vec<[Vec<(usize, f64)>; 2]>, ax: &mut Vec<[Vec<(usize, f64)>; 2]>, from: usize, to: usize, yi: f64| {
            for node in 0..2 {
                let mut na = a[from][node].clone();
                na.extend([(ry(from, node), yi), (ry(to, node), -yi)]);
                let mut nax = ax[from][node].clone();
                let s = yi / l;
                nax.extend([(ry(from, 1), s), (ry(from, 0), -s), (ry(to, 1), -s), (ry(to, 0), s)]);
                a[to][node] = na;
                ax[to][node] = nax;
            }
        };
    for k in reference..layers.saturating_sub(1) {
        step(&mut a, &mut ax, k, k + 1, bounds[k].1);
    }
    for k in (1..=reference).rev() {
        step(&mut a, &mut ax, k, k - 1, bounds[k].0);
    }
    (0..layers)
        .map(|k| LayerMap {
            blocks: [
                canonical_terms(a[k][0].clone()),
                canonical_terms(ax[k][0].clone()),
                vec![(ry(k, 0), 1.0)],
                canonical_terms(a[k][1].clone()),
                canonical_terms(ax[k][1].clone()),
                vec![(ry(k, 1), 1.0)],
            ],
        })
        .collect()
}

/// Generic C0 column kernel over a single-layer Beam2D12 kernel (isotropic or anisotropic).
pub struct GenericColumn {
    key: KernelKey,
    layer_kernel: Arc<dyn ElementKernel>,
    reference: usize,
}

impl GenericColumn {
    /// A column of `key.layers` layers with reference layer `reference`, each layer evaluated by `layer_kernel`
    /// (a one-layer kernel of `key`'s material and geometry: its parameters are the column's head, one layer
    /// block and, for a general `key`, the layer's 12 reference coordinates).
    pub fn new(key: KernelKey, layer_kernel: Arc<dyn ElementKernel>, reference: usize) -> Self {
        GenericColumn { key: KernelKey { column: Some(reference), ..key }, layer_kernel, reference }
    }

    /// The reference layer R.
    pub fn reference(&self) -> usize {
        self.reference
    }

    fn evaluate(&self, e: &[f64], p: &[f64], q: &mut [f64], mut k: Option<&mut [f64]>) {
        let n = self.n_coords();
        q.iter_mut().for_each(|v| *v = 0.0);
        if let Some(k) = k.as_deref_mut() {
            k.iter_mut().for_each(|v| *v = 0.0);
        }
        let layout = ParamLayout::of(&self.key);
        let layer_layout = self.layer_kernel.key().params();
        let block = |k: usize| &p[layout.layer_start(k)..layout.layer_start(k + 1)];
        let bounds: Vec<(f64, f64)> = (0..self.key.layers).map(|k| (block(k)[0], block(k)[1])).collect();
        let general = self.key.geometry == Geometry::General;
        let column_reference = &p[layout.reference_start()..];
        let head = [p[0], p[1]];
        let (mut ek, mut qk, mut kk, mut ek0) = ([0.0; 12], [0.0; 12], [0.0; 144], [0.0; 12]);
        for (layer, map) in layer_maps(p[0], &bounds, self.reference).iter().enumerate() {
            let b = block(layer);
            if general {
                map.element_coordinates(column_reference, &mut ek0);
            }
            let e0: &[f64] = if general { &ek0 } else { &[] };
            let pk = layer_layout.write(head, &[(b[0], b[1], &b[2..])], e0);
            map.element_coordinates(e, &mut ek);
            match k.as_deref_mut() {
                None => self.layer_kernel.force(&ek, &pk, &mut qk),
                Some(k) => {
                    self.layer_kernel.force_jacobian(&ek, &pk, &mut qk, &mut kk);
                    map.add_congruent(&kk, n, k);
                }
            }
            map.add_transposed(&qk, q);
        }
    }
}

impl ElementKernel for GenericColumn {
    fn key(&self) -> KernelKey {
        self.key
    }
    fn origin(&self) -> KernelOrigin {
        KernelOrigin::Generic
    }
    fn n_coords(&self) -> usize {
        column_coords(self.key.layers)
    }
    fn n_params(&self) -> usize {
        self.key.n_params()
    }
    fn force(&self, e: &[f64], p: &[f64], q: &mut [f64]) {
        self.evaluate(e, p, q, None);
    }
    fn force_jacobian(&self, e: &[f64], p: &[f64], q: &mut [f64], k: &mut [f64]) {
        self.evaluate(e, p, q, Some(k));
    }
    fn column_reference(&self) -> Option<usize> {
        Some(self.reference)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::beam2d12;

    /// The map satisfies the ties it encodes: equal r and r_x of neighbouring layers at each interface and both
    /// ends, for random column coordinates (ARCHITECTURE.md §7.4, C0).
    #[test]
    fn layer_fields_agree_at_every_interface() {
        let bounds = [(-0.03, -0.01), (-0.01, 0.004), (0.004, 0.02), (0.02, 0.025)];
        let l = 0.3;
        for reference in 0..bounds.len() {
            let maps = layer_maps(l, &bounds, reference);
            let q: Vec<f64> = (0..column_coords(4)).map(|i| (0.7 * i as f64 + 0.3).sin()).collect();
            let fields: Vec<[f64; 12]> = maps
                .iter()
                .map(|m| {
                    let mut e = [0.0; 12];
                    m.element_coordinates(&q, &mut e);
                    e
                })
                .collect();
            for k in 0..bounds.len() - 1 {
                let y = bounds[k].1;
                for xi in [0.0, 0.37, 1.0] {
                    let (lo, hi) =
                        (beam2d12::position(&fields[k], xi, y, l), beam2d12::position(&fields[k + 1], xi, y, l));
                    let (lo_x, _) = beam2d12::gradients(&fields[k], xi, y, l);
                    let (hi_x, _) = beam2d12::gradients(&fields[k + 1], xi, y, l);
                    for c in 0..2 {
                        assert!((lo[c] - hi[c]).abs() < 1e-14, "R = {reference}, interface {k}, ξ = {xi}: r");
                        assert!((lo_x[c] - hi_x[c]).abs() < 1e-13, "R = {reference}, interface {k}, ξ = {xi}: r_x");
                    }
                }
            }
            // The reference layer's field at y = 0 is the first three input vectors of node A.
            let r = beam2d12::position(&fields[reference], 0.0, 0.0, l);
            assert!((r[0] - q[0]).abs() < 1e-15 && (r[1] - q[1]).abs() < 1e-15);
        }
    }

    /// The sparse transforms equal the dense T_kᵀ K T_k they replace.
    #[test]
    fn sparse_congruence_equals_dense() {
        let bounds = [(-0.02, 0.0), (0.0, 0.01), (0.01, 0.03)];
        let maps = layer_maps(0.5, &bounds, 1);
        let n = column_coords(3);
        let kk: Vec<f64> = (0..144).map(|i| ((i * 7 % 13) as f64 - 6.0) * 0.1).collect();
        for map in &maps {
            let mut t = vec![0.0; 12 * n];
            for (a, row) in map.blocks.iter().enumerate() {
                for &(v, w) in row {
                    t[(2 * a) * n + 2 * v] = w;
                    t[(2 * a + 1) * n + 2 * v + 1] = w;
                }
            }
            let mut sparse = vec![0.0; n * n];
            map.add_congruent(&kk, n, &mut sparse);
            for a in 0..n {
                for b in 0..n {
                    let dense: f64 = (0..12)
                        .map(|i| (0..12).map(|j| t[i * n + a] * kk[i * 12 + j] * t[j * n + b]).sum::<f64>())
                        .sum();
                    assert!((dense - sparse[a * n + b]).abs() < 1e-13, "({a}, {b})");
                }
            }
        }
    }
}
