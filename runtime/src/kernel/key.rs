//! Names of kernel combinations: element × material × integration × layer count × reference geometry.

use std::fmt;

/// Element formulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ElementKind {
    /// Planar fully parameterized beam, 2 nodes × (r, r_x, r_y) ∈ R², 12 coordinates (Omar & Shabana 2001).
    Beam2D12,
    /// Spatial fully parameterized beam BE24, 2 nodes × (r, r_x, r_y, r_z) ∈ R³ (Shabana & Yakoub 2001).
    Beam3D24,
    /// Fully parameterized plate, 4 nodes × (r, r_x, r_y, r_z) ∈ R³, 48 coordinates (Mikkola & Shabana 2003).
    Plate48,
}

/// Constitutive model of the layers an element integrates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MaterialKind {
    /// St. Venant–Kirchhoff, isotropic: parameters (λ, μ) per layer; plane stress uses the condensed λ.
    SvkIsotropic,
    /// St. Venant–Kirchhoff with a general Voigt stiffness per layer (a rotated orthotropic ply): its upper
    /// triangle row-major, 6 entries in 2D (Voigt [E11, E22, 2E12]), 21 in 3D.
    SvkAnisotropic,
}

/// Quadrature scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Integration {
    /// The element's full Gauss rule on the plain continuum. Exact for the Beam2D12 SVK force and Jacobian (5
    /// points along x, 3 through each layer); for BE24 (Chrono's 3 × 2 × 2) and Plate48 (4 × 4 in-plane, 2
    /// through each layer) it is the references' rule, not exact for the quartic SVK energy of the cubic shape
    /// functions, and it locks in bending when ν ≠ 0 (use `PoissonSplit`).
    Full,
    /// Poisson-locking remedy: the elasticity tensor split into a ν = 0 part integrated with the full rule and
    /// the Poisson coupling integrated at reduced points through the cross-section (3D elements).
    PoissonSplit,
}

/// Reference (stress-free) configuration of an element.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Geometry {
    /// Straight element with its gradients orthonormal in the reference state (any rigid placement).
    Prismatic,
    /// Any stress-free reference (curved, tapered, skewed): the kernel parameters are the prismatic layout of
    /// the same element, material, integration and layer count, followed by the element's reference
    /// coordinates e0 (`n_coords` values, element order). The material law acts in the local orthonormal frame
    /// of the reference gradients (see [`generic::general`](crate::kernel::generic::general)); generated
    /// kernels form the same frame at every quadrature point (`ancf_codegen::reference`).
    General,
}

impl Geometry {
    /// Name used in kernel keys and the catalogue (`"prismatic"`, `"general"`).
    pub fn name(self) -> &'static str {
        match self {
            Geometry::Prismatic => "prismatic",
            Geometry::General => "general",
        }
    }
}

/// A kernel combination. The generated catalogue and the generic kernels are looked up by it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct KernelKey {
    /// Element formulation.
    pub element: ElementKind,
    /// Layer material model.
    pub material: MaterialKind,
    /// Quadrature scheme.
    pub integration: Integration,
    /// Number of layers integrated inside the element (≥ 1).
    pub layers: usize,
    /// Reference geometry kind.
    pub geometry: Geometry,
}

impl fmt::Display for KernelKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let element = match self.element {
            ElementKind::Beam2D12 => "beam2d12",
            ElementKind::Beam3D24 => "beam3d24",
            ElementKind::Plate48 => "plate48",
        };
        let material = match self.material {
            MaterialKind::SvkIsotropic => "svk",
            MaterialKind::SvkAnisotropic => "svk_aniso",
        };
        let integration = match self.integration {
            Integration::Full => "full",
            Integration::PoissonSplit => "poisson_split",
        };
        let geometry = self.geometry.name();
        write!(f, "{element}-{material}-{integration}-L{}-{geometry}", self.layers)
    }
}
