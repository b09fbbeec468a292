//! [`KernelKey`]: one kernel combination, the name the catalogue, the generator and the runtime share.

use std::fmt;

use crate::{ElementKind, Geometry, Integration, MaterialKind, ParamLayout, SplitLayout, column_coords};

/// A kernel combination: element × material × integration × layer count × reference geometry, and for a
/// Beam2D12 connection-type-1, C0 column the reference layer. The generated catalogue and the generic kernels
/// are looked up by it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct KernelKey {
    /// Element formulation.
    pub element: ElementKind,
    /// Constitutive model of every layer.
    pub material: MaterialKind,
    /// Quadrature scheme.
    pub integration: Integration,
    /// Layers integrated inside the element (≥ 1).
    pub layers: usize,
    /// Reference configuration kind.
    pub geometry: Geometry,
    /// `Some(R)`: a connection-type-1, C0 column kernel whose layers are separate elements tied at their
    /// interfaces; its inputs are the column's independent coordinates (per node: the reference surface's r,
    /// r_x, r_y taken in layer R, then r_y of every other layer). `None`: one element integrating every layer
    /// (equal to a type-1, C1 column).
    pub column: Option<usize>,
}

impl KernelKey {
    /// The single-element key (no column).
    pub fn element(
        element: ElementKind,
        material: MaterialKind,
        integration: Integration,
        layers: usize,
        geometry: Geometry,
    ) -> Self {
        KernelKey { element, material, integration, layers, geometry, column: None }
    }

    /// Number of kernel inputs: the element's coordinates, or the column's independent coordinates.
    pub fn n_coords(&self) -> usize {
        match self.column {
            None => self.element.coords(),
            Some(_) => column_coords(self.layers),
        }
    }

    /// Coordinates of one ordinary element (a column's layers are such elements).
    pub fn element_coords(&self) -> usize {
        self.element.coords()
    }

    /// Spatial dimension of the element.
    pub fn dim(&self) -> usize {
        self.element.dim()
    }

    /// Storage of the Poisson split's two stiffness halves for this element.
    pub fn split_layout(&self) -> SplitLayout {
        SplitLayout::of(self.element)
    }

    /// Parameters of one layer: its two thickness bounds, then the material constants.
    pub fn layer_params(&self) -> usize {
        self.params().layer_params()
    }

    /// Parameters of the prismatic layout: `[l, width, (bottom, top, material constants…) per layer]`.
    pub fn prismatic_params(&self) -> usize {
        self.params().prismatic_params()
    }

    /// The parameter layout of this kernel.
    pub fn params(&self) -> ParamLayout {
        ParamLayout::of(self)
    }

    /// Number of runtime parameters.
    pub fn n_params(&self) -> usize {
        self.params().n_params()
    }

    /// Identifier of the generated module, e.g. `beam2d12_svk_full_l1_prismatic`.
    pub fn module_name(&self) -> String {
        self.to_string().replace('-', "_").to_lowercase()
    }
}

impl fmt::Display for KernelKey {
    /// `beam2d12-svk-full-L1-prismatic`, a column `…-c0r{R}`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}-{}-{}-L{}-{}", self.element, self.material, self.integration, self.layers, self.geometry)?;
        match self.column {
            Some(r) => write!(f, "-c0r{r}"),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_display_is_the_catalogue_name() {
        for &e in ElementKind::ALL {
            assert_eq!(ElementKind::from_name(e.name()), Ok(e));
        }
        for &m in MaterialKind::ALL {
            assert_eq!(MaterialKind::from_name(m.name()), Ok(m));
        }
        assert!(Integration::from_name("mean").unwrap_err().to_string().contains("full | poisson_split | reduced"));
        let key = KernelKey::element(
            ElementKind::Plate48,
            MaterialKind::SvkAnisotropic,
            Integration::PoissonSplit,
            4,
            Geometry::General,
        );
        assert_eq!(key.to_string(), "plate48-svk_aniso-poisson_split-L4-general");
        assert_eq!(key.module_name(), "plate48_svk_aniso_poisson_split_l4_general");
        let column = KernelKey { column: Some(1), layers: 3, element: ElementKind::Beam2D12, ..key };
        assert_eq!(column.to_string(), "beam2d12-svk_aniso-poisson_split-L3-general-c0r1");
        assert_eq!(column.n_coords(), 20);
    }
}
