//! `KernelSpec`: everything about a kernel that is known at build time. Geometry values, material constants and
//! layer bounds are not part of it: they stay runtime parameters, so one kernel serves every model of that shape.

use std::fmt;

/// Element formulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Element {
    /// Planar fully parameterized beam (Omar & Shabana 2001): 2 nodes × (r, r_x, r_y) ∈ R², 12 coordinates.
    Beam2D12,
    /// Spatial fully parameterized beam BE24 (Shabana & Yakoub 2001): 2 nodes × (r, r_x, r_y, r_z) ∈ R³.
    Beam3D24,
    /// Fully parameterized plate (Mikkola & Shabana 2003): 4 nodes × (r, r_x, r_y, r_z) ∈ R³, 48 coordinates.
    Plate48,
}

/// Constitutive model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Material {
    /// St. Venant–Kirchhoff, isotropic, (λ, μ) per layer (plane stress passes the condensed λ*).
    SvkIsotropic,
    /// St. Venant–Kirchhoff with a general (e.g. rotated orthotropic ply) Voigt stiffness per layer: its upper
    /// triangle, row-major (6 entries in 2D, 21 in 3D).
    SvkAnisotropic,
}

/// Quadrature scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Integration {
    /// The element's full Gauss rule on the plain continuum (Beam2D12: exact for SVK; BE24: Chrono's 3 × 2 × 2 and
    /// Plate48: 4 × 4 × 2 per layer, the references' rules — not exact, and locking in bending when ν ≠ 0).
    Full,
    /// Poisson-locking remedy: the ν = 0 part D0 (diagonal) on the full rule, the Poisson coupling Dv on reduced
    /// cross-section points. Material block per layer: [D0 diagonal (6), Dv upper triangle (21)].
    PoissonSplit,
}

/// Reference configuration kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Geometry {
    /// Straight, gradients orthonormal in the reference state: F = ∂r/∂X directly.
    Prismatic,
    /// Any stress-free reference given by its coordinates e0, which follow the prismatic parameters: the law
    /// acts in the local orthonormal frame of the reference gradients (see [`crate::reference`]).
    General,
}

/// Parameters before the per-layer blocks: the element's two sizes (beam: length and width).
pub const HEAD_PARAMS: usize = 2;

/// One kernel combination.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct KernelSpec {
    /// Element formulation.
    pub element: Element,
    /// Constitutive model of every layer.
    pub material: Material,
    /// Quadrature scheme.
    pub integration: Integration,
    /// Layers integrated inside the element (≥ 1).
    pub layers: usize,
    /// Reference configuration kind.
    pub geometry: Geometry,
    /// `Some(R)`: a connection-type-1, C0 column kernel whose layers are separate elements tied at their
    /// interfaces; its inputs are the column's independent coordinates (per node: the reference surface's r,
    /// r_x, r_y taken in layer R, then r_y of every other layer), see [`crate::column`]. `None`: one element
    /// integrating every layer (equal to a type-1, C1 column).
    pub column: Option<usize>,
}

impl KernelSpec {
    /// Coordinates of one ordinary element.
    pub fn element_coords(&self) -> usize {
        match self.element {
            Element::Beam2D12 => 12,
            Element::Beam3D24 => 24,
            Element::Plate48 => 48,
        }
    }

    /// Number of kernel inputs: the element's coordinates, or the column's independent coordinates.
    pub fn n_coords(&self) -> usize {
        match self.column {
            None => self.element_coords(),
            Some(_) => crate::column::column_coords(self),
        }
    }

    /// Spatial dimension of the element.
    pub fn dim(&self) -> usize {
        match self.element {
            Element::Beam2D12 => 2,
            Element::Beam3D24 | Element::Plate48 => 3,
        }
    }

    /// Parameters of one layer: its two thickness bounds, then the material constants.
    pub fn layer_params(&self) -> usize {
        2 + match self.integration {
            Integration::PoissonSplit => self.split_layout().params(),
            Integration::Full => crate::material::params_per_layer(self.material, self.dim()),
        }
    }

    /// Storage of the Poisson split's two stiffness halves for this element.
    pub fn split_layout(&self) -> crate::material::SplitLayout {
        match self.element {
            Element::Plate48 => crate::material::SplitLayout::Full,
            Element::Beam2D12 | Element::Beam3D24 => crate::material::SplitLayout::Diagonal,
        }
    }

    /// Parameters of the prismatic layout: `[l, width, (bottom, top, material constants…) per layer]`.
    pub fn prismatic_params(&self) -> usize {
        HEAD_PARAMS + self.layers * self.layer_params()
    }

    /// Number of runtime parameters: the prismatic layout, then (general geometry) the reference coordinates e0
    /// in the layout of the inputs.
    pub fn n_params(&self) -> usize {
        self.prismatic_params()
            + match self.geometry {
                Geometry::Prismatic => 0,
                Geometry::General => self.n_coords(),
            }
    }

    /// Identifier used for the generated module, e.g. `beam2d12_svk_full_l1_prismatic`.
    pub fn module_name(&self) -> String {
        self.to_string().replace('-', "_").to_lowercase()
    }
}

impl fmt::Display for KernelSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let element = match self.element {
            Element::Beam2D12 => "beam2d12",
            Element::Beam3D24 => "beam3d24",
            Element::Plate48 => "plate48",
        };
        let material = match self.material {
            Material::SvkIsotropic => "svk",
            Material::SvkAnisotropic => "svk_aniso",
        };
        let integration = match self.integration {
            Integration::Full => "full",
            Integration::PoissonSplit => "poisson_split",
        };
        let geometry = match self.geometry {
            Geometry::Prismatic => "prismatic",
            Geometry::General => "general",
        };
        write!(f, "{element}-{material}-{integration}-L{}-{geometry}", self.layers)?;
        match self.column {
            Some(r) => write!(f, "-c0r{r}"),
            None => Ok(()),
        }
    }
}
