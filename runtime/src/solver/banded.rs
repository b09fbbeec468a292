//! Banded Cholesky L Lᵀ = P K Pᵀ after a reverse Cuthill–McKee ordering P, for tangents with a narrow band.
//!
//! The reduced tangent of a beam couples each node to its neighbours only, so in node order (or after RCM,
//! which recovers that order when ties or layer elements scramble it) every nonzero lies within b of the
//! diagonal, b = 11 for a Beam2D12 cantilever (6 coordinates per node, two nodes per element). In band storage
//! L has n (b + 1) entries and the factorisation costs n b (b + 3)/2 multiply-adds, in unit-stride loops without
//! index indirection — at 384 dofs ~20× less work than the sparse factorisation's bookkeeping. The values of K
//! are copied into the band through a scatter map built once from the pattern.
//!
//! Band storage, column-major lower band: entry (i, j), j ≤ i ≤ j + b, at `band[j (b + 1) + i − j]`.

use faer::sparse::SymbolicSparseColMatRef;

/// Reverse Cuthill–McKee ordering of a symmetric pattern (full storage): `perm[new] = old`. Each connected part
/// starts at a pseudo-peripheral node (the end of a repeated breadth-first search from a node of least degree);
/// neighbours are visited by increasing degree, ties by index, so the ordering is deterministic.
pub(crate) fn reverse_cuthill_mckee(pattern: SymbolicSparseColMatRef<'_, usize>) -> Vec<usize> {
    let n = pattern.ncols();
    let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
    let neighbours = |j: usize| ri[cp[j]..cp[j + 1]].iter().copied().filter(move |&i| i != j && i < n);
    let degree: Vec<usize> = (0..n).map(|j| neighbours(j).count()).collect();
    let mut order = Vec::with_capacity(n);
    let mut placed = vec![false; n];
    let mut level = vec![usize::MAX; n];
    // Breadth-first levels from `root` within its part; returns the last level's nodes.
    let bfs_last_level = |root: usize, level: &mut Vec<usize>| -> (usize, Vec<usize>) {
        let mut frontier = vec![root];
        let mut seen = vec![root];
        level[root] = 0;
        let mut depth = 0;
        loop {
            let mut next = Vec::new();
            for &j in &frontier {
                for i in neighbours(j) {
                    if level[i] == usize::MAX {
                        level[i] = depth + 1;
                        seen.push(i);
                        next.push(i);
                    }
                }
            }
            if next.is_empty() {
                for &s in &seen {
                    level[s] = usize::MAX;
                }
                return (depth, frontier);
            }
            frontier = next;
            depth += 1;
        }
    };
    let mut by_degree: Vec<usize> = (0..n).collect();
    by_degree.sort_by_key(|&j| (degree[j], j));
    for &start in &by_degree {
        if placed[start] {
            continue;
        }
        // Pseudo-peripheral root: move to a least-degree node of the last level while the depth grows.
        let mut root = start;
        let (mut depth, mut last) = bfs_last_level(root, &mut level);
        for _ in 0..8 {
            let Some(&candidate) = last.iter().min_by_key(|&&j| (degree[j], j)) else { break };
            let (d, l) = bfs_last_level(candidate, &mut level);
            if d <= depth {
                break;
            }
            (root, depth, last) = (candidate, d, l);
        }
        // Cuthill–McKee from the root.
        let first = order.len();
        order.push(root);
        placed[root] = true;
        let mut head = first;
        let mut next = Vec::new();
        while head < order.len() {
            let j = order[head];
            head += 1;
            next.clear();
            next.extend(neighbours(j).filter(|&i| !placed[i]));
            next.sort_by_key(|&i| (degree[i], i));
            next.dedup();
            for &i in &next {
                placed[i] = true;
                order.push(i);
            }
        }
    }
    order.reverse();
    order
}

/// Half-bandwidth max |inv[i] − inv[j]| of the pattern under the ordering `inv[old] = new`.
pub(crate) fn bandwidth(pattern: SymbolicSparseColMatRef<'_, usize>, inv: &[usize]) -> usize {
    let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
    (0..pattern.ncols())
        .flat_map(|j| ri[cp[j]..cp[j + 1]].iter().map(move |&i| inv[i].abs_diff(inv[j])))
        .max()
        .unwrap_or(0)
}

/// The ordering with the narrower band, natural or RCM (natural on a tie): (perm, inv, half-bandwidth).
pub(crate) fn band_ordering(pattern: SymbolicSparseColMatRef<'_, usize>) -> (Vec<usize>, Vec<usize>, usize) {
    let n = pattern.ncols();
    let natural: Vec<usize> = (0..n).collect();
    let b_natural = bandwidth(pattern, &natural);
    let perm = reverse_cuthill_mckee(pattern);
    let mut inv = vec![0; n];
    for (new, &old) in perm.iter().enumerate() {
        inv[old] = new;
    }
    let b_rcm = bandwidth(pattern, &inv);
    if b_rcm < b_natural { (perm, inv, b_rcm) } else { (natural.clone(), natural, b_natural) }
}

/// Column strides of the fixed-width factorisation kernel ([`factor_fixed`]), the narrowest ≥ b + 1 is used.
const FIXED_WIDTHS: [usize; 5] = [8, 12, 16, 24, 32];

/// Banded Cholesky workspace for one pattern: ordering, scatter map, band storage and a permuted right-hand side.
pub(crate) struct BandedCholesky {
    n: usize,
    /// Half-bandwidth b; a column of the band holds b + 1 entries.
    b: usize,
    /// Storage stride of a column, ≥ b + 1: one of [`FIXED_WIDTHS`] for narrow bands (the rows below b + 1 and
    /// `w` padding columns after the last stay zero), else b + 1.
    w: usize,
    perm: Vec<usize>,
    /// (position in K's value array, slot in `band`) of every stored entry in the lower band (in the new
    /// ordering), in value order; the upper triangle is not read by the factorisation, so it is not copied.
    copy: Vec<(u32, u32)>,
    band: Vec<f64>,
    work: Vec<f64>,
}

impl BandedCholesky {
    /// The workspace for `pattern` (square, symmetric, full storage) under `perm`/`inv` with half-bandwidth `b`.
    pub(crate) fn new(pattern: SymbolicSparseColMatRef<'_, usize>, perm: Vec<usize>, inv: &[usize], b: usize) -> Self {
        let n = pattern.ncols();
        let fixed = FIXED_WIDTHS.iter().copied().find(|&w| w > b);
        let w = fixed.unwrap_or(b + 1);
        let columns = if fixed.is_some() { n + w } else { n };
        let (cp, ri) = (pattern.col_ptr(), pattern.row_idx());
        let mut copy = Vec::with_capacity(ri.len() / 2 + n);
        for j in 0..n {
            for p in cp[j]..cp[j + 1] {
                let (r, c) = (inv[ri[p]], inv[j]);
                if r >= c && r - c <= b {
                    copy.push((p as u32, (c * w + (r - c)) as u32));
                }
            }
        }
        BandedCholesky { n, b, w, perm, copy, band: vec![0.0; columns * w], work: vec![0.0; n] }
    }

    /// The half-bandwidth b.
    pub(crate) fn bandwidth(&self) -> usize {
        self.b
    }

    /// L Lᵀ = P K Pᵀ from the values of K (the pattern of `new`); `false` on a pivot that is not positive and
    /// finite (K not numerically positive definite).
    pub(crate) fn factor(&mut self, values: &[f64]) -> bool {
        let (n, b, w) = (self.n, self.b, self.w);
        let band = &mut self.band;
        band.iter_mut().for_each(|x| *x = 0.0);
        for &(p, slot) in &self.copy {
            band[slot as usize] = values[p as usize];
        }
        match w {
            8 => return factor_fixed::<8>(band, n),
            12 => return factor_fixed::<12>(band, n),
            16 => return factor_fixed::<16>(band, n),
            24 => return factor_fixed::<24>(band, n),
            32 => return factor_fixed::<32>(band, n),
            _ => {}
        }
        for j in 0..n {
            let pivot = band[j * w];
            if !(pivot > 0.0 && pivot.is_finite()) {
                return false;
            }
            let d = pivot.sqrt();
            let m = b.min(n - 1 - j);
            let (column, rest) = band[j * w..].split_at_mut(w);
            column[0] = d;
            let inv_d = 1.0 / d;
            column[1..=m].iter_mut().for_each(|x| *x *= inv_d);
            // Trailing update: column j + c (c = 1..=m), rows j + c ..= j + m, minus L[j+r, j] L[j+c, j].
            for c in 1..=m {
                let lc = column[c];
                if lc != 0.0 {
                    let target = &mut rest[(c - 1) * w..(c - 1) * w + (m - c + 1)];
                    for (t, &l) in target.iter_mut().zip(&column[c..=m]) {
                        *t -= l * lc;
                    }
                }
            }
        }
        true
    }

    /// x with K x = rhs, from the last successful [`factor`](Self::factor).
    pub(crate) fn solve(&mut self, rhs: &[f64], x: &mut [f64]) {
        let (n, b, w) = (self.n, self.b, self.w);
        let (band, y) = (&self.band, &mut self.work);
        for (new, &old) in self.perm.iter().enumerate() {
            y[new] = rhs[old];
        }
        // L y = P rhs (column oriented).
        for j in 0..n {
            let col = &band[j * w..j * w + b + 1];
            let yj = y[j] / col[0];
            y[j] = yj;
            let m = b.min(n - 1 - j);
            if yj != 0.0 {
                for (t, &l) in y[j + 1..=j + m].iter_mut().zip(&col[1..=m]) {
                    *t -= l * yj;
                }
            }
        }
        // Lᵀ z = y (dot products down the columns).
        for j in (0..n).rev() {
            let col = &band[j * w..j * w + b + 1];
            let m = b.min(n - 1 - j);
            let s: f64 = col[1..=m].iter().zip(&y[j + 1..=j + m]).map(|(l, z)| l * z).sum();
            y[j] = (y[j] - s) / col[0];
        }
        for (new, &old) in self.perm.iter().enumerate() {
            x[old] = y[new];
        }
    }
}

/// The factorisation of [`BandedCholesky::factor`] for a band stored with the fixed column stride `W` ≥ b + 1
/// and `W` zero padding columns after the last: every column j updates the full W − 1 columns after it over all
/// W rows (a rectangle instead of the triangle, twice the multiply-adds) in loops of constant length, which the
/// compiler unrolls and vectorises — 2.1× fewer instructions than the triangular loops at b = 11 (callgrind).
/// The extra terms are products with the zeros outside the band (rows beyond b + 1 and beyond n, which the
/// updates never make non-zero), so every entry of L is bit-identical to the triangular loop's.
fn factor_fixed<const W: usize>(band: &mut [f64], n: usize) -> bool {
    assert!(band.len() >= (n + W) * W, "band storage with padding");
    // Column j's entries below the diagonal, then zeros (the rows past the band).
    let mut l = [[0.0f64; W]; 2];
    for j in 0..n {
        let column: &mut [f64; W] = (&mut band[j * W..(j + 1) * W]).try_into().expect("W entries");
        let pivot = column[0];
        if !(pivot > 0.0 && pivot.is_finite()) {
            return false;
        }
        let d = pivot.sqrt();
        column[0] = d;
        let inv_d = 1.0 / d;
        for o in 1..W {
            column[o] *= inv_d;
            l[0][o] = column[o];
        }
        let flat = l.as_flattened();
        for c in 1..W {
            let lc = flat[c];
            let lw: &[f64; W] = flat[c..c + W].try_into().expect("W entries");
            let target: &mut [f64; W] = (&mut band[(j + c) * W..(j + c + 1) * W]).try_into().expect("W entries");
            for (t, &x) in target.iter_mut().zip(lw) {
                *t -= x * lc;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::{SparseColMat, Triplet};

    /// A symmetric positive definite matrix with the pattern of a shuffled chain of 4-dof blocks.
    fn shuffled_chain(blocks: usize) -> (SparseColMat<usize, f64>, usize) {
        let n = 4 * blocks;
        // A fixed scrambling of the dofs (i ↦ 7 i mod n, n not a multiple of 7).
        let map = |i: usize| (7 * i) % n;
        let mut t = Vec::new();
        for e in 0..blocks - 1 {
            for a in 0..8 {
                for c in 0..8 {
                    let (i, j) = (4 * e + a, 4 * e + c);
                    let v = if a == c { 10.0 } else { 1.0 / (1.0 + (a + c) as f64) };
                    t.push(Triplet::new(map(i), map(j), v));
                }
            }
        }
        (SparseColMat::try_new_from_triplets(n, n, &t).unwrap(), 7)
    }

    /// RCM recovers a narrow band from a scrambled chain (natural order of the chain: b = 7); the banded solve
    /// satisfies the system to round-off; a matrix with a negative pivot is refused.
    #[test]
    fn rcm_band_and_solve() {
        let (k, chain_band) = shuffled_chain(40);
        let n = k.nrows();
        let natural: Vec<usize> = (0..n).collect();
        assert!(bandwidth(k.symbolic(), &natural) > 4 * chain_band);
        let (perm, inv, b) = band_ordering(k.symbolic());
        assert!(b <= chain_band + 4, "RCM bandwidth {b}");
        let mut sorted = perm.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, natural, "a permutation");
        let mut chol = BandedCholesky::new(k.symbolic(), perm, &inv, b);
        assert!(chol.factor(k.val()));
        let rhs: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut x = vec![0.0; n];
        chol.solve(&rhs, &mut x);
        let kx = k.to_dense() * faer::Mat::from_fn(n, 1, |i, _| x[i]);
        let err = (0..n).map(|i| (kx[(i, 0)] - rhs[i]).abs()).fold(0.0, f64::max);
        assert!(err < 1e-13, "residual {err}");
        let mut values = k.val().to_vec();
        let (cp, ri) = (k.symbolic().col_ptr(), k.symbolic().row_idx());
        let d = (cp[3]..cp[4]).find(|&p| ri[p] == 3).unwrap();
        values[d] = -1.0;
        assert!(!chol.factor(&values));
    }
}
