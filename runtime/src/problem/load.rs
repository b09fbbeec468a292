//! `[[loads]]`: external loads, applied in full at load factor 1 and in equal increments before it.

use super::Boundary;

/// One external load (`loads[i].kind` selects the variant).
#[derive(Clone, Debug, PartialEq)]
pub enum Load {
    /// `kind = "point"`: a force of fixed direction at a material point.
    Point {
        /// `at`: material point in the reference configuration, m ([x, y] for beam2d, [x, y, z] otherwise).
        at: Vec<f64>,
        /// `force`: N, same number of components as `at`.
        force: Vec<f64>,
    },
    /// `kind = "gravity"`: the body force ρ g over every layer.
    Gravity {
        /// `acceleration`: g, m/s² ([gx, gy] for beam2d, [gx, gy, gz] otherwise).
        acceleration: Vec<f64>,
    },
    /// `kind = "moment"`: a moment on a beam3d end cross-section (the other elements: not available yet).
    Moment {
        /// `at`: the cross-section, [`Boundary::XStart`] or [`Boundary::XEnd`].
        at: Boundary,
        /// `moment`: [mx, my, mz], N·m.
        moment: Vec<f64>,
    },
}

impl Load {
    /// The `kind` name used in scene files (`"point"`, `"gravity"`, `"moment"`).
    pub fn kind_name(&self) -> &'static str {
        match self {
            Load::Point { .. } => "point",
            Load::Gravity { .. } => "gravity",
            Load::Moment { .. } => "moment",
        }
    }
}
