//! The sparse pattern of the reduced tangent K_r — column by column, rows sorted, the full diagonal — from the
//! reduced dofs each element touches, and each element's block of positions in it.
//!
//! Column c holds row r when some element touches both (and the diagonal always). Built column by column from
//! the elements incident to c: a marker array collects the union of their dofs, which is then sorted; a column
//! whose incident elements are those of the previous column (the other dofs of the same node) copies its rows.
//! The positions of an element's block are then read off a scatter array filled once per column, instead of a
//! binary search per entry. On a 32 × 32 plate (12 672 dofs, 1 024 elements of 48) this replaces sorting the
//! 2.4 M (column, row) pairs of all element blocks and 2.4 M binary searches.

/// K_r's pattern in compressed-column form: column c's rows are `row_idx[col_ptr[c]..col_ptr[c + 1]]`, ascending.
pub(super) struct Pattern {
    pub col_ptr: Vec<usize>,
    pub row_idx: Vec<usize>,
}

/// For each reduced dof, the elements touching it and its index in each element's (sorted) dof list.
struct Incidence {
    start: Vec<usize>,
    entries: Vec<(u32, u32)>,
}

impl Incidence {
    fn new(n: usize, element_dofs: &[&[usize]]) -> Self {
        let mut start = vec![0usize; n + 1];
        for dofs in element_dofs {
            for &c in *dofs {
                start[c + 1] += 1;
            }
        }
        for c in 0..n {
            start[c + 1] += start[c];
        }
        let mut next = start.clone();
        let mut entries = vec![(0u32, 0u32); start[n]];
        for (e, dofs) in element_dofs.iter().enumerate() {
            for (b, &c) in dofs.iter().enumerate() {
                entries[next[c]] = (e as u32, b as u32);
                next[c] += 1;
            }
        }
        Incidence { start, entries }
    }

    /// (element, local index) pairs of reduced dof c, elements ascending.
    fn of(&self, c: usize) -> &[(u32, u32)] {
        &self.entries[self.start[c]..self.start[c + 1]]
    }
}

/// The pattern of K_r (n × n) for elements touching the sorted, unique reduced dofs `element_dofs[e]` (each
/// below n; fewer than 2³² elements of fewer than 2³² dofs).
pub(super) fn pattern(n: usize, element_dofs: &[&[usize]]) -> Pattern {
    let incidence = Incidence::new(n, element_dofs);
    let mut col_ptr = Vec::with_capacity(n + 1);
    col_ptr.push(0);
    let mut row_idx: Vec<usize> = Vec::new();
    let mut mark = vec![usize::MAX; n];
    let mut rows: Vec<usize> = Vec::new();
    for c in 0..n {
        let elements = incidence.of(c);
        let same_as_previous = c > 0
            && !elements.is_empty()
            && elements.len() == incidence.of(c - 1).len()
            && elements.iter().zip(incidence.of(c - 1)).all(|(a, b)| a.0 == b.0);
        if !same_as_previous {
            rows.clear();
            mark[c] = c;
            rows.push(c);
            for &(e, _) in elements {
                for &r in element_dofs[e as usize] {
                    if mark[r] != c {
                        mark[r] = c;
                        rows.push(r);
                    }
                }
            }
            rows.sort_unstable();
        }
        row_idx.extend_from_slice(&rows);
        col_ptr.push(row_idx.len());
    }
    Pattern { col_ptr, row_idx }
}

/// Each element's block of positions in `pattern`'s value array: `blocks[e][a m + b]` is the position of
/// (row `element_dofs[e][a]`, column `element_dofs[e][b]`), m the element's dof count. The pattern must hold
/// every element block (as [`pattern`] builds it) and have fewer than 2³² entries.
pub(super) fn block_positions(pattern: &Pattern, element_dofs: &[&[usize]]) -> Vec<Vec<u32>> {
    let n = pattern.col_ptr.len() - 1;
    let incidence = Incidence::new(n, element_dofs);
    let mut blocks: Vec<Vec<u32>> = element_dofs.iter().map(|dofs| vec![u32::MAX; dofs.len() * dofs.len()]).collect();
    let mut position_of_row = vec![u32::MAX; n];
    for c in 0..n {
        let range = pattern.col_ptr[c]..pattern.col_ptr[c + 1];
        for (p, &r) in range.clone().zip(&pattern.row_idx[range]) {
            position_of_row[r] = p as u32;
        }
        for &(e, b) in incidence.of(c) {
            let dofs = element_dofs[e as usize];
            let (m, b) = (dofs.len(), b as usize);
            let block = &mut blocks[e as usize];
            for (a, &r) in dofs.iter().enumerate() {
                block[a * m + b] = position_of_row[r];
            }
        }
    }
    blocks
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pattern and positions against the direct construction: every element block's (column, row) pairs
    /// and the diagonal, sorted and deduplicated, and a binary search per entry — on overlapping elements of
    /// different sizes, a dof no element touches, dofs in any order of first appearance, and consecutive columns
    /// with the same elements (the copied rows).
    #[test]
    fn pattern_and_positions_equal_the_sorted_pairs() {
        let elements: Vec<Vec<usize>> =
            vec![vec![0, 1, 2, 3], vec![2, 3, 4, 5], vec![4, 5, 8, 9], vec![1, 9], vec![10, 11, 12], vec![3]];
        let n = 14; // dofs 6, 7 and 13 are touched by no element
        let dofs: Vec<&[usize]> = elements.iter().map(Vec::as_slice).collect();
        let built = pattern(n, &dofs);
        let mut pairs: Vec<(usize, usize)> = (0..n).map(|i| (i, i)).collect();
        for d in &elements {
            for &i in d {
                for &j in d {
                    pairs.push((j, i));
                }
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        let mut col_ptr = vec![0usize; n + 1];
        for &(c, _) in &pairs {
            col_ptr[c + 1] += 1;
        }
        for c in 0..n {
            col_ptr[c + 1] += col_ptr[c];
        }
        let row_idx: Vec<usize> = pairs.iter().map(|&(_, r)| r).collect();
        assert_eq!((&built.col_ptr, &built.row_idx), (&col_ptr, &row_idx));
        let blocks = block_positions(&built, &dofs);
        for (d, block) in elements.iter().zip(&blocks) {
            let m = d.len();
            for a in 0..m {
                for b in 0..m {
                    let (row, col) = (d[a], d[b]);
                    let p = col_ptr[col] + row_idx[col_ptr[col]..col_ptr[col + 1]].binary_search(&row).unwrap();
                    assert_eq!(block[a * m + b] as usize, p, "element {d:?}, ({a}, {b})");
                }
            }
        }
    }
}
