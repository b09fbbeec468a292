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
    /// `w` is one of [`FIXED_WIDTHS`] with its padding columns (the fixed-width kernels apply).
    fixed: bool,
    perm: Vec<usize>,
    /// (position in K's value array, slot in `band`) of every stored entry in the lower band (in the new
    /// ordering), in value order; the upper triangle is not read by the factorisation, so it is not copied.
    copy: Vec<(u32, u32)>,
    band: Vec<f64>,
    /// The permuted right-hand side and solution; for a fixed stride `w` zeros past n (the padding columns).
    work: Vec<f64>,
}

impl BandedCholesky {
    /// The workspace for `pattern` (square, symmetric, full storage) under `perm`/`inv` with half-bandwidth `b`.
    pub(crate) fn new(pattern: SymbolicSparseColMatRef<'_, usize>, perm: Vec<usize>, inv: &[usize], b: usize) -> Self {
        Self::with_stride(pattern, perm, inv, b, true)
    }

    /// [`new`](Self::new), with the fixed-width kernels only when `fixed_width` (tests compare both paths).
    fn with_stride(
        pattern: SymbolicSparseColMatRef<'_, usize>,
        perm: Vec<usize>,
        inv: &[usize],
        b: usize,
        fixed_width: bool,
    ) -> Self {
        let n = pattern.ncols();
        let fixed = FIXED_WIDTHS.iter().copied().find(|&w| w > b).filter(|_| fixed_width);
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
        BandedCholesky {
            n,
            b,
            w,
            fixed: fixed.is_some(),
            perm,
            copy,
            band: vec![0.0; columns * w],
            work: vec![0.0; columns],
        }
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
        match if self.fixed { w } else { 0 } {
            8 => return factor_fixed_dispatch::<8>(band, n),
            12 => return factor_fixed_dispatch::<12>(band, n),
            16 => return factor_fixed_dispatch::<16>(band, n),
            24 => return factor_fixed_dispatch::<24>(band, n),
            32 => return factor_fixed_dispatch::<32>(band, n),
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
        // The padding is zero again (a non-finite solve would have left NaN there).
        y[n..].iter_mut().for_each(|v| *v = 0.0);
        let fixed = match if self.fixed { w } else { 0 } {
            8 => solve_fixed_dispatch::<8>(band, n, y),
            12 => solve_fixed_dispatch::<12>(band, n, y),
            16 => solve_fixed_dispatch::<16>(band, n, y),
            24 => solve_fixed_dispatch::<24>(band, n, y),
            32 => solve_fixed_dispatch::<32>(band, n, y),
            _ => false,
        };
        if fixed {
            for (new, &old) in self.perm.iter().enumerate() {
                x[old] = y[new];
            }
            return;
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

/// [`factor_fixed`] compiled for AVX2 when the CPU has it (four lanes instead of SSE2's two; no FMA, so every
/// product and difference is rounded as in the portable build and the factor is bit-identical to it).
fn factor_fixed_dispatch<const W: usize>(band: &mut [f64], n: usize) -> bool {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (checked just above).
        return unsafe { factor_fixed_avx2::<W>(band, n) };
    }
    factor_fixed::<W>(band, n)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn factor_fixed_avx2<const W: usize>(band: &mut [f64], n: usize) -> bool {
    factor_fixed::<W>(band, n)
}

/// The factorisation of [`BandedCholesky::factor`] for a band stored with the fixed column stride `W` ≥ b + 1
/// (a multiple of 4) and `W` zero padding columns after the last: column j updates the W − 1 columns after it
/// over rectangles of rows in loops of constant length that the compiler unrolls and vectorises
/// ([`update_columns`]; for W ≤ 16 the columns j + c, 4 g ≤ c < 4 g + 4, over their first W − 4 g rows only:
/// whole vectors of four, 21 instead of 33 at W = 12). The extra terms are products with the zeros outside the
/// band (rows beyond b + 1 and beyond n, which the updates never make non-zero), so every entry of L is
/// bit-identical to the triangular loop's. With AVX2: 86 k instructions per factorisation of the 64-element
/// cantilever (b = 11) against 190 k for the SSE2 rectangle (callgrind).
#[inline(always)]
fn factor_fixed<const W: usize>(band: &mut [f64], n: usize) -> bool {
    assert!(band.len() >= (n + W) * W, "band storage with padding (the caller sizes it)");
    assert!(W % 4 == 0, "column stride a multiple of 4 (the dispatch only instantiates such W)");
    // Column j's entries below the diagonal, then zeros (the rows past the band).
    let mut l = [[0.0f64; W]; 2];
    for j in 0..n {
        let column: &mut [f64; W] = (&mut band[j * W..(j + 1) * W]).try_into().expect("a range of length W");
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
        // Columns j + c with 4 g ≤ c < 4 g + 4 need their rows 0 .. W − 4 g (the rows from W − c on would only
        // take products with the zeros past column j's band).
        match W {
            8 => {
                update_columns::<W, 8>(band, flat, j, 1..4);
                update_columns::<W, 4>(band, flat, j, 4..8);
            }
            12 => {
                update_columns::<W, 12>(band, flat, j, 1..4);
                update_columns::<W, 8>(band, flat, j, 4..8);
                update_columns::<W, 4>(band, flat, j, 8..12);
            }
            16 => {
                update_columns::<W, 16>(band, flat, j, 1..4);
                update_columns::<W, 12>(band, flat, j, 4..8);
                update_columns::<W, 8>(band, flat, j, 8..12);
                update_columns::<W, 4>(band, flat, j, 12..16);
            }
            _ => update_columns::<W, W>(band, flat, j, 1..W),
        }
    }
    true
}

/// Column j's update of the columns j + c, c in `columns`, over their first `R` rows: band[j + c][o] −=
/// L[j + c + o, j] L[j + c, j] (`l` is column j below its diagonal, then zeros), loops of constant length.
#[inline(always)]
fn update_columns<const W: usize, const R: usize>(
    band: &mut [f64],
    l: &[f64],
    j: usize,
    columns: std::ops::Range<usize>,
) {
    for c in columns {
        let lc = l[c];
        let src: &[f64; R] = l[c..c + R].try_into().expect("a range of length R");
        let target: &mut [f64; R] = (&mut band[(j + c) * W..(j + c) * W + R]).try_into().expect("a range of length R");
        for (t, &x) in target.iter_mut().zip(src) {
            *t -= x * lc;
        }
    }
}

/// The solves of [`BandedCholesky::solve`] for a fixed column stride `W` (as [`factor_fixed_dispatch`]); `y`
/// holds P rhs and W zeros after it, and ends as the permuted solution. `false` when `W` is not fixed-width.
fn solve_fixed_dispatch<const W: usize>(band: &[f64], n: usize, y: &mut [f64]) -> bool {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (checked just above).
        unsafe { solve_fixed_avx2::<W>(band, n, y) };
        return true;
    }
    solve_fixed::<W>(band, n, y);
    true
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn solve_fixed_avx2<const W: usize>(band: &[f64], n: usize, y: &mut [f64]) {
    solve_fixed::<W>(band, n, y)
}

/// L y = P rhs then Lᵀ z = y over whole columns of W entries: the entries past the band (and past n) are zeros
/// of the factor and of the padded `y`, so the sums are the triangular loop's, term for term in the same order,
/// with zeros added after them.
#[inline(always)]
fn solve_fixed<const W: usize>(band: &[f64], n: usize, y: &mut [f64]) {
    assert!(band.len() >= n * W && y.len() >= n + W, "band storage and padded right-hand side (the caller sizes them)");
    for j in 0..n {
        let col: &[f64; W] = band[j * W..(j + 1) * W].try_into().expect("a range of length W");
        let t: &mut [f64; W] = (&mut y[j..j + W]).try_into().expect("a range of length W");
        let yj = t[0] / col[0];
        t[0] = yj;
        if yj != 0.0 {
            for o in 1..W {
                t[o] -= col[o] * yj;
            }
        }
    }
    for j in (0..n).rev() {
        let col: &[f64; W] = band[j * W..(j + 1) * W].try_into().expect("a range of length W");
        let z: &[f64; W] = y[j..j + W].try_into().expect("a range of length W");
        let s: f64 = col[1..].iter().zip(&z[1..]).map(|(l, z)| l * z).sum();
        y[j] = (y[j] - s) / col[0];
    }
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

    /// The fixed-width factorisation and solves (whole columns, AVX2 where present) give the triangular loops'
    /// factor and solution bit for bit (a scrambled chain, short and long, its RCM band in a wider stride).
    #[test]
    fn fixed_width_is_bit_identical_to_triangular() {
        for blocks in [3usize, 40] {
            let (k, _) = shuffled_chain(blocks);
            let n = k.nrows();
            let (perm, inv, b) = band_ordering(k.symbolic());
            let mut fixed = BandedCholesky::new(k.symbolic(), perm.clone(), &inv, b);
            let mut plain = BandedCholesky::with_stride(k.symbolic(), perm, &inv, b, false);
            assert!(FIXED_WIDTHS.contains(&fixed.w), "a fixed stride");
            assert_eq!(plain.w, b + 1);
            assert!(fixed.factor(k.val()) && plain.factor(k.val()));
            for j in 0..n {
                for o in 0..=b {
                    let (f, p) = (fixed.band[j * fixed.w + o], plain.band[j * plain.w + o]);
                    assert!(f == p, "L entry ({}, {j}): {f:e} vs {p:e}", j + o);
                }
            }
            let rhs: Vec<f64> = (0..n).map(|i| (i as f64 * 0.61).cos()).collect();
            let (mut xf, mut xp) = (vec![0.0; n], vec![0.0; n]);
            fixed.solve(&rhs, &mut xf);
            plain.solve(&rhs, &mut xp);
            assert_eq!(xf, xp, "{blocks} blocks");
        }
    }
}
