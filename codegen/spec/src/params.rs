//! The kernel parameter layout, owned here once:
//!
//! ```text
//! [ head (HEAD_PARAMS: l, width — plate: a, b) | per layer: bottom, top, material constants… | e0 (general) ]
//! ```
//!
//! `bottom` and `top` are the layer's bounds along the stacking axis in the element's own normal coordinate;
//! the material block is [`ParamLayout::material_params`] long; a [`Geometry::General`] kernel takes the
//! element's reference coordinates e0 (in the order of its inputs) after the last layer.

use crate::{ElementKind, Geometry, Integration, KernelKey, MaterialKind};

/// Parameters before the per-layer blocks: the element's two sizes (beam: length and width; plate: a and b).
pub const HEAD_PARAMS: usize = 2;

/// Voigt size for a spatial dimension (3 in 2D, 6 in 3D).
pub fn voigt_size(dim: usize) -> usize {
    dim * (dim + 1) / 2
}

/// Independent coordinates of a Beam2D12 connection-type-1, C0 column of `layers` layers: per node the
/// reference surface's r, r_x, r_y, then r_y of every other layer (6 + 2(L − 1)), two nodes.
pub fn column_coords(layers: usize) -> usize {
    2 * (6 + 2 * layers.saturating_sub(1))
}

/// How the two halves of the Poisson split are stored in a layer's material block (n = the Voigt size of the
/// element's dimension: 3 planar, 6 spatial).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SplitLayout {
    /// [D0 diagonal (n), Dv upper triangle (n(n + 1)/2)] — Chrono's ν = 0 split (beams: 6 + 21 for BE24,
    /// 3 + 6 for Beam2D12).
    Diagonal,
    /// [D0 upper triangle, Dv upper triangle] — a full D0 (plates: the plane-stress part, 21 + 21).
    Full,
}

impl SplitLayout {
    /// The split layout of an element's Poisson-split kernels.
    pub fn of(element: ElementKind) -> Self {
        match element {
            ElementKind::Plate48 => SplitLayout::Full,
            ElementKind::Beam2D12 | ElementKind::Beam2D3Q | ElementKind::Beam3D24 | ElementKind::Beam3D3Q => {
                SplitLayout::Diagonal
            }
        }
    }

    /// Entries of D0 (the first half of the block) in `dim` dimensions; Dv follows them.
    pub fn d0_params(self, dim: usize) -> usize {
        let n = voigt_size(dim);
        match self {
            SplitLayout::Diagonal => n,
            SplitLayout::Full => n * (n + 1) / 2,
        }
    }

    /// Material parameters per layer in `dim` dimensions: D0, then Dv's upper triangle.
    pub fn params(self, dim: usize) -> usize {
        let n = voigt_size(dim);
        self.d0_params(dim) + n * (n + 1) / 2
    }
}

/// Where each part of a kernel's parameter vector sits (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParamLayout {
    /// Layers (parameter blocks).
    pub layers: usize,
    /// Material constants per layer.
    pub material_params: usize,
    /// Reference coordinates appended (general geometry), else 0.
    pub reference_coords: usize,
}

impl ParamLayout {
    /// The layout of `key`'s kernel.
    pub fn of(key: &KernelKey) -> Self {
        let material_params = match key.integration {
            Integration::PoissonSplit => SplitLayout::of(key.element).params(key.element.dim()),
            Integration::Full | Integration::Reduced | Integration::Sri | Integration::Fbar => {
                Self::law_params(key.material, key.element.dim())
            }
        };
        let reference_coords = match key.geometry {
            Geometry::Prismatic => 0,
            Geometry::General => key.n_coords(),
        };
        ParamLayout { layers: key.layers, material_params, reference_coords }
    }

    /// Constants of one layer of `material` in `dim` dimensions on the full rule.
    pub fn law_params(material: MaterialKind, dim: usize) -> usize {
        match material {
            MaterialKind::SvkIsotropic => 2,
            MaterialKind::SvkAnisotropic => voigt_size(dim) * (voigt_size(dim) + 1) / 2,
            MaterialKind::NeoHookean => 2,
            MaterialKind::MooneyRivlin => 3,
        }
    }

    /// Parameters of one layer: its two bounds, then its material constants.
    pub fn layer_params(&self) -> usize {
        2 + self.material_params
    }

    /// Start of layer `k`'s block (its `bottom`).
    pub fn layer_start(&self, k: usize) -> usize {
        HEAD_PARAMS + k * self.layer_params()
    }

    /// Length of the prismatic part: head and every layer block.
    pub fn prismatic_params(&self) -> usize {
        self.layer_start(self.layers)
    }

    /// Start of e0 (general geometry; equals [`prismatic_params`](Self::prismatic_params)).
    pub fn reference_start(&self) -> usize {
        self.prismatic_params()
    }

    /// Total parameters.
    pub fn n_params(&self) -> usize {
        self.prismatic_params() + self.reference_coords
    }

    /// Write a parameter vector: the head, each layer's (bottom, top, material constants) and e0. A material
    /// block of the wrong length or a wrong layer count gives NaN entries (the kernel then reports a
    /// non-finite result naming the element) rather than a misaligned vector.
    pub fn write(&self, head: [f64; HEAD_PARAMS], layers: &[(f64, f64, &[f64])], reference: &[f64]) -> Vec<f64> {
        let mut p = Vec::with_capacity(self.n_params());
        p.extend_from_slice(&head);
        for k in 0..self.layers {
            match layers.get(k) {
                Some(&(bottom, top, material)) if material.len() == self.material_params => {
                    p.push(bottom);
                    p.push(top);
                    p.extend_from_slice(material);
                }
                _ => p.extend(std::iter::repeat_n(f64::NAN, self.layer_params())),
            }
        }
        if self.reference_coords > 0 {
            if reference.len() == self.reference_coords {
                p.extend_from_slice(reference);
            } else {
                p.extend(std::iter::repeat_n(f64::NAN, self.reference_coords));
            }
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(element: ElementKind, material: MaterialKind, integration: Integration, geometry: Geometry) -> KernelKey {
        KernelKey { element, material, integration, layers: 3, geometry, column: None }
    }

    #[test]
    fn layout_counts_match_the_kernels() {
        use ElementKind::*;
        use MaterialKind::*;
        let iso = ParamLayout::of(&key(Beam2D12, SvkIsotropic, Integration::Full, Geometry::Prismatic));
        assert_eq!((iso.layer_params(), iso.n_params()), (4, 2 + 3 * 4));
        let aniso2 = ParamLayout::of(&key(Beam2D12, SvkAnisotropic, Integration::Full, Geometry::General));
        assert_eq!(aniso2.material_params, 6);
        assert_eq!(aniso2.n_params(), 2 + 3 * 8 + 12);
        let split_beam =
            ParamLayout::of(&key(Beam3D24, SvkAnisotropic, Integration::PoissonSplit, Geometry::Prismatic));
        assert_eq!(split_beam.material_params, 27);
        let split_plate = ParamLayout::of(&key(Plate48, SvkAnisotropic, Integration::PoissonSplit, Geometry::General));
        assert_eq!(split_plate.n_params(), 2 + 3 * 44 + 48);
        // The planar split: D0 diagonal (3), Dv upper triangle (6).
        let split_planar =
            ParamLayout::of(&key(Beam2D12, SvkAnisotropic, Integration::PoissonSplit, Geometry::Prismatic));
        assert_eq!((split_planar.material_params, split_planar.n_params()), (9, 2 + 3 * 11));
        assert_eq!(SplitLayout::Diagonal.d0_params(2), 3);
        let column = KernelKey { column: Some(1), ..key(Beam2D12, SvkIsotropic, Integration::Full, Geometry::General) };
        assert_eq!(ParamLayout::of(&column).reference_coords, column_coords(3));
    }

    #[test]
    fn write_places_every_block_and_marks_bad_input_nan() {
        let layout = ParamLayout { layers: 2, material_params: 2, reference_coords: 3 };
        let p = layout.write([1.0, 2.0], &[(-1.0, 0.0, &[3.0, 4.0]), (0.0, 1.0, &[5.0, 6.0])], &[7.0, 8.0, 9.0]);
        assert_eq!(p, vec![1.0, 2.0, -1.0, 0.0, 3.0, 4.0, 0.0, 1.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
        assert_eq!(layout.layer_start(1), 6);
        assert_eq!(layout.reference_start(), 10);
        let bad = layout.write([1.0, 2.0], &[(-1.0, 0.0, &[3.0])], &[]);
        assert_eq!(bad.len(), layout.n_params());
        assert!(bad[2..].iter().all(|v| v.is_nan()));
    }
}
