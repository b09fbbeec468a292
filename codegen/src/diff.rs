//! Symbolic differentiation on the DAG (forward mode).
//!
//! One pass per input variable walks the nodes reachable from the roots in ascending id order (a
//! topological order, so no recursion) and builds each node's derivative from its children's, memoised in a
//! per-pass vector. A node none of whose children depends on the input gets a zero derivative without any
//! work, so a pass costs O(reachable nodes) plus the size of the derivative it creates. Derivatives are
//! built with the simplifying builders of [`Graph`], so they share structure with the original expression
//! and with each other.

use crate::expr::{ExprId, Graph, Node, ONE_THIRD_BITS};

/// `d roots / d Input(wrt)`, as new graph nodes (zero for roots that do not depend on the input).
pub fn derivative(g: &mut Graph, roots: &[ExprId], wrt: usize) -> Vec<ExprId> {
    let reach = g.reachable(roots);
    let d = forward(g, &reach, wrt);
    let zero = g.zero();
    roots.iter().map(|r| d[r.index()].unwrap_or(zero)).collect()
}

/// Full Jacobian: `[i][j] = d outputs[i] / d Input(j)` for `j < n_inputs`; one forward pass per input.
pub fn jacobian(g: &mut Graph, outputs: &[ExprId], n_inputs: usize) -> Vec<Vec<ExprId>> {
    let reach = g.reachable(outputs);
    let zero = g.zero();
    let mut rows = vec![Vec::with_capacity(n_inputs); outputs.len()];
    for j in 0..n_inputs {
        let d = forward(g, &reach, j);
        for (row, out) in rows.iter_mut().zip(outputs) {
            row.push(d[out.index()].unwrap_or(zero));
        }
    }
    rows
}

/// Upper triangle of the Jacobian (entries `j >= i`, diagonal included), the others `None` — for Jacobians
/// known to be symmetric. Pass `j` only visits the cone of `outputs[..=j]`.
pub fn jacobian_upper(g: &mut Graph, outputs: &[ExprId], n_inputs: usize) -> Vec<Vec<Option<ExprId>>> {
    let zero = g.zero();
    let mut rows = vec![vec![None; n_inputs]; outputs.len()];
    for j in 0..n_inputs {
        let needed = &outputs[..outputs.len().min(j + 1)];
        if needed.is_empty() {
            continue;
        }
        let reach = g.reachable(needed);
        let d = forward(g, &reach, j);
        for (i, out) in needed.iter().enumerate() {
            rows[i][j] = Some(d[out.index()].unwrap_or(zero));
        }
    }
    rows
}

/// Derivatives w.r.t. `Input(wrt)` of every node marked in `reach`; `None` means identically zero.
/// Only ids below `reach.len()` are visited, so nodes created during the pass are never revisited.
fn forward(g: &mut Graph, reach: &[bool], wrt: usize) -> Vec<Option<ExprId>> {
    let mut d: Vec<Option<ExprId>> = vec![None; reach.len()];
    for i in 0..reach.len() {
        if !reach[i] {
            continue;
        }
        let id = ExprId(i as u32);
        let node = g.node(id);
        let di = match node {
            Node::Input(k) => (*k as usize == wrt).then(|| g.one()),
            Node::Const(_) | Node::Param(_) => None,
            _ if node.children().iter().all(|c| d[c.index()].is_none()) => None,
            _ => {
                let node = node.clone();
                let r = rule(g, id, &node, &d);
                (g.as_constant(r) != Some(0.0)).then_some(r)
            }
        };
        d[i] = di;
    }
    d
}

/// The chain rule for one node with at least one child of non-zero derivative.
fn rule(g: &mut Graph, id: ExprId, node: &Node, d: &[Option<ExprId>]) -> ExprId {
    let dx = |x: &ExprId| d[x.index()];
    match node {
        Node::Add(ops) => {
            let terms: Vec<ExprId> = ops.iter().filter_map(dx).collect();
            g.sum(&terms)
        }
        Node::Mul(ops) => {
            // Σ_i f_i' Π_{j≠i} f_j over the factors with a non-zero derivative.
            let mut terms = Vec::new();
            let mut factors = Vec::with_capacity(ops.len());
            for (i, f) in ops.iter().enumerate() {
                if let Some(df) = dx(f) {
                    factors.clear();
                    factors.extend(ops.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, &o)| o));
                    factors.push(df);
                    terms.push(g.product(&factors));
                }
            }
            g.sum(&terms)
        }
        &Node::Pow(x, n) => {
            let (c, p, dx) = (g.constant(f64::from(n)), g.powi(x, n - 1), derivative_of(d, x));
            g.product(&[c, p, dx])
        }
        &Node::Powf(x, bits) => {
            let e = f64::from_bits(bits);
            // The cube root's x^(−2/3) must be exactly −2/3 (1/3 − 1 rounds differently), so that it becomes a
            // power of the same cube root instead of a `powf` of its own.
            let lower = if bits == ONE_THIRD_BITS { -2.0 / 3.0 } else { e - 1.0 };
            let (c, p, dx) = (g.constant(e), g.powf(x, lower), derivative_of(d, x));
            g.product(&[c, p, dx])
        }
        &Node::Sqrt(x) => {
            let (half, inv, dx) = (g.constant(0.5), g.powi(id, -1), derivative_of(d, x));
            g.product(&[half, inv, dx])
        }
        &Node::Ln(x) => {
            let inv = g.powi(x, -1);
            g.product(&[inv, derivative_of(d, x)])
        }
        &Node::Exp(x) => g.product(&[id, derivative_of(d, x)]),
        Node::Const(_) | Node::Input(_) | Node::Param(_) => unreachable!("leaves are handled by forward()"),
    }
}

/// The derivative of the single child of a unary node; `forward` only calls `rule` when it is non-zero.
fn derivative_of(d: &[Option<ExprId>], x: ExprId) -> ExprId {
    d[x.index()].expect("rule() is only called when a child has a non-zero derivative")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elementary_rules() {
        let mut g = Graph::new();
        let x = g.input(0);
        let y = g.input(1);
        let p = g.param(0);
        let x3 = g.powi(x, 3);
        let xy = g.mul(x, y);
        let px = g.mul(p, x);
        let d = derivative(&mut g, &[x3, xy, p, y, px], 0);
        let three = g.constant(3.0);
        let x2 = g.powi(x, 2);
        assert_eq!(d[0], g.mul(three, x2));
        assert_eq!(d[1], y);
        assert_eq!(d[2], g.zero());
        assert_eq!(d[3], g.zero());
        assert_eq!(d[4], p);
        let l = g.ln(x);
        let dl = derivative(&mut g, &[l], 0);
        assert_eq!(dl[0], g.powi(x, -1));
        // d∛x/dx = ⅓ (∛x)⁻²: a power of the same cube root, no second root.
        let cb = g.powf(x, 1.0 / 3.0);
        let dc = derivative(&mut g, &[cb], 0);
        let inv_sq = g.powi(cb, -2);
        assert_eq!(dc[0], g.scale(1.0 / 3.0, inv_sq));
    }

    #[test]
    fn upper_jacobian_has_only_upper_entries() {
        let mut g = Graph::new();
        let x = g.input(0);
        let y = g.input(1);
        let xy = g.mul(x, y);
        let x2 = g.mul(x, x);
        let k = jacobian_upper(&mut g, &[x2, xy], 2);
        assert!(k[0][0].is_some() && k[0][1].is_some() && k[1][0].is_none() && k[1][1].is_some());
        assert_eq!(k[0][1], Some(g.zero()));
        assert_eq!(k[1][1], Some(x));
    }
}
