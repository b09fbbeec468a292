//! Primitive value checks shared by the problem's validation and the scene lowering: each takes the file and
//! the dotted key path and returns an [`Error::SceneValue`] that names them.

use crate::error::Error;
pub(crate) use crate::error::value_error;

/// Longest name or snippet of the scene echoed into a message, in characters; longer ones are cut ([`clip`]).
pub const MAX_ECHO: usize = 80;

/// `s` as echoed in a message: whole up to [`MAX_ECHO`] characters, else its first [`MAX_ECHO`] characters, an
/// ellipsis and the original length (`aaaa… (52000000 characters)`), so that a huge name or value in a scene
/// cannot blow an error message (and the failure JSON that copies it) up to its own size.
pub fn clip(s: &str) -> String {
    match s.char_indices().nth(MAX_ECHO) {
        None => s.to_owned(),
        Some((end, _)) => format!("{}… ({} characters)", &s[..end], s.chars().count()),
    }
}

/// `s` quoted as a scene string (`"tip"`, escapes as in Rust's `{:?}`), cut like [`clip`]:
/// `"pppp…" (52000000 characters)`.
pub fn quoted(s: &str) -> String {
    match s.char_indices().nth(MAX_ECHO) {
        None => format!("{s:?}"),
        Some((end, _)) => {
            let head = format!("{:?}", &s[..end]);
            format!("{}…\" ({} characters)", &head[..head.len() - 1], s.chars().count())
        }
    }
}

/// A number as echoed in a message: as written for ordinary magnitudes (`0.002`, `-1.5`, `2500`), in short
/// scientific form (shortest round-trip digits) for very large or small ones (`1e308`, `5e-324`, `2.07e11`),
/// never the hundreds of digits of plain `{}` formatting.
pub fn num(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() || (1e-4..1e6).contains(&a) { format!("{v}") } else { format!("{v:e}") }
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
        Err(value_error(file, key, format!("must be a positive finite number, got {}", num(v))))
    }
}

/// `v` must be finite and ≥ 0.
pub(crate) fn non_negative(file: &str, key: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(value_error(file, key, format!("must be a finite number ≥ 0, got {}", num(v))))
    }
}

/// `v` must be finite.
pub(crate) fn finite(file: &str, key: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() { Ok(()) } else { Err(value_error(file, key, format!("must be a finite number, got {}", num(v)))) }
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
    let parts: Vec<String> = v.iter().map(|x| num(*x)).collect();
    format!("({})", parts.join(", "))
}

/// Component names for a `dim`-vector: `planar` for 2, `spatial` otherwise.
pub(crate) fn names(dim: usize, planar: &'static str, spatial: &'static str) -> &'static str {
    if dim == 2 { planar } else { spatial }
}

/// The error of a point support's component `name` (index `j`) that is not one of the body's axes or repeated.
pub(crate) fn bad_component(file: &str, key: &str, j: usize, name: &str, dim: usize) -> Error {
    let axes = &["x", "y", "z"][..dim];
    value_error(
        file,
        &format!("{key}.components[{j}]"),
        format!("{} is not one of {axes:?} or is repeated", quoted(name)),
    )
}
