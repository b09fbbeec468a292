//! Constraint forces at a converged state: the Lagrange multipliers λ of C e = c and the resultant force each
//! group of rows (a support) exerts on the body.
//!
//! At a static equilibrium e of the constrained problem (stationary Π(e) − λᵀ(C e − c)), the raw residual
//! r = Q(e) − F_ext — elastic force minus external force, both in raw coordinates — is the generalized force the
//! constraints exert: r = Cᵀλ. The reduced residual Tᵀr vanishes (T spans the null space of C), so r lies in
//! the row space of C and λ is unique on a set of linearly independent rows.
//!
//! # Algorithm
//!
//! The elimination ([`crate::constraints::eliminate`]) made one pivot per non-redundant row: the dependent raw
//! coordinates P (those not in [`Reduction::independent`]) are as many as the independent rows I, and C[I, P]
//! is square and nonsingular (Gaussian elimination of the rows with threshold pivoting: C[I, P] = L U with U
//! triangular in pivot order). So λ_I solves the square sparse system C[I, P]ᵀ λ_I = r[P] (faer sparse LU,
//! one refinement step), and redundant rows carry λ = 0 — the split between a redundant row and the rows it
//! repeats is not determined by the equilibrium, only their sum is. The remaining equations
//! C[I, Q]ᵀ λ_I = r[Q] on the independent coordinates Q hold to the solver's residual (they are Tᵀr = 0).
//! Cost: one sparse LU of an m × m matrix with the sparsity of the constraint rows (m = rank of C), plus one
//! force-only assembly for r; both small next to a Newton solve.
//!
//! # Resultants
//!
//! The force the rows R exert on the body along the rigid translation t_c is Σ_{k∈R} λ_k (C_k · t_c): the
//! virtual work of the constraint force Cᵀλ in the translation. Position rows contribute their held
//! components, gradient rows (C_k · t_c = 0) none; layer ties and assembly conditions are internal (their
//! C_k · t_c = 0). Over all rows the sum is tᵀCᵀλ = tᵀQ(e) − tᵀF_ext = −tᵀF_ext (elastic forces do no work in
//! a rigid translation): the reactions balance the applied load.

use faer::prelude::*;
use faer::sparse::{SparseColMat, Triplet};

use super::linear::residual;
use crate::constraints::{LinearConstraints, Reduction};
use crate::error::Error;

/// The multipliers λ (one per row of `constraints`, in order) with Cᵀλ = `raw_residual` on the non-redundant
/// rows of `reduction` (redundant rows: λ = 0). `raw_residual` is Q(e) − F_ext at a converged e, length
/// `reduction.n_raw()`.
///
/// Errors: [`Error::InvalidModel`] when the sizes do not match or the reduction is not of these constraints,
/// [`Error::LinearAlgebra`] if the square system cannot be solved (it is nonsingular by construction).
pub fn constraint_multipliers(
    constraints: &LinearConstraints,
    reduction: &Reduction,
    raw_residual: &[f64],
) -> Result<Vec<f64>, Error> {
    let n = reduction.n_raw();
    let invalid = |message: String| Error::InvalidModel { place: "constraint multipliers".into(), message };
    if raw_residual.len() != n || constraints.len() != reduction.rows() {
        return Err(invalid(format!(
            "{} rows and a residual of {} entries against a reduction of {} rows and {n} coordinates",
            constraints.len(),
            raw_residual.len(),
            reduction.rows()
        )));
    }
    // Column of each dependent raw coordinate in the square system (usize::MAX: independent).
    let mut column = vec![0usize; n];
    for &i in reduction.independent() {
        column[i] = usize::MAX;
    }
    let mut dependent = Vec::with_capacity(n - reduction.n_reduced());
    for (i, c) in column.iter_mut().enumerate() {
        if *c != usize::MAX {
            *c = dependent.len();
            dependent.push(i);
        }
    }
    let mut redundant = vec![false; constraints.len()];
    for &k in reduction.redundant_rows() {
        if let Some(r) = redundant.get_mut(k) {
            *r = true;
        }
    }
    let rows: Vec<usize> = (0..constraints.len()).filter(|&k| !redundant[k]).collect();
    let m = rows.len();
    if m != dependent.len() {
        return Err(invalid(format!("{m} independent rows but {} dependent coordinates", dependent.len())));
    }
    let mut lambda = vec![0.0; constraints.len()];
    if m == 0 {
        return Ok(lambda);
    }
    // A = C[I, P]ᵀ: row = dependent coordinate, column = independent constraint row.
    let mut triplets = Vec::new();
    for (j, &k) in rows.iter().enumerate() {
        for &(i, a) in &constraints.rows[k].terms {
            match column.get(i) {
                Some(&c) if c != usize::MAX => triplets.push(Triplet::new(c, j, a)),
                Some(_) => {}
                None => return Err(invalid(format!("row {k} references coordinate {i} of {n}"))),
            }
        }
    }
    let linear = |message: String| Error::LinearAlgebra { context: "constraint multipliers".into(), message };
    let a = SparseColMat::<usize, f64>::try_new_from_triplets(m, m, &triplets).map_err(|e| linear(format!("{e:?}")))?;
    let lu = a.sp_lu().map_err(|e| linear(format!("{e:?}")))?;
    let b: Vec<f64> = dependent.iter().map(|&i| raw_residual[i]).collect();
    let solve = |rhs: &[f64]| {
        let mut x = rhs.to_vec();
        lu.solve_in_place(MatMut::from_column_major_slice_mut(&mut x, m, 1));
        x
    };
    let mut x = solve(&b);
    // One step of iterative refinement (the system may mix position and gradient rows of different scales).
    let d = solve(&residual(a.as_ref(), &x, &b));
    x.iter_mut().zip(&d).for_each(|(xi, di)| *xi += di);
    if x.iter().any(|v| !v.is_finite()) {
        return Err(linear("non-finite multipliers".into()));
    }
    for (&k, &v) in rows.iter().zip(&x) {
        lambda[k] = v;
    }
    Ok(lambda)
}

/// The force the rows `rows` (indices into `constraints`) exert on the body along each of `translations`
/// (raw rigid translation modes): Σ_k λ_k (C_k · t_c).
pub fn resultant(
    constraints: &LinearConstraints,
    lambda: &[f64],
    rows: impl IntoIterator<Item = usize>,
    translations: &[&[f64]],
) -> Vec<f64> {
    let mut out = vec![0.0; translations.len()];
    for k in rows {
        let (Some(row), Some(&l)) = (constraints.rows.get(k), lambda.get(k)) else { continue };
        if l == 0.0 {
            continue;
        }
        for (o, t) in out.iter_mut().zip(translations) {
            let ct: f64 = row.terms.iter().map(|&(i, a)| a * t.get(i).copied().unwrap_or(0.0)).sum();
            *o += l * ct;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constraints::{ConstraintRow, DEFAULT_TOLERANCE, eliminate};

    fn row(terms: &[(usize, f64)], rhs: f64) -> ConstraintRow {
        ConstraintRow { terms: terms.to_vec(), rhs, label: String::new() }
    }

    /// λ reproduces r = Cᵀλ for a consistent r, with a redundant row (λ = 0) and a chain of ties.
    #[test]
    fn multipliers_reproduce_a_consistent_residual() {
        let mut c = LinearConstraints::default();
        c.push(row(&[(0, 1.0)], 0.0));
        c.push(row(&[(1, 1.0), (0, -1.0)], 0.0));
        c.push(row(&[(2, 2.0), (1, -1.0), (4, 0.5)], 0.0));
        c.push(row(&[(1, 1.0)], 0.0)); // redundant: rows 0 and 1 imply it
        let red = eliminate(6, &c, DEFAULT_TOLERANCE).unwrap();
        assert_eq!(red.redundant_rows(), &[3]);
        let want = [3.0, -2.0, 0.25, 0.0];
        let mut r = vec![0.0; 6];
        for (k, l) in want.iter().enumerate() {
            for &(i, a) in &c.rows[k].terms {
                r[i] += l * a;
            }
        }
        let lambda = constraint_multipliers(&c, &red, &r).unwrap();
        for (got, want) in lambda.iter().zip(want) {
            assert!((got - want).abs() < 1e-14, "{lambda:?}");
        }
        let t = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0];
        let f = resultant(&c, &lambda, 0..1, &[&t]);
        assert!((f[0] - 3.0).abs() < 1e-14);
    }

    #[test]
    fn sizes_are_checked() {
        let mut c = LinearConstraints::default();
        c.push(row(&[(0, 1.0)], 0.0));
        let red = eliminate(2, &c, DEFAULT_TOLERANCE).unwrap();
        assert!(matches!(constraint_multipliers(&c, &red, &[0.0]), Err(Error::InvalidModel { .. })));
        let none = eliminate(2, &LinearConstraints::default(), DEFAULT_TOLERANCE).unwrap();
        assert_eq!(
            constraint_multipliers(&LinearConstraints::default(), &none, &[1.0, 2.0]).unwrap(),
            Vec::<f64>::new()
        );
    }
}
