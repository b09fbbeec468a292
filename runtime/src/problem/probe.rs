//! `[[probes]]`: material points whose displacement (and, on request, strain and stress) is reported.

/// `probes[i].quantities`: what a probe reports besides its displacement.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProbeQuantity {
    /// `"displacement"`: u = r − X (always reported).
    Displacement,
    /// `"rotation"`: beam3d only, the cross-section's small-rotation vector (always reported for beam3d).
    Rotation,
    /// `"strain"`: Green–Lagrange strain in the layer's material frame (JSON `strain`, with `layer`).
    Strain,
    /// `"stress"`: second Piola–Kirchhoff stress S = C : E in the same frame (JSON `stress`, with `layer`).
    Stress,
}

impl ProbeQuantity {
    /// Every quantity, in the order of [`name`](Self::name)s a scene accepts.
    pub const ALL: [ProbeQuantity; 4] =
        [ProbeQuantity::Displacement, ProbeQuantity::Rotation, ProbeQuantity::Strain, ProbeQuantity::Stress];

    /// The name used in scene files (`"displacement"`, `"rotation"`, `"strain"`, `"stress"`).
    pub fn name(self) -> &'static str {
        match self {
            ProbeQuantity::Displacement => "displacement",
            ProbeQuantity::Rotation => "rotation",
            ProbeQuantity::Strain => "strain",
            ProbeQuantity::Stress => "stress",
        }
    }

    /// The quantity a scene name denotes.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|q| q.name() == name)
    }
}

/// A named material point whose displacement (beam3d: also its cross-section rotation) is reported.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    /// `name`: unique, non-empty; the key in the report's `probes` object.
    pub name: String,
    /// `at`: material point in the reference configuration, m — [x, y] for beam2d, [x, y, z] otherwise (curved
    /// bodies: arc length first, see [`Body::radius`](super::Body::radius)).
    pub at: Vec<f64>,
    /// `quantities`: what to report (default empty = `["displacement"]`; displacement, and for beam3d rotation,
    /// are always reported).
    pub quantities: Vec<ProbeQuantity>,
}

impl Probe {
    /// A probe `name` at material point `at` (displacement only).
    pub fn new(name: impl Into<String>, at: impl Into<Vec<f64>>) -> Self {
        Probe { name: name.into(), at: at.into(), quantities: Vec::new() }
    }

    /// This probe also reporting `quantities`.
    pub fn with_quantities(mut self, quantities: impl Into<Vec<ProbeQuantity>>) -> Self {
        self.quantities = quantities.into();
        self
    }

    /// Whether the probe asks for `quantity`.
    pub fn wants(&self, quantity: ProbeQuantity) -> bool {
        self.quantities.contains(&quantity)
    }
}
