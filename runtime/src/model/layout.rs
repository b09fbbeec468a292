//! What a laminated body is before it is meshed: its layers ([`Layer`]: thickness, material law, density), how
//! they become elements ([`Layout`]), which rows a support adds ([`SupportLayers`]), and the [`Laminate`] that
//! gathers them with the body's size, mesh and reference line for any [`Element`].
//!
//! Layers stack bottom to top along the element's normal axis (beams: y, plates: z) about the laminate
//! mid-surface 0: layer k spans [b_k, t_k] with b_0 = −h/2, t_k = b_k + h_k ([`Laminate::layer_bounds`]). The
//! *reference layer* is the one containing the mid-surface (the one above when it is an interface): supports and
//! the joins between type-1 columns act on its field there.

use std::marker::PhantomData;

use crate::element::{Derivative, Element, Shape};
use crate::kernel::{Geometry, KernelKey, MaterialKind};

use super::reference_line::{CURVED_TYPE2, ReferenceLine};
use super::ties::{Connection, Continuity};

/// The constitutive law of one layer, in element axes (x along the element, the stacking direction the
/// element's normal). A new law (e.g. a hyperelastic one) is a new variant here and a material block in each
/// element's [`Element::material_blocks`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LayerMaterial {
    /// Isotropic St. Venant–Kirchhoff: Lamé pair (a planar element takes its plane-stress or plane-strain λ).
    Isotropic {
        /// λ.
        lambda: f64,
        /// Shear modulus μ.
        mu: f64,
    },
    /// General planar Voigt stiffness (S = C E on [E11, E22, 2E12]), e.g. a rotated orthotropic ply of a
    /// planar beam.
    Planar([[f64; 3]; 3]),
    /// General 6 × 6 Voigt stiffness on [E11, E22, E33, 2E23, 2E13, 2E12], e.g. a rotated orthotropic ply.
    Spatial([[f64; 6]; 6]),
    /// A decoupled hyperelastic law (Neo-Hookean, Mooney–Rivlin): any element (beam2d in plane strain).
    Hyperelastic(crate::material::Hyperelastic),
}

impl LayerMaterial {
    /// The planar Voigt stiffness (isotropic: [[λ + 2μ, λ, 0], [λ, λ + 2μ, 0], [0, 0, μ]]); `None` for a
    /// spatial stiffness.
    pub fn voigt3(&self) -> Option<[[f64; 3]; 3]> {
        match *self {
            LayerMaterial::Isotropic { lambda: l, mu: m } => {
                Some([[l + 2.0 * m, l, 0.0], [l, l + 2.0 * m, 0.0], [0.0, 0.0, m]])
            }
            LayerMaterial::Planar(c) => Some(c),
            LayerMaterial::Spatial(_) | LayerMaterial::Hyperelastic(_) => None,
        }
    }

    /// The 6 × 6 Voigt stiffness; `None` for a planar stiffness.
    pub fn voigt6(&self) -> Option<[[f64; 6]; 6]> {
        match *self {
            LayerMaterial::Isotropic { lambda, mu } => {
                let mut c = [[0.0; 6]; 6];
                for i in 0..3 {
                    for j in 0..3 {
                        c[i][j] = lambda;
                    }
                    c[i][i] = lambda + 2.0 * mu;
                    c[i + 3][i + 3] = mu;
                }
                Some(c)
            }
            LayerMaterial::Spatial(c) => Some(c),
            LayerMaterial::Planar(_) | LayerMaterial::Hyperelastic(_) => None,
        }
    }
}

/// One layer of a laminate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layer {
    /// Thickness (m) along the stacking direction.
    pub thickness: f64,
    /// Constitutive law.
    pub material: LayerMaterial,
    /// Density ρ.
    pub density: f64,
    /// Shear correction factor κ of the transverse shear entries of D0 under BE24's `PoissonSplit` (1 = none;
    /// [`crate::element::beam3d24::cowper`] gives the rectangle value); ignored elsewhere.
    pub shear_correction: f64,
}

impl Layer {
    /// An isotropic layer from its Lamé pair, no shear correction.
    pub fn isotropic(thickness: f64, lambda: f64, mu: f64, density: f64) -> Self {
        Layer { thickness, material: LayerMaterial::Isotropic { lambda, mu }, density, shear_correction: 1.0 }
    }
}

/// The layers (indices) of each law family, in order of first appearance: one group of every layer unless SVK
/// (isotropic, planar, spatial) and hyperelastic layers mix, then the two families. An element integrating
/// layers of both is evaluated as one kernel per family over the same coordinates (the energy is additive
/// over layers).
pub fn law_groups(layers: &[Layer]) -> Vec<Vec<usize>> {
    let hyper = |l: &Layer| matches!(l.material, LayerMaterial::Hyperelastic(_));
    let first = layers.first().map(hyper).unwrap_or(false);
    let (a, b): (Vec<usize>, Vec<usize>) = (0..layers.len()).partition(|&i| hyper(&layers[i]) == first);
    if b.is_empty() { vec![a] } else { vec![a, b] }
}

/// How the layers of a body become elements and constraints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// One element per cell integrating every layer (type 1 + C1 kinematics, the "multi-layer material model"
    /// of Liu, Tian & Hu 2011; no layer ties): the fast route.
    MultiLayerElement,
    /// One C0 column kernel per cell on the column's own independent coordinates (type 1 + C0, no tie rows;
    /// elements with [`Element::column_maps`]: Beam2D12).
    C0Column,
    /// Every layer its own single-layer elements, tied by constraint rows.
    Layers {
        /// Connection type.
        connection: Connection,
        /// Continuity between neighbouring layers.
        continuity: Continuity,
    },
}

/// Which rows a support adds when the layers have their own fields (separate layer elements, a C0 column;
/// ignored by [`Layout::MultiLayerElement`], whose support holds the shared node).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SupportLayers {
    /// "Careful": only the reference layer at the mid-surface (clamped: r and every gradient; pinned: r) plus,
    /// when the normal gradient is held and the continuity is C0, every other layer's normal gradient (so the
    /// whole cross-section is held). The ties carry the rest: no redundant rows.
    Reference,
    /// "Naive": where the support holds the whole cross-section (the normal gradient is held: clamped), r and
    /// the normal gradient of every layer at its own node and the tangent gradients of the reference layer at
    /// the mid-surface. The rows that repeat the ties are redundant (consistent) and dropped by the elimination —
    /// per node 4(L − 1) (beam2d C1), 2(L − 1) (beam2d C0), 6(L − 1) (3D C1), 3(L − 1) (3D C0) — same solution as
    /// [`Reference`](Self::Reference). A support that leaves the cross-section free to rotate (pinned, simply
    /// supported) is held on the reference layer only: every layer's r held would also fix the
    /// through-thickness fibre through the r ties ((h_k + h_{k+1})/2 · Δr_n = 0 with C1) — a silently stiffer
    /// support (measured: a pinned–pinned sandwich 4× too stiff, a simply supported 2-layer plate 9%). The
    /// default of a connection type 2 scene.
    EveryLayer,
    /// Every held quantity of every layer at its own node (the most naive clamp). This **over-constrains**
    /// (consistently, so silently): the tangent ties at the support are evaluated off the layers' reference
    /// surfaces, r_x(0, y) = r_x^A + y (r_y^B − r_y^A)/l, so with every nodal r_x fixed they become equations on
    /// the next node's normal gradients (beam2d: 2(L − 1) rows beyond the careful set for C0, 2 for C1). Kept
    /// to show the failure; not reachable from a scene.
    EveryCoordinate,
}

/// A laminated body of element `E` before meshing: a `length` × `width` reference surface (beams: length along
/// x, `width` the cross-section's other extent; plates: x × y) meshed into `elements` cells (`[n, 1]` for beams),
/// the layers bottom to top, the element's options (integration), the layout, the support rule and the reference
/// line (straight, or a circular arc of the x-direction lines, [`ReferenceLine`]).
#[derive(Clone, Debug)]
pub struct Laminate<E: Element> {
    /// Size along x (arc length on a curved line).
    pub length: f64,
    /// Beams: width of the section (beam2d: out of plane; BE24: along z); plates: size along y.
    pub width: f64,
    /// Cells `[nx, ny]` (beams: `[n, 1]`).
    pub elements: [usize; 2],
    /// Layers bottom to top.
    pub layers: Vec<Layer>,
    /// Element-specific kernel choices (integration).
    pub options: E::Options,
    /// Elements and ties.
    pub layout: Layout,
    /// Rows a support adds (layers with their own fields only).
    pub support_layers: SupportLayers,
    /// The stress-free reference line.
    pub line: ReferenceLine,
    /// The element.
    pub element: PhantomData<E>,
}

impl<E: Element> Laminate<E> {
    /// A straight body of `layers` in `layout`, default options, supports on the reference layer.
    pub fn new(length: f64, width: f64, elements: [usize; 2], layers: Vec<Layer>, layout: Layout) -> Self {
        Laminate {
            length,
            width,
            elements,
            layers,
            options: E::Options::default(),
            layout,
            support_layers: SupportLayers::Reference,
            line: ReferenceLine::Straight,
            element: PhantomData,
        }
    }

    /// Total laminate thickness.
    pub fn thickness(&self) -> f64 {
        self.layers.iter().map(|l| l.thickness).sum()
    }

    /// Layer bounds (bottom, top), bottom to top, about the mid-surface.
    pub fn layer_bounds(&self) -> Vec<(f64, f64)> {
        let mut y = -0.5 * self.thickness();
        self.layers
            .iter()
            .map(|layer| {
                let bottom = y;
                y += layer.thickness;
                (bottom, y)
            })
            .collect()
    }

    /// The reference layer: the layer containing the mid-surface (the one above when it is an interface).
    pub fn reference_layer(&self) -> usize {
        let tol = 1e-12 * self.thickness();
        let bounds = self.layer_bounds();
        bounds.iter().position(|&(_, top)| top > tol).unwrap_or(self.layers.len().saturating_sub(1))
    }

    /// Layers integrated by one element: every layer for the multi-layer element and the C0 column, 1 for
    /// separate layer elements (plus any extra integration region of the element's options).
    pub fn kernel_layers(&self) -> usize {
        match self.layout {
            Layout::MultiLayerElement | Layout::C0Column => E::kernel_layers(&self.layers, &self.options),
            Layout::Layers { .. } => self.layers.first().map_or(1, |l| E::kernel_layers(&[*l], &self.options)),
        }
    }

    /// The kernel's material model (the body's: one kernel serves every layer element).
    pub fn material_kind(&self) -> Result<MaterialKind, String> {
        E::kernel_kind(&self.layers, &self.options).map(|(m, _)| m)
    }

    /// The kernel combination every element of this body needs: element, material and integration of the
    /// layers and options, [`kernel_layers`](Self::kernel_layers), general geometry on a curved line, and for a
    /// C0 column its reference layer. A laminate of two law families ([`law_groups`]) gets the key of the
    /// first layer's family (its elements integrating the other family's layers get theirs, see
    /// [`crate::model::Body::with_kernels`]).
    pub fn kernel_key(&self) -> Result<KernelKey, String> {
        let groups = law_groups(&self.layers);
        let first: Vec<Layer> = groups.first().map(|g| g.iter().map(|&i| self.layers[i]).collect()).unwrap_or_default();
        let (material, integration) = E::kernel_kind(&first, &self.options)?;
        let layers = match self.layout {
            Layout::MultiLayerElement | Layout::C0Column if groups.len() > 1 => E::kernel_layers(&first, &self.options),
            Layout::Layers { .. } => first.first().map_or(1, |l| E::kernel_layers(&[*l], &self.options)),
            _ => self.kernel_layers(),
        };
        Ok(KernelKey {
            element: E::KIND,
            material,
            integration,
            layers,
            geometry: if self.line.is_curved() { Geometry::General } else { Geometry::Prismatic },
            column: (self.layout == Layout::C0Column).then(|| self.reference_layer()),
        })
    }

    /// The continuity between layers with their own fields (`None`: the multi-layer element).
    pub fn continuity(&self) -> Option<Continuity> {
        match self.layout {
            Layout::MultiLayerElement => None,
            Layout::C0Column => Some(Continuity::C0),
            Layout::Layers { continuity, .. } => Some(continuity),
        }
    }

    /// Why this laminate cannot be built on its reference line, if it cannot: a bad radius, or a curved
    /// connection type 2 laminate of several layers.
    pub fn check_line(&self) -> Result<(), String> {
        let geometry = if self.line.is_curved() { Geometry::General } else { Geometry::Prismatic };
        self.line.check(geometry)?;
        let type2 = matches!(self.layout, Layout::Layers { connection: Connection::Type2, .. });
        if self.line.is_curved() && type2 && self.layers.len() > 1 {
            return Err(CURVED_TYPE2.to_string());
        }
        Ok(())
    }

    /// The element of one cell.
    pub fn element(&self) -> E {
        E::sized(self.length, self.width, self.elements)
    }

    /// Total mass (of the true arc when curved: [`ReferenceLine::slab_volume_factor`]).
    pub fn mass(&self) -> f64 {
        let bounds = self.layer_bounds();
        let slabs = bounds.iter().zip(&self.layers);
        slabs.map(|(&(b, t), l)| l.density * self.line.slab_volume_factor(b, t)).sum::<f64>() * self.width * self.length
    }
}

/// A sparse map of an element's vector blocks onto a field's vectors: element block a = Σ w · field vector v
/// over `blocks[a]` = [(v, w)], the same for every spatial component (T = T̃ ⊗ I_dim). A C0 column's layer `k`
/// is such a map of the column's independent coordinates onto the layer element's (see
/// [`crate::kernel::generic::column`]).
#[derive(Clone, Debug, PartialEq)]
pub struct VectorMap {
    /// Sparse rows of T̃, one per element vector block.
    pub blocks: Vec<Vec<(usize, f64)>>,
    /// Field vectors (columns of T̃).
    pub vectors: usize,
}

impl VectorMap {
    /// Element coordinates T q for field coordinates `q` (`dim` components per vector).
    pub fn element_coordinates(&self, q: &[f64], dim: usize) -> Vec<f64> {
        let mut e = vec![0.0; dim * self.blocks.len()];
        for (a, row) in self.blocks.iter().enumerate() {
            for c in 0..dim {
                e[dim * a + c] = row.iter().map(|&(v, w)| w * q.get(dim * v + c).copied().unwrap_or(f64::NAN)).sum();
            }
        }
        e
    }

    /// Tᵀ f for an element-space vector `f` (a generalized force).
    pub fn transposed(&self, f: &[f64], dim: usize) -> Vec<f64> {
        let mut out = vec![0.0; dim * self.vectors];
        for (a, row) in self.blocks.iter().enumerate() {
            for &(v, w) in row {
                for c in 0..dim {
                    out[dim * v + c] += w * f[dim * a + c];
                }
            }
        }
        out
    }

    /// The field's shape functions: S̃_v = Σ_a S_a T̃_{a v} of the element's `s`.
    fn compose(&self, s: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.vectors];
        for (a, row) in self.blocks.iter().enumerate() {
            for &(v, w) in row {
                if let Some(o) = out.get_mut(v) {
                    *o += w * s[a];
                }
            }
        }
        out
    }
}

/// A field's shape functions in the coordinates it reads: the element's own, or composed with a map (a C0
/// column's layer). Ties, supports, loads and probes then use the element-agnostic rows of
/// [`super::ties`] unchanged.
pub(crate) struct FieldShape<'a, E: Element> {
    /// The element.
    pub element: &'a E,
    /// The layer's map, if the field reads a column's coordinates.
    pub map: Option<&'a VectorMap>,
}

impl<E: Element> Shape for FieldShape<'_, E> {
    fn n_shape(&self) -> usize {
        self.map.map_or(self.element.n_shape(), |m| m.vectors)
    }

    fn dim(&self) -> usize {
        self.element.dim()
    }

    fn shape(&self, point: &[f64], derivative: Derivative) -> Vec<f64> {
        let s = self.element.shape(point, derivative);
        match self.map {
            Some(map) => map.compose(&s),
            None => s,
        }
    }

    fn normal(&self) -> Derivative {
        self.element.normal()
    }

    fn tangents(&self) -> &'static [Derivative] {
        self.element.tangents()
    }
}
