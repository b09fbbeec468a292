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
