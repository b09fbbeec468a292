//! Beam3D3Q: spatial three-node ANCF beam with quadratic interpolation along the axis (Nachbagauer, Gruber &
//! Gerstmayr 2013, "Structural and continuum mechanics approaches for a 3D shear deformable ANCF beam finite
//! element: application to static and linearized dynamic examples", J Comput Nonlinear Dyn 8; Chrono's
//! ChElementBeamANCF_3333).
//!
//! Three nodes A (ξ = 0), M (ξ = ½), B (ξ = 1), each with (r, r_y, r_z) ∈ R³, so
//! e = [r^A, r_y^A, r_z^A, r^M, r_y^M, r_z^M, r^B, r_y^B, r_z^B] and block k occupies e\[3k..3k+3\] (27
//! coordinates). With ξ = x/l and (y, z) from the element's reference line (a multi-layer element: the
//! laminate mid-surface y = 0 and the width centre z = 0):
//!
//! r(x, y, z) = Σ_i N_i(ξ) (r_i + y r_y,i + z r_z,i),  N_A = (1 − ξ)(1 − 2ξ), N_M = 4ξ(1 − ξ), N_B = ξ(2ξ − 1),
//!
//! i.e. S_3i = N_i, S_3i+1 = y N_i, S_3i+2 = z N_i. Position and both cross-section vectors are quadratic along
//! the axis (BE24: r_y, r_z linear), so the curvatures and the twist are linear in an element where BE24's are
//! constant. The section field is linear in (y, z): the section cannot warp, so torsion sees G I_p, not the
//! Saint-Venant stiffness (measured in `tests/beam3d3q.rs`).
//!
//! Parameters are BE24's layout (`[l, width, (y_bot, y_top, material…) per layer]`, the same material blocks,
//! [`Beam3dOptions`] and neutral-axis Poisson region); the kernels integrate 2 Gauss
//! points along ξ × 2 × 2 over each layer's section — the reduced axial order is the quadratic element's
//! locking remedy (ARCHITECTURE.md §5.6) — and the Poisson split adds 2 × 1 × 1 per layer.
//! Nodes: a body of N elements has 2N + 1 nodes, the mid-nodes at the element centres.

use super::beam2d3q::{lagrange, lagrange_dxi};
use super::beam3d24::Beam3d24;
use super::{Beam3dOptions, Derivative, Element, Shape};
use crate::kernel::samples::SampleRng;
use crate::kernel::{ElementKind, HEAD_PARAMS, Integration, KernelKey, MaterialKind};
use crate::model::{ArcPlane, Layer, ReferenceLine};
use crate::quadrature::GaussRule;

/// Number of element coordinates.
pub const N_COORDS: usize = 27;
/// Number of shape functions (one per 3-vector block of e).
pub const N_SHAPE: usize = 9;

/// Shape functions S₁..S₉ at (ξ, y, z).
pub fn shape(xi: f64, y: f64, z: f64) -> [f64; 9] {
    let n = lagrange(xi);
    std::array::from_fn(|k| n[k / 3] * [1.0, y, z][k % 3])
}

/// ∂Sₖ/∂x (physical x = lξ) at (ξ, y, z) for element length l.
pub fn shape_dx(xi: f64, y: f64, z: f64, l: f64) -> [f64; 9] {
    let d = lagrange_dxi(xi);
    std::array::from_fn(|k| d[k / 3] / l * [1.0, y, z][k % 3])
}

/// ∂Sₖ/∂y at ξ.
pub fn shape_dy(xi: f64) -> [f64; 9] {
    let n = lagrange(xi);
    std::array::from_fn(|k| if k % 3 == 1 { n[k / 3] } else { 0.0 })
}

/// ∂Sₖ/∂z at ξ.
pub fn shape_dz(xi: f64) -> [f64; 9] {
    let n = lagrange(xi);
    std::array::from_fn(|k| if k % 3 == 2 { n[k / 3] } else { 0.0 })
}

/// A Beam3D3Q element of length `length` and width `width` (z ∈ [−width/2, width/2]); local point (ξ, y, z),
/// layers stacked along y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Beam3d3q {
    /// Element length l.
    pub length: f64,
    /// Width along z.
    pub width: f64,
}

impl Shape for Beam3d3q {
    fn n_shape(&self) -> usize {
        N_SHAPE
    }

    fn dim(&self) -> usize {
        3
    }

    fn shape(&self, point: &[f64], derivative: Derivative) -> Vec<f64> {
        let c = |i: usize| point.get(i).copied().unwrap_or(0.0);
        let (xi, y, z) = (c(0), c(1), c(2));
        match derivative {
            Derivative::Value => shape(xi, y, z).to_vec(),
            Derivative::Dx => shape_dx(xi, y, z, self.length).to_vec(),
            Derivative::Dy => shape_dy(xi).to_vec(),
            Derivative::Dz => shape_dz(xi).to_vec(),
        }
    }

    fn normal(&self) -> Derivative {
        Derivative::Dy
    }

    /// r_z: r along an interface line is the quadratic interpolant of its three nodal values (no nodal r_x to
    /// tie), and equal r and r_z at the three interface points make the whole interface face coincide.
    fn tangents(&self) -> &'static [Derivative] {
        &[Derivative::Dz]
    }
}

/// An element's 27 coordinates from a slice (missing entries NaN: never a panic).
fn coords27(v: &[f64]) -> [f64; 27] {
    std::array::from_fn(|i| v.get(i).copied().unwrap_or(f64::NAN))
}

impl Element for Beam3d3q {
    const KIND: ElementKind = ElementKind::Beam3D3Q;
    const DIM: usize = 3;
    const N_SHAPE: usize = N_SHAPE;
    const NORMAL_AXIS: usize = 1;
    const SURFACE_DIMS: usize = 1;
    const LAYER_MAJOR_SUPPORTS: bool = true;
    const SECTION_MOMENTS: bool = true;
    // The quadratic element's 2 along ξ (its locking remedy, ARCHITECTURE.md §5.6), BE24's section rule.
    const FULL_RULE: [usize; 3] = [2, 2, 2];
    const CONTINUUM_SVK: bool = true;
    // Dv at each region's centre, as BE24 (a multi-layer body passes its neutral-axis region as one more
    // layer, `Beam3dOptions`).
    const SHARED_POISSON_CENTRE: bool = false;
    type Options = Beam3dOptions;

    /// BE24's options: the Poisson coupling sampled on the neutral axis.
    fn options(integration: Integration) -> Beam3dOptions {
        Beam3d24::options(integration)
    }

    /// BE24's section: Cowper's κ for isotropic layers, 5/6 for an orthotropic ply.
    fn shear_correction(poisson_ratio: Option<f64>) -> f64 {
        Beam3d24::shear_correction(poisson_ratio)
    }

    fn sized(length: f64, width: f64, cells: [usize; 2]) -> Self {
        Beam3d3q { length: length / cells[0].max(1) as f64, width }
    }

    fn corners(&self) -> &'static [[f64; 3]] {
        &[[0.0; 3], [0.5, 0.0, 0.0], [1.0, 0.0, 0.0]]
    }

    fn node_vectors(&self) -> &'static [Derivative] {
        &[Derivative::Value, Derivative::Dy, Derivative::Dz]
    }

    /// [r, r_y, r_z] of the line's spatial node block (the arc in the x–y plane, as BE24).
    fn node_reference(line: &ReferenceLine, s: f64, _across: f64) -> Vec<f64> {
        let b = line.spatial_node(ArcPlane::XY, s, 0.0);
        [&b[..3], &b[6..]].concat()
    }

    fn head(&self) -> [f64; HEAD_PARAMS] {
        [self.length, self.width]
    }

    /// S_a S_b is degree 4 in ξ and ≤ 2 in y and in z: 4 × 2 × 2 Gauss points per layer integrate it exactly,
    /// and with a curved reference's det J0 (degree ≤ 3 in ξ, 2 in y) too.
    fn mass_points(&self, layers: &[(f64, f64, f64)], f: &mut dyn FnMut([f64; 3], f64)) {
        let (rx, ry) = (GaussRule::legendre_on(4, 0.0, 1.0), GaussRule::legendre(2));
        let rz = GaussRule::legendre_on(2, -0.5 * self.width, 0.5 * self.width);
        for &(yb, yt, rho) in layers {
            let (ym, hh) = (0.5 * (yb + yt), 0.5 * (yt - yb));
            for (&xi, &wx) in rx.points.iter().zip(&rx.weights) {
                for (&eta, &wy) in ry.points.iter().zip(&ry.weights) {
                    for (&z, &wz) in rz.points.iter().zip(&rz.weights) {
                        f([xi, ym + hh * eta, z], rho * self.length * wx * hh * wy * wz);
                    }
                }
            }
        }
    }

    /// As BE24 (the same laws, integrations, material blocks and neutral-axis Poisson region).
    fn kernel_kind(layers: &[Layer], options: &Beam3dOptions) -> Result<(MaterialKind, Integration), String> {
        Beam3d24::kernel_kind(layers, options)
    }

    fn kernel_layers(layers: &[Layer], options: &Beam3dOptions) -> usize {
        Beam3d24::kernel_layers(layers, options)
    }

    /// BE24's sample (the same parameter layout) with its straight element as three nodes (r, r_y, r_z).
    fn kernel_sample(key: &KernelKey, rng: &mut SampleRng, amplitude: f64) -> Option<(Vec<f64>, Vec<f64>)> {
        let (e, p) = Beam3d24::kernel_sample(&KernelKey { element: ElementKind::Beam3D24, ..*key }, rng, 0.0)?;
        let mid: Vec<f64> = (0..3).map(|i| 0.5 * (e[i] + e[12 + i])).collect();
        let mut q = [&e[0..3], &e[6..12], &mid, &e[6..12], &e[12..15], &e[18..24]].concat();
        q.iter_mut().for_each(|v| *v += amplitude * rng.next());
        Some((q, p))
    }

    fn material_blocks(
        layers: &[Layer],
        bounds: &[(f64, f64)],
        options: &Beam3dOptions,
        material: MaterialKind,
    ) -> Vec<(f64, f64, Vec<f64>)> {
        Beam3d24::material_blocks(layers, bounds, options, material)
    }

    /// [`moment_force`] on the cross-section at ξ = `point[0]`.
    fn moment_force(&self, reference: &[f64], point: [f64; 3], moment: [f64; 3]) -> Option<Vec<f64>> {
        Some(moment_force(&coords27(reference), point[0], self.length, moment).to_vec())
    }

    /// [`rotation`] of the cross-section at ξ = `point[0]`.
    fn rotation(&self, e: &[f64], reference: &[f64], point: [f64; 3]) -> Option<[f64; 3]> {
        Some(rotation(&coords27(e), &coords27(reference), point[0], self.length))
    }
}

/// Σₖ sₖ eₖ for a 9-entry weight vector (shape values or their derivatives).
fn combine(e: &[f64; 27], s: &[f64; 9]) -> [f64; 3] {
    std::array::from_fn(|i| (0..9).map(|k| s[k] * e[3 * k + i]).sum())
}

/// Gradients (r_x, r_y, r_z) at (ξ, y, z): the columns of F for a prismatic reference.
pub fn gradients(e: &[f64; 27], xi: f64, y: f64, z: f64, l: f64) -> [[f64; 3]; 3] {
    [combine(e, &shape_dx(xi, y, z, l)), combine(e, &shape_dy(xi)), combine(e, &shape_dz(xi))]
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The reference axis d_x⁰ (unit) and cross-section vectors d_y⁰, d_z⁰ at ξ.
fn reference_frame(reference: &[f64; 27], xi: f64, l: f64) -> [[f64; 3]; 3] {
    let [dx, dy, dz] = gradients(reference, xi, 0.0, 0.0, l);
    let n = dot(&dx, &dx).sqrt();
    let dx = if n > 0.0 { dx.map(|v| v / n) } else { dx };
    [dx, dy, dz]
}

/// Small-rotation vector θ (radians, about x, y, z) of the cross-section at ξ: BE24's measure
/// ([`super::beam3d24::rotation`]) on this element's cross-section vectors,
/// θ = P⁰ (d_y⁰ × r_y + d_z⁰ × r_z), P⁰ = I − ½ d_x⁰ d_x⁰ᵀ, with r_y, r_z interpolated by N_i(ξ). Linear in e;
/// [`moment_force`] is its exact conjugate; valid for small rotations (a finite one about one axis gives sin φ).
pub fn rotation(e: &[f64; 27], reference: &[f64; 27], xi: f64, l: f64) -> [f64; 3] {
    let [dx, dy, dz] = reference_frame(reference, xi, l);
    let [_, ry, rz] = gradients(e, xi, 0.0, 0.0, l);
    let (a, b) = (cross(&dy, &ry), cross(&dz, &rz));
    let v = [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
    let vx = dot(&dx, &v);
    std::array::from_fn(|i| v[i] - 0.5 * vx * dx[i])
}

/// Generalized force of a moment M (N·m, fixed in space) on the cross-section at ξ: Q = ∂(M · θ(e))/∂e with θ
/// of [`rotation`]: with m = P⁰ M, Q_{r_y,i} = N_i(ξ) m × d_y⁰ and Q_{r_z,i} = N_i(ξ) m × d_z⁰ on the three
/// nodes' cross-section vectors (a torque splits equally between r_y and r_z, as BE24's; nothing on positions).
/// Constant (reference configuration): valid while the loaded section rotates little.
pub fn moment_force(reference: &[f64; 27], xi: f64, l: f64, moment: [f64; 3]) -> [f64; 27] {
    let [dx, dy, dz] = reference_frame(reference, xi, l);
    let mx = dot(&dx, &moment);
    let m: [f64; 3] = std::array::from_fn(|i| moment[i] - 0.5 * mx * dx[i]);
    let (qy, qz) = (cross(&m, &dy), cross(&m, &dz));
    let n = lagrange(xi);
    let mut q = [0.0; 27];
    for node in 0..3 {
        for i in 0..3 {
            q[9 * node + 3 + i] = n[node] * qy[i];
            q[9 * node + 6 + i] = n[node] * qz[i];
        }
    }
    q
}

/// Reference coordinates of a straight element from `a` along the unit `t`, cross-section vectors `n`, `b`
/// (an orthonormal right-handed triad), length l.
pub fn straight_reference(a: [f64; 3], [t, n, b]: [[f64; 3]; 3], l: f64) -> [f64; 27] {
    let mut e = [0.0; 27];
    for (node, s) in [0.0, 0.5, 1.0].into_iter().enumerate() {
        let pos: [f64; 3] = std::array::from_fn(|i| a[i] + s * l * t[i]);
        for (k, v) in [pos, n, b].iter().enumerate() {
            e[9 * node + 3 * k..9 * node + 3 * k + 3].copy_from_slice(v);
        }
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    const L: f64 = 0.7;

    #[test]
    fn nodal_values_and_derivatives() {
        for (i, xi) in [0.0, 0.5, 1.0].into_iter().enumerate() {
            let s = shape(xi, 0.0, 0.0);
            for node in 0..3 {
                assert_eq!(s[3 * node], if i == node { 1.0 } else { 0.0 });
            }
        }
        let (xi, y, z, h) = (0.37, 0.021, -0.013, 1e-6);
        let (dx, dy, dz) = (shape_dx(xi, y, z, L), shape_dy(xi), shape_dz(xi));
        let d = |a: [f64; 9], b: [f64; 9], k: usize| (a[k] - b[k]) / (2.0 * h);
        for k in 0..9 {
            let fx = d(shape(xi + h / L, y, z), shape(xi - h / L, y, z), k);
            let fy = d(shape(xi, y + h, z), shape(xi, y - h, z), k);
            let fz = d(shape(xi, y, z + h), shape(xi, y, z - h), k);
            assert!((fx - dx[k]).abs() < 1e-8 && (fy - dy[k]).abs() < 1e-8 && (fz - dz[k]).abs() < 1e-8, "{k}");
        }
        // A straight reference reproduces (x, y, z) and the identity gradient.
        let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let e = straight_reference([0.0; 3], id, L);
        let s = shape(xi, y, z);
        let r = combine(&e, &s);
        assert!((r[0] - xi * L).abs() < 1e-15 && (r[1] - y).abs() < 1e-15 && (r[2] - z).abs() < 1e-15);
        let g = gradients(&e, xi, y, z, L);
        for (a, row) in g.iter().enumerate() {
            for (i, v) in row.iter().enumerate() {
                assert!((v - id[a][i]).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn mass_rule_integrates_the_mass() {
        let el = Beam3d3q { length: 0.7, width: 0.05 };
        let layers = [(-0.03, -0.01, 1200.0), (-0.01, 0.02, 7800.0)];
        let m = el.mass_matrix(&layers);
        let n = 27;
        let mut u = vec![0.0; n];
        for node in 0..3 {
            u[9 * node + 1] = 1.0;
        }
        let total: f64 = (0..n).map(|r| (0..n).map(|c| u[r] * m[r * n + c] * u[c]).sum::<f64>()).sum();
        let want = 0.7 * 0.05 * (1200.0 * 0.02 + 7800.0 * 0.03);
        assert!((total - want).abs() < 1e-12 * want, "{total} vs {want}");
    }

    /// A small rigid rotation is returned by the measure, and `moment_force` is its exact conjugate.
    #[test]
    fn rotation_measure_and_moment_are_conjugate() {
        let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let e0 = straight_reference([0.1, 0.2, 0.3], id, L);
        let theta = [0.8e-4, -1.3e-4, 0.5e-4];
        let mut e = e0;
        for k in 0..9 {
            let v = [e0[3 * k], e0[3 * k + 1], e0[3 * k + 2]];
            let w = cross(&theta, &v);
            for i in 0..3 {
                e[3 * k + i] += w[i];
            }
        }
        for xi in [0.0, 0.3, 0.5, 1.0] {
            let th = rotation(&e, &e0, xi, L);
            assert!((0..3).all(|i| (th[i] - theta[i]).abs() < 1e-15), "{th:?}");
        }
        let m = [3.0, -2.0, 0.7];
        for xi in [0.0, 0.35, 1.0] {
            let q = moment_force(&e0, xi, L, m);
            let de: [f64; 27] = std::array::from_fn(|i| ((i * 7 + 3) % 11) as f64 * 0.1 - 0.5);
            let mut shifted = e0;
            for i in 0..27 {
                shifted[i] += de[i];
            }
            let th = rotation(&shifted, &e0, xi, L);
            let work: f64 = (0..27).map(|i| q[i] * de[i]).sum();
            assert!((work - dot(&m, &th)).abs() < 1e-13, "{work} vs {}", dot(&m, &th));
        }
    }
}
