//! `[[supports]]`: boundary conditions on a boundary of the body or at a material point.

use std::fmt;

/// A boundary of the body, as named by `supports[i].at` or `loads[i].at` (`"x=0"`, `"x=L"`, `"y=0"`, `"y=W"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Boundary {
    /// x = 0 (a curved body: the start of the arc).
    XStart,
    /// x = L (a curved body: the end of the arc).
    XEnd,
    /// y = 0 (plates).
    YStart,
    /// y = W (plates).
    YEnd,
}

impl fmt::Display for Boundary {
    /// As in a scene: `x=0`, `x=L`, `y=0`, `y=W`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Boundary::XStart => "x=0",
            Boundary::XEnd => "x=L",
            Boundary::YStart => "y=0",
            Boundary::YEnd => "y=W",
        })
    }
}

/// `supports[i].kind`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SupportKind {
    /// Position and all gradients fixed.
    Clamped,
    /// Position fixed, gradients free (the only kind at a material point).
    Pinned,
    /// Plate edge: transverse displacement fixed (plates only).
    SimplySupported,
}

impl SupportKind {
    /// The name used in scene files (`"clamped"`, …).
    pub fn name(self) -> &'static str {
        match self {
            SupportKind::Clamped => "clamped",
            SupportKind::Pinned => "pinned",
            SupportKind::SimplySupported => "simply_supported",
        }
    }
}

/// A global axis, as named by `supports[i].components` (`"x"`, `"y"`, `"z"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Axis {
    /// x.
    X,
    /// y.
    Y,
    /// z (3D bodies).
    Z,
}

impl Axis {
    /// The axes of a `dim`-dimensional body, in order.
    pub fn of_dimension(dim: usize) -> &'static [Axis] {
        &[Axis::X, Axis::Y, Axis::Z][..dim.min(3)]
    }

    /// The axis index (x = 0, y = 1, z = 2).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The name used in scene files (`"x"`, …).
    pub fn name(self) -> &'static str {
        ["x", "y", "z"][self.index()]
    }
}

/// `supports[i].at`: where a support acts.
#[derive(Clone, Debug, PartialEq)]
pub enum SupportAt {
    /// The whole cross-section (beams) or edge (plates) on a boundary.
    Boundary(Boundary),
    /// A material point [x, y] / [x, y, z] in the reference configuration, m, whose displacement is held.
    Point(Vec<f64>),
}

impl fmt::Display for SupportAt {
    /// As in a scene: `x=0` or `[x, y]`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SupportAt::Boundary(b) => b.fmt(f),
            SupportAt::Point(p) => {
                let parts: Vec<String> = p.iter().map(|v| v.to_string()).collect();
                write!(f, "[{}]", parts.join(", "))
            }
        }
    }
}

/// One support.
#[derive(Clone, Debug, PartialEq)]
pub struct Support {
    /// `at`: a boundary, or (with [`SupportKind::Pinned`]) a material point.
    pub at: SupportAt,
    /// `kind`: what the support holds.
    pub kind: SupportKind,
    /// `components`: a point support's held global displacement components in the order given (`None`: all of
    /// the body's axes). Not used by boundary supports.
    pub components: Option<Vec<Axis>>,
}

impl Support {
    /// A support of `kind` on boundary `at`.
    pub fn boundary(at: Boundary, kind: SupportKind) -> Self {
        Support { at: SupportAt::Boundary(at), kind, components: None }
    }

    /// A pinned material point `at` holding `components` (`None`: every component).
    pub fn point(at: impl Into<Vec<f64>>, components: Option<Vec<Axis>>) -> Self {
        Support { at: SupportAt::Point(at.into()), kind: SupportKind::Pinned, components }
    }

    /// The held components of a point support as axis indices, in the order given; all `dim` by default.
    pub fn held_components(&self, dim: usize) -> Vec<usize> {
        match &self.components {
            None => (0..dim).collect(),
            Some(axes) => axes.iter().map(|a| a.index()).collect(),
        }
    }

    /// The label of this support's constraint rows: `supports[i] (kind at AT)`.
    pub fn label(&self, i: usize) -> String {
        format!("supports[{i}] ({} at {})", self.kind.name(), self.at)
    }
}
