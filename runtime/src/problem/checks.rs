//! Primitive value checks shared by the problem's validation and the scene lowering: each takes the file and
//! the dotted key path and returns an [`Error::SceneValue`] that names them.

use crate::error::Error;
pub(crate) use crate::error::value_error;

/// "`key`: X is not available yet (available: …)".
pub(crate) fn not_available(file: &str, key: &str, what: &str, available: &str) -> Error {
    value_error(file, key, format!("{what} is not available yet (available: {available})"))
}

/// `body.integration` named `name` is not available for a body of `element` (`spatial`: beam3d or plate).
pub(crate) fn unavailable_integration(file: &str, name: &str, element: &str, spatial: bool) -> Error {
    if spatial {
        not_available(
            file,
            "body.integration",
            &format!("integration {name:?} for {element}"),
            "\"full\", \"poisson_split\"",
        )
    } else {
        not_available(file, "body.integration", &format!("integration {name:?}"), "\"full\"")
    }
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

/// Component names for a `dim`-vector: `planar` for 2, `spatial` otherwise.
pub(crate) fn names(dim: usize, planar: &'static str, spatial: &'static str) -> &'static str {
    if dim == 2 { planar } else { spatial }
}

/// The error of a point support's component `name` (index `j`) that is not one of the body's axes or repeated.
pub(crate) fn bad_component(file: &str, key: &str, j: usize, name: &str, dim: usize) -> Error {
    let axes = &["x", "y", "z"][..dim];
    value_error(file, &format!("{key}.components[{j}]"), format!("{name:?} is not one of {axes:?} or is repeated"))
}
