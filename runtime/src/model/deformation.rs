//! The deformation of a body's state at its elements' points, for checks after each accepted load step: the
//! smallest det F (an element turned inside out: det F ≤ 0, where SVK still returns a "converged" state) and the
//! largest principal Green–Lagrange strain of each layer (SVK is only reliable for small strains).
//!
//! At a point P of a field, with J = [∂r/∂x, ∂r/∂y(, ∂r/∂z)] the current gradients and J0 the reference's
//! (both through the element's shape functions, the field's [`Shape`](crate::element::Shape)), F = J J0⁻¹, det F = det J / det J0
//! and E = ½(FᵀF − I). The points are the element's exact mass rule ([`Element::mass_points`]) over each layer:
//! Gauss points along the element and through every layer's thickness, the same for every element kind and
//! layout (C0 columns through their layer maps).

use super::Body;
use crate::element::{Derivative, Element, Shape};

/// Where a point of [`Deformation`] lies.
#[derive(Clone, Debug, PartialEq)]
pub struct PointPlace {
    /// Layer index (bottom 0).
    pub layer: usize,
    /// Element (cell) label, e.g. `element 7` or `element (2, 3)`.
    pub element: String,
    /// Element-local point (ξ, normal, …) as the element takes it.
    pub point: [f64; 3],
}

/// The deformation of one state at every checked point (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Deformation {
    /// The smallest det F and where.
    pub min_det: (f64, PointPlace),
    /// Per layer, the largest principal Green–Lagrange strain magnitude |E_i| and where.
    pub max_strain: Vec<(f64, PointPlace)>,
}

impl<E: Element> Body<E> {
    /// The deformation of raw coordinates `e` against the reference (module documentation). A non-finite
    /// det F counts as the smallest. Without `strains` only det F is formed (the check after every load step;
    /// the principal strains, an eigenvalue problem per point, are wanted of the last state only) and every
    /// layer's largest strain is reported as 0.
    pub fn deformation(&self, e: &[f64], strains: bool) -> Deformation {
        let dim = self.element.dim();
        let bounds = self.laminate.layer_bounds();
        let derivatives = [Derivative::Dx, Derivative::Dy, Derivative::Dz];
        let reference = &self.model.reference;
        let place = |layer: usize, cell: usize, point: [f64; 3]| PointPlace {
            layer,
            element: self.mesh.labels.get(cell).cloned().unwrap_or_default(),
            point,
        };
        // (value, layer, cell, point): the labels are looked up once at the end
        let mut min_det = (f64::INFINITY, 0, 0, [0.0; 3]);
        let mut max_strain: Vec<(f64, usize, usize, [f64; 3])> =
            (0..bounds.len()).map(|k| (0.0, k, 0, [0.0; 3])).collect();
        for (f, field) in self.fields.iter().enumerate() {
            let shape = self.field_shape(f);
            for layer in field.layers.clone() {
                // Every cell's element is the same: the points and their shape-function gradients are shared.
                let (bottom, top) = bounds[layer];
                let mut points = Vec::new();
                self.element.mass_points(&[(bottom - field.offset, top - field.offset, 1.0)], &mut |p, _| {
                    points.push(p);
                });
                let gradients: Vec<(usize, [f64; 3], Vec<Vec<f64>>)> = points
                    .iter()
                    .map(|p| (layer, *p, derivatives.iter().take(dim).map(|d| shape.shape(p, *d)).collect()))
                    .collect();
                for (cell, dofs) in field.dofs.iter().enumerate() {
                    for (layer, p, shapes) in &gradients {
                        // J and J0 from the shared shape-function gradients
                        let (mut j, mut j0) = ([[0.0; 3]; 3], [[0.0; 3]; 3]);
                        for (col, s) in shapes.iter().enumerate() {
                            for (k, sk) in s.iter().enumerate().filter(|(_, v)| **v != 0.0) {
                                for c in 0..dim {
                                    if let Some(&i) = dofs.get(dim * k + c) {
                                        j[c][col] += sk * e.get(i).copied().unwrap_or(f64::NAN);
                                        j0[c][col] += sk * reference.get(i).copied().unwrap_or(f64::NAN);
                                    }
                                }
                            }
                        }
                        if dim == 2 {
                            (j[2][2], j0[2][2]) = (1.0, 1.0);
                        }
                        let (det, strain) = if strains { deformation_at(&j, &j0) } else { (det_ratio(&j, &j0), 0.0) };
                        if !min_det.0.is_nan() && !(det >= min_det.0) {
                            min_det = (det, *layer, cell, *p);
                        }
                        if strain > max_strain[*layer].0 {
                            max_strain[*layer] = (strain, *layer, cell, *p);
                        }
                    }
                }
            }
        }
        Deformation {
            min_det: (min_det.0, place(min_det.1, min_det.2, min_det.3)),
            max_strain: max_strain.into_iter().map(|(v, layer, cell, p)| (v, place(layer, cell, p))).collect(),
        }
    }
}

/// det F and the largest principal |E| for current and reference gradients `j`, `j0` (3 × 3; a planar element
/// pads with the identity).
pub(crate) fn deformation_at(j: &[[f64; 3]; 3], j0: &[[f64; 3]; 3]) -> (f64, f64) {
    let det0 = det3(j0);
    let Some(inv0) = inverse3(j0, det0) else { return (f64::NAN, f64::NAN) };
    (det3(j) / det0, largest_strain(j, &inv0))
}

/// det F = det J / det J0 (NaN for a singular or non-finite reference), as [`deformation_at`] forms it.
fn det_ratio(j: &[[f64; 3]; 3], j0: &[[f64; 3]; 3]) -> f64 {
    let det0 = det3(j0);
    if !invertible(det0) {
        return f64::NAN;
    }
    det3(j) / det0
}

/// Whether a matrix of determinant `det` is taken as invertible (finite and not zero).
fn invertible(det: f64) -> bool {
    det.is_finite() && det != 0.0
}

/// The largest principal |E| of F = J J0⁻¹.
fn largest_strain(j: &[[f64; 3]; 3], inv0: &[[f64; 3]; 3]) -> f64 {
    let mut f = [[0.0; 3]; 3];
    for (r, row) in f.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|k| j[r][k] * inv0[k][c]).sum();
        }
    }
    let mut strain = [[0.0; 3]; 3];
    for (a, row) in strain.iter_mut().enumerate() {
        for (b, v) in row.iter_mut().enumerate() {
            let c: f64 = (0..3).map(|k| f[k][a] * f[k][b]).sum();
            *v = 0.5 * (c - if a == b { 1.0 } else { 0.0 });
        }
    }
    symmetric_eigenvalues(strain).iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn det3(m: &[[f64; 3]; 3]) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

fn inverse3(m: &[[f64; 3]; 3], det: f64) -> Option<[[f64; 3]; 3]> {
    if !invertible(det) {
        return None;
    }
    let c = |r: usize, s: usize| {
        let (r1, r2, s1, s2) = ((r + 1) % 3, (r + 2) % 3, (s + 1) % 3, (s + 2) % 3);
        m[r1][s1] * m[r2][s2] - m[r1][s2] * m[r2][s1]
    };
    Some(std::array::from_fn(|i| std::array::from_fn(|k| c(k, i) / det)))
}

/// Eigenvalues of a symmetric 3 × 3 matrix by cyclic Jacobi rotations (converges quadratically: a few sweeps
/// reach round-off of the diagonal, at most 12 for any input).
fn symmetric_eigenvalues(mut a: [[f64; 3]; 3]) -> [f64; 3] {
    for _ in 0..12 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let scale = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if !(off > 1e-17 * scale) {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = 0.5 * (a[q][q] - a[p][p]) / a[p][q];
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let (c, s) = (1.0 / (t * t + 1.0).sqrt(), t / (t * t + 1.0).sqrt());
            // a ← Gᵀ a G with the rotation G in the (p, q) plane
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
        }
    }
    [a[0][0], a[1][1], a[2][2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    const I: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

    #[test]
    fn stretch_rotation_and_inversion() {
        // uniaxial stretch 1.1 along x: E11 = (1.21 − 1)/2 = 0.105, det F = 1.1
        let j = [[1.1, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let (det, e) = deformation_at(&j, &I);
        assert!((det - 1.1).abs() < 1e-15 && (e - 0.105).abs() < 1e-15, "{det} {e}");
        // a rigid rotation by 0.7 rad on a rotated reference: no strain, det F = 1
        let (c, s) = (0.7f64.cos(), 0.7f64.sin());
        let j0 = [[0.8, -0.6, 0.0], [0.6, 0.8, 0.0], [0.0, 0.0, 2.0]];
        let r = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
        let j: [[f64; 3]; 3] =
            std::array::from_fn(|a| std::array::from_fn(|b| (0..3).map(|k| r[a][k] * j0[k][b]).sum()));
        let (det, e) = deformation_at(&j, &j0);
        assert!((det - 1.0).abs() < 1e-14 && e < 1e-14, "{det} {e}");
        // compressed through zero length along x: det F < 0
        let j = [[-0.3, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        assert!(deformation_at(&j, &I).0 < 0.0);
    }

    #[test]
    fn shear_strain_principal_value() {
        // simple shear γ: C = [[1, γ], [γ, 1 + γ²]], principal E = (γ² ± γ √(γ² + 4)) / 4
        let g = 0.3;
        let j = [[1.0, g, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let expected = (g * g + g * (g * g + 4.0f64).sqrt()) / 4.0;
        let (_, e) = deformation_at(&j, &I);
        assert!((e - expected).abs() < 1e-14, "{e} vs {expected}");
    }

    /// The per-step check forms det F alone: the same bits as the full evaluation, NaN on a singular reference.
    #[test]
    fn det_alone_equals_the_full_evaluation() {
        let (c, s) = (0.3f64.cos(), 0.3f64.sin());
        let cases = [
            ([[1.1, 0.2, 0.0], [0.1, 0.9, 0.3], [0.0, 0.0, 1.0]], I),
            ([[c, -s, 0.1], [s, c, 0.0], [0.0, 0.2, 1.7]], [[0.8, -0.6, 0.0], [0.6, 0.8, 0.0], [0.0, 0.0, 2.0]]),
            ([[-0.3, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], I),
        ];
        for (j, j0) in cases {
            assert_eq!(det_ratio(&j, &j0).to_bits(), deformation_at(&j, &j0).0.to_bits());
        }
        let singular = [[1.0, 2.0, 0.0], [2.0, 4.0, 0.0], [0.0, 0.0, 1.0]];
        assert!(det_ratio(&I, &singular).is_nan() && deformation_at(&I, &singular).0.is_nan());
    }
}
