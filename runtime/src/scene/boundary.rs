//! Boundary names in scene files: `"x=0"`, `"x=L"`, `"x=<number>"`, `"y=0"`, `"y=W"`, `"y=<number>"`.

use crate::problem::Boundary;

/// Relative tolerance (to the body's size along that axis) for a numeric boundary position.
pub const BOUNDARY_TOLERANCE: f64 = 1e-12;

/// Parses a boundary name against a body of size `length` (x) × `width` (y). Spaces are ignored. A number must
/// equal 0 or the size within [`BOUNDARY_TOLERANCE`] · size. The error says what is accepted.
pub fn parse_boundary(at: &str, length: f64, width: f64) -> Result<Boundary, String> {
    let compact: String = at.chars().filter(|c| !c.is_whitespace()).collect();
    let expected = "expected \"x=0\", \"x=L\", \"y=0\" or \"y=W\" (or x=/y= followed by 0 or the body's size)";
    let Some((axis, value)) = compact.split_once('=') else {
        return Err(format!("cannot read {at:?} as a boundary: {expected}"));
    };
    let (size, size_name, start, end) = match axis {
        "x" | "X" => (length, "L", Boundary::XStart, Boundary::XEnd),
        "y" | "Y" => (width, "W", Boundary::YStart, Boundary::YEnd),
        _ => return Err(format!("cannot read {at:?} as a boundary: {expected}")),
    };
    if value == size_name || value == size_name.to_lowercase() {
        return Ok(end);
    }
    let Ok(v) = value.parse::<f64>() else {
        return Err(format!("cannot read {at:?} as a boundary: {expected}"));
    };
    let tol = BOUNDARY_TOLERANCE * size.abs();
    if v.abs() <= tol {
        Ok(start)
    } else if (v - size).abs() <= tol {
        Ok(end)
    } else {
        Err(format!(
            "{at:?} is not a boundary of the body: {axis} must be 0 or {size_name} = {size} (interior supports are not available)"
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_numbers() {
        assert_eq!(parse_boundary("x=0", 2.0, 0.1), Ok(Boundary::XStart));
        assert_eq!(parse_boundary(" x = L ", 2.0, 0.1), Ok(Boundary::XEnd));
        assert_eq!(parse_boundary("x=2.0", 2.0, 0.1), Ok(Boundary::XEnd));
        assert_eq!(parse_boundary("x=0.0", 2.0, 0.1), Ok(Boundary::XStart));
        assert_eq!(parse_boundary("y=W", 2.0, 0.1), Ok(Boundary::YEnd));
        assert!(parse_boundary("x=1.0", 2.0, 0.1).is_err());
        assert!(parse_boundary("z=0", 2.0, 0.1).is_err());
        assert!(parse_boundary("left", 2.0, 0.1).is_err());
    }
}
