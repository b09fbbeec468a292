//! Connection type 1 with C0 continuity, generically: a column of L Beam2D12 layer elements tied at their
//! interfaces, evaluated as L single-layer kernels plus the transform to the column's independent coordinates,
//! Q_col = Σ_k T_kᵀ Q_k(T_k q), K_col = Σ_k T_kᵀ K_k T_k.
//!
//! Column inputs, node-major (A then B), per node: the reference surface's r, r_x, r_y (the field of layer R at
//! y = 0), then r_y of every other layer in ascending order — 6 + 2(L − 1) per node. Layer k is written in the
//! laminate's y: ê_k = [â^A, â_x^A, r_y,k^A, â^B, â_x^B, r_y,k^B] with r_k(x, y) = â_k(x) + y b_k(ξ). Equal
//! position and r_x at each interface y_i (both ends) give, with Δr_y = r_y^B − r_y^A,
//! â_{k±1} = â_k + y_i (r_y,k − r_y,k±1),   â_{k±1,x} = â_{k,x} + y_i (Δr_y,k − Δr_y,k±1)/l.
//! The generated column kernels (codegen/src/column.rs) expand the same map symbolically.

use std::sync::Arc;

use crate::kernel::{ElementKernel, KernelKey, KernelOrigin};

/// Independent coordinates of a Beam2D12 C0 column with `layers` layers.
pub fn column_coords(layers: usize) -> usize {
    2 * (6 + 2 * (layers - 1))
}

/// T_k (12 × n, row-major) of every layer for element length `l`, layer bounds (y_bot, y_top) in the
/// laminate's y, and reference layer `reference`.
pub fn layer_transforms(l: f64, bounds: &[(f64, f64)], reference: usize) -> Vec<Vec<f64>> {
    let layers = bounds.len();
    let n = column_coords(layers);
    let per_node = 6 + 2 * (layers - 1);
    // Each quantity is a row of coefficients over the inputs.
    let unit = |index: usize| {
        let mut row = vec![0.0; n];
        row[index] = 1.0;
        row
    };
    let ry_slot = |k: usize| {
        if k == reference {
            2
        } else if k < reference {
            3 + k
        } else {
            2 + k
        }
    };
    let ry = |k: usize, node: usize, c: usize| unit(node * per_node + 2 * ry_slot(k) + c);
    let mut a = vec![vec![vec![vec![0.0; n]; 2]; 2]; layers];
    let mut ax = a.clone();
    for node in 0..2 {
        for c in 0..2 {
            a[reference][node][c] = unit(node * per_node + c);
            ax[reference][node][c] = unit(node * per_node + 2 + c);
        }
    }
    let step = |a: &mut Vec<Vec<Vec<Vec<f64>>>>, ax: &mut Vec<Vec<Vec<Vec<f64>>>>, from: usize, to: usize, yi: f64| {
        for c in 0..2 {
            for node in 0..2 {
                let mut na = a[from][node][c].clone();
                let mut nax = ax[from][node][c].clone();
                for m in 0..n {
                    na[m] += yi * (ry(from, node, c)[m] - ry(to, node, c)[m]);
                    let d_from = ry(from, 1, c)[m] - ry(from, 0, c)[m];
                    let d_to = ry(to, 1, c)[m] - ry(to, 0, c)[m];
                    nax[m] += yi / l * (d_from - d_to);
                }
                a[to][node][c] = na;
                ax[to][node][c] = nax;
            }
        }
    };
    for k in reference..layers.saturating_sub(1) {
        step(&mut a, &mut ax, k, k + 1, bounds[k].1);
    }
    for k in (1..=reference).rev() {
        step(&mut a, &mut ax, k, k - 1, bounds[k].0);
    }
    (0..layers)
        .map(|k| {
            let mut t = Vec::with_capacity(12 * n);
            for node in 0..2 {
                for c in 0..2 {
                    t.extend_from_slice(&a[k][node][c]);
                }
                for c in 0..2 {
                    t.extend_from_slice(&ax[k][node][c]);
                }
                for c in 0..2 {
                    t.extend_from_slice(&ry(k, node, c));
                }
            }
            t
        })
        .collect()
}

/// Generic C0 column kernel over a single-layer Beam2D12 kernel (isotropic or anisotropic).
pub struct GenericColumn {
    key: KernelKey,
    layer_kernel: Arc<dyn ElementKernel>,
    layer_params: usize,
    reference: usize,
}

impl GenericColumn {
    /// A column of `key.layers` layers with reference layer `reference`, each layer evaluated by `layer_kernel`
    /// (a one-layer kernel taking `[l, width, y_bot, y_top, material…]`, `layer_params` values per layer).
    pub fn new(key: KernelKey, layer_kernel: Arc<dyn ElementKernel>, layer_params: usize, reference: usize) -> Self {
        GenericColumn { key, layer_kernel, layer_params, reference }
    }

    /// The reference layer R.
    pub fn reference(&self) -> usize {
        self.reference
    }

    fn layer_param_vector(&self, p: &[f64], k: usize, out: &mut Vec<f64>) {
        out.clear();
        out.extend_from_slice(&p[..2]);
        out.extend_from_slice(&p[2 + k * self.layer_params..2 + (k + 1) * self.layer_params]);
    }

    fn transforms(&self, p: &[f64]) -> Vec<Vec<f64>> {
        let bounds: Vec<(f64, f64)> =
            (0..self.key.layers).map(|k| (p[2 + k * self.layer_params], p[3 + k * self.layer_params])).collect();
        layer_transforms(p[0], &bounds, self.reference)
    }

    fn evaluate(&self, e: &[f64], p: &[f64], q: &mut [f64], mut k: Option<&mut [f64]>) {
        let n = self.n_coords();
        q.iter_mut().for_each(|v| *v = 0.0);
        if let Some(k) = k.as_deref_mut() {
            k.iter_mut().for_each(|v| *v = 0.0);
        }
        let mut pk = Vec::with_capacity(2 + self.layer_params);
        let (mut ek, mut qk, mut kk) = ([0.0; 12], [0.0; 12], [0.0; 144]);
        let mut kt = vec![0.0; 12 * n];
        for (layer, t) in self.transforms(p).iter().enumerate() {
            self.layer_param_vector(p, layer, &mut pk);
            for i in 0..12 {
                ek[i] = (0..n).map(|m| t[i * n + m] * e[m]).sum();
            }
            match k.as_deref_mut() {
                None => self.layer_kernel.force(&ek, &pk, &mut qk),
                Some(_) => self.layer_kernel.force_jacobian(&ek, &pk, &mut qk, &mut kk),
            }
            for m in 0..n {
                q[m] += (0..12).map(|i| t[i * n + m] * qk[i]).sum::<f64>();
            }
            if let Some(k) = k.as_deref_mut() {
                for i in 0..12 {
                    for m in 0..n {
                        kt[i * n + m] = (0..12).map(|j| kk[i * 12 + j] * t[j * n + m]).sum();
                    }
                }
                for a in 0..n {
                    for b in 0..n {
                        k[a * n + b] += (0..12).map(|i| t[i * n + a] * kt[i * n + b]).sum::<f64>();
                    }
                }
            }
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
        2 + self.key.layers * self.layer_params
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
