//! `KernelSpec`: everything about a kernel that is known at build time. Geometry values, material constants and
//! layer bounds are not part of it: they stay runtime parameters, so one kernel serves every model of that shape.

use std::fmt;

/// Element formulation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Element {
    /// Planar fully parameterized beam (Omar & Shabana 2001): 2 nodes × (r, r_x, r_y) ∈ R², 12 coordinates.
    Beam2D12,
}

/// Constitutive model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Material {
    /// St. Venant–Kirchhoff, isotropic, (λ, μ) per layer (plane stress passes the condensed λ*).
    SvkIsotropic,
}

/// Quadrature scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Integration {
    /// The Gauss rule that integrates SVK exactly on a prismatic element.
    Full,
}

/// Reference configuration kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Geometry {
    /// Straight, gradients orthonormal in the reference state: F = ∂r/∂X directly.
    Prismatic,
}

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
}

impl KernelSpec {
    /// Number of element coordinates.
    pub fn n_coords(&self) -> usize {
        match self.element {
            Element::Beam2D12 => 12,
        }
    }

    /// Number of runtime parameters: `[l, width, (y_bot, y_top, λ, μ) per layer]` for Beam2D12 SVK.
    pub fn n_params(&self) -> usize {
        match (self.element, self.material) {
            (Element::Beam2D12, Material::SvkIsotropic) => 2 + 4 * self.layers,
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
        };
        let material = match self.material {
            Material::SvkIsotropic => "svk",
        };
        let integration = match self.integration {
            Integration::Full => "full",
        };
        let geometry = match self.geometry {
            Geometry::Prismatic => "prismatic",
        };
        write!(f, "{element}-{material}-{integration}-L{}-{geometry}", self.layers)
    }
}
