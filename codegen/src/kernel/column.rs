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
