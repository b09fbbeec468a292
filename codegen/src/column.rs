//! Connection type 1 with C0 continuity: a column of L layer elements tied at their interfaces, expressed in
//! the column's independent coordinates, so the generated kernel returns the column's force and Jacobian
//! directly (no raw-space assembly, no global elimination of the ties).
//!
//! Beam2D12 column inputs, node-major (A then B), per node: the reference surface's r, r_x, r_y (the field of
//! layer R at y = 0), then r_y of every other layer in ascending order — 6 + 2(L − 1) per node.
//!
//! Each layer k is written in the laminate's y (its field r_k(x, y) = â_k(x) + y b_k(ξ) is linear in y), with
//! ê_k = [â^A, â_x^A, r_y,k^A, â^B, â_x^B, r_y,k^B]. Equal position and r_x at the interface y_i between layers
//! k and k+1 at both ends give the recursion (Δr_y = r_y^B − r_y^A)
//! â_{k+1} = â_k + y_i (r_y,k − r_y,k+1),   â_{k+1,x} = â_{k,x} + y_i (Δr_y,k − Δr_y,k+1)/l,
//! and the same downwards from R. With C1 (all r_y equal) every ê_k equals the reference element: the
//! multi-layer material kernel.

use crate::expr::{ExprId, Graph};
use crate::spec::{Element, HEAD_PARAMS, KernelSpec};

/// Independent coordinates of a C0 column.
pub fn column_coords(spec: &KernelSpec) -> usize {
    assert_eq!(spec.element, Element::Beam2D12, "C0 column kernels exist for Beam2D12 only (the catalogue checks)");
    ancf_spec::column_coords(spec.layers)
}

/// Each layer's element coordinates (in the laminate's y) as linear expressions of the column coordinates
/// `leaf(g, i)`: the kernel inputs, or (general geometry) the column's reference coordinates among the
/// parameters, which map to each layer's reference the same way.
pub fn layer_coordinates(
    g: &mut Graph,
    spec: &KernelSpec,
    reference: usize,
    leaf: &dyn Fn(&mut Graph, usize) -> ExprId,
) -> Vec<Vec<ExprId>> {
    assert_eq!(spec.element, Element::Beam2D12, "C0 column kernels exist for Beam2D12 only (the catalogue checks)");
    let layers = spec.layers;
    let per_node = 6 + 2 * (layers - 1);
    let input = |g: &mut Graph, node: usize, slot: usize, c: usize| leaf(g, node * per_node + 2 * slot + c);
    let inv_l = {
        let l = g.param(0);
        g.powi(l, -1)
    };
    let bound =
        |g: &mut Graph, layer: usize, top: bool| g.param(HEAD_PARAMS + layer * spec.layer_params() + top as usize);
    // r_y[k][node][c]
    let ry: Vec<Vec<Vec<ExprId>>> = (0..layers)
        .map(|k| {
            let slot = match k.cmp(&reference) {
                std::cmp::Ordering::Equal => 2,
                std::cmp::Ordering::Less => 3 + k,
                std::cmp::Ordering::Greater => 2 + k,
            };
            (0..2).map(|node| (0..2).map(|c| input(g, node, slot, c)).collect()).collect()
        })
        .collect();
    let mut a: Vec<Vec<Vec<ExprId>>> = vec![Vec::new(); layers];
    let mut ax: Vec<Vec<Vec<ExprId>>> = vec![Vec::new(); layers];
    a[reference] = (0..2).map(|node| (0..2).map(|c| input(g, node, 0, c)).collect()).collect();
    ax[reference] = (0..2).map(|node| (0..2).map(|c| input(g, node, 1, c)).collect()).collect();
    // Step from layer `from` to its neighbour `to` across the interface at y_i.
    let step = |g: &mut Graph,
                a: &mut Vec<Vec<Vec<ExprId>>>,
                ax: &mut Vec<Vec<Vec<ExprId>>>,
                from: usize,
                to: usize,
                yi: ExprId| {
        let mut na = vec![vec![g.zero(); 2]; 2];
        let mut nax = vec![vec![g.zero(); 2]; 2];
        for c in 0..2 {
            let d_from = g.sub(ry[from][1][c], ry[from][0][c]);
            let d_to = g.sub(ry[to][1][c], ry[to][0][c]);
            let dd = g.sub(d_from, d_to);
            let slope = g.product(&[yi, inv_l, dd]);
            for node in 0..2 {
                let jump = g.sub(ry[from][node][c], ry[to][node][c]);
                let t = g.mul(yi, jump);
                na[node][c] = g.add(a[from][node][c], t);
                nax[node][c] = g.add(ax[from][node][c], slope);
            }
        }
        a[to] = na;
        ax[to] = nax;
    };
    for k in reference..layers - 1 {
        let yi = bound(g, k, true);
        step(g, &mut a, &mut ax, k, k + 1, yi);
    }
    for k in (1..=reference).rev() {
        let yi = bound(g, k, false);
        step(g, &mut a, &mut ax, k, k - 1, yi);
    }
    (0..layers)
        .map(|k| {
            let mut e = Vec::with_capacity(12);
            for node in 0..2 {
                e.extend_from_slice(&a[k][node]);
                e.extend_from_slice(&ax[k][node]);
                e.extend_from_slice(&ry[k][node]);
            }
            e
        })
        .collect()
}
