//! A state sampled on the visualisation [`Mesh`]: the current position and displacement of every point and
//! the strain at every cell centre, from the body's displacement field u(e, X) alone.
//!
//! The field is linear in the raw coordinates e, so u(0, X) = r(0, X) − r(e0, X) = −r0(X): the reference
//! position of every point (straight or curved) comes from the same field. At a cell centre the gradients
//! G = ∂r/∂X are exact: along each material axis the field is a polynomial of degree ≤ 3 on the cell's span
//! ([`Cell::spans`]: the element, the layer), so the derivative of its cubic interpolant through four points
//! of that span is the derivative itself. With G0 the reference's (G − G0 = ∂u/∂X):
//!
//! F = G G0⁻¹,  E = ½(FᵀF − I)  (the Green–Lagrange strain in the global axes of the reference),
//! E_loc = R0ᵀ E R0  (in the local frame of the reference gradients, R0 from Gram–Schmidt of G0's columns: its
//! first axis the reference x-gradient — a curved beam's tangent —, the second in the plane of the first two,
//! as the kernels' material axes, ARCHITECTURE.md §6),
//!
//! the largest principal |E_i| and det F. Beam2d is planar: its tensors are the in-plane 2 × 2 block padded
//! with E33 = 0 (the element has no thickness-normal strain out of its plane), its points have z = 0.

use super::mesh::{Cell, Mesh};
use crate::interpolation::derivative_weights;
use crate::model::deformation_at;
use crate::pipeline::DisplacementField;

/// Fractions of a span at which the field is sampled for its derivative (four distinct interior points).
const FRACTIONS: [f64; 4] = [0.125, 0.375, 0.625, 0.875];

/// A symmetric tensor in VTK's (and ParaView's) 6-component order: XX, YY, ZZ, XY, YZ, XZ.
pub type Symmetric = [f64; 6];

/// One state on the mesh (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// Current position r of every point (3 components; beam2d z = 0).
    pub positions: Vec<[f64; 3]>,
    /// Displacement u = r − r0 of every point.
    pub displacements: Vec<[f64; 3]>,
    /// Green–Lagrange strain at every cell centre, global axes of the reference.
    pub strain: Vec<Symmetric>,
    /// Green–Lagrange strain at every cell centre in the local frame of the reference gradients.
    pub strain_local: Vec<Symmetric>,
    /// Largest principal |E_i| at every cell centre.
    pub max_principal: Vec<f64>,
    /// det F at every cell centre.
    pub det_f: Vec<f64>,
}

/// The mesh of a body with its displacement field and the reference quantities of every point and cell.
pub struct Sampler {
    /// The mesh.
    pub mesh: Mesh,
    field: DisplacementField,
    /// Raw coordinates of zero (u(0, X) = −r0(X)).
    zeros: Vec<f64>,
    /// Reference position of every point.
    reference: Vec<[f64; 3]>,
    /// Reference gradients G0 of every cell centre (3 × 3, beam2d padded).
    reference_gradients: Vec<[[f64; 3]; 3]>,
}

impl Sampler {
    /// The sampler of `mesh` over `field`, for raw coordinate vectors of length `n_coords`.
    pub fn new(mesh: Mesh, field: DisplacementField, n_coords: usize) -> Self {
        let zeros = vec![0.0; n_coords];
        let reference = mesh.points.iter().map(|p| pad(&field(&zeros, p)).map(|v| -v)).collect();
        let mut sampler = Sampler { mesh, field, zeros, reference, reference_gradients: Vec::new() };
        let planar = sampler.planar();
        sampler.reference_gradients = sampler
            .mesh
            .cells
            .iter()
            .map(|cell| {
                // u(0) = −r0, so ∂u(0)/∂X = −G0; a planar body's third axis is the identity
                let du0 = sampler.displacement_gradient(&sampler.zeros, cell);
                let mut g0: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| -du0[i][j]));
                if planar {
                    g0[2] = [0.0, 0.0, 1.0];
                }
                g0
            })
            .collect();
        sampler
    }

    /// Whether the body is planar (beam2d: 2 material coordinates).
    fn planar(&self) -> bool {
        self.mesh.points.first().is_some_and(|p| p.len() == 2)
    }

    /// Reference position of every point.
    pub fn reference_positions(&self) -> &[[f64; 3]] {
        &self.reference
    }

    /// The displacement of every point for raw coordinates `e`.
    pub fn displacements(&self, e: &[f64]) -> Vec<[f64; 3]> {
        self.mesh.points.iter().map(|p| pad(&(self.field)(e, p))).collect()
    }

    /// The state of raw coordinates `e` on the mesh.
    pub fn sample(&self, e: &[f64]) -> Sample {
        let displacements = self.displacements(e);
        let positions = displacements
            .iter()
            .zip(&self.reference)
            .map(|(u, r0)| [r0[0] + u[0], r0[1] + u[1], r0[2] + u[2]])
            .collect();
        let n = self.mesh.cells.len();
        let mut sample = Sample {
            positions,
            displacements,
            strain: Vec::with_capacity(n),
            strain_local: Vec::with_capacity(n),
            max_principal: Vec::with_capacity(n),
            det_f: Vec::with_capacity(n),
        };
        for (cell, g0) in self.mesh.cells.iter().zip(&self.reference_gradients) {
            let du = self.displacement_gradient(e, cell);
            let g: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| g0[i][j] + du[i][j]));
            let (det, largest) = deformation_at(&g, g0);
            let strain = green_lagrange(&g, g0);
            let r0 = frame(g0);
            // E_loc = R0ᵀ E R0
            let local: [[f64; 3]; 3] = std::array::from_fn(|a| {
                std::array::from_fn(|b| {
                    (0..3).map(|i| (0..3).map(|j| r0[i][a] * strain[i][j] * r0[j][b]).sum::<f64>()).sum()
                })
            });
            sample.strain.push(voigt(&strain));
            sample.strain_local.push(voigt(&local));
            sample.max_principal.push(largest);
            sample.det_f.push(det);
        }
        sample
    }

    /// ∂u/∂X at the centre of `cell` for raw coordinates `e` (3 × 3, zero-padded for beam2d).
    fn displacement_gradient(&self, e: &[f64], cell: &Cell) -> [[f64; 3]; 3] {
        let mut g = [[0.0; 3]; 3];
        for (j, &(a, b)) in cell.spans.iter().enumerate() {
            let t: Vec<f64> = FRACTIONS.iter().map(|f| a + f * (b - a)).collect();
            let weights = derivative_weights(&t, cell.centre[j]);
            for (tk, wk) in t.iter().zip(&weights) {
                let mut p = cell.centre.clone();
                p[j] = *tk;
                for (row, ui) in g.iter_mut().zip((self.field)(e, &p)) {
                    row[j] += wk * ui;
                }
            }
        }
        g
    }
}

/// A 2- or 3-component vector as 3 components (z = 0).
fn pad(v: &[f64]) -> [f64; 3] {
    std::array::from_fn(|i| v.get(i).copied().unwrap_or(0.0))
}

/// E = ½(FᵀF − I) with F = G G0⁻¹ (NaN where G0 is singular).
fn green_lagrange(g: &[[f64; 3]; 3], g0: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let Some(inv) = inverse(g0) else { return [[f64::NAN; 3]; 3] };
    let f: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| g[i][k] * inv[k][j]).sum()));
    std::array::from_fn(|a| {
        std::array::from_fn(|b| {
            let c: f64 = (0..3).map(|k| f[k][a] * f[k][b]).sum();
            0.5 * (c - if a == b { 1.0 } else { 0.0 })
        })
    })
}

fn inverse(m: &[[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let c = |r: usize, s: usize| {
        let (r1, r2, s1, s2) = ((r + 1) % 3, (r + 2) % 3, (s + 1) % 3, (s + 2) % 3);
        m[r1][s1] * m[r2][s2] - m[r1][s2] * m[r2][s1]
    };
    let det = m[0][0] * c(0, 0) + m[0][1] * c(0, 1) + m[0][2] * c(0, 2);
    if !(det.is_finite() && det != 0.0) {
        return None;
    }
    Some(std::array::from_fn(|i| std::array::from_fn(|k| c(k, i) / det)))
}

/// The orthonormal frame R0 (columns) of Gram–Schmidt on the columns of `g0`, in order.
fn frame(g0: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let column = |j: usize| [g0[0][j], g0[1][j], g0[2][j]];
    let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let mut q: Vec<[f64; 3]> = Vec::with_capacity(3);
    for j in 0..3 {
        let mut v = column(j);
        for u in &q {
            let d = dot(&v, u);
            v = [v[0] - d * u[0], v[1] - d * u[1], v[2] - d * u[2]];
        }
        let n = dot(&v, &v).sqrt();
        q.push([v[0] / n, v[1] / n, v[2] / n]);
    }
    std::array::from_fn(|i| std::array::from_fn(|j| q[j][i]))
}

/// A symmetric 3 × 3 matrix in VTK's order XX, YY, ZZ, XY, YZ, XZ.
fn voigt(m: &[[f64; 3]; 3]) -> Symmetric {
    [m[0][0], m[1][1], m[2][2], m[0][1], m[1][2], m[0][2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivative_of_a_cubic_is_exact() {
        // f = 2 − x + 3x² − 0.5x³ on [1, 3]: f'(2.2) = −1 + 6·2.2 − 1.5·2.2²
        let f = |x: f64| 2.0 - x + 3.0 * x * x - 0.5 * x * x * x;
        let t: Vec<f64> = FRACTIONS.iter().map(|s| 1.0 + 2.0 * s).collect();
        let w = derivative_weights(&t, 2.2);
        let d: f64 = t.iter().zip(&w).map(|(x, w)| w * f(*x)).sum();
        assert!((d - (-1.0 + 6.0 * 2.2 - 1.5 * 2.2 * 2.2)).abs() < 1e-12, "{d}");
    }

    #[test]
    fn strain_of_a_stretch_in_a_rotated_frame() {
        // reference gradients: a frame rotated by 30° about z; current: stretched by 1.1 along the frame's first
        // axis. Global E = 0.105 n nᵀ, local E = diag(0.105, 0, 0).
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let g0 = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
        let g = [[1.1 * c, -s, 0.0], [1.1 * s, c, 0.0], [0.0, 0.0, 1.0]];
        let e = green_lagrange(&g, &g0);
        let expected = [[c * c, c * s, 0.0], [c * s, s * s, 0.0], [0.0, 0.0, 0.0]];
        for i in 0..3 {
            for j in 0..3 {
                assert!((e[i][j] - 0.105 * expected[i][j]).abs() < 1e-14, "{e:?}");
            }
        }
        let r0 = frame(&g0);
        let local: f64 = (0..3).map(|i| (0..3).map(|j| r0[i][0] * e[i][j] * r0[j][0]).sum::<f64>()).sum();
        assert!((local - 0.105).abs() < 1e-14, "{local}");
    }
}
