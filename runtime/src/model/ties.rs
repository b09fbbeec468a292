//! Layer ties, assembly conditions and supports as linear constraint rows built by evaluating shape functions
//! (ARCHITECTURE.md §7.1): every such equation is r_{i,β}(P) − r_{j,β}(P) = 0 (or r_{i,β}(P) = value for a support)
//! with r_{α,β}(P) = S_{α,β}(P) e_α, β = value, ∂x, ∂y or ∂z.
//!
//! Nothing here knows a particular element: a field provides its [`Shape`] (number of shape functions, spatial
//! dimension, shape values and derivatives at a local point) and the raw coordinate index of each of its
//! coordinates; [`tie`], [`hold`] and [`evaluate`] do the rest. The element's coordinates are
//! blocks of `dim` numbers per shape function, block k at local positions `dim·k .. dim·k + dim`
//! (e.g. Beam2D12: 6 blocks r^A, r_x^A, r_y^A, r^B, r_x^B, r_y^B of 2 components).
//!
//! Which derivatives a tie equates is [`interface_derivatives`]: C0 = position and the interface-tangent
//! gradients, C1 = C0 plus the normal (stacking-direction) gradient.
//!
//! The body that places these rows for every layout is [`super::Body`].

use crate::constraints::{ConstraintRow, canonical_terms};
use crate::element::{Derivative, Shape};

/// Continuity between neighbouring layers (ARCHITECTURE.md §7.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Continuity {
    /// Equal position and interface-tangent gradients: no gap, each layer keeps its own normal gradient.
    C0,
    /// C0 plus equal normal gradient: the laminate has the coordinates of one layer.
    C1,
}

/// How multi-layer elements form a body (paper's Fig. 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Connection {
    /// Element columns whose layers are tied at the interface points; columns joined at the reference surface.
    Type1,
    /// Every layer an ordinary mesh with shared nodes; layers tied at every interface node.
    Type2,
}

/// The derivatives a layer tie equates for `continuity`: position, the interface tangents, and for C1 the
/// normal gradient (Beam2D12: C0 = r, r_x; C1 = r, r_x, r_y).
pub fn interface_derivatives(shape: &dyn Shape, continuity: Continuity) -> Vec<Derivative> {
    let mut d = vec![Derivative::Value];
    d.extend_from_slice(shape.tangents());
    if continuity == Continuity::C1 {
        d.push(shape.normal());
    }
    d
}

/// A material point of one element: its shape functions, the raw coordinate index of each element coordinate
/// (local order, `n_shape · dim` entries) and the local point.
#[derive(Clone, Copy)]
pub struct ElementPoint<'a> {
    /// Shape functions of the element.
    pub shape: &'a dyn Shape,
    /// Raw coordinate index of each element coordinate.
    pub dofs: &'a [usize],
    /// Local point in the element's own coordinates.
    pub point: &'a [f64],
}

const COMPONENTS: [&str; 3] = ["x", "y", "z"];

impl ElementPoint<'_> {
    /// Sparse coefficient rows of component c of r_β(P) = Σ_k S_{k,β}(P) e_{dim·k + c}: one row per component.
    /// Exact zeros are left out.
    pub fn rows(&self, derivative: Derivative) -> Vec<Vec<(usize, f64)>> {
        let s = self.shape.shape(self.point, derivative);
        let dim = self.shape.dim();
        (0..dim)
            .map(|c| {
                s.iter()
                    .enumerate()
                    .filter(|(_, v)| **v != 0.0)
                    .filter_map(|(k, &v)| self.dofs.get(dim * k + c).map(|&d| (d, v)))
                    .collect()
            })
            .collect()
    }
}

/// Rows r_β(a) − r_β(b) = 0, one per spatial component, labelled `"{label}, {β}.{component}"`
/// (e.g. `tie layers 0/1, column 3, end A, r_x.y`).
pub fn tie(a: &ElementPoint<'_>, b: &ElementPoint<'_>, derivative: Derivative, label: &str) -> Vec<ConstraintRow> {
    a.rows(derivative)
        .into_iter()
        .zip(b.rows(derivative))
        .enumerate()
        .map(|(c, (ra, rb))| {
            let terms = canonical_terms(ra.into_iter().chain(rb.into_iter().map(|(i, v)| (i, -v))).collect());
            ConstraintRow { terms, rhs: 0.0, label: format!("{label}, {}.{}", derivative.name(), COMPONENTS[c]) }
        })
        .collect()
}

/// Rows r_β(p) = value (a support or a prescribed state), labelled like [`tie`].
pub fn hold(p: &ElementPoint<'_>, derivative: Derivative, value: &[f64], label: &str) -> Vec<ConstraintRow> {
    p.rows(derivative)
        .into_iter()
        .enumerate()
        .map(|(c, terms)| ConstraintRow {
            terms: canonical_terms(terms),
            rhs: value.get(c).copied().unwrap_or(0.0),
            label: format!("{label}, {}.{}", derivative.name(), COMPONENTS[c]),
        })
        .collect()
}

/// The unit vector along axis `c` (0 = x, 1 = y, 2 = z).
pub fn axis_unit<const N: usize>(c: usize) -> [f64; N] {
    std::array::from_fn(|k| f64::from(k == c))
}

/// The axis `d` lies along if it is exactly a unit axis vector ([`axis_unit`]), else `None`.
pub fn axis_of(d: &[f64; 3]) -> Option<usize> {
    (0..3).find(|&c| *d == axis_unit::<3>(c))
}

/// Rows d·r_β(p) = d·value for each unit direction d in `directions` (a support along directions that are not
/// the global axes, e.g. a curved plate edge's normal). An axis direction gives exactly [`hold`]'s row of that
/// component.
pub fn hold_along(
    p: &ElementPoint<'_>,
    derivative: Derivative,
    value: &[f64],
    directions: &[[f64; 3]],
    label: &str,
) -> Vec<ConstraintRow> {
    let rows = p.rows(derivative);
    let component = |c: usize| value.get(c).copied().unwrap_or(0.0);
    directions
        .iter()
        .map(|d| match axis_of(d).filter(|&c| c < rows.len()) {
            Some(c) => ConstraintRow {
                terms: canonical_terms(rows[c].clone()),
                rhs: component(c),
                label: format!("{label}, {}.{}", derivative.name(), COMPONENTS[c]),
            },
            None => ConstraintRow {
                terms: canonical_terms(
                    rows.iter().enumerate().flat_map(|(c, row)| row.iter().map(move |&(i, v)| (i, d[c] * v))).collect(),
                ),
                rhs: (0..rows.len()).map(|c| d[c] * component(c)).sum(),
                label: format!("{label}, [{:.6}, {:.6}, {:.6}]·{}", d[0], d[1], d[2], derivative.name()),
            },
        })
        .collect()
}

/// r_β(p) for raw coordinates `e` (indices out of range count as 0).
pub fn evaluate(p: &ElementPoint<'_>, derivative: Derivative, e: &[f64]) -> Vec<f64> {
    p.rows(derivative).iter().map(|row| row.iter().map(|&(i, v)| v * e.get(i).copied().unwrap_or(0.0)).sum()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::{Beam2d12, Beam3d24, Plate48, beam2d12, beam3d24, plate48};

    #[test]
    fn rows_reproduce_the_element_field() {
        let l = 0.4;
        let shape = Beam2d12 { length: l, width: 1.0 };
        let e: Vec<f64> = (0..12).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut local = [0.0; 12];
        local.copy_from_slice(&e);
        let dofs: Vec<usize> = (0..12).collect();
        let (xi, y) = (0.3, 0.02);
        let p = ElementPoint { shape: &shape, dofs: &dofs, point: &[xi, y] };
        let r = beam2d12::position(&local, xi, y, l);
        let (rx, ry) = beam2d12::gradients(&local, xi, y, l);
        for (d, want) in [(Derivative::Value, r), (Derivative::Dx, rx), (Derivative::Dy, ry)] {
            let got = evaluate(&p, d, &e);
            assert!((got[0] - want[0]).abs() < 1e-15 && (got[1] - want[1]).abs() < 1e-15);
        }
    }

    /// Coordinates of a deformed element: smooth, non-symmetric values.
    fn deformed(n: usize) -> Vec<f64> {
        (0..n).map(|i| (i as f64 * 0.37).sin() + 0.1 * i as f64).collect()
    }

    fn assert_close(got: &[f64], want: &[f64; 3], what: &str) {
        for c in 0..3 {
            assert!((got[c] - want[c]).abs() < 1e-13 * (1.0 + want[c].abs()), "{what}.{c}: {got:?} vs {want:?}");
        }
    }

    #[test]
    fn beam3d24_rows_reproduce_the_element_field() {
        let l = 0.4;
        let shape = Beam3d24 { length: l, width: 1.0 };
        let e = deformed(24);
        let mut local = [0.0; 24];
        local.copy_from_slice(&e);
        let dofs: Vec<usize> = (0..24).collect();
        let (xi, y, z) = (0.3, 0.02, -0.015);
        let p = ElementPoint { shape: &shape, dofs: &dofs, point: &[xi, y, z] };
        let r = beam3d24::position(&local, xi, y, z, l);
        let [rx, ry, rz] = beam3d24::gradients(&local, xi, y, z, l);
        for (d, want) in [(Derivative::Value, r), (Derivative::Dx, rx), (Derivative::Dy, ry), (Derivative::Dz, rz)] {
            assert_close(&evaluate(&p, d, &e), &want, d.name());
        }
        assert_eq!(
            interface_derivatives(&shape, Continuity::C0),
            vec![Derivative::Value, Derivative::Dx, Derivative::Dz]
        );
        assert_eq!(interface_derivatives(&shape, Continuity::C1).last(), Some(&Derivative::Dy));
    }

    #[test]
    fn plate48_rows_reproduce_the_element_field() {
        let (a, b) = (0.4, 0.25);
        let shape = Plate48 { a, b };
        let e = deformed(48);
        let dofs: Vec<usize> = (0..48).collect();
        let (xi, eta, z) = (0.3, 0.8, 0.004);
        let p = ElementPoint { shape: &shape, dofs: &dofs, point: &[xi, eta, z] };
        let r = plate48::position(&e, xi, eta, z, a, b);
        let [rx, ry, rz] = plate48::gradients(&e, xi, eta, z, a, b);
        for (d, want) in [(Derivative::Value, r), (Derivative::Dx, rx), (Derivative::Dy, ry), (Derivative::Dz, rz)] {
            assert_close(&evaluate(&p, d, &e), &want, d.name());
        }
        assert_eq!(
            interface_derivatives(&shape, Continuity::C0),
            vec![Derivative::Value, Derivative::Dx, Derivative::Dy]
        );
        assert_eq!(interface_derivatives(&shape, Continuity::C1).last(), Some(&Derivative::Dz));
    }

    #[test]
    fn tie_labels_and_shared_coordinates() {
        let shape = Beam2d12 { length: 1.0, width: 1.0 };
        let a: Vec<usize> = (0..12).collect();
        let b: Vec<usize> = (6..18).collect(); // shares node B of `a` as its node A
        let pa = ElementPoint { shape: &shape, dofs: &a, point: &[1.0, 0.0] };
        let pb = ElementPoint { shape: &shape, dofs: &b, point: &[0.0, 0.0] };
        let rows = tie(&pa, &pb, Derivative::Value, "join");
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[1].label, "join, r.y");
        // the same coordinate on both sides cancels: an empty (trivially redundant) row
        assert!(rows.iter().all(|r| r.terms.is_empty()));
        assert_eq!(interface_derivatives(&shape, Continuity::C0), vec![Derivative::Value, Derivative::Dx]);
        assert_eq!(interface_derivatives(&shape, Continuity::C1).len(), 3);
    }
}
