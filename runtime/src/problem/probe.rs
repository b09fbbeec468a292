//! `[[probes]]`: material points whose displacement is reported.

/// A named material point whose displacement (beam3d: also its cross-section rotation) is reported.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    /// `name`: unique, non-empty; the key in the report's `probes` object.
    pub name: String,
    /// `at`: material point in the reference configuration, m — [x, y] for beam2d, [x, y, z] otherwise (curved
    /// bodies: arc length first, see [`Body::radius`](super::Body::radius)).
    pub at: Vec<f64>,
}

impl Probe {
    /// A probe `name` at material point `at`.
    pub fn new(name: impl Into<String>, at: impl Into<Vec<f64>>) -> Self {
        Probe { name: name.into(), at: at.into() }
    }
}
