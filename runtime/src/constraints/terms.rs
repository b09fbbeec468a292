//! Sparse linear combinations Σ w_i x_i as (index, weight) lists: the one canonical form that constraint rows and
//! coordinate maps share.

/// Sums repeated indices, sorts by index and drops exact zeros (a coordinate may appear on both sides of a tie,
/// or twice in a chain of substitutions).
pub fn canonical_terms(mut terms: Vec<(usize, f64)>) -> Vec<(usize, f64)> {
    terms.sort_by_key(|&(i, _)| i);
    let mut out: Vec<(usize, f64)> = Vec::with_capacity(terms.len());
    for (i, w) in terms {
        match out.last_mut() {
            Some((j, v)) if *j == i => *v += w,
            _ => out.push((i, w)),
        }
    }
    out.retain(|&(_, w)| w != 0.0);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_sorts_and_drops_zeros() {
        let t = canonical_terms(vec![(3, 1.0), (1, 2.0), (3, -1.0), (1, 0.5), (0, 0.0)]);
        assert_eq!(t, vec![(1, 2.5)]);
    }
}
