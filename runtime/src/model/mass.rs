//! The reduced mass matrix M_r = Tᵀ M T of a modal analysis, with the T of the same elimination as the
//! stiffness (ARCHITECTURE.md §8).
//!
//! What the elimination does to the mass: e = T q + e_p, so the kinetic energy ½ ėᵀ M ė = ½ q̇ᵀ (Tᵀ M T) q̇ —
//! e_p is constant and carries none. A *dependent* coordinate (a tied layer's, a joined column's) keeps its
//! mass: it moves as its row of T, so its inertia lands on the independent coordinates it follows. A *prescribed*
//! coordinate (a support) has an empty row of T and does not move: its mass drops out, as it must. Nothing is
//! lumped or dropped beyond that, so M_r is positive definite whenever every layer has a positive density.

use faer::sparse::{SparseColMat, Triplet};

use crate::constraints::Reduction;
use crate::error::Error;

/// M_r = Tᵀ M T from element mass blocks `(raw coordinate indices, row-major n × n)` (as
/// [`Body::mass_matrices`](super::Body::mass_matrices) returns them). Each block is reduced on its own —
/// T_eᵀ M_e T_e over the reduced dofs its rows of T touch — and summed into a sparse n_r × n_r matrix (full
/// symmetric pattern).
pub fn reduced_mass(
    blocks: &[(Vec<usize>, Vec<f64>)],
    reduction: &Reduction,
) -> Result<SparseColMat<usize, f64>, Error> {
    let n = reduction.n_reduced();
    let mut triplets = Vec::new();
    for (dofs, m) in blocks {
        let size = dofs.len();
        if m.len() != size * size || dofs.iter().any(|&d| d >= reduction.n_raw()) {
            return Err(Error::InvalidModel {
                place: "mass matrix".into(),
                message: format!("a block of {} values for {size} coordinates, or a coordinate out of range", m.len()),
            });
        }
        // The reduced dofs of this block and T_e (size × local) densely: blocks are small.
        let mut local: Vec<usize> = dofs.iter().flat_map(|&d| reduction.raw_row(d).iter().map(|&(j, _)| j)).collect();
        local.sort_unstable();
        local.dedup();
        let width = local.len();
        if width == 0 {
            continue;
        }
        let mut t = vec![0.0; size * width];
        for (a, &d) in dofs.iter().enumerate() {
            for &(j, v) in reduction.raw_row(d) {
                let c = local.binary_search(&j).unwrap_or(0); // present: `local` holds every j of these rows
                t[a * width + c] += v;
            }
        }
        // W = M_e T_e (size × width), then T_eᵀ W (width × width).
        let mut w = vec![0.0; size * width];
        for a in 0..size {
            for b in 0..size {
                let mab = m[a * size + b];
                if mab != 0.0 {
                    for c in 0..width {
                        w[a * width + c] += mab * t[b * width + c];
                    }
                }
            }
        }
        for c in 0..width {
            for d in 0..width {
                let v: f64 = (0..size).map(|a| t[a * width + c] * w[a * width + d]).sum();
                if v != 0.0 {
                    triplets.push(Triplet::new(local[c], local[d], v));
                }
            }
        }
    }
    SparseColMat::try_new_from_triplets(n, n, &triplets)
        .map_err(|e| Error::InvalidModel { place: "reduced mass matrix".into(), message: format!("{e:?}") })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constraints::{LinearConstraints, eliminate};

    /// Two point masses of 1 and 3 kg on coordinates 0 and 1, tied (e0 = e1): one dof of mass 4. A third,
    /// prescribed coordinate of mass 5 drops out.
    #[test]
    fn tied_mass_adds_and_prescribed_mass_drops_out() {
        let mut c = LinearConstraints::default();
        c.push(crate::constraints::ConstraintRow { terms: vec![(0, 1.0), (1, -1.0)], rhs: 0.0, label: "tie".into() });
        c.fix(2, 0.0, "support");
        let reduction = eliminate(3, &c, 1e-10).unwrap();
        let blocks = vec![(vec![0], vec![1.0]), (vec![1, 2], vec![3.0, 0.5, 0.5, 5.0])];
        let m = reduced_mass(&blocks, &reduction).unwrap();
        assert_eq!((m.nrows(), m.ncols()), (1, 1));
        assert_eq!(crate::solver::diagonal(&m), vec![4.0]);
    }
}
