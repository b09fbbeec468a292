//! Rank-revealing sparse elimination of linear constraints: C e = c  →  e = T q + e_p.
//!
//! Rows are processed one by one in the order given. Each incoming row is rewritten in terms of the coordinates
//! that are still independent (already eliminated coordinates are substituted). What remains decides:
//!
//! * every remaining coefficient ≤ `tol · scale` and the residual right-hand side ≤ `tol · scale_c` → the row is
//!   **redundant** (a consistent repetition or combination of earlier rows): dropped and counted;
//! * every remaining coefficient ≤ `tol · scale`, residual larger → **conflicting**:
//!   [`Error::ConflictingConstraints`] naming the row;
//! * otherwise one coordinate becomes **dependent**: threshold partial pivoting, among the coefficients within a
//!   factor 10 of the largest (or any, for a coordinate only this row references) the coordinate that the fewest
//!   rows reference (then the fewest later rows, the largest |coefficient|, the smallest raw index;
//!   deterministic; keeps T sparse for chains of ties, see `add_row`).
//!
//! `scale` is the row's largest |coefficient|, including the magnitudes of the terms brought in by substitution;
//! `scale_c` is the largest of |c_i| and the substituted constants' contributions, where a substituted constant
//! carries the magnitude of the right-hand sides it was built from (so a residual that is the round-off of
//! cancelling reference coordinates, e.g. −0.009 + 0.001 + 0.008, is redundant, not conflicting). The
//! independent coordinates (never pivots) are numbered in increasing raw index and form q.
//!
//! Cost: dependent expressions are stored lazily (in terms of coordinates independent *when the pivot was made*)
//! and brought up to date on demand with path compression, then once more at the end in reverse pivot order.
//! An eager update of every expression on each new pivot would be O(n²) for a chain of ties
//! e_{i+1} − e_i = 0 (each new pivot rewrites all earlier ones); the lazy form keeps chain-like structures
//! (layer ties, assembly conditions) near-linear: 10⁵ chained coordinates eliminate in milliseconds.

use crate::error::Error;

/// Default rank tolerance of [`eliminate`]: a substituted coefficient is zero when it is at most
/// `1e-10 ×` the row's largest |coefficient| (and likewise for the right-hand side residual).
pub const DEFAULT_TOLERANCE: f64 = 1e-10;

/// Threshold of the pivot choice: a coefficient within this factor of the row's largest remaining one may be the
/// pivot (sparse LU practice; bounds the growth of T's entries per elimination step by 1 + 1/threshold).
const PIVOT_THRESHOLD: f64 = 0.1;

/// One linear equation Σ a_k e_k = rhs over raw coordinates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ConstraintRow {
    /// Sparse coefficients (raw coordinate index, a_k); repeated indices are summed.
    pub terms: Vec<(usize, f64)>,
    /// Right-hand side c.
    pub rhs: f64,
    /// Where the row comes from, e.g. `support x=0: node 0 r_x.y` or `tie layer 1/2, element 3, end A, r_y.x`;
    /// used in error messages and redundancy reports.
    pub label: String,
}

/// The set of linear constraints C e = c of a model (supports, layer ties, assembly conditions).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LinearConstraints {
    /// The rows, in the order they are eliminated (which decides which duplicate is reported as redundant).
    pub rows: Vec<ConstraintRow>,
}

impl LinearConstraints {
    /// Appends a row.
    pub fn push(&mut self, row: ConstraintRow) {
        self.rows.push(row);
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// Appends e_coord = value (a support / prescribed coordinate).
    pub fn fix(&mut self, coord: usize, value: f64, label: impl Into<String>) {
        self.rows.push(ConstraintRow { terms: vec![(coord, 1.0)], rhs: value, label: label.into() });
    }
}

/// Result of [`eliminate`]: e = T q + e_p with T sparse (n_raw × n_reduced), stored by raw row.
#[derive(Clone, Debug)]
pub struct Reduction {
    n_raw: usize,
    rows: usize,
    redundant_labels: Vec<String>,
    /// Input indices of the redundant rows (increasing), parallel to `redundant_labels`.
    redundant_rows: Vec<usize>,
    /// Raw index of each reduced coordinate q_j (increasing).
    independent: Vec<usize>,
    /// CSR of T by raw row: row i has entries `row_ptr[i]..row_ptr[i+1]`, columns sorted.
    row_ptr: Vec<usize>,
    entries: Vec<(usize, f64)>,
    particular: Vec<f64>,
}

impl Reduction {
    /// Number of raw coordinates (length of e).
    pub fn n_raw(&self) -> usize {
        self.n_raw
    }

    /// Number of independent coordinates (length of q).
    pub fn n_reduced(&self) -> usize {
        self.independent.len()
    }

    /// Number of constraint rows given to [`eliminate`].
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of consistent rows that were dropped as redundant; `rows() − redundant()` is the rank of C.
    pub fn redundant(&self) -> usize {
        self.redundant_labels.len()
    }

    /// Labels of the redundant rows, in input order (to tell the user which conditions were superfluous).
    pub fn redundant_labels(&self) -> &[String] {
        &self.redundant_labels
    }

    /// Indices (into the rows given to [`eliminate`], increasing) of the redundant rows, parallel to
    /// [`redundant_labels`](Self::redundant_labels). The other rows are linearly independent (they have full rank
    /// `rows() − redundant()`), and their matrix restricted to the dependent (non-independent) raw coordinates is
    /// square and nonsingular: the elimination made one pivot per independent row.
    pub fn redundant_rows(&self) -> &[usize] {
        &self.redundant_rows
    }

    /// Raw index of each reduced coordinate: q_j is the raw coordinate `independent()[j]`.
    pub fn independent(&self) -> &[usize] {
        &self.independent
    }

    /// Sparse row i of T: e_i = Σ_j T_ij q_j + e_p\[i\], entries (j, T_ij) with j increasing. An independent
    /// coordinate has the single entry (its q index, 1.0); a fully prescribed one has none.
    ///
    /// Panics if `i ≥ n_raw()` (a caller bug, not user input).
    pub fn raw_row(&self, i: usize) -> &[(usize, f64)] {
        &self.entries[self.row_ptr[i]..self.row_ptr[i + 1]]
    }

    /// Particular part e_p (zero for independent coordinates), length `n_raw()`.
    pub fn particular(&self) -> &[f64] {
        &self.particular
    }

    /// Number of nonzeros of T.
    pub fn nnz(&self) -> usize {
        self.entries.len()
    }

    /// e = T q + e_p.
    pub fn expand(&self, q: &[f64]) -> Vec<f64> {
        let mut e = vec![0.0; self.n_raw];
        self.expand_into(q, &mut e);
        e
    }

    /// e = T q + e_p into a caller-owned buffer (no allocation; for Newton loops).
    ///
    /// Panics if `q.len() != n_reduced()` or `e.len() != n_raw()`.
    pub fn expand_into(&self, q: &[f64], e: &mut [f64]) {
        assert_eq!(q.len(), self.n_reduced(), "expand: q has the wrong length");
        assert_eq!(e.len(), self.n_raw, "expand: e has the wrong length");
        for (i, ei) in e.iter_mut().enumerate() {
            let mut s = self.particular[i];
            for &(j, t) in self.raw_row(i) {
                s += t * q[j];
            }
            *ei = s;
        }
    }

    /// Tᵀ v: reduces a raw generalized force (virtual work δeᵀ v = δqᵀ Tᵀ v).
    ///
    /// Panics if `raw.len() != n_raw()`.
    pub fn reduce(&self, raw: &[f64]) -> Vec<f64> {
        assert_eq!(raw.len(), self.n_raw, "reduce: vector has the wrong length");
        let mut out = vec![0.0; self.n_reduced()];
        for (i, &v) in raw.iter().enumerate() {
            if v != 0.0 {
                for &(j, t) in self.raw_row(i) {
                    out[j] += t * v;
                }
            }
        }
        out
    }

    /// A q with T q + e_p = e, for an e that satisfies the constraints (e.g. the reference configuration): the
    /// independent raw coordinates are read directly. For an e that violates the constraints this is still the
    /// q that keeps e's independent coordinates, and `expand` returns the nearest admissible configuration in
    /// that sense (dependent coordinates recomputed).
    ///
    /// Panics if `e.len() != n_raw()`.
    pub fn project(&self, e: &[f64]) -> Vec<f64> {
        assert_eq!(e.len(), self.n_raw, "project: e has the wrong length");
        self.independent.iter().map(|&i| e[i]).collect()
    }
}

/// Sparse accumulator over raw coordinates: values, largest contribution magnitude (for cancellation), and the
/// list of touched indices. Cleared in O(touched).
struct Accumulator {
    val: Vec<f64>,
    mag: Vec<f64>,
    stamp: Vec<u32>,
    current: u32,
    touched: Vec<usize>,
}

impl Accumulator {
    fn new(n: usize) -> Self {
        Self { val: vec![0.0; n], mag: vec![0.0; n], stamp: vec![0; n], current: 1, touched: Vec::new() }
    }

    fn clear(&mut self) {
        self.touched.clear();
        if self.current == u32::MAX {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.current = 0;
        }
        self.current += 1;
    }

    #[inline]
    fn add(&mut self, j: usize, v: f64) {
        if self.stamp[j] != self.current {
            self.stamp[j] = self.current;
            self.val[j] = 0.0;
            self.mag[j] = 0.0;
            self.touched.push(j);
        }
        self.val[j] += v;
        self.mag[j] = self.mag[j].max(v.abs());
    }

    /// Touched entries that survived cancellation (|value| above round-off of its largest contribution),
    /// sorted by index.
    fn drain_sorted(&mut self, out: &mut Vec<(usize, f64)>) {
        out.clear();
        self.touched.sort_unstable();
        for &j in &self.touched {
            let v = self.val[j];
            if v != 0.0 && v.abs() > 8.0 * f64::EPSILON * self.mag[j] {
                out.push((j, v));
            }
        }
    }
}

/// e_d = Σ a_j e_j + b of a dependent coordinate.
#[derive(Clone, Default)]
struct Expr {
    terms: Vec<(usize, f64)>,
    constant: f64,
    /// Largest magnitude of the right-hand-side contributions `constant` was summed from (≥ |constant|).
    magnitude: f64,
}

struct Eliminator {
    is_dep: Vec<bool>,
    exprs: Vec<Expr>,
    /// Epoch (number of pivots made) at which the expression was last known to reference only independents.
    resolved_at: Vec<usize>,
    epoch: usize,
    pivots: Vec<usize>,
    acc: Accumulator,
    stack: Vec<(usize, bool)>,
    buf: Vec<(usize, f64)>,
    /// Number of rows after the current one that reference each raw coordinate (pivot choice).
    future: Vec<usize>,
    /// Number of rows that reference each raw coordinate (pivot choice).
    total: Vec<usize>,
}

impl Eliminator {
    fn new(n: usize) -> Self {
        Self {
            is_dep: vec![false; n],
            exprs: vec![Expr::default(); n],
            resolved_at: vec![usize::MAX; n],
            epoch: 0,
            pivots: Vec::new(),
            acc: Accumulator::new(n),
            stack: Vec::new(),
            buf: Vec::new(),
            future: vec![0; n],
            total: vec![0; n],
        }
    }

    fn is_current(&self, d: usize) -> bool {
        self.resolved_at[d] == self.epoch
    }

    /// Brings the expression of dependent `d` up to date (independent coordinates only), compressing every
    /// expression on the way. Iterative post-order DFS: expressions only reference coordinates that became
    /// pivots later, so the graph is acyclic.
    fn resolve(&mut self, d: usize) {
        if self.is_current(d) {
            return;
        }
        self.stack.clear();
        self.stack.push((d, false));
        while let Some((x, expanded)) = self.stack.pop() {
            if self.is_current(x) {
                continue;
            }
            if !expanded {
                let mut any = false;
                self.stack.push((x, true));
                for &(j, _) in &self.exprs[x].terms {
                    if self.is_dep[j] && self.resolved_at[j] != self.epoch {
                        self.stack.push((j, false));
                        any = true;
                    } else if self.is_dep[j] {
                        any = true;
                    }
                }
                if !any {
                    self.stack.pop();
                    self.resolved_at[x] = self.epoch;
                }
                continue;
            }
            // All dependents referenced by x are current: substitute one level.
            self.acc.clear();
            let mut constant = self.exprs[x].constant;
            let mut magnitude = self.exprs[x].magnitude;
            let terms = std::mem::take(&mut self.exprs[x].terms);
            for &(j, a) in &terms {
                if self.is_dep[j] {
                    constant += a * self.exprs[j].constant;
                    magnitude = magnitude.max(a.abs() * self.exprs[j].magnitude);
                    for &(k, b) in &self.exprs[j].terms {
                        self.acc.add(k, a * b);
                    }
                } else {
                    self.acc.add(j, a);
                }
            }
            let mut out = terms;
            self.acc.drain_sorted(&mut out);
            self.exprs[x] = Expr { terms: out, constant, magnitude };
            self.resolved_at[x] = self.epoch;
        }
    }

    /// Processes one row. Ok(true): new pivot; Ok(false): redundant; Err: conflicting or invalid.
    fn add_row(&mut self, row: &ConstraintRow, n: usize, tol: f64) -> Result<bool, Error> {
        if !row.rhs.is_finite() {
            return Err(invalid(row, "right-hand side is not finite".into()));
        }
        let mut scale: f64 = 0.0;
        for &(k, c) in &row.terms {
            if k >= n {
                return Err(invalid(row, format!("coordinate {k} out of range (model has {n} coordinates)")));
            }
            if !c.is_finite() {
                return Err(invalid(row, format!("coefficient of coordinate {k} is not finite")));
            }
            scale = scale.max(c.abs());
        }
        // Resolve referenced dependents first (resolve uses the accumulator).
        for &(k, _) in &row.terms {
            if self.is_dep[k] {
                self.resolve(k);
            }
        }
        self.acc.clear();
        let mut residual = row.rhs;
        let mut rhs_scale = row.rhs.abs();
        for &(k, c) in &row.terms {
            if c == 0.0 {
                continue;
            }
            if self.is_dep[k] {
                let ex = &self.exprs[k];
                let contrib = c * ex.constant;
                residual -= contrib;
                rhs_scale = rhs_scale.max(contrib.abs()).max(c.abs() * ex.magnitude);
                for &(j, a) in &ex.terms {
                    self.acc.add(j, c * a);
                }
            } else {
                self.acc.add(k, c);
            }
        }
        let mut remaining = std::mem::take(&mut self.buf);
        self.acc.drain_sorted(&mut remaining);
        for &j in &self.acc.touched {
            scale = scale.max(self.acc.mag[j]);
        }
        // Pivot: threshold partial pivoting (sparse LU practice, Duff, Erisman & Reid, *Direct Methods for Sparse
        // Matrices*, §7.8): any coefficient ≥ PIVOT_THRESHOLD × the largest is acceptable (a coordinate no other
        // row references: any coefficient above the rank tolerance); among those the
        // coordinate referenced by the fewest rows in all (a static Markowitz column count: few earlier
        // expressions and few later rows to substitute it into), then by the fewest later rows, then the largest
        // |coefficient|, then the smallest index (`remaining` is sorted, strict comparisons keep the first).
        // Plain partial pivoting chains layer ties whose largest coefficient is a gradient of the *next* node
        // (h/2l > 1 on fine meshes): every node then depends on the first, O(N) entries per row of T.
        let largest = remaining.iter().fold(0.0f64, |m, &(_, v)| m.max(v.abs()));
        let mut pivot: Option<(usize, f64)> = None;
        for &(j, v) in &remaining {
            // A singleton (no other row mentions it) creates no fill and its expression is never substituted:
            // any coefficient above the rank tolerance will do.
            let threshold = if self.total[j] == 1 { 0.0 } else { PIVOT_THRESHOLD * largest };
            if v.abs() < threshold || v.abs() <= tol * scale {
                continue;
            }
            let better = match pivot {
                None => true,
                Some((p, cp)) => {
                    (self.total[j], self.future[j]) < (self.total[p], self.future[p])
                        || ((self.total[j], self.future[j]) == (self.total[p], self.future[p]) && v.abs() > cp.abs())
                }
            };
            if better {
                pivot = Some((j, v));
            }
        }
        let result = match pivot {
            Some((p, cp)) if cp.abs() > tol * scale => {
                let terms: Vec<(usize, f64)> =
                    remaining.iter().filter(|&&(j, _)| j != p).map(|&(j, v)| (j, -v / cp)).collect();
                let constant = residual / cp;
                let magnitude = (rhs_scale / cp.abs()).max(constant.abs());
                self.exprs[p] = Expr { terms, constant, magnitude };
                self.is_dep[p] = true;
                self.epoch += 1;
                self.resolved_at[p] = self.epoch;
                self.pivots.push(p);
                Ok(true)
            }
            _ => {
                if residual.abs() <= tol * rhs_scale {
                    Ok(false)
                } else {
                    Err(Error::ConflictingConstraints { row: row.label.clone(), residual: residual.abs() })
                }
            }
        };
        self.buf = remaining;
        result
    }
}

fn invalid(row: &ConstraintRow, message: String) -> Error {
    Error::InvalidModel { place: format!("constraint `{}`", row.label), message }
}

/// Eliminates C e = c: returns e = T q + e_p with q the independent raw coordinates (increasing raw index).
///
/// `tol` is the relative rank tolerance (use [`DEFAULT_TOLERANCE`]): after substitution, a coefficient ≤ `tol`
/// × the row's largest |coefficient| counts as zero. Redundant consistent rows are dropped and counted
/// ([`Reduction::redundant_labels`]); an inconsistent row is [`Error::ConflictingConstraints`] naming it; an
/// out-of-range index or non-finite value is [`Error::InvalidModel`].
pub fn eliminate(n_raw: usize, constraints: &LinearConstraints, tol: f64) -> Result<Reduction, Error> {
    if !(tol.is_finite() && tol >= 0.0) {
        return Err(Error::InvalidModel {
            place: "constraint elimination".into(),
            message: format!("tolerance must be finite and ≥ 0, got {tol}"),
        });
    }
    let mut el = Eliminator::new(n_raw);
    for row in &constraints.rows {
        for &(k, _) in &row.terms {
            if let Some(f) = el.future.get_mut(k) {
                *f += 1;
            }
        }
    }
    el.total.clone_from(&el.future);
    let mut redundant_labels = Vec::new();
    let mut redundant_rows = Vec::new();
    for (index, row) in constraints.rows.iter().enumerate() {
        for &(k, _) in &row.terms {
            if let Some(f) = el.future.get_mut(k) {
                *f = f.saturating_sub(1);
            }
        }
        if !el.add_row(row, n_raw, tol)? {
            redundant_labels.push(row.label.clone());
            redundant_rows.push(index);
        }
    }
    // Final back substitution: bring every dependent expression up to date.
    for idx in (0..el.pivots.len()).rev() {
        let p = el.pivots[idx];
        el.resolve(p);
    }
    let mut q_index = vec![usize::MAX; n_raw];
    let mut independent = Vec::with_capacity(n_raw - el.pivots.len());
    for (i, qi) in q_index.iter_mut().enumerate() {
        if !el.is_dep[i] {
            *qi = independent.len();
            independent.push(i);
        }
    }
    let mut row_ptr = Vec::with_capacity(n_raw + 1);
    let mut entries = Vec::new();
    let mut particular = vec![0.0; n_raw];
    row_ptr.push(0);
    for i in 0..n_raw {
        if el.is_dep[i] {
            let ex = &el.exprs[i];
            particular[i] = ex.constant;
            // Terms are sorted by raw index and q_index is monotone: columns come out sorted.
            entries.extend(ex.terms.iter().map(|&(j, a)| (q_index[j], a)));
        } else {
            entries.push((q_index[i], 1.0));
        }
        row_ptr.push(entries.len());
    }
    Ok(Reduction {
        n_raw,
        rows: constraints.rows.len(),
        redundant_labels,
        redundant_rows,
        independent,
        row_ptr,
        entries,
        particular,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(terms: &[(usize, f64)], rhs: f64, label: &str) -> ConstraintRow {
        ConstraintRow { terms: terms.to_vec(), rhs, label: label.into() }
    }

    /// Max |C e − c| over all rows.
    fn violation(c: &LinearConstraints, e: &[f64]) -> f64 {
        c.rows.iter().map(|r| (r.terms.iter().map(|&(k, a)| a * e[k]).sum::<f64>() - r.rhs).abs()).fold(0.0, f64::max)
    }

    /// Dense T (n_raw × n_reduced) for small checks.
    fn dense_t(r: &Reduction) -> Vec<Vec<f64>> {
        (0..r.n_raw())
            .map(|i| {
                let mut v = vec![0.0; r.n_reduced()];
                for &(j, t) in r.raw_row(i) {
                    v[j] += t;
                }
                v
            })
            .collect()
    }

    fn rank(mut a: Vec<Vec<f64>>) -> usize {
        let (m, n) = (a.len(), a.first().map_or(0, |r| r.len()));
        let mut r = 0;
        for c in 0..n {
            let Some(p) = (r..m).max_by(|&x, &y| a[x][c].abs().total_cmp(&a[y][c].abs())) else { break };
            if a[p][c].abs() < 1e-12 {
                continue;
            }
            a.swap(r, p);
            for i in 0..m {
                if i != r {
                    let f = a[i][c] / a[r][c];
                    let pivot_row = a[r].clone();
                    a[i].iter_mut().zip(&pivot_row).for_each(|(x, y)| *x -= f * y);
                }
            }
            r += 1;
        }
        r
    }

    #[test]
    fn simple_fixes() {
        let mut c = LinearConstraints::default();
        c.fix(1, 2.5, "support: node 0 r.y");
        c.fix(3, -1.0, "support: node 1 r.y");
        let r = eliminate(5, &c, DEFAULT_TOLERANCE).unwrap();
        assert_eq!((r.n_raw(), r.n_reduced(), r.rows(), r.redundant()), (5, 3, 2, 0));
        assert_eq!(r.independent(), &[0, 2, 4]);
        assert_eq!(r.raw_row(1), &[] as &[(usize, f64)]);
        assert_eq!(r.raw_row(2), &[(1, 1.0)]);
        let e = r.expand(&[10.0, 20.0, 30.0]);
        assert_eq!(e, vec![10.0, 2.5, 20.0, -1.0, 30.0]);
        assert_eq!(r.reduce(&[1.0, 2.0, 3.0, 4.0, 5.0]), vec![1.0, 3.0, 5.0]);
        assert_eq!(r.project(&e), vec![10.0, 20.0, 30.0]);
    }

    #[test]
    fn chain_of_ties_plus_fix_makes_all_equal() {
        let n = 50;
        let mut c = LinearConstraints::default();
        for i in 0..n - 1 {
            c.push(row(&[(i + 1, 1.0), (i, -1.0)], 0.0, &format!("tie {i}")));
        }
        c.fix(n / 2, 0.75, "fix middle");
        let r = eliminate(n, &c, DEFAULT_TOLERANCE).unwrap();
        assert_eq!(r.n_reduced(), 0);
        assert_eq!(r.redundant(), 0);
        assert!(r.expand(&[]).iter().all(|&x| (x - 0.75).abs() < 1e-15));
        // Without the fix: one free coordinate, every row of T is [1].
        c.rows.pop();
        let r = eliminate(n, &c, DEFAULT_TOLERANCE).unwrap();
        assert_eq!(r.n_reduced(), 1);
        // Pivots: e_i in row i (fewer later rows than e_{i+1}), and in the last row e_{n−1}, which only that row
        // references: e_{n−2} stays independent.
        assert_eq!(r.independent(), &[n - 2]);
        assert!((0..n).all(|i| r.raw_row(i) == [(0, 1.0)]));
    }

    #[test]
    fn redundant_rows_are_counted() {
        let mut c = LinearConstraints::default();
        c.push(row(&[(0, 1.0), (1, -1.0)], 0.0, "tie a"));
        c.push(row(&[(1, 1.0), (2, -1.0)], 0.0, "tie b"));
        c.push(row(&[(1, 2.0), (0, -2.0)], 0.0, "tie a again (scaled)"));
        c.push(row(&[(0, 1.0), (2, -1.0)], 0.0, "tie a+b"));
        c.fix(2, 1.0, "fix 2");
        c.fix(0, 1.0, "fix 0 (implied)");
        c.push(row(&[(3, 1.0), (4, 1.0)], 3.0, "sum"));
        c.push(row(&[(3, 1.0), (4, 1.0), (0, 1.0)], 4.0, "sum + e0"));
        let r = eliminate(6, &c, DEFAULT_TOLERANCE).unwrap();
        assert_eq!(r.redundant(), 4);
        assert_eq!(r.redundant_labels(), &["tie a again (scaled)", "tie a+b", "fix 0 (implied)", "sum + e0"]);
        assert_eq!(r.n_reduced(), 6 - (c.len() - 4));
        let q: Vec<f64> = (0..r.n_reduced()).map(|j| 0.3 * j as f64 + 0.1).collect();
        assert!(violation(&c, &r.expand(&q)) < 1e-14);
    }

    #[test]
    fn conflicting_pair_names_the_row() {
        let mut c = LinearConstraints::default();
        c.fix(0, 0.0, "support x=0: node 0 r.x");
        c.push(row(&[(0, 1.0), (1, -1.0)], 0.0, "tie layer 0/1, node 0, r.x"));
        c.fix(2, 1.0, "unrelated");
        c.fix(1, 0.5, "support x=0: node 0 layer 1 r.x");
        match eliminate(3, &c, DEFAULT_TOLERANCE) {
            Err(Error::ConflictingConstraints { row, residual }) => {
                assert_eq!(row, "support x=0: node 0 layer 1 r.x");
                assert!((residual - 0.5).abs() < 1e-15);
            }
            other => panic!("expected a conflict, got {other:?}"),
        }
    }

    /// A consistent row whose right-hand side is 0 while the substituted constants cancel only to round-off
    /// (layer ties between reference coordinates: −0.009 + 0.001 + 0.008 ≠ 0 in floating point) is redundant.
    #[test]
    fn round_off_of_cancelling_constants_is_redundant() {
        let (y0, h0, h1) = (-0.01 + 0.001, 0.001, 0.008);
        let mut c = LinearConstraints::default();
        c.fix(0, y0, "layer 0 r.y");
        c.fix(1, 1.0, "layer 0 r_y.y");
        // tie: e0 + h0 e1 − e2 + h1 e3 = 0, e3 = 1 → e2 = y0 + h0 + h1 ≈ 0 (round-off)
        c.fix(3, 1.0, "layer 1 r_y.y");
        c.push(row(&[(0, 1.0), (1, h0), (2, -1.0), (3, h1)], 0.0, "tie"));
        c.fix(2, 0.0, "layer 1 r.y (implied)");
        let r = eliminate(4, &c, DEFAULT_TOLERANCE).expect("consistent up to round-off");
        assert_eq!(r.redundant_labels(), &["layer 1 r.y (implied)"]);
        // a real inconsistency of the same size as the data is still a conflict
        c.fix(2, 1e-3, "layer 1 r.y (displaced)");
        assert!(matches!(eliminate(4, &c, DEFAULT_TOLERANCE), Err(Error::ConflictingConstraints { .. })));
    }

    #[test]
    fn invalid_rows_are_errors() {
        let mut c = LinearConstraints::default();
        c.fix(7, 0.0, "bad index");
        assert!(matches!(eliminate(3, &c, DEFAULT_TOLERANCE), Err(Error::InvalidModel { .. })));
        let mut c = LinearConstraints::default();
        c.push(row(&[(0, f64::NAN)], 0.0, "nan"));
        assert!(matches!(eliminate(3, &c, DEFAULT_TOLERANCE), Err(Error::InvalidModel { .. })));
    }

    #[test]
    fn rank_and_projection() {
        // Dense-ish random-like constraints on 12 coordinates: 5 independent rows + 2 combinations.
        let n = 12;
        let mut c = LinearConstraints::default();
        let coef = |i: usize, k: usize| (((i * 7 + k * 13) % 11) as f64 - 5.0) / 3.0;
        let base: Vec<Vec<(usize, f64)>> =
            (0..5).map(|i| (0..n).filter(|k| (i + k) % 3 != 0).map(|k| (k, coef(i, k))).collect()).collect();
        let e_ref: Vec<f64> = (0..n).map(|k| (k as f64 * 0.37).sin()).collect();
        let rhs = |t: &[(usize, f64)]| t.iter().map(|&(k, a)| a * e_ref[k]).sum::<f64>();
        for (i, t) in base.iter().enumerate() {
            c.push(row(t, rhs(t), &format!("row {i}")));
        }
        let mut comb: Vec<(usize, f64)> = base[0].iter().map(|&(k, a)| (k, 2.0 * a)).collect();
        comb.extend(base[3].iter().map(|&(k, a)| (k, -0.5 * a)));
        c.push(row(&comb, rhs(&comb), "combination 2·r0 − r3/2"));
        let r = eliminate(n, &c, DEFAULT_TOLERANCE).unwrap();
        assert_eq!(r.redundant(), 1);
        assert_eq!(r.n_reduced(), n - 5);
        assert_eq!(rank(dense_t(&r)), n - 5);
        let e = r.expand(&r.project(&e_ref));
        for (a, b) in e.iter().zip(&e_ref) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
        // T spans the null space: C T = 0 (columns of T satisfy the homogeneous rows).
        for j in 0..r.n_reduced() {
            let mut q = vec![0.0; r.n_reduced()];
            q[j] = 1.0;
            let mut d = r.expand(&q);
            d.iter_mut().zip(r.particular()).for_each(|(x, p)| *x -= p);
            for rw in &c.rows {
                assert!(rw.terms.iter().map(|&(k, a)| a * d[k]).sum::<f64>().abs() < 1e-12);
            }
        }
    }

    #[test]
    fn tie_breaking_is_deterministic() {
        let mut c = LinearConstraints::default();
        c.push(row(&[(4, 1.0), (2, -1.0)], 0.0, "tie"));
        let r = eliminate(5, &c, DEFAULT_TOLERANCE).unwrap();
        assert_eq!(r.independent(), &[0, 1, 3, 4]); // coordinate 2 (smallest index) became dependent
    }

    /// Two-layer laminate, connection type 1 with C1 ties (Beam2D12-like coordinates): per element column 2
    /// layers × 2 ends × 6 coordinates (r, r_x, r_y ∈ R²); layers tied at both ends, neighbouring columns
    /// joined at the reference surface, clamped at column 0. Rows in model-builder order.
    fn laminate_type1(columns: usize) -> (usize, LinearConstraints) {
        let h2 = 0.05;
        let idx = |j: usize, layer: usize, end: usize, comp: usize| ((j * 2 + layer) * 2 + end) * 6 + comp;
        let (r, rx, ry) = (0, 2, 4);
        let mut c = LinearConstraints::default();
        c.push(row(&[(idx(0, 0, 0, r), 1.0), (idx(0, 0, 0, ry), h2)], 0.0, "support r.x"));
        c.push(row(&[(idx(0, 0, 0, r + 1), 1.0), (idx(0, 0, 0, ry + 1), h2)], h2, "support r.y"));
        c.fix(idx(0, 0, 0, rx + 1), 0.0, "support r_x.y");
        c.fix(idx(0, 0, 0, ry), 0.0, "support r_y.x");
        for j in 0..columns {
            for end in 0..2 {
                for d in 0..2 {
                    let (a, b) = ((j, 0, end), (j, 1, end));
                    c.push(row(
                        &[
                            (idx(a.0, a.1, a.2, r + d), 1.0),
                            (idx(a.0, a.1, a.2, ry + d), h2),
                            (idx(b.0, b.1, b.2, r + d), -1.0),
                            (idx(b.0, b.1, b.2, ry + d), h2),
                        ],
                        0.0,
                        "tie r",
                    ));
                    c.push(row(&[(idx(j, 0, end, rx + d), 1.0), (idx(j, 1, end, rx + d), -1.0)], 0.0, "tie r_x"));
                    c.push(row(&[(idx(j, 0, end, ry + d), 1.0), (idx(j, 1, end, ry + d), -1.0)], 0.0, "tie r_y"));
                }
            }
            if j + 1 < columns {
                for d in 0..2 {
                    c.push(row(
                        &[
                            (idx(j, 0, 1, r + d), 1.0),
                            (idx(j, 0, 1, ry + d), h2),
                            (idx(j + 1, 0, 0, r + d), -1.0),
                            (idx(j + 1, 0, 0, ry + d), -h2),
                        ],
                        0.0,
                        "assembly r",
                    ));
                    c.push(row(&[(idx(j, 0, 1, rx + d), 1.0), (idx(j + 1, 0, 0, rx + d), -1.0)], 0.0, "assembly r_x"));
                    c.push(row(&[(idx(j, 0, 1, ry + d), 1.0), (idx(j + 1, 0, 0, ry + d), -1.0)], 0.0, "assembly r_y"));
                }
            }
        }
        (columns * 24, c)
    }

    #[test]
    fn scaling_to_1e5_coordinates() {
        for &n in &[1_000usize, 10_000, 100_000] {
            // Forward chain of ties with a fix at the far end (the worst case for eager substitution).
            let mut c = LinearConstraints::default();
            for i in 0..n - 1 {
                c.push(row(&[(i, 1.0), (i + 1, -1.0)], 0.0, "chain"));
            }
            c.fix(n - 1, 1.0, "fix end");
            c.fix(0, 1.0, "fix start (redundant)");
            let t0 = std::time::Instant::now();
            let r = eliminate(n, &c, DEFAULT_TOLERANCE).unwrap();
            let t_chain = t0.elapsed();
            assert_eq!((r.n_reduced(), r.redundant()), (0, 1));
            assert!(r.particular().iter().all(|&x| x == 1.0));

            // Two-layer type-1 laminate with C1 ties: the DOFs of a single-layer beam remain.
            let columns = n / 24;
            let (n_lam, c) = laminate_type1(columns);
            let t0 = std::time::Instant::now();
            let r = eliminate(n_lam, &c, DEFAULT_TOLERANCE).unwrap();
            let t_layer = t0.elapsed();
            assert_eq!((r.n_reduced(), r.redundant()), (6 * columns + 2, 0));
            let q: Vec<f64> = (0..r.n_reduced()).map(|j| (j as f64).cos()).collect();
            assert!(violation(&c, &r.expand(&q)) < 1e-12);
            eprintln!("elimination n = {n}: chain {t_chain:?}; laminate n = {n_lam}: {t_layer:?} (nnz T {})", r.nnz());
            assert!(t_chain.as_secs_f64() < 3.0 && t_layer.as_secs_f64() < 3.0);
        }
    }
}
