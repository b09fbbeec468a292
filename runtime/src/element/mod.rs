//! Element formulations: shape functions, reference configurations, parameter layouts and the constant
//! element matrices (mass, gravity, point loads). Elastic forces live in the kernels (`crate::kernel`).
//!
//! Every element is a field r(P) = Σ_k S_k(P) e_k over blocks e_k ∈ R^dim (one per shape function, node-major:
//! node A's r, r_x, r_y(, r_z), then node B's …), evaluated at an element-local point P = (ξ, y, z) for beams
//! (ξ = x/l, y and z from the element's own reference line) and (ξ, η, z) for plates. [`Shape`] is that field;
//! [`Element`] adds what a laminated body needs to mesh, load and probe one: the node layout, the nodal reference
//! blocks on a straight or curved reference ([`ReferenceLine`]), the kernel parameters (written through
//! [`ParamLayout::write`](crate::kernel::ParamLayout::write), the one owner of their layout), the exact mass rule and with it the constant
//! matrices
//!
//! M = ∫_V0 ρ SᵀS dV0,  Q_g = ∫_V0 ρ Sᵀ g dV0,  Q_f = S(P)ᵀ f,
//!
//! (prismatic reference: dV0 = dx dy dz; curved: × det J0), and the element-specific extras (a BE24
//! cross-section moment and rotation, the C0 column maps of Beam2D12). A body over any `Element` is
//! [`crate::model::Body`]; the problem names an element through the [`registry`] (one line per element: its
//! [`BodyKind`], scene name and type), and everything else asks the trait ([`ElementFacts`]). Adding an element
//! is one file here, its registry line, its generator file, and catalogue lines (ARCHITECTURE.md §14).

pub mod beam2d12;
pub mod beam2d3q;
pub mod beam3d24;
pub mod beam3d3q;
pub mod plate48;
pub mod registry;

use std::fmt::Debug;

use crate::kernel::samples::SampleRng;
use crate::kernel::{ElementKind, HEAD_PARAMS, Integration, KernelKey, MaterialKind};
use crate::model::{Layer, ReferenceLine, VectorMap};

pub use beam2d3q::Beam2d3q;
pub use beam2d12::{Beam2d12, Beam2dOptions};
pub use beam3d3q::Beam3d3q;
pub use beam3d24::{Beam3d24, Beam3dOptions, PoissonSampling};
pub use plate48::{Plate48, PlateIntegration};
pub use registry::{BodyKind, BodyShape, ElementFacts, ElementFn, SizedElementFn};

/// Which quantity of the field r is evaluated at a point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Derivative {
    /// r itself.
    Value,
    /// ∂r/∂x.
    Dx,
    /// ∂r/∂y.
    Dy,
    /// ∂r/∂z.
    Dz,
}

impl Derivative {
    /// Every derivative, in nodal-vector order (r, r_x, r_y, r_z).
    pub const ALL: [Derivative; 4] = [Derivative::Value, Derivative::Dx, Derivative::Dy, Derivative::Dz];

    /// Name used in row labels: `r`, `r_x`, `r_y`, `r_z`.
    pub fn name(self) -> &'static str {
        match self {
            Derivative::Value => "r",
            Derivative::Dx => "r_x",
            Derivative::Dy => "r_y",
            Derivative::Dz => "r_z",
        }
    }
}

/// Shape functions of a field, evaluated at local points: an element's own, or a layer of a C0 column in the
/// column's coordinates (composed with its [`VectorMap`]).
pub trait Shape {
    /// Number of shape functions (coordinate blocks).
    fn n_shape(&self) -> usize;
    /// Spatial dimension: components of r and of every coordinate block.
    fn dim(&self) -> usize;
    /// Values (or the requested derivative) of every shape function at the local `point` (its layout is the
    /// element's: Beam2D12 takes (ξ, y)). Length [`n_shape`](Self::n_shape).
    fn shape(&self, point: &[f64], derivative: Derivative) -> Vec<f64>;
    /// The stacking direction of layers (beams: ∂y; plates: ∂z).
    fn normal(&self) -> Derivative;
    /// The gradients tangent to an interface (Beam2D12: ∂x; Beam3D24: ∂x, ∂z; Plate48: ∂x, ∂y).
    fn tangents(&self) -> &'static [Derivative];
}

/// One element kind with its sizes: everything a laminated body needs beyond the kernel.
///
/// Nodes sit at [`corners`](Self::corners) of the element (normal coordinate 0; a beam may have nodes inside,
/// at fractions of its length) and carry the [`node_vectors`](Self::node_vectors) (r and gradients), so an element's coordinates are its nodes' blocks of
/// [`node_coords`](Self::node_coords) numbers in element node order. A body meshes its reference surface into
/// a grid of `[nx, ny]` cells (beams: `[n, 1]`, nodes along x only, [`SURFACE_DIMS`](Self::SURFACE_DIMS) = 1).
pub trait Element: Shape + Clone + Debug + Send + Sync + 'static {
    /// The kernel element kind.
    const KIND: ElementKind;
    /// [`Shape::dim`] as a constant: the fixed sizes of the generic kernels, spelled once per element by the
    /// [`registry`] (stable Rust cannot use `E::DIM` as a const argument inside generic code).
    const DIM: usize;
    /// [`Shape::n_shape`] as a constant (see [`DIM`](Self::DIM)).
    const N_SHAPE: usize;
    /// Index of the stacking direction in local points and in space (beams: 1 = y; plates: 2 = z).
    const NORMAL_AXIS: usize;
    /// Directions the cells of a body span (beams 1: x; plates 2: x, y).
    const SURFACE_DIMS: usize;
    /// Row order of the naive support rules ([`crate::model::SupportLayers::EveryLayer`], `EveryCoordinate`):
    /// `true` holds layer by layer (every derivative of layer 0, then layer 1, …), `false` derivative by
    /// derivative. Kept per element because elimination pivots depend on row order.
    const LAYER_MAJOR_SUPPORTS: bool = false;
    /// Whether [`moment_force`](Self::moment_force) and [`rotation`](Self::rotation) are defined: a problem may
    /// then load the body with moments and probe cross-section rotations.
    const SECTION_MOMENTS: bool = false;
    /// Gauss orders of the continuum kernel's full rule along the parametric axes of
    /// [`continuum_axes`](Self::continuum_axes) (ξ, then beams y[, z], plates η, z; entries past
    /// [`DIM`](Self::DIM) are unused). The `reduced`, `sri` and `fbar` point sets follow from it
    /// (`kernel::generic::continuum`).
    const FULL_RULE: [usize; 3] = [2, 2, 2];
    /// Whether the generic continuum kernel also serves this element's SVK `full` and `poisson_split` keys
    /// (an element without a per-element SVK kernel: D0 on the full rule, Dv on the cross-section axes at
    /// order 1).
    const CONTINUUM_SVK: bool = false;
    /// Whether the split SVK Poisson points of a multi-layer element sit on its reference line (normal
    /// coordinate 0: the layers share the element's cross-section vectors) rather than at each layer's centre
    /// (BE24-style sampling, where a multi-layer body passes its neutral-axis region as one more layer).
    const SHARED_POISSON_CENTRE: bool = true;
    /// Element-specific choices of the kernel (integration variants).
    type Options: Clone + Copy + Debug + Default + PartialEq;

    /// The options of a problem's `integration` (elements with integration variants map it; the default is
    /// [`Default`]).
    fn options(integration: Integration) -> Self::Options {
        let _ = integration;
        Self::Options::default()
    }

    /// Shear correction factor κ of an SVK layer ([`Layer::shear_correction`]): isotropic with Poisson's ratio
    /// `Some(ν)`, an orthotropic ply with `None`. 1 (none) unless the element's section needs one.
    fn shear_correction(poisson_ratio: Option<f64>) -> f64 {
        let _ = poisson_ratio;
        1.0
    }

    /// The element of a body `length` × `width` meshed into `cells` (beams: `[n, 1]`).
    fn sized(length: f64, width: f64, cells: [usize; 2]) -> Self;

    /// Element-local point of each node (normal entry 0), in element node order.
    fn corners(&self) -> &'static [[f64; 3]];

    /// The vectors each node carries, in block order: by default the first `n_shape / corners` of r, r_x, r_y,
    /// r_z (Beam2D3Q: r, r_y).
    fn node_vectors(&self) -> &'static [Derivative] {
        static ALL: [Derivative; 4] = Derivative::ALL;
        &ALL[..(self.n_shape() / self.corners().len()).min(4)]
    }

    /// Coordinates per node: dim × vectors per node.
    fn node_coords(&self) -> usize {
        self.dim() * self.n_shape() / self.corners().len()
    }

    /// Reference block [r, r_x, …] of the node at surface position (`s` along x — arc length on a curved line —
    /// and `across`: the plate's y, 0 for beams) on `line`, normal offset 0.
    fn node_reference(line: &ReferenceLine, s: f64, across: f64) -> Vec<f64>;

    /// Reference coordinates of the element whose reference surface is this element's (reference coordinates
    /// `mid`, a curved one) shifted by `offset` along the normal: the field and gradients of `mid` at each
    /// corner at normal coordinate `offset`. Its field is then exactly `mid`'s shifted (the normal gradient is
    /// linear along a beam / bilinear over a plate cell, which the position shape functions reproduce), so layer
    /// ties and joins hold exactly in a curved reference.
    fn offset_reference(&self, mid: &[f64], offset: f64) -> Vec<f64> {
        let local: Vec<usize> = (0..mid.len()).collect();
        let mut out = Vec::with_capacity(mid.len());
        for corner in self.corners() {
            let mut point = *corner;
            point[Self::NORMAL_AXIS] = offset;
            let at = crate::model::ElementPoint { shape: self, dofs: &local, point: &point };
            for &d in self.node_vectors() {
                out.extend(crate::model::ties::evaluate(&at, d, mid));
            }
        }
        out
    }

    /// The kernel parameters' head: (l, width) for beams, (a, b) for plates.
    fn head(&self) -> [f64; HEAD_PARAMS];

    /// The element whose kernel head is `head` (the inverse of [`head`](Self::head); by default
    /// [`sized`](Self::sized) as one cell).
    fn from_head(head: [f64; HEAD_PARAMS]) -> Self {
        Self::sized(head[0], head[1], [1, 1])
    }

    /// The parametric axes of the layer [`bottom`, `top`] (normal coordinate) for the continuum kernel, and
    /// the constant volume factor of its points. By default read off the element's geometry: axis 0 along ξ
    /// ∈ [0, 1] (length l or a); a plate's axis 1 along η ∈ [0, 1] (length b); the normal axis through the
    /// layer; a spatial beam's axis 2 across the width z ∈ [−w/2, w/2]; axes past [`DIM`](Self::DIM) unused; a
    /// planar element's factor is its width (the volume element carries it), else 1. Orders:
    /// [`FULL_RULE`](Self::FULL_RULE).
    fn continuum_axes(&self, bottom: f64, top: f64) -> ([ParametricAxis; 3], f64) {
        let [h0, h1] = self.head();
        let order = Self::FULL_RULE;
        let axes = std::array::from_fn(|a| {
            let (lo, hi, length, cross) = if a >= Self::DIM {
                return ParametricAxis { lo: 0.0, hi: 0.0, length: 1.0, order: 1, cross: false };
            } else if a == Self::NORMAL_AXIS {
                (bottom, top, top - bottom, true)
            } else if a == 0 {
                (0.0, 1.0, h0, false)
            } else if Self::SURFACE_DIMS == 2 {
                (0.0, 1.0, h1, false)
            } else {
                (-0.5 * h1, 0.5 * h1, h1, true)
            };
            ParametricAxis { lo, hi, length, order: order[a], cross }
        });
        (axes, if Self::DIM == 2 { h1 } else { 1.0 })
    }

    /// The parametric shape gradients G at the local `point` (rows: shape functions, columns ∂/∂x, ∂/∂y[,
    /// ∂/∂z]) into `out`, column-major (`out[c * N_SHAPE + a]`, the layout of a fixed-size nalgebra matrix);
    /// by default through [`Shape::shape`].
    fn shape_gradients(&self, point: &[f64; 3], out: &mut [f64]) {
        let n = Self::N_SHAPE;
        for (c, d) in [Derivative::Dx, Derivative::Dy, Derivative::Dz].into_iter().take(Self::DIM).enumerate() {
            let column = self.shape(point, d);
            for (a, slot) in out[c * n..(c + 1) * n].iter_mut().enumerate() {
                *slot = column.get(a).copied().unwrap_or(f64::NAN);
            }
        }
    }

    /// A deterministic sample (coordinates, parameters) of `key` on the prismatic reference for the kernel
    /// checks and benches ([`crate::kernel::samples`], which derives the continuum kernel's keys from the SVK
    /// `full` one of the same element and layers): a rigidly placed reference perturbed by `amplitude` and
    /// distinct layers. `None` where the element defines no sample for the key (the default).
    fn kernel_sample(key: &KernelKey, rng: &mut SampleRng, amplitude: f64) -> Option<(Vec<f64>, Vec<f64>)> {
        let _ = (key, rng, amplitude);
        None
    }

    /// Calls `f(P, w)` at every point of the exact mass rule over `layers` = (bottom, top, ρ) in the element's
    /// normal coordinate, w including ρ and the prismatic volume element.
    fn mass_points(&self, layers: &[(f64, f64, f64)], f: &mut dyn FnMut([f64; 3], f64));

    /// The kernel's material model and integration for a body with `layers` and `options`.
    fn kernel_kind(layers: &[Layer], options: &Self::Options) -> Result<(MaterialKind, Integration), String>;

    /// Integration regions one kernel of `layers` integrates (the layers, plus any extra region of `options`).
    fn kernel_layers(layers: &[Layer], options: &Self::Options) -> usize {
        let _ = options;
        layers.len()
    }

    /// The per-region blocks (bottom, top in the element's normal coordinate, material constants) of a kernel
    /// integrating `layers` at `bounds` with material model `material` (the body's: an isotropic layer of an
    /// anisotropic body enters through its Voigt stiffness).
    fn material_blocks(
        layers: &[Layer],
        bounds: &[(f64, f64)],
        options: &Self::Options,
        material: MaterialKind,
    ) -> Vec<(f64, f64, Vec<f64>)>;

    /// The kernel parameters of one element: `key`'s [`ParamLayout`](crate::kernel::ParamLayout) filled with
    /// this element's head, the blocks of [`material_blocks`](Self::material_blocks) and, for a general
    /// geometry, its reference coordinates `e0`.
    fn params(&self, key: &KernelKey, blocks: &[(f64, f64, Vec<f64>)], e0: &[f64]) -> Vec<f64> {
        let blocks: Vec<(f64, f64, &[f64])> = blocks.iter().map(|(b, t, m)| (*b, *t, m.as_slice())).collect();
        key.params().write(self.head(), &blocks, e0)
    }

    /// Maps of a connection-type-1, C0 column onto its layers ([`VectorMap`] per layer, layer bounds in the
    /// laminate's normal coordinate, reference layer `reference`), for elements with C0 column kernels.
    fn column_maps(&self, bounds: &[(f64, f64)], reference: usize) -> Option<Vec<VectorMap>> {
        let _ = (bounds, reference);
        None
    }

    /// Generalized force of a moment (fixed in space) on the cross-section through `point`, for the reference
    /// coordinates `reference`; `None` where the element defines none.
    fn moment_force(&self, reference: &[f64], point: [f64; 3], moment: [f64; 3]) -> Option<Vec<f64>> {
        let _ = (reference, point, moment);
        None
    }

    /// Small-rotation vector of the cross-section through `point` for coordinates `e` against `reference`;
    /// `None` where the element defines none.
    fn rotation(&self, e: &[f64], reference: &[f64], point: [f64; 3]) -> Option<[f64; 3]> {
        let _ = (e, reference, point);
        None
    }

    /// Consistent mass matrix M = ∫ ρ SᵀS dV0 (row-major n × n, n = dim · n_shape) of a prismatic element with
    /// `layers` = (bottom, top, ρ): the scalar matrix ∫ ρ S_a S_b dV0 expanded by ⊗ I_dim, on the exact mass rule.
    fn mass_matrix(&self, layers: &[(f64, f64, f64)]) -> Vec<f64> {
        let (ns, dim) = (self.n_shape(), self.dim());
        let mut scalar = vec![0.0; ns * ns];
        self.mass_points(layers, &mut |p, w| {
            let s = self.shape(&p, Derivative::Value);
            for a in 0..ns {
                let wa = w * s[a];
                for b in a..ns {
                    scalar[a * ns + b] += wa * s[b];
                }
            }
        });
        let n = dim * ns;
        let mut m = vec![0.0; n * n];
        for a in 0..ns {
            for b in 0..ns {
                for c in 0..dim {
                    m[(dim * a + c) * n + dim * b + c] = scalar[a.min(b) * ns + a.max(b)]; // upper triangle
                }
            }
        }
        m
    }

    /// Generalized self-weight ∫ ρ Sᵀ g dV0 of an element with reference coordinates `e0` (`None`: prismatic,
    /// det J0 = 1; else dV0 = det J0 dV with J0 = [∂r0/∂x, ∂r0/∂y(, ∂r0/∂z)] — a curved reference's fibres
    /// towards the centre are shorter) and `layers` = (bottom, top, ρ), on the exact mass rule.
    fn gravity_force(&self, layers: &[(f64, f64, f64)], g: &[f64], e0: Option<&[f64]>) -> Vec<f64> {
        let dim = self.dim();
        let mut q = vec![0.0; dim * self.n_shape()];
        self.mass_points(layers, &mut |p, w| {
            let det = e0.map_or(1.0, |e0| reference_volume(self, e0, &p));
            let s = self.shape(&p, Derivative::Value);
            for (k, sk) in s.iter().enumerate() {
                for c in 0..dim {
                    let wd = if e0.is_some() { w * det } else { w };
                    q[dim * k + c] += wd * sk * g.get(c).copied().unwrap_or(0.0);
                }
            }
        });
        q
    }
}

/// One parametric axis of an element's layer ([`Element::continuum_axes`]): local interval, physical length
/// (the factor of the unit weight), the full rule's Gauss order, and whether it spans the cross-section
/// (collapsed to one point by `sri` and by the Poisson coupling of a split SVK layer).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParametricAxis {
    /// Lower end of the local interval.
    pub lo: f64,
    /// Upper end of the local interval.
    pub hi: f64,
    /// Physical length of the interval.
    pub length: f64,
    /// Gauss order of the full rule.
    pub order: usize,
    /// Whether the axis spans the cross-section.
    pub cross: bool,
}

/// det J0 at local point `p` of an element with reference coordinates `e0`: J0's columns are the reference
/// gradients along the element's parametric axes.
fn reference_volume<E: Element>(element: &E, e0: &[f64], p: &[f64; 3]) -> f64 {
    let dim = element.dim();
    let column = |d: Derivative| -> [f64; 3] {
        let mut c = [0.0; 3];
        for (k, dk) in element.shape(p, d).iter().enumerate() {
            for (i, ci) in c.iter_mut().enumerate().take(dim) {
                *ci += dk * e0.get(dim * k + i).copied().unwrap_or(f64::NAN);
            }
        }
        c
    };
    let [a, b, c] = [column(Derivative::Dx), column(Derivative::Dy), column(Derivative::Dz)];
    if dim == 2 {
        return (a[0] * b[1] - a[1] * b[0]).abs();
    }
    (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])).abs()
}

/// The material constants of `layer` for a kernel of `material` in `dim` dimensions on the full rule: (λ, μ),
/// or the upper triangle of its Voigt stiffness (an isotropic layer of an anisotropic kernel through its Voigt
/// matrix); `None` when the layer's stiffness has the other dimension.
pub(crate) fn law_block(layer: &Layer, material: MaterialKind, dim: usize) -> Option<Vec<f64>> {
    use crate::material::voigt_upper;
    use crate::model::LayerMaterial;
    match (material, layer.material) {
        (MaterialKind::SvkIsotropic, LayerMaterial::Isotropic { lambda, mu }) => Some(vec![lambda, mu]),
        (MaterialKind::SvkIsotropic, _) => None,
        (MaterialKind::SvkAnisotropic, m) if dim == 2 => m.voigt3().map(|c| voigt_upper(&c)),
        (MaterialKind::SvkAnisotropic, m) => m.voigt6().map(|c| voigt_upper(&c)),
        (MaterialKind::NeoHookean, LayerMaterial::Hyperelastic(h)) if h.c01 == 0.0 => Some(vec![2.0 * h.c10, h.kappa]),
        (MaterialKind::MooneyRivlin, LayerMaterial::Hyperelastic(h)) => Some(vec![h.c10, h.c01, h.kappa]),
        (MaterialKind::NeoHookean | MaterialKind::MooneyRivlin, _) => None,
    }
}

/// The kernel material of layers with a hyperelastic law, if any layer has one: `NeoHookean` when every layer
/// is Neo-Hookean (c01 = 0), else `MooneyRivlin` (a Neo-Hookean layer enters it with c01 = 0). Layers of
/// different families (an SVK face on a rubber core) in one kernel are an error: one kernel integrates one law.
pub(crate) fn hyperelastic_kind(layers: &[Layer]) -> Option<Result<MaterialKind, String>> {
    use crate::model::LayerMaterial;
    let hyper = |l: &Layer| matches!(l.material, LayerMaterial::Hyperelastic(_));
    if !layers.iter().any(hyper) {
        return None;
    }
    if !layers.iter().all(hyper) {
        return Some(Err("one kernel integrates one law family: SVK and hyperelastic layers are split into one \
                         kernel per family (crate::model::law_groups)"
            .into()));
    }
    let neo = layers.iter().all(|l| matches!(l.material, LayerMaterial::Hyperelastic(h) if h.c01 == 0.0));
    Some(Ok(if neo { MaterialKind::NeoHookean } else { MaterialKind::MooneyRivlin }))
}

/// The kernel (material, integration) of SVK `layers` under `integration` with `svk` the SVK material: `sri` and
/// `fbar` need a hyperelastic law (an error here; validation names `body.integration` first).
pub(crate) fn svk_kind(svk: MaterialKind, integration: Integration) -> Result<(MaterialKind, Integration), String> {
    match integration {
        Integration::Sri | Integration::Fbar => {
            Err(format!("integration `{integration}` splits a hyperelastic volumetric energy; SVK layers have none"))
        }
        _ => Ok((svk, integration)),
    }
}
