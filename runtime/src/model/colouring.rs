//! Element colouring for concurrent assembly: groups of elements no two of which touch the same reduced dof.
//!
//! The elements of one group can add into the force vector and the tangent's value array at the same time
//! without two threads ever writing one entry, and every stored entry receives at most one contribution per
//! group. Assembling the groups one after another therefore adds each entry's contributions in group order
//! whatever the number of threads or the split of a group between them: results are bit-identical for any
//! thread count, and equal to a sequential loop over the elements in (group, element) order.

/// Greedy colouring in element order: element e takes the first group none of whose elements shares a dof
/// with it. `dofs[e]` are element e's reduced dofs (< `n`); elements without dofs (fully prescribed) are left
/// out. Structured meshes get the natural 2 (beams) or 4 (plates) groups.
pub(crate) fn colour_elements<'a>(dofs: impl Iterator<Item = &'a [usize]>, n: usize) -> Vec<Vec<usize>> {
    let mut groups: Vec<Vec<usize>> = Vec::new();
    // used[g][d]: group g already has an element touching dof d.
    let mut used: Vec<Vec<bool>> = Vec::new();
    for (e, element) in dofs.enumerate() {
        if element.is_empty() {
            continue;
        }
        let g = match used.iter().position(|u| element.iter().all(|&d| !u[d])) {
            Some(g) => g,
            None => {
                groups.push(Vec::new());
                used.push(vec![false; n]);
                groups.len() - 1
            }
        };
        for &d in element {
            used[g][d] = true;
        }
        groups[g].push(e);
    }
    groups
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chain of 2-node elements gets two alternating groups; a 3 × 2 grid of 4-node cells gets four; no group
    /// has two elements sharing a dof; empty elements are skipped.
    #[test]
    fn groups_are_conflict_free_and_small() {
        let chain: Vec<Vec<usize>> = (0..6).map(|e| vec![2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3]).collect();
        let groups = colour_elements(chain.iter().map(Vec::as_slice), 14);
        assert_eq!(groups, vec![vec![0, 2, 4], vec![1, 3, 5]]);
        let node = |i: usize, j: usize| j * 4 + i;
        let grid: Vec<Vec<usize>> = (0..2)
            .flat_map(|j| (0..3).map(move |i| vec![node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)]))
            .chain(std::iter::once(Vec::new()))
            .collect();
        let groups = colour_elements(grid.iter().map(Vec::as_slice), 12);
        assert_eq!(groups.len(), 4, "{groups:?}");
        assert_eq!(groups.iter().map(Vec::len).sum::<usize>(), 6);
        for group in &groups {
            for (a, &x) in group.iter().enumerate() {
                for &y in &group[a + 1..] {
                    assert!(grid[x].iter().all(|d| !grid[y].contains(d)), "{x} and {y} share a dof");
                }
            }
        }
    }
}
