//! Primitive value checks shared by the scene validation: each takes the file and the dotted key path and returns
//! an [`Error::SceneValue`] that names them.

use crate::error::Error;

/// An [`Error::SceneValue`] for `key` in `file`.
pub(crate) fn value_error(file: &str, key: &str, message: impl Into<String>) -> Error {
    Error::SceneValue { file: file.to_owned(), key: key.to_owned(), message: message.into() }
}

/// "`key`: X is not available yet (available: …)".
pub(crate) fn not_available(file: &str, key: &str, what: &str, available: &str) -> Error {
    value_error(file, key, format!("{what} is not available yet (available: {available})"))
}

/// `v` must be finite and > 0.
pub(crate) fn positive(file: &str, key: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(value_error(file, key, format!("must be a positive finite number, got {v}")))
    }
}

/// `v` must be finite and ≥ 0.
pub(crate) fn non_negative(file: &str, key: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(value_error(file, key, format!("must be a finite number ≥ 0, got {v}")))
    }
}

/// `v` must be finite.
pub(crate) fn finite(file: &str, key: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() { Ok(()) } else { Err(value_error(file, key, format!("must be a finite number, got {v}"))) }
}

/// `lo ≤ n ≤ hi` for a count.
pub(crate) fn count_in(file: &str, key: &str, n: usize, lo: usize, hi: usize) -> Result<(), Error> {
    if (lo..=hi).contains(&n) {
        Ok(())
    } else {
        Err(value_error(file, key, format!("must be an integer from {lo} to {hi}, got {n}")))
    }
}

/// A vector of exactly `dim` finite components; `what` names them, e.g. "(x, y)".
pub(crate) fn finite_vector(
    file: &str,
    key: &str,
    v: &[f64],
    dim: usize,
    what: &str,
    element: &str,
) -> Result<(), Error> {
    if v.len() != dim {
        return Err(value_error(
            file,
            key,
            format!("must have {dim} components {what} for a {element} body, got {}", v.len()),
        ));
    }
    for (i, x) in v.iter().enumerate() {
        finite(file, &format!("{key}[{i}]"), *x)?;
    }
    Ok(())
}

/// Formats a point as "(x, y)".
pub(crate) fn point(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
    format!("({})", parts.join(", "))
}

/// Body checks of the spatial elements (beam3d, plate): integration `full` or `poisson_split`. Every connection,
/// continuity and layer-element choice is available (combined layer elements only with type 1 + C1, checked with
/// the other elements in `validate`).
pub(crate) fn spatial_body(b: &super::schema::Body, file: &str) -> Result<(), Error> {
    use super::schema::IntegrationKind;
    if !matches!(b.integration_kind(), IntegrationKind::Full | IntegrationKind::PoissonSplit) {
        return Err(not_available(
            file,
            "body.integration",
            &format!("integration {:?} for {}", b.integration_kind().name(), b.element.name()),
            "\"full\", \"poisson_split\"",
        ));
    }
    Ok(())
}

/// A plate material point must satisfy 0 ≤ x ≤ L, 0 ≤ y ≤ W, −H/2 ≤ z ≤ H/2 (relative slack
/// [`INSIDE_TOLERANCE`](super::INSIDE_TOLERANCE)).
pub(crate) fn plate_inside(
    at: &[f64],
    key: &str,
    what: &str,
    b: &super::schema::Body,
    file: &str,
) -> Result<(), Error> {
    let (l, w, h) = (b.length, b.width, b.total_thickness());
    let c = |i: usize| at.get(i).copied().unwrap_or(0.0);
    let (x, y, z) = (c(0), c(1), c(2));
    let tol = super::INSIDE_TOLERANCE;
    if x >= -tol * l
        && x <= l * (1.0 + tol)
        && y >= -tol * w
        && y <= w * (1.0 + tol)
        && z.abs() <= 0.5 * h * (1.0 + tol)
    {
        Ok(())
    } else {
        Err(value_error(
            file,
            key,
            format!(
                "{what} at {} is outside the plate, which spans 0 ≤ x ≤ {l}, 0 ≤ y ≤ {w} and {} ≤ z ≤ {} \
                 (z = 0 is the mid-surface)",
                point(at),
                -0.5 * h,
                0.5 * h
            ),
        ))
    }
}

/// A beam3d material point must satisfy 0 ≤ x ≤ L, −H/2 ≤ y ≤ H/2, −W/2 ≤ z ≤ W/2 (W = `width`, relative
/// slack [`INSIDE_TOLERANCE`](super::INSIDE_TOLERANCE)).
pub(crate) fn beam3d_inside(
    at: &[f64],
    key: &str,
    what: &str,
    b: &super::schema::Body,
    file: &str,
) -> Result<(), Error> {
    let (l, w, h) = (b.length, b.width, b.total_thickness());
    let c = |i: usize| at.get(i).copied().unwrap_or(0.0);
    let (x, y, z) = (c(0), c(1), c(2));
    let tol = super::INSIDE_TOLERANCE;
    if x >= -tol * l && x <= l * (1.0 + tol) && y.abs() <= 0.5 * h * (1.0 + tol) && z.abs() <= 0.5 * w * (1.0 + tol) {
        Ok(())
    } else {
        Err(value_error(
            file,
            key,
            format!(
                "{what} at {} is outside the beam, which spans 0 ≤ x ≤ {l}, {} ≤ y ≤ {} and {} ≤ z ≤ {} \
                 (y = 0 is the laminate mid-surface, z = 0 the width centre)",
                point(at),
                -0.5 * h,
                0.5 * h,
                -0.5 * w,
                0.5 * w
            ),
        ))
    }
}

/// A beam3d moment: `at` a cross-section "x=0" or "x=L", `moment` three finite components (N·m).
pub(crate) fn beam3d_moment(
    l: &super::schema::Load,
    key: &str,
    b: &super::schema::Body,
    file: &str,
) -> Result<(), Error> {
    use super::schema::Boundary;
    use super::values::LoadAt;
    let Some(LoadAt::Boundary(at)) = &l.at else {
        return Err(value_error(
            file,
            &format!("{key}.at"),
            "a moment acts on a cross-section: at = \"x=0\" or \"x=L\"",
        ));
    };
    match super::boundary::parse_boundary(at, b.length, b.width) {
        Ok(Boundary::XStart | Boundary::XEnd) => {}
        Ok(_) => {
            return Err(value_error(
                file,
                &format!("{key}.at"),
                format!("{at:?}: a beam moment acts at \"x=0\" or \"x=L\""),
            ));
        }
        Err(m) => return Err(value_error(file, &format!("{key}.at"), m)),
    }
    let m = l.moment.as_deref().unwrap_or_default();
    finite_vector(file, &format!("{key}.moment"), m, 3, "(mx, my, mz)", "beam3d")
}

/// Component names for a `dim`-vector: `planar` for 2, `spatial` otherwise.
pub(crate) fn names(dim: usize, planar: &'static str, spatial: &'static str) -> &'static str {
    if dim == 2 { planar } else { spatial }
}
