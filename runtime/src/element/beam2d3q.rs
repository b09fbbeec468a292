//! Beam2D3Q: planar three-node ANCF beam with quadratic interpolation (Nachbagauer, Pechstein, Irschik &
//! Gerstmayr 2011, "A new locking-free formulation for planar, shear deformable, linear and quadratic beam
//! finite elements based on the absolute nodal coordinate formulation", Multibody Syst Dyn 26).
//!
//! Three nodes A (ξ = 0), M (ξ = ½), B (ξ = 1), each with (r, r_y) ∈ R², so
//! e = [r^A, r_y^A, r^M, r_y^M, r^B, r_y^B] and block k occupies e\[2k\], e\[2k+1\]. With ξ = x/l and y from the
//! element's reference line:
//!
//! N_A = (1 − ξ)(1 − 2ξ), N_M = 4ξ(1 − ξ), N_B = ξ(2ξ − 1),  r(x, y) = Σ_i N_i(ξ) (r_i + y r_y,i),
//!
//! i.e. shape functions S_2i = N_i, S_2i+1 = y N_i. Position and cross-section vector are both quadratic along the
//! axis, so the curvature (through ∂r_y/∂x) is linear in an element where Beam2D12's is constant.
//!
//! Parameters are Beam2D12's layout (`[l, width, (y_bot, y_top, material…) per layer]`, the same material blocks
//! and [`Beam2dOptions`](super::Beam2dOptions)); the kernels integrate 2 Gauss points along ξ × 3 through each
//! layer, the locking remedy of the quadratic element (ARCHITECTURE.md §5.5), and the Poisson split adds 2 × 1 per
//! layer.
//! Nodes: a body of N elements has 2N + 1 nodes, the mid-nodes at the element centres.

use super::beam2d12::Beam2d12;
use super::{Derivative, Element, Shape};
use crate::kernel::samples::SampleRng;
use crate::kernel::{ElementKind, HEAD_PARAMS, Integration, KernelKey, MaterialKind};
use crate::model::{Layer, ReferenceLine};
use crate::quadrature::GaussRule;

/// Number of element coordinates.
pub const N_COORDS: usize = 12;
/// Number of shape functions (one per 2-vector block of e).
pub const N_SHAPE: usize = 6;

/// The quadratic Lagrange polynomials (N_A, N_M, N_B) at ξ.
pub fn lagrange(xi: f64) -> [f64; 3] {
    [(1.0 - xi) * (1.0 - 2.0 * xi), 4.0 * xi * (1.0 - xi), xi * (2.0 * xi - 1.0)]
}

/// dN_i/dξ at ξ.
pub fn lagrange_dxi(xi: f64) -> [f64; 3] {
    [4.0 * xi - 3.0, 4.0 - 8.0 * xi, 4.0 * xi - 1.0]
}

/// Shape functions S₁..S₆ at (ξ, y).
pub fn shape(xi: f64, y: f64) -> [f64; 6] {
    let n = lagrange(xi);
    [n[0], y * n[0], n[1], y * n[1], n[2], y * n[2]]
}

/// ∂Sₖ/∂x (physical x = lξ) at (ξ, y) for element length l.
pub fn shape_dx(xi: f64, y: f64, l: f64) -> [f64; 6] {
    let d = lagrange_dxi(xi).map(|v| v / l);
    [d[0], y * d[0], d[1], y * d[1], d[2], y * d[2]]
}

/// ∂Sₖ/∂y at ξ.
pub fn shape_dy(xi: f64) -> [f64; 6] {
    let n = lagrange(xi);
    [0.0, n[0], 0.0, n[1], 0.0, n[2]]
}

/// A Beam2D3Q element of length `length` and out-of-plane width `width` (z); local point (ξ, y), layers stacked
/// along y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Beam2d3q {
    /// Element length l.
    pub length: f64,
    /// Out-of-plane width.
    pub width: f64,
}

impl Shape for Beam2d3q {
    fn n_shape(&self) -> usize {
        N_SHAPE
    }

    fn dim(&self) -> usize {
        2
    }

    fn shape(&self, point: &[f64], derivative: Derivative) -> Vec<f64> {
        let xi = point.first().copied().unwrap_or(0.0);
        let y = point.get(1).copied().unwrap_or(0.0);
        match derivative {
            Derivative::Value => shape(xi, y).to_vec(),
            Derivative::Dx => shape_dx(xi, y, self.length).to_vec(),
            Derivative::Dy => shape_dy(xi).to_vec(),
            Derivative::Dz => vec![0.0; N_SHAPE],
        }
    }

    fn normal(&self) -> Derivative {
        Derivative::Dy
    }

    /// None: r along an interface line is the quadratic interpolant of its values at the three nodes, so equal
    /// r at the three interface points is C0 (no nodal tangent gradient to tie).
    fn tangents(&self) -> &'static [Derivative] {
        &[]
    }
}

impl Element for Beam2d3q {
    const KIND: ElementKind = ElementKind::Beam2D3Q;
    const DIM: usize = 2;
    const N_SHAPE: usize = N_SHAPE;
    const NORMAL_AXIS: usize = 1;
    const SURFACE_DIMS: usize = 1;
    const LAYER_MAJOR_SUPPORTS: bool = true;
    // The quadratic element's rule is its locking remedy (ARCHITECTURE.md §5.5): 2 along ξ.
    const FULL_RULE: [usize; 3] = [2, 3, 1];
    const CONTINUUM_SVK: bool = true;
    type Options = super::Beam2dOptions;

    fn options(integration: Integration) -> Self::Options {
        Beam2d12::options(integration)
    }

    fn sized(length: f64, width: f64, cells: [usize; 2]) -> Self {
        Beam2d3q { length: length / cells[0] as f64, width }
    }

    fn corners(&self) -> &'static [[f64; 3]] {
        &[[0.0; 3], [0.5, 0.0, 0.0], [1.0, 0.0, 0.0]]
    }

    fn node_vectors(&self) -> &'static [Derivative] {
        &[Derivative::Value, Derivative::Dy]
    }

    /// [r, r_y] of the line's node block.
    fn node_reference(line: &ReferenceLine, s: f64, _across: f64) -> Vec<f64> {
        let b = line.node_reference(s, 0.0);
        vec![b[0], b[1], b[4], b[5]]
    }

    fn head(&self) -> [f64; HEAD_PARAMS] {
        [self.length, self.width]
    }

    /// S_a S_b is degree 4 in ξ and 2 in y: 4 × 2 Gauss points per layer integrate it exactly, and with a
    /// curved reference's det J0 (degree ≤ 3 in ξ, 2 in y) too.
    fn mass_points(&self, layers: &[(f64, f64, f64)], f: &mut dyn FnMut([f64; 3], f64)) {
        let (rx, ry) = (GaussRule::legendre_on(4, 0.0, 1.0), GaussRule::legendre(2));
        for &(yb, yt, rho) in layers {
            let (ym, hh) = (0.5 * (yb + yt), 0.5 * (yt - yb));
            for (&xi, &wx) in rx.points.iter().zip(&rx.weights) {
                for (&eta, &wy) in ry.points.iter().zip(&ry.weights) {
                    f([xi, ym + hh * eta, 0.0], rho * self.width * self.length * wx * hh * wy);
                }
            }
        }
    }

    /// As Beam2D12 (the same laws, integrations and material blocks).
    fn kernel_kind(layers: &[Layer], options: &Self::Options) -> Result<(MaterialKind, Integration), String> {
        Beam2d12::kernel_kind(layers, options)
    }

    /// Beam2D12's sample (the same parameter layout) with its straight element as three nodes (r, r_y).
    fn kernel_sample(key: &KernelKey, rng: &mut SampleRng, amplitude: f64) -> Option<(Vec<f64>, Vec<f64>)> {
        let (e, p) = Beam2d12::kernel_sample(&KernelKey { element: ElementKind::Beam2D12, ..*key }, rng, 0.0)?;
        let mid = [0.5 * (e[0] + e[6]), 0.5 * (e[1] + e[7])];
        let mut q = vec![e[0], e[1], e[4], e[5], mid[0], mid[1], e[4], e[5], e[6], e[7], e[10], e[11]];
        q.iter_mut().for_each(|v| *v += amplitude * rng.next());
        Some((q, p))
    }

    fn material_blocks(
        layers: &[Layer],
        bounds: &[(f64, f64)],
        options: &Self::Options,
        material: MaterialKind,
    ) -> Vec<(f64, f64, Vec<f64>)> {
        Beam2d12::material_blocks(layers, bounds, options, material)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nodal_values_and_derivatives() {
        for (i, xi) in [0.0, 0.5, 1.0].into_iter().enumerate() {
            let n = lagrange(xi);
            for (j, v) in n.iter().enumerate() {
                assert_eq!(*v, if i == j { 1.0 } else { 0.0 });
            }
        }
        let (xi, y, l, h) = (0.37, 0.021, 0.7, 1e-6);
        let (dx, dy) = (shape_dx(xi, y, l), shape_dy(xi));
        let (sp, sm) = (shape(xi + h / l, y), shape(xi - h / l, y));
        let (tp, tm) = (shape(xi, y + h), shape(xi, y - h));
        for k in 0..6 {
            assert!(((sp[k] - sm[k]) / (2.0 * h) - dx[k]).abs() < 1e-8, "dx {k}");
            assert!(((tp[k] - tm[k]) / (2.0 * h) - dy[k]).abs() < 1e-8, "dy {k}");
        }
        // A straight reference reproduces (x, y).
        let e = [0.0, 0.0, 0.0, 1.0, 0.5 * l, 0.0, 0.0, 1.0, l, 0.0, 0.0, 1.0];
        let s = shape(xi, y);
        let r: [f64; 2] = std::array::from_fn(|c| (0..6).map(|k| s[k] * e[2 * k + c]).sum());
        assert!((r[0] - xi * l).abs() < 1e-15 && (r[1] - y).abs() < 1e-15);
    }

    #[test]
    fn mass_rule_integrates_the_mass() {
        let el = Beam2d3q { length: 0.7, width: 0.05 };
        let layers = [(-0.03, -0.01, 1200.0), (-0.01, 0.02, 7800.0)];
        let m = el.mass_matrix(&layers);
        let n = 12;
        let mut u = vec![0.0; n];
        for node in 0..3 {
            u[4 * node] = 1.0;
        }
        let total: f64 = (0..n).map(|r| (0..n).map(|c| u[r] * m[r * n + c] * u[c]).sum::<f64>()).sum();
        let want = 0.7 * 0.05 * (1200.0 * 0.02 + 7800.0 * 0.03);
        assert!((total - want).abs() < 1e-12 * want, "{total} vs {want}");
    }
}
