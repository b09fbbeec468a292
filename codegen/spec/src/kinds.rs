//! The four axes of a kernel combination, each with the name the catalogue and kernel keys use.

use std::fmt;

/// A catalogue or scene name that names no value of an axis.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    /// Which axis (`element`, `material`, `integration`, `geometry`).
    pub axis: &'static str,
    /// The name given.
    pub given: String,
    /// The names accepted.
    pub expected: &'static [&'static str],
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown {} `{}` (expected {})", self.axis, self.given, self.expected.join(" | "))
    }
}

impl std::error::Error for ParseError {}

/// Defines a `Copy` enum with its catalogue names, `name()`, `from_name()`, `ALL` and `Display`.
macro_rules! named_enum {
    ($(#[$meta:meta])* $name:ident, $axis:literal, { $($(#[$vmeta:meta])* $variant:ident => $text:literal),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum $name {
            $($(#[$vmeta])* $variant),+
        }

        impl $name {
            /// Every value, in declaration order.
            pub const ALL: &'static [$name] = &[$($name::$variant),+];

            /// The name used in kernel keys and the catalogue.
            pub fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text),+
                }
            }

            /// The value with catalogue name `name`.
            pub fn from_name(name: &str) -> Result<Self, ParseError> {
                match name {
                    $($text => Ok($name::$variant),)+
                    other => Err(ParseError {
                        axis: $axis,
                        given: other.to_string(),
                        expected: &[$($text),+],
                    }),
                }
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

named_enum!(
    /// Element formulation.
    ElementKind, "element", {
        /// Planar fully parameterized beam (Omar & Shabana 2001): 2 nodes × (r, r_x, r_y) ∈ R², 12 coordinates.
        Beam2D12 => "beam2d12",
        /// Spatial fully parameterized beam BE24 (Shabana & Yakoub 2001): 2 nodes × (r, r_x, r_y, r_z) ∈ R³.
        Beam3D24 => "beam3d24",
        /// Fully parameterized plate (Mikkola & Shabana 2003): 4 nodes × (r, r_x, r_y, r_z) ∈ R³, 48 coordinates.
        Plate48 => "plate48",
    }
);

named_enum!(
    /// Constitutive model of the layers an element integrates.
    MaterialKind, "material", {
        /// St. Venant–Kirchhoff, isotropic: (λ, μ) per layer (a planar layer passes its plane-stress or
        /// plane-strain λ).
        SvkIsotropic => "svk",
        /// St. Venant–Kirchhoff with a general Voigt stiffness per layer (a rotated orthotropic ply): its upper
        /// triangle, row-major (6 entries in 2D, Voigt [E11, E22, 2E12]; 21 in 3D).
        SvkAnisotropic => "svk_aniso",
    }
);

named_enum!(
    /// Quadrature scheme.
    Integration, "integration", {
        /// The element's full Gauss rule on the plain continuum. Exact for the Beam2D12 SVK force and Jacobian
        /// (5 points along x, 3 through each layer); for BE24 (Chrono's 3 × 2 × 2) and Plate48 (4 × 4 in-plane,
        /// 2 through each layer) the references' rules, not exact, and locking in bending when ν ≠ 0.
        Full => "full",
        /// Poisson-locking remedy: the ν = 0 part D0 on the full rule, the Poisson coupling Dv at reduced
        /// cross-section points. Material block per layer: [D0, Dv] ([`crate::SplitLayout`]).
        PoissonSplit => "poisson_split",
    }
);

named_enum!(
    /// Reference (stress-free) configuration of an element.
    Geometry, "geometry", {
        /// Straight, gradients orthonormal in the reference state (any rigid placement): F = ∂r/∂X directly.
        Prismatic => "prismatic",
        /// Any stress-free reference given by its coordinates e0, appended to the prismatic parameters: the law
        /// acts in the local orthonormal frame of the reference gradients.
        General => "general",
    }
);

impl ElementKind {
    /// Coordinates of one element.
    pub fn coords(self) -> usize {
        match self {
            ElementKind::Beam2D12 => 12,
            ElementKind::Beam3D24 => 24,
            ElementKind::Plate48 => 48,
        }
    }

    /// Spatial dimension (components of r and of every nodal vector).
    pub fn dim(self) -> usize {
        match self {
            ElementKind::Beam2D12 => 2,
            ElementKind::Beam3D24 | ElementKind::Plate48 => 3,
        }
    }

    /// Whether connection-type-1, C0 column kernels exist for this element.
    pub fn has_c0_columns(self) -> bool {
        self == ElementKind::Beam2D12
    }
}
