//! `[initial]` and `loads[i].time_function`: the initial state and the load histories of a dynamic analysis.

/// `[initial]`: the initial velocity field of a dynamic analysis (the initial position is the reference
/// configuration). Default: at rest.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Initial {
    /// `angular_velocity`: [ωx, ωy, ωz], rad/s, a rigid rotation about the first point support (`[[supports]]`
    /// with `at = [x, y(, z)]`; without one, about the origin). beam2d: only ωz (x and y must be 0; `[ωz]` is
    /// accepted too). Empty: none.
    pub angular_velocity: Vec<f64>,
    /// `velocity`: a uniform translation, m/s (2 components for beam2d, 3 otherwise). Empty: none.
    pub velocity: Vec<f64>,
}

impl Initial {
    /// At rest.
    pub fn is_rest(&self) -> bool {
        self.angular_velocity.iter().chain(&self.velocity).all(|v| *v == 0.0)
    }

    /// The angular velocity as [ωx, ωy, ωz] (a single value is ωz).
    pub fn omega(&self) -> [f64; 3] {
        match self.angular_velocity.as_slice() {
            [z] => [0.0, 0.0, *z],
            [x, y, z] => [*x, *y, *z],
            _ => [0.0; 3],
        }
    }
}

/// `loads[i].time_function`: how a point load's magnitude varies in a dynamic analysis, F(t) = f(t) F with the
/// load's `force` F. Static and modal analyses apply F (f = 1).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum TimeFunction {
    /// `"constant"`: f = 1 (the default).
    #[default]
    Constant,
    /// `"ramp"`: f = min(t / ramp_time, 1) (key `ramp_time`, s, > 0).
    Ramp {
        /// `ramp_time`, s.
        ramp_time: f64,
    },
    /// `"sine"`: f = sin(2π frequency t + phase) (keys `frequency`, Hz, > 0, and `phase`, rad, default 0).
    Sine {
        /// `frequency`, Hz.
        frequency: f64,
        /// `phase`, rad.
        phase: f64,
    },
}

impl TimeFunction {
    /// f(t).
    pub fn value(&self, t: f64) -> f64 {
        match *self {
            TimeFunction::Constant => 1.0,
            TimeFunction::Ramp { ramp_time } => (t / ramp_time).min(1.0),
            TimeFunction::Sine { frequency, phase } => (2.0 * std::f64::consts::PI * frequency * t + phase).sin(),
        }
    }

    /// The name used in scene files (`"constant"`, `"ramp"`, `"sine"`).
    pub fn name(&self) -> &'static str {
        match self {
            TimeFunction::Constant => "constant",
            TimeFunction::Ramp { .. } => "ramp",
            TimeFunction::Sine { .. } => "sine",
        }
    }
}
