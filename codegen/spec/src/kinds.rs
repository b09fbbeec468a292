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
        /// Planar three-node beam with quadratic interpolation (Nachbagauer, Pechstein, Irschik & Gerstmayr 2011):
        /// 3 nodes (ξ = 0, ½, 1) × (r, r_y) ∈ R², 12 coordinates.
        Beam2D3Q => "beam2d3q",
        /// Spatial fully parameterized beam BE24 (Shabana & Yakoub 2001): 2 nodes × (r, r_x, r_y, r_z) ∈ R³.
        Beam3D24 => "beam3d24",
        /// Spatial three-node beam with quadratic interpolation (Nachbagauer, Gruber & Gerstmayr 2013; Chrono's
        /// ANCF 3333): 3 nodes (ξ = 0, ½, 1) × (r, r_y, r_z) ∈ R³, 27 coordinates.
        Beam3D3Q => "beam3d3q",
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
        /// Compressible Neo-Hookean, decoupled: Ψ = (μ/2)(Ī1 − 3) + (κ/2)(J − 1)², Ī1 = J^(−2/3) tr C.
        /// Constants per layer: [μ, κ]. Planar elements use plane strain (F33 = 1).
        NeoHookean => "neo_hookean",
        /// Compressible Mooney–Rivlin, decoupled: Ψ = c10 (Ī1 − 3) + c01 (Ī2 − 3) + (κ/2)(J − 1)²,
        /// Ī2 = J^(−4/3) ½((tr C)² − tr C²). Constants per layer: [c10, c01, κ]. Planar: plane strain.
        MooneyRivlin => "mooney_rivlin",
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
        /// One Gauss order less in every direction than `full` (Beam2D12 4 × 2 per layer, BE24 2 × 1 × 1,
        /// Plate48 3 × 3 × 1): cheap, and unstable (hourglass modes) — offered so the failure can be shown and
        /// detected.
        Reduced => "reduced",
        /// Selective reduced integration for the decoupled hyperelastic laws: the isochoric energy on the full
        /// rule, the volumetric energy (κ/2)(J − 1)² on one thickness point per layer at every station of the
        /// full rule (Beam2D12 5 × 1, BE24 3 × 1 × 1, Plate48 4 × 4 × 1 per layer). More than one volumetric
        /// constraint per layer element against one thickness-stretch unknown (a layer's r_y, or the plate's r_z,
        /// per node): it locks partially in bending where F-bar (one point) does not (ARCHITECTURE.md §4.9).
        Sri => "sri",
        /// F-bar, F̄ = (J̄/J)^(1/3) F with J̄ = J at the centre of each layer element. For the decoupled laws
        /// Ψ(F̄) = Ψ_iso(F) + U(J̄), so the element energy is the isochoric part on the full rule plus
        /// U(J_centre) times the layer element's reference volume: one volumetric point per layer at the
        /// centre, weighted by the layer element's reference volume (the sum of the full rule's weights, each
        /// × det J0 at its point on a general reference) — exactly the F-bar energy, and its exact derivatives
        /// are the consistently linearized F-bar force and tangent.
        Fbar => "fbar",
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

impl MaterialKind {
    /// Whether the law is one of the decoupled hyperelastic ones (isochoric + volumetric energy).
    pub fn is_hyperelastic(self) -> bool {
        matches!(self, MaterialKind::NeoHookean | MaterialKind::MooneyRivlin)
    }
}

impl Integration {
    /// Whether the scheme integrates the volumetric energy of a hyperelastic law on its own point set.
    pub fn splits_volume(self) -> bool {
        matches!(self, Integration::Sri | Integration::Fbar)
    }
}

impl ElementKind {
    /// Coordinates of one element.
    pub fn coords(self) -> usize {
        match self {
            ElementKind::Beam2D12 | ElementKind::Beam2D3Q => 12,
            ElementKind::Beam3D24 => 24,
            ElementKind::Beam3D3Q => 27,
            ElementKind::Plate48 => 48,
        }
    }

    /// Spatial dimension (components of r and of every nodal vector).
    pub fn dim(self) -> usize {
        match self {
            ElementKind::Beam2D12 | ElementKind::Beam2D3Q => 2,
            ElementKind::Beam3D24 | ElementKind::Beam3D3Q | ElementKind::Plate48 => 3,
        }
    }

    /// Whether connection-type-1, C0 column kernels exist for this element.
    pub fn has_c0_columns(self) -> bool {
        self == ElementKind::Beam2D12
    }
}
