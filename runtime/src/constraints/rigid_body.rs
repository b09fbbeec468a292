//! Support check: do the constraints remove every rigid-body motion?
//!
//! A rigid-body mode δe_m (translation, rotation of the whole model) costs no strain energy, so unless the
//! homogeneous constraints C δe = 0 exclude it, the tangent stiffness is singular and no static solution exists.
//! The check works on the k ≤ 6 given modes only: A = C R (rows × k), columns scaled to unit length (so metres vs
//! radians do not matter), G = AᵀA, and an eigenvalue of G ≤ 1e-10 · max(trace G, tiny) marks a free combination.

use nalgebra::{DMatrix, SymmetricEigen};

use super::LinearConstraints;
use crate::error::Error;

/// Relative eigenvalue threshold below which a combination of rigid-body modes counts as unconstrained.
const FREE_TOLERANCE: f64 = 1e-10;

/// Checks that no nonzero combination of `modes` (name, raw δe of length `n_raw`, e.g. `("translation along
/// x", …)`) satisfies C δe = 0. Returns [`Error::RigidBodyMotion`] naming each free combination by its
/// dominant modes (`"rotation about z"`, `"translation along x + rotation about z"`; several free combinations
/// are joined by `" and "`), or [`Error::InvalidModel`] if a mode has the wrong length or a constraint index is
/// out of range.
pub fn check_supported(
    n_raw: usize,
    constraints: &LinearConstraints,
    modes: &[(String, Vec<f64>)],
) -> Result<(), Error> {
    free_combinations(n_raw, constraints, modes, None)
}

/// [`check_supported`], also collecting the free combinations as raw vectors into `subspace`.
fn free_combinations(
    n_raw: usize,
    constraints: &LinearConstraints,
    modes: &[(String, Vec<f64>)],
    mut subspace: Option<&mut Vec<Vec<f64>>>,
) -> Result<(), Error> {
    let k = modes.len();
    if k == 0 {
        return Ok(());
    }
    for (name, v) in modes {
        if v.len() != n_raw {
            return Err(Error::InvalidModel {
                place: format!("rigid-body mode `{name}`"),
                message: format!("has {} entries, the model has {n_raw} coordinates", v.len()),
            });
        }
    }
    // A = C R, accumulated directly into G = AᵀA row by row (k ≤ 6: O(rows · k²)).
    // Alongside, the size of each column without cancellation, Σ_rows (Σ_i |c_i v_i|)²: the scale of a mode.
    let mut g = DMatrix::<f64>::zeros(k, k);
    let mut magnitude = vec![0.0; k];
    let mut a_row = vec![0.0; k];
    let mut abs_row = vec![0.0; k];
    for row in &constraints.rows {
        a_row.iter_mut().for_each(|x| *x = 0.0);
        abs_row.iter_mut().for_each(|x| *x = 0.0);
        for &(i, c) in &row.terms {
            if i >= n_raw {
                return Err(Error::InvalidModel {
                    place: format!("constraint `{}`", row.label),
                    message: format!("coordinate {i} out of range (model has {n_raw} coordinates)"),
                });
            }
            for (m, (_, v)) in modes.iter().enumerate() {
                a_row[m] += c * v[i];
                abs_row[m] += (c * v[i]).abs();
            }
        }
        for (m, x) in abs_row.iter().enumerate() {
            magnitude[m] += x * x;
        }
        for a in 0..k {
            for b in 0..k {
                g[(a, b)] += a_row[a] * a_row[b];
            }
        }
    }
    if g.iter().any(|x| !x.is_finite()) {
        return Err(Error::InvalidModel {
            place: "rigid-body check".into(),
            message: "constraint coefficients or rigid-body modes are not finite".into(),
        });
    }
    // Scale columns of A by their size without cancellation: G_s = D G D with D = diag(1/‖|C| |v_m|‖), so metres
    // vs radians do not matter and a mode the rows cancel exactly up to round-off (a rigid motion of tied layer
    // elements: residues ~1e-19) keeps a tiny column instead of being blown up to unit length and passing as
    // held. An untouched mode (zero column) keeps scale 1 and shows up as a zero eigenvalue.
    let s: Vec<f64> = magnitude.iter().map(|&m2| if m2 > 0.0 { m2.sqrt() } else { 1.0 }).collect();
    let gs = DMatrix::from_fn(k, k, |a, b| g[(a, b)] / (s[a] * s[b]));
    let eig = SymmetricEigen::new(gs.clone());
    let trace: f64 = (0..k).map(|m| gs[(m, m)]).sum();
    let threshold = FREE_TOLERANCE * trace.max(f64::MIN_POSITIVE);
    let free: Vec<usize> = (0..k).filter(|&i| eig.eigenvalues[i] <= threshold).collect();
    if free.is_empty() {
        return Ok(());
    }
    if let Some(out) = subspace.as_deref_mut() {
        // The free combinations as raw vectors Σ_m (a_m / s_m) δe_m (the eigenvectors are in scaled columns).
        for &i in &free {
            let mut v = vec![0.0; n_raw];
            for (m, (_, mode)) in modes.iter().enumerate() {
                let a = eig.eigenvectors[(m, i)] / s[m];
                v.iter_mut().zip(mode).for_each(|(x, y)| *x += a * y);
            }
            out.push(v);
        }
    }
    // Canonical basis of the free subspace (eigenvectors of a repeated eigenvalue are arbitrary): reduced row
    // echelon form with pivots in mode order, so "x and y free" reads as two plain translations.
    let mut basis: Vec<Vec<f64>> = free.iter().map(|&i| eig.eigenvectors.column(i).iter().copied().collect()).collect();
    let mut combos = Vec::new();
    let mut used = vec![false; basis.len()];
    for col in 0..k {
        let pivot = (0..basis.len())
            .filter(|&r| !used[r])
            .max_by(|&x, &y| basis[x][col].abs().total_cmp(&basis[y][col].abs()).then(y.cmp(&x)));
        let Some(p) = pivot else { break };
        if basis[p][col].abs() < 1e-8 {
            continue;
        }
        used[p] = true;
        let f = basis[p][col];
        basis[p].iter_mut().for_each(|x| *x /= f);
        let pivot_row = basis[p].clone();
        for (r, row) in basis.iter_mut().enumerate() {
            let f = row[col];
            if r != p && f != 0.0 {
                row.iter_mut().zip(&pivot_row).for_each(|(x, y)| *x -= f * y);
            }
        }
        combos.push(p);
    }
    let names: Vec<String> = combos
        .iter()
        .map(|&p| {
            let v = &basis[p];
            let big = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let parts: Vec<&str> = (0..k).filter(|&m| v[m].abs() >= 0.1 * big).map(|m| modes[m].0.as_str()).collect();
            parts.join(" + ")
        })
        .collect();
    Err(Error::RigidBodyMotion { modes: names.join(" and ") })
}

/// The independent combinations of `modes` that the constraints leave free (none when [`check_supported`]
/// passes) as raw vectors (C δe = 0), with their names: a free body's rigid-body modes, which a modal analysis at
/// the reference state allows and reports as zero-frequency modes.
pub fn free_rigid_modes(
    n_raw: usize,
    constraints: &LinearConstraints,
    modes: &[(String, Vec<f64>)],
) -> Result<(Vec<Vec<f64>>, String), Error> {
    let mut subspace = Vec::new();
    match free_combinations(n_raw, constraints, modes, Some(&mut subspace)) {
        Ok(()) => Ok((Vec::new(), String::new())),
        Err(Error::RigidBodyMotion { modes }) => Ok((subspace, modes)),
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constraints::ConstraintRow;

    /// Planar "model": 3 points at x = 0, 1, 2 (y = 0) with coordinates (x_i, y_i) at 2i, 2i+1.
    fn modes() -> Vec<(String, Vec<f64>)> {
        let pts = [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)];
        let mut tx = vec![0.0; 6];
        let mut ty = vec![0.0; 6];
        let mut rz = vec![0.0; 6];
        for (i, &(x, y)) in pts.iter().enumerate() {
            tx[2 * i] = 1.0;
            ty[2 * i + 1] = 1.0;
            rz[2 * i] = -y * 1000.0; // deliberately badly scaled: column scaling must handle it
            rz[2 * i + 1] = x * 1000.0;
        }
        vec![("translation along x".into(), tx), ("translation along y".into(), ty), ("rotation about z".into(), rz)]
    }

    fn fixes(coords: &[usize]) -> LinearConstraints {
        let mut c = LinearConstraints::default();
        for &k in coords {
            c.fix(k, 0.0, format!("fix {k}"));
        }
        c
    }

    fn free(c: &LinearConstraints) -> Option<String> {
        match check_supported(6, c, &modes()) {
            Ok(()) => None,
            Err(Error::RigidBodyMotion { modes }) => Some(modes),
            Err(e) => panic!("unexpected {e}"),
        }
    }

    #[test]
    fn clamped_and_simply_supported_are_fine() {
        assert_eq!(free(&fixes(&[0, 1, 3])), None); // pin + roller
        assert_eq!(free(&fixes(&[0, 1, 5])), None);
    }

    #[test]
    fn free_modes_are_named() {
        assert_eq!(free(&fixes(&[0, 1])).as_deref(), Some("rotation about z"));
        assert_eq!(free(&fixes(&[1, 3, 5])).as_deref(), Some("translation along x"));
        assert_eq!(
            free(&fixes(&[])).as_deref(),
            Some("translation along x and translation along y and rotation about z")
        );
        // Only y of the middle point: x translation free; rotation about the middle point free too.
        // (rotation about the middle point = translation along y + rotation about z).
        assert_eq!(
            free(&fixes(&[3])).as_deref(),
            Some("translation along x and translation along y + rotation about z")
        );
        // Only x fixed at point 0: y translation and rotation about point 0 are free.
        assert_eq!(free(&fixes(&[0])).as_deref(), Some("translation along y and rotation about z"));
    }

    #[test]
    fn free_combinations_are_counted() {
        let count = |c: &LinearConstraints| {
            let (vectors, _) = free_rigid_modes(6, c, &modes()).unwrap();
            // each free combination satisfies the homogeneous constraints
            for v in &vectors {
                for row in &c.rows {
                    let r: f64 = row.terms.iter().map(|&(i, a)| a * v[i]).sum();
                    assert!(r.abs() < 1e-12, "{r}");
                }
            }
            vectors.len()
        };
        assert_eq!(count(&fixes(&[0, 1, 3])), 0);
        assert_eq!(count(&fixes(&[0, 1])), 1);
        assert_eq!(count(&fixes(&[0])), 2);
        assert_eq!(count(&fixes(&[])), 3);
    }

    #[test]
    fn combination_is_named() {
        // y_0 = x_1 kinematically ties rotation and translation: t_y + r_z/…… combinations.
        let mut c = fixes(&[1]);
        c.push(ConstraintRow { terms: vec![(2, 1.0), (3, 1.0)], rhs: 0.0, label: "x1 + y1".into() });
        // Constrained: y_0 = 0 kills t_y (rz leaves y_0 = 0); x1 + y1 = t_x + 1000 θ  → free: t_x − θ/1000.
        assert_eq!(free(&c).as_deref(), Some("translation along x + rotation about z"));
    }

    #[test]
    fn wrong_mode_length_is_an_error() {
        let m = vec![("t".to_string(), vec![1.0; 3])];
        assert!(matches!(check_supported(6, &fixes(&[0]), &m), Err(Error::InvalidModel { .. })));
    }
}
