//! The C0 column transform: where a region's element coordinates come from, and how its element-sized force
//! and tangent reach the kernel's inputs.
//!
//! An ordinary kernel has one region (every layer of one element, coordinates = the inputs q). A C0 column
//! ([`crate::column`]) has one region per layer, each an element whose coordinates ê_k = T_k q are linear in
//! the column's independent coordinates; its contributions map back as Q_col = Σ_k T_kᵀ Q_k and
//! K_col = Σ_k T_kᵀ K_k T_k.

use super::continuum::packed_upper;
use crate::column::layer_coordinates;
use crate::element::Point;
use crate::expr::{ExprId, Graph};
use crate::spec::{Geometry, KernelSpec};

/// Each region's element coordinates (`coords`) and, on a general geometry, its reference coordinates e0
/// (`Param(prismatic_params + i)` in the inputs' layout, mapped like the inputs for a C0 column).
pub(super) fn region_coordinates(g: &mut Graph, spec: &KernelSpec) -> (Vec<Vec<ExprId>>, Option<Vec<Vec<ExprId>>>) {
    let n = spec.n_coords();
    let base = spec.prismatic_params();
    let input = |g: &mut Graph, i: usize| g.input(i);
    let reference = move |g: &mut Graph, i: usize| g.param(base + i);
    let map = |g: &mut Graph, leaf: &dyn Fn(&mut Graph, usize) -> ExprId| -> Vec<Vec<ExprId>> {
        match spec.column {
            None => {
                let e: Vec<ExprId> = (0..n).map(|i| leaf(g, i)).collect();
                vec![e; spec.layers]
            }
            Some(r) => layer_coordinates(g, spec, r, leaf),
        }
    };
    let coords = map(g, &input);
    let e0 = (spec.geometry == Geometry::General).then(|| map(g, &reference));
    (coords, e0)
}

/// The non-empty regions of `group` with their points, in order: the whole group (index 0), or (C0 column)
/// each layer's points (index = the layer).
pub(super) fn regions(spec: &KernelSpec, group: &[Point]) -> Vec<(usize, Vec<Point>)> {
    let count = if spec.column.is_some() { spec.layers } else { 1 };
    (0..count)
        .map(|layer| (layer, group.iter().filter(|p| spec.column.is_none() || p.layer == layer).copied().collect()))
        .filter(|(_, pts): &(usize, Vec<Point>)| !pts.is_empty())
        .collect()
}

/// Adds one region's element force `q_e` and (with `jacobian`) its full symmetric tangent `k_e` into the
/// kernel's `force` and packed upper triangle `upper`: directly, or (C0 column) as Tᵀ Q_e and Tᵀ K_e T with
/// T = ∂ê/∂q of the region's coordinates `coords` (linear, thickness-dependent).
#[allow(clippy::too_many_arguments)]
pub(super) fn add_region(
    g: &mut Graph,
    spec: &KernelSpec,
    coords: &[ExprId],
    q_e: &[ExprId],
    k_e: &[Vec<ExprId>],
    jacobian: bool,
    force: &mut [ExprId],
    upper: &mut [ExprId],
) {
    let n = spec.n_coords();
    let n_element = spec.element_coords();
    match spec.column {
        None => {
            for i in 0..n {
                force[i] = g.accumulate(force[i], q_e[i]);
                if jacobian {
                    for j in i..n {
                        let idx = packed_upper(n, i, j);
                        upper[idx] = g.accumulate(upper[idx], k_e[i][j]);
                    }
                }
            }
        }
        Some(_) => {
            // Q_col = Tᵀ Q_e and K_col = Tᵀ K_e T with T = ∂ê/∂q (linear, thickness-dependent).
            let t = crate::diff::jacobian(g, coords, n);
            for m in 0..n {
                let col: Vec<ExprId> = (0..n_element).map(|i| t[i][m]).collect();
                let v = g.dot(&col, q_e);
                force[m] = g.accumulate(force[m], v);
            }
            if jacobian {
                let kt: Vec<Vec<ExprId>> = (0..n_element)
                    .map(|i| {
                        (0..n)
                            .map(|m| {
                                let col: Vec<ExprId> = (0..n_element).map(|j| t[j][m]).collect();
                                g.dot(&k_e[i], &col)
                            })
                            .collect()
                    })
                    .collect();
                for m in 0..n {
                    let tm: Vec<ExprId> = (0..n_element).map(|i| t[i][m]).collect();
                    for mm in m..n {
                        let col: Vec<ExprId> = (0..n_element).map(|i| kt[i][mm]).collect();
                        let v = g.dot(&tm, &col);
                        let idx = packed_upper(n, m, mm);
                        upper[idx] = g.accumulate(upper[idx], v);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::{Element, Integration, Material};

    fn beam(layers: usize, column: Option<usize>) -> KernelSpec {
        KernelSpec {
            element: Element::Beam2D12,
            material: Material::SvkIsotropic,
            integration: Integration::Full,
            layers,
            geometry: Geometry::Prismatic,
            column,
        }
    }

    #[test]
    fn regions_are_the_element_or_each_layer() {
        let pts = crate::element::points(&beam(3, None));
        let whole = regions(&beam(3, None), &pts);
        assert_eq!(whole.len(), 1);
        assert_eq!((whole[0].0, whole[0].1.len()), (0, pts.len()));
        let layers = regions(&beam(3, Some(1)), &pts);
        assert_eq!(layers.iter().map(|(r, _)| *r).collect::<Vec<_>>(), [0, 1, 2]);
        assert!(layers.iter().all(|(r, pts)| pts.iter().all(|p| p.layer == *r)));
        assert_eq!(layers.iter().map(|(_, p)| p.len()).sum::<usize>(), pts.len());
        // Layers without points are no regions.
        let top: Vec<Point> = pts.iter().filter(|p| p.layer == 2).copied().collect();
        assert_eq!(regions(&beam(3, Some(1)), &top).len(), 1);
    }

    /// With ê = T q the mapped force and tangent are the q-derivatives of W = Q_e·ê + ½ êᵀ K_e ê at ê = 0:
    /// Tᵀ Q_e and Tᵀ K_e T, checked against differentiation on the DAG; without a column, Q_e and K_e.
    #[test]
    fn mapped_force_and_tangent_are_the_chain_rule() {
        for spec in [beam(2, None), beam(3, Some(1)), beam(4, Some(2))] {
            let (n, ne) = (spec.n_coords(), spec.element_coords());
            let mut g = Graph::new();
            let (coords, e0) = region_coordinates(&mut g, &spec);
            assert!(e0.is_none());
            let layer = spec.layers - 1;
            let q_e: Vec<ExprId> = (0..ne).map(|i| g.constant(0.3 + i as f64)).collect();
            let k_e: Vec<Vec<ExprId>> =
                (0..ne).map(|i| (0..ne).map(|j| g.constant(1.0 / (1 + i + j) as f64)).collect()).collect();
            let zero = g.zero();
            let (mut force, mut upper) = (vec![zero; n], vec![zero; n * (n + 1) / 2]);
            add_region(&mut g, &spec, &coords[layer], &q_e, &k_e, true, &mut force, &mut upper);
            let ke: Vec<ExprId> = (0..ne).map(|i| g.dot(&k_e[i], &coords[layer])).collect();
            let quadratic = g.dot(&coords[layer], &ke);
            let half = g.scale(0.5, quadratic);
            let linear = g.dot(&q_e, &coords[layer]);
            let w = g.add(linear, half);
            let dw = crate::diff::jacobian(&mut g, &[w], n).remove(0);
            let hessian = crate::diff::jacobian(&mut g, &dw, n);
            let params: Vec<f64> = (0..spec.n_params()).map(|i| 0.1 + 0.05 * i as f64).collect();
            let zeros = vec![0.0; n];
            let (got, want) = (g.eval(&force, &zeros, &params), g.eval(&dw, &zeros, &params));
            for m in 0..n {
                assert!(
                    (got[m] - want[m]).abs() <= 1e-12 * (1.0 + want[m].abs()),
                    "{spec}: Q[{m}] {} vs {}",
                    got[m],
                    want[m]
                );
            }
            for m in 0..n {
                for mm in m..n {
                    let (a, b) = (
                        g.eval(&[upper[packed_upper(n, m, mm)]], &zeros, &params)[0],
                        g.eval(&[hessian[m][mm]], &zeros, &params)[0],
                    );
                    assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{spec}: K[{m}][{mm}] {a} vs {b}");
                }
            }
        }
    }
}
