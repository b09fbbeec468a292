//! Plate48: fully parameterized ANCF plate (Mikkola & Shabana 2003; Dmitrochenko & Pogorelov 2003), the element
//! behind Chrono's ShellANCF_3443.
//!
//! # Geometry and coordinates
//!
//! An element of size a × b (along x, y) with ξ = x/a, η = y/b ∈ [0, 1] and z measured from the element's
//! mid-surface (for a multi-layer element: the laminate mid-surface). Nodes counter-clockwise:
//! 1 (ξ, η) = (0, 0), 2 (1, 0), 3 (1, 1), 4 (0, 1). Each node carries e_i = [r, r_x, r_y, r_z], four vectors
//! in R³, so node i (0-based) occupies e[12i..12i + 12] and vector j (0 = r, 1 = r_x, 2 = r_y, 3 = r_z) of
//! node i occupies e[12i + 3j..12i + 3j + 3]. Shape function index k = 4i + j multiplies that vector:
//! r(x, y, z) = Σₖ Sₖ(x, y, z) e[3k..3k + 3].
//!
//! # Shape functions
//!
//! Incomplete bicubic in-plane (the 12-term polynomial 1, ξ, η, ξ², ξη, η², ξ³, ξ²η, ξη², η³, ξ³η, ξη³ for the
//! r, r_x, r_y parts), linear through the thickness. In node-local coordinates
//!
//! p = ξ (nodes 1, 4) or 1 − ξ (nodes 2, 3),  s_x = +1 (nodes 1, 4) or −1 (nodes 2, 3),
//! q = η (nodes 1, 2) or 1 − η (nodes 3, 4),  s_y = +1 (nodes 1, 2) or −1 (nodes 3, 4),
//!
//! the four multipliers of node i are
//!
//! - S_r  = (1 − p)(1 − q)(1 + p + q − 2p² − 2q²)
//! - S_rx = s_x · a · p(1 − p)²(1 − q)
//! - S_ry = s_y · b · q(1 − q)²(1 − p)
//! - S_rz = z (1 − p)(1 − q)
//!
//! Written out for node 1: S₁ = (1 − ξ)(1 − η)(1 + ξ + η − 2ξ² − 2η²), S₂ = aξ(1 − ξ)²(1 − η),
//! S₃ = bη(1 − η)²(1 − ξ), S₄ = z(1 − ξ)(1 − η); for node 2: S₅ = ξ(1 − η)(3ξ − 2ξ² + η − 2η²)
//! (= (1 − p)(1 − q)(1 + p + q − 2p² − 2q²) with p = 1 − ξ), S₆ = −aξ²(1 − ξ)(1 − η), S₇ = bξη(1 − η)²,
//! S₈ = zξ(1 − η); nodes 3 and 4 follow from the rule above. Each S_r is 1 at its node and 0 at the others
//! with zero in-plane derivatives at every node; ∂S_rx/∂x (∂S_ry/∂y) is 1 at its node; so the nodal r, r_x,
//! r_y are interpolated, and r_z interpolates bilinearly (∂r/∂z = Σᵢ (1 − pᵢ)(1 − qᵢ) r_z,i). Along every
//! edge r is the cubic Hermite interpolant of the two end nodes. Derivatives (∂p/∂ξ = s_x, ∂q/∂η = s_y):
//!
//! - ∂S_r/∂x = (s_x/a)(1 − q)(6p² − 6p − q + 2q²),  ∂S_r/∂y = (s_y/b)(1 − p)(6q² − 6q − p + 2p²)
//! - ∂S_rx/∂x = (1 − 4p + 3p²)(1 − q),  ∂S_rx/∂y = −s_x s_y (a/b) p(1 − p)²
//! - ∂S_ry/∂x = −s_x s_y (b/a) q(1 − q)²,  ∂S_ry/∂y = (1 − 4q + 3q²)(1 − p)
//! - ∂S_rz/∂x = −z s_x (1 − q)/a,  ∂S_rz/∂y = −z s_y (1 − p)/b,  ∂S_rz/∂z = (1 − p)(1 − q);
//!   ∂S/∂z = 0 for the r, r_x, r_y multipliers.
//!
//! # Continuum and reference
//!
//! Prismatic (flat, rectangular) reference: r = (x₀ + x, y₀ + y, z₀ + z), gradients the unit axes, so the
//! material coordinates are an orthonormal frame: F = [∂r/∂x, ∂r/∂y, ∂r/∂z], E = ½(FᵀF − I), dV0 = dx dy dz.
//!
//! # Kernel parameters (shared by the generic and the generated kernels)
//!
//! p = [a, b, then per layer k (bottom to top along z; z = 0 the laminate mid-surface): z_bot, z_top,
//! material block]. Material blocks:
//!
//! - `SvkIsotropic`, `Full`: [λ, μ] (3D Lamé) — 4 values per layer;
//! - `SvkAnisotropic`, `Full`: the 21 entries of the upper triangle, row-major, of the 6×6 Voigt stiffness C on
//!   [E11, E22, E33, 2E23, 2E13, 2E12] — 23 values per layer;
//! - `SvkAnisotropic`, `PoissonSplit`: [D0 upper triangle (21), Dv upper triangle (21)] — 44 values per layer,
//!   C = D0 + Dv; see [`plane_stress_split`] (the split the runtime uses) and [`diagonal_split`] (Chrono's).
//! - a general (e.g. curved) reference, key geometry `general`: any layout above followed by the element's
//!   reference coordinates e0 (48 values); see [`general`](crate::kernel::generic::general).
//!
//! # Quadrature (see `kernel::generic::GenericPlate48Svk`)
//!
//! `Full` (Chrono's 3443 rule): 4 × 4 Gauss points in-plane on [0, 1]², ξ-major then η, × 2 Gauss points
//! through each layer's thickness; order: in-plane point, then layer, then thickness point.
//! `PoissonSplit`: S = D0 ε on the Full rule plus S = Dv ε on 4 × 4 × 1 per layer: for every in-plane point
//! and layer k one point at the element's mid-surface z = 0 (not at the layer's mid-thickness) with weight
//! a b w_ξ w_η h_k — so Dv only ever sees the membrane strain, also in a multi-layer element. (At the layers'
//! own mid-thickness the outer layers' Dv points see bending strain and the laminate locks again: −1% for a
//! [0/0/0] carbon strip, −6% for [90/0/90], not converging with the mesh.) Order: in-plane point, layer, then
//! the layer's 2 D0 points, then its Dv point.

use super::{Derivative, Element, Shape, law_block};
use crate::kernel::samples::{SampleRng, random_bounds, random_lame, random_ply};
use crate::kernel::{ElementKind, HEAD_PARAMS, Integration, KernelKey, MaterialKind};
use crate::material::{poisson_split, voigt_upper};
use crate::model::{ArcPlane, Layer, LayerMaterial, ReferenceLine};
use crate::quadrature::GaussRule;

/// A 6×6 Voigt stiffness on [E11, E22, E33, 2E23, 2E13, 2E12].
pub type Stiffness6 = [[f64; 6]; 6];

/// Number of element coordinates.
pub const N_COORDS: usize = 48;
/// Coordinates per node (r, r_x, r_y, r_z, each in R³).
pub const NODE_COORDS: usize = 12;
/// Number of shape functions (one per 3-vector block of e).
pub const N_SHAPE: usize = 16;
/// Per-layer parameters of `SvkIsotropic` / `Full`: z_bot, z_top, λ, μ.
pub const ISO_LAYER_PARAMS: usize = 4;
/// Per-layer parameters of `SvkAnisotropic` / `Full`: z_bot, z_top, 21 stiffness entries.
pub const ANISO_LAYER_PARAMS: usize = 23;
/// Per-layer parameters of `SvkAnisotropic` / `PoissonSplit`: z_bot, z_top, 21 entries of D0, 21 of Dv.
pub const SPLIT_LAYER_PARAMS: usize = 44;

/// In-plane Gauss points per direction of the kernels' rules (and of the exact mass rule).
pub const INPLANE_POINTS: usize = 4;
/// Gauss points through each layer's thickness of the `Full` rule (and of the exact mass rule).
pub const THICKNESS_POINTS: usize = 2;

/// Node corners (ξ, η) in node order 1..4.
pub const NODE_CORNERS: [(f64, f64); 4] = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];

/// Through-thickness treatment of a plate's elements.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PlateIntegration {
    /// 4 × 4 × 2 per layer with the full stiffness: Poisson/thickness locking when ν ≠ 0 (bending too stiff).
    #[default]
    Full,
    /// The plane-stress split ([`plane_stress_split`]): D0 on 4 × 4 × 2 per layer, Dv at 4 × 4 × 1 (one point per
    /// layer at the mid-surface z = 0, weight h_k). The remedy: `integration = "poisson_split"` in a scene.
    PoissonSplit,
    /// Chrono's diagonal split ([`diagonal_split`]) on the same points; bending stiffness E t³/12 instead of
    /// E t³/(12(1 − ν²)). For comparison only.
    PoissonSplitDiagonal,
    /// `reduced`: 3 × 3 × 1 per layer, any law (the generic continuum kernel).
    Reduced,
    /// `sri`: hyperelastic layers, isochoric on 4 × 4 × 2, volumetric on 4 × 4 × 1 per layer.
    Sri,
    /// `fbar`: hyperelastic layers, isochoric on 4 × 4 × 2, volumetric at each layer element's centre.
    Fbar,
}

impl PlateIntegration {
    /// The kernel integration of this choice.
    pub fn integration(self) -> Integration {
        match self {
            PlateIntegration::Full => Integration::Full,
            PlateIntegration::PoissonSplit | PlateIntegration::PoissonSplitDiagonal => Integration::PoissonSplit,
            PlateIntegration::Reduced => Integration::Reduced,
            PlateIntegration::Sri => Integration::Sri,
            PlateIntegration::Fbar => Integration::Fbar,
        }
    }
}

/// A Plate48 element of size `a` × `b`; local point (ξ, η, z), z from the element's own mid-surface, layers
/// stacked along z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plate48 {
    /// Element size along x.
    pub a: f64,
    /// Element size along y.
    pub b: f64,
}

impl Shape for Plate48 {
    fn n_shape(&self) -> usize {
        N_SHAPE
    }

    fn dim(&self) -> usize {
        3
    }

    fn shape(&self, point: &[f64], derivative: Derivative) -> Vec<f64> {
        let c = |i: usize| point.get(i).copied().unwrap_or(0.0);
        let (xi, eta, z, a, b) = (c(0), c(1), c(2), self.a, self.b);
        match derivative {
            Derivative::Value => shape(xi, eta, z, a, b).to_vec(),
            Derivative::Dx => shape_dx(xi, eta, z, a, b).to_vec(),
            Derivative::Dy => shape_dy(xi, eta, z, a, b).to_vec(),
            Derivative::Dz => shape_dz(xi, eta).to_vec(),
        }
    }

    fn normal(&self) -> Derivative {
        Derivative::Dz
    }

    fn tangents(&self) -> &'static [Derivative] {
        &[Derivative::Dx, Derivative::Dy]
    }
}

impl Element for Plate48 {
    const KIND: ElementKind = ElementKind::Plate48;
    const DIM: usize = 3;
    const N_SHAPE: usize = N_SHAPE;
    const NORMAL_AXIS: usize = 2;
    const SURFACE_DIMS: usize = 2;
    const FULL_RULE: [usize; 3] = [INPLANE_POINTS, INPLANE_POINTS, THICKNESS_POINTS];
    type Options = PlateIntegration;

    fn options(integration: Integration) -> PlateIntegration {
        match integration {
            Integration::Full => PlateIntegration::Full,
            Integration::PoissonSplit => PlateIntegration::PoissonSplit,
            Integration::Reduced => PlateIntegration::Reduced,
            Integration::Sri => PlateIntegration::Sri,
            Integration::Fbar => PlateIntegration::Fbar,
        }
    }

    fn sized(length: f64, width: f64, cells: [usize; 2]) -> Self {
        Plate48 { a: length / cells[0] as f64, b: width / cells[1] as f64 }
    }

    fn corners(&self) -> &'static [[f64; 3]] {
        &[[0.0; 3], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]]
    }

    fn node_reference(line: &ReferenceLine, s: f64, across: f64) -> Vec<f64> {
        line.spatial_node(ArcPlane::XZ, s, across).to_vec()
    }

    fn head(&self) -> [f64; HEAD_PARAMS] {
        [self.a, self.b]
    }

    fn mass_points(&self, layers: &[(f64, f64, f64)], f: &mut dyn FnMut([f64; 3], f64)) {
        for_mass_points(self.a, self.b, layers, |xi, eta, z, w| f([xi, eta, z], w));
    }

    /// `SvkIsotropic`/`Full` when every layer is isotropic and the rule is full, `SvkAnisotropic`/`Full` with any
    /// anisotropic layer, `SvkAnisotropic`/`PoissonSplit` for both splits.
    fn kernel_kind(layers: &[Layer], options: &PlateIntegration) -> Result<(MaterialKind, Integration), String> {
        if layers.iter().any(|l| matches!(l.material, LayerMaterial::Planar(_))) {
            return Err("a plate layer takes a spatial (6 × 6) stiffness".into());
        }
        let integration = options.integration();
        if let Some(kind) = super::hyperelastic_kind(layers) {
            if integration == Integration::PoissonSplit {
                return Err("poisson_split is the SVK remedy; hyperelastic layers take sri or fbar".into());
            }
            return kind.map(|m| (m, integration));
        }
        let all_iso = layers.iter().all(|l| matches!(l.material, LayerMaterial::Isotropic { .. }));
        let svk = match integration {
            Integration::Full | Integration::Reduced if all_iso => MaterialKind::SvkIsotropic,
            _ => MaterialKind::SvkAnisotropic,
        };
        super::svk_kind(svk, integration)
    }

    /// An a × b element (a ≈ 0.3, b ≈ 0.2) with distinct layers along z (isotropic 3D Lamé pairs, or
    /// orthotropic plies turned about z so all 21 stiffness entries of each layer are non-zero; for
    /// `PoissonSplit` their plane-stress D0/Dv split, [`plane_stress_split`]), the flat reference rotated by a
    /// random rotation.
    fn kernel_sample(key: &KernelKey, rng: &mut SampleRng, amplitude: f64) -> Option<(Vec<f64>, Vec<f64>)> {
        let (a, b, h) = (0.3 + 0.05 * rng.next(), 0.2 + 0.05 * rng.next(), 0.01);
        let bounds = random_bounds(rng, key.layers, h, 0.002);
        let ply = |rng: &mut SampleRng| random_ply(rng, 2);
        let p = match (key.material, key.integration) {
            (MaterialKind::SvkIsotropic, Integration::Full) => {
                let layers: Vec<_> = bounds.iter().map(|&(b, t)| random_lame(rng, b, t)).collect();
                isotropic_params(a, b, &layers)
            }
            (MaterialKind::SvkAnisotropic, Integration::Full) => {
                let layers: Vec<_> = bounds.iter().map(|&(b, t)| (b, t, ply(rng))).collect();
                anisotropic_params(a, b, &layers)
            }
            (MaterialKind::SvkAnisotropic, Integration::PoissonSplit) => {
                let layers: Vec<_> = bounds
                    .iter()
                    .map(|&(b, t)| {
                        let (d0, dv) = plane_stress_split(&ply(rng));
                        (b, t, d0, dv)
                    })
                    .collect();
                split_params(a, b, &layers)
            }
            _ => return None,
        };
        // Random rotation: Rodrigues about a random axis.
        let mut u = [rng.next(), rng.next(), rng.next() + 1.5];
        let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
        u.iter_mut().for_each(|x| *x /= n);
        let (s, c) = (0.8 * rng.next()).sin_cos();
        let cross = [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]];
        let frame: [[f64; 3]; 3] = std::array::from_fn(|i| {
            std::array::from_fn(|j| if i == j { c } else { 0.0 } + s * cross[i][j] + (1.0 - c) * u[i] * u[j])
        });
        let mut e = placed_reference([0.1, -0.2, 0.05], frame, a, b).to_vec();
        e.iter_mut().for_each(|v| *v += amplitude * rng.next());
        Some((e, p))
    }

    fn material_blocks(
        layers: &[Layer],
        bounds: &[(f64, f64)],
        options: &PlateIntegration,
        material: MaterialKind,
    ) -> Vec<(f64, f64, Vec<f64>)> {
        let block = |l: &Layer| match options {
            PlateIntegration::Full | PlateIntegration::Reduced | PlateIntegration::Sri | PlateIntegration::Fbar => {
                law_block(l, material, 3).unwrap_or_default()
            }
            split => {
                let c = l.material.voigt6().unwrap_or([[f64::NAN; 6]; 6]);
                let (d0, dv) = if *split == PlateIntegration::PoissonSplitDiagonal {
                    diagonal_split(&c)
                } else {
                    plane_stress_split(&c)
                };
                [voigt_upper(&d0), voigt_upper(&dv)].concat()
            }
        };
        layers.iter().zip(bounds).map(|(l, &(b, t))| (b, t, block(l))).collect()
    }
}

/// Node-local coordinates and signs (p, q, s_x, s_y) of node `i` at (ξ, η).
#[inline(always)]
fn local(i: usize, xi: f64, eta: f64) -> (f64, f64, f64, f64) {
    let (sx, p) = if i == 0 || i == 3 { (1.0, xi) } else { (-1.0, 1.0 - xi) };
    let (sy, q) = if i < 2 { (1.0, eta) } else { (-1.0, 1.0 - eta) };
    (p, q, sx, sy)
}

/// Normalised in-plane shape data at (ξ, η), independent of a and b. For node i, `[i]` holds
/// [S_r, S_rx/a, S_ry/b, B, a ∂S_r/∂x, b ∂S_r/∂y, ∂S_rx/∂x, (b/a) ∂S_rx/∂y, (a/b) ∂S_ry/∂x, ∂S_ry/∂y,
/// a ∂B/∂x, b ∂B/∂y] with B = (1 − p)(1 − q) (so S_rz = z B).
pub fn normalized(xi: f64, eta: f64) -> [[f64; 12]; 4] {
    std::array::from_fn(|i| {
        let (p, q, sx, sy) = local(i, xi, eta);
        let (p1, q1) = (1.0 - p, 1.0 - q);
        let (hp, hq) = (p * p1 * p1, q * q1 * q1);
        let (dhp, dhq) = (1.0 - 4.0 * p + 3.0 * p * p, 1.0 - 4.0 * q + 3.0 * q * q);
        [
            p1 * q1 * (1.0 + p + q - 2.0 * p * p - 2.0 * q * q),
            sx * hp * q1,
            sy * hq * p1,
            p1 * q1,
            sx * q1 * (6.0 * p * p - 6.0 * p - q + 2.0 * q * q),
            sy * p1 * (6.0 * q * q - 6.0 * q - p + 2.0 * p * p),
            dhp * q1,
            -sx * sy * hp,
            -sx * sy * hq,
            dhq * p1,
            -sx * q1,
            -sy * p1,
        ]
    })
}

/// Shape functions S₀..S₁₅ at (ξ, η, z) for an a × b element (index k = 4·node + vector).
pub fn shape(xi: f64, eta: f64, z: f64, a: f64, b: f64) -> [f64; 16] {
    let n = normalized(xi, eta);
    std::array::from_fn(|k| {
        let v = &n[k / 4];
        match k % 4 {
            0 => v[0],
            1 => a * v[1],
            2 => b * v[2],
            _ => z * v[3],
        }
    })
}

/// ∂Sₖ/∂x at (ξ, η, z).
pub fn shape_dx(xi: f64, eta: f64, z: f64, a: f64, b: f64) -> [f64; 16] {
    let n = normalized(xi, eta);
    std::array::from_fn(|k| {
        let v = &n[k / 4];
        match k % 4 {
            0 => v[4] / a,
            1 => v[6],
            2 => b / a * v[8],
            _ => z * v[10] / a,
        }
    })
}

/// ∂Sₖ/∂y at (ξ, η, z).
pub fn shape_dy(xi: f64, eta: f64, z: f64, a: f64, b: f64) -> [f64; 16] {
    let n = normalized(xi, eta);
    std::array::from_fn(|k| {
        let v = &n[k / 4];
        match k % 4 {
            0 => v[5] / b,
            1 => a / b * v[7],
            2 => v[9],
            _ => z * v[11] / b,
        }
    })
}

/// ∂Sₖ/∂z at (ξ, η) (independent of z: the element is linear through the thickness).
pub fn shape_dz(xi: f64, eta: f64) -> [f64; 16] {
    let n = normalized(xi, eta);
    std::array::from_fn(|k| if k % 4 == 3 { n[k / 4][3] } else { 0.0 })
}

/// Σₖ sₖ e[3k..3k + 3] for a 16-entry weight vector (shape values or derivatives). `e` shorter than 48 reads
/// as NaN (never a panic).
pub fn combine(e: &[f64], s: &[f64; 16]) -> [f64; 3] {
    let mut r = [0.0; 3];
    for (k, sk) in s.iter().enumerate() {
        for (i, ri) in r.iter_mut().enumerate() {
            *ri += sk * e.get(3 * k + i).copied().unwrap_or(f64::NAN);
        }
    }
    r
}

/// Position r(ξ, η, z) of a material point.
pub fn position(e: &[f64], xi: f64, eta: f64, z: f64, a: f64, b: f64) -> [f64; 3] {
    combine(e, &shape(xi, eta, z, a, b))
}

/// Gradients (r_x, r_y, r_z) at (ξ, η, z): the three columns of F for a prismatic reference.
pub fn gradients(e: &[f64], xi: f64, eta: f64, z: f64, a: f64, b: f64) -> [[f64; 3]; 3] {
    [combine(e, &shape_dx(xi, eta, z, a, b)), combine(e, &shape_dy(xi, eta, z, a, b)), combine(e, &shape_dz(xi, eta))]
}

/// Reference coordinates of a flat a × b element with node 1 at `origin` and its edges along x and y:
/// r_i = origin + (aξᵢ, bηᵢ, 0), r_x = (1, 0, 0), r_y = (0, 1, 0), r_z = (0, 0, 1).
pub fn flat_reference(origin: [f64; 3], a: f64, b: f64) -> [f64; 48] {
    placed_reference(origin, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], a, b)
}

/// Reference coordinates of a flat a × b element placed rigidly: node 1 at `origin`, element axes x, y, z along
/// the columns of `frame` (`frame[i][c]` = component i of axis c; an orthonormal, right-handed frame gives a
/// stress-free reference).
pub fn placed_reference(origin: [f64; 3], frame: [[f64; 3]; 3], a: f64, b: f64) -> [f64; 48] {
    let mut e = [0.0; 48];
    for (i, &(xi, eta)) in NODE_CORNERS.iter().enumerate() {
        for c in 0..3 {
            e[12 * i + c] = origin[c] + a * xi * frame[c][0] + b * eta * frame[c][1];
            e[12 * i + 3 + c] = frame[c][0];
            e[12 * i + 6 + c] = frame[c][1];
            e[12 * i + 9 + c] = frame[c][2];
        }
    }
    e
}

/// Length of the kernel parameter vector: 2 + per-layer block × L, the block being [`ISO_LAYER_PARAMS`],
/// [`ANISO_LAYER_PARAMS`] or [`SPLIT_LAYER_PARAMS`].
pub const fn n_params(layer_params: usize, layers: usize) -> usize {
    HEAD_PARAMS + layer_params * layers
}

/// p = [a, b, (z_bot, z_top, λ, μ) per layer] (`SvkIsotropic`, `Full`).
pub fn isotropic_params(a: f64, b: f64, layers: &[(f64, f64, f64, f64)]) -> Vec<f64> {
    let mut p = Vec::with_capacity(n_params(ISO_LAYER_PARAMS, layers.len()));
    p.extend_from_slice(&[a, b]);
    for &(zb, zt, lam, mu) in layers {
        p.extend_from_slice(&[zb, zt, lam, mu]);
    }
    p
}

/// p = [a, b, (z_bot, z_top, upper triangle of C) per layer] (`SvkAnisotropic`, `Full`).
pub fn anisotropic_params(a: f64, b: f64, layers: &[(f64, f64, [[f64; 6]; 6])]) -> Vec<f64> {
    let mut p = Vec::with_capacity(n_params(ANISO_LAYER_PARAMS, layers.len()));
    p.extend_from_slice(&[a, b]);
    for (zb, zt, c) in layers {
        p.extend_from_slice(&[*zb, *zt]);
        p.extend(voigt_upper(c));
    }
    p
}

/// p = [a, b, (z_bot, z_top, upper triangle of D0, upper triangle of Dv) per layer] (`SvkAnisotropic`,
/// `PoissonSplit`). `layers` = (z_bot, z_top, D0, Dv).
pub fn split_params(a: f64, b: f64, layers: &[(f64, f64, Stiffness6, Stiffness6)]) -> Vec<f64> {
    let mut p = Vec::with_capacity(n_params(SPLIT_LAYER_PARAMS, layers.len()));
    p.extend_from_slice(&[a, b]);
    for (zb, zt, d0, dv) in layers {
        p.extend_from_slice(&[*zb, *zt]);
        p.extend(voigt_upper(d0));
        p.extend(voigt_upper(dv));
    }
    p
}

/// The symmetric 6×6 matrix from its row-major upper triangle (21 entries; missing entries read as NaN).
pub fn from_voigt_upper(v: &[f64]) -> [[f64; 6]; 6] {
    let mut c = [[0.0; 6]; 6];
    let mut n = 0;
    for i in 0..6 {
        for j in i..6 {
            let x = v.get(n).copied().unwrap_or(f64::NAN);
            c[i][j] = x;
            c[j][i] = x;
            n += 1;
        }
    }
    c
}

/// The Poisson/thickness-locking split the runtime uses (`integration = "poisson_split"`): the plane-stress
/// split C = D0 + Dv with, for Voigt indices i, j ≠ 2 (2 = E33),
///
/// D0_ij = C_ij − C_i2 C_j2 / C_22,  D0_22 = C_22,  D0_i2 = 0;  Dv_ij = C_i2 C_j2 / C_22,  Dv_i2 = C_i2,  Dv_22 = 0.
///
/// Integrated as S = D0 ε on the full rule and S = Dv ε at the mid-surface z = 0, the bending part (linear
/// in z, seen by D0 only) gets the plane-stress (σ33 = 0) stiffness Q = C_ip − c c ᵀ/C33 of plate theory, while
/// the membrane part (constant in z) sees D0 + Dv = C, from which the free E33 condenses to Q again. E33 of this
/// element is constant through the thickness, which is what makes the unsplit element lock.
pub fn plane_stress_split(c: &[[f64; 6]; 6]) -> ([[f64; 6]; 6], [[f64; 6]; 6]) {
    let c33 = c[2][2];
    let mut d0 = [[0.0; 6]; 6];
    let mut dv = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            match (i == 2, j == 2) {
                (true, true) => d0[i][j] = c33,
                (true, false) | (false, true) => dv[i][j] = c[i][j],
                (false, false) => {
                    let v = c[i][2] * c[j][2] / c33;
                    dv[i][j] = v;
                    d0[i][j] = c[i][j] - v;
                }
            }
        }
    }
    (d0, dv)
}

/// Chrono's split ([`crate::material::poisson_split`]): D0 = diag(1/S_11 … 1/S_66) with S = C⁻¹ (isotropic:
/// diag(E, E, E, G, G, G), the ν = 0 part), Dv = C − D0, as full matrices for [`split_params`]. With it the
/// bending stiffness of a plate is E t³/12 instead of E t³/(12(1 − ν²)) (the in-plane Poisson coupling is lost in
/// bending): kept for comparison only.
pub fn diagonal_split(c: &[[f64; 6]; 6]) -> ([[f64; 6]; 6], [[f64; 6]; 6]) {
    let (d, dv) = poisson_split(c);
    let mut d0 = [[0.0; 6]; 6];
    for i in 0..6 {
        d0[i][i] = d[i];
    }
    (d0, dv)
}

/// Gauss rules that integrate ρ Sₐ S_b exactly on a prismatic element: Sₐ S_b is degree ≤ 6 in ξ and in η
/// (4 points each, exact to degree 7) and degree ≤ 2 in z (2 points per layer, exact to degree 3).
fn mass_rules() -> (GaussRule, GaussRule) {
    (GaussRule::legendre_on(INPLANE_POINTS, 0.0, 1.0), GaussRule::legendre(THICKNESS_POINTS))
}

/// Calls `f(ξ, η, z, w)` at every point of the exact mass rule, w = ρ · a b w_ξ w_η · (h/2) w_ζ.
pub(crate) fn for_mass_points(a: f64, b: f64, layers: &[(f64, f64, f64)], mut f: impl FnMut(f64, f64, f64, f64)) {
    let (r, rz) = mass_rules();
    for (&xi, &wx) in r.points.iter().zip(&r.weights) {
        for (&eta, &wy) in r.points.iter().zip(&r.weights) {
            for &(zb, zt, rho) in layers {
                let (zm, hh) = (0.5 * (zb + zt), 0.5 * (zt - zb));
                for (&zeta, &wz) in rz.points.iter().zip(&rz.weights) {
                    f(xi, eta, zm + hh * zeta, rho * a * b * wx * wy * hh * wz);
                }
            }
        }
    }
}

/// Consistent mass matrix M = ∫ ρ SᵀS dV0 (row-major 48×48) = (∫ ρ Sₐ S_b dV0) ⊗ I₃, integrated exactly with
/// 4 × 4 in-plane × 2 points per layer. `layers` = (z_bot, z_top, ρ) per layer.
pub fn mass_matrix(a: f64, b: f64, layers: &[(f64, f64, f64)]) -> Vec<f64> {
    let mut m16 = [[0.0; 16]; 16];
    for_mass_points(a, b, layers, |xi, eta, z, w| {
        let s = shape(xi, eta, z, a, b);
        for i in 0..16 {
            let wi = w * s[i];
            for j in i..16 {
                m16[i][j] += wi * s[j];
            }
        }
    });
    let mut m = vec![0.0; 48 * 48];
    for i in 0..16 {
        for j in 0..16 {
            let v = m16[i.min(j)][i.max(j)];
            for c in 0..3 {
                m[(3 * i + c) * 48 + 3 * j + c] = v;
            }
        }
    }
    m
}

/// Generalised gravity force ∫ ρ Sᵀ g dV0 (constant; exact with the mass rule). `layers` = (z_bot, z_top, ρ).
pub fn gravity_force(a: f64, b: f64, layers: &[(f64, f64, f64)], g: [f64; 3]) -> [f64; 48] {
    let mut q = [0.0; 48];
    for_mass_points(a, b, layers, |xi, eta, z, w| {
        let s = shape(xi, eta, z, a, b);
        for k in 0..16 {
            for c in 0..3 {
                q[3 * k + c] += w * s[k] * g[c];
            }
        }
    });
    q
}

/// Generalised force of a point force `f` (fixed direction) at the material point (ξ, η, z): S(ξ, η, z)ᵀ f.
pub fn point_force(xi: f64, eta: f64, z: f64, a: f64, b: f64, f: [f64; 3]) -> [f64; 48] {
    let s = shape(xi, eta, z, a, b);
    let mut q = [0.0; 48];
    for k in 0..16 {
        for c in 0..3 {
            q[3 * k + c] = s[k] * f[c];
        }
    }
    q
}

/// An edge of the element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Edge {
    /// ξ = 0 (nodes 1, 4).
    XiStart,
    /// ξ = 1 (nodes 2, 3).
    XiEnd,
    /// η = 0 (nodes 1, 2).
    EtaStart,
    /// η = 1 (nodes 4, 3).
    EtaEnd,
}

/// Generalised force of a line force `f` per unit length (N/m, fixed direction) along an edge of the element at
/// height z: ∫ Sᵀ f ds over the edge (length b for ξ-edges, a for η-edges). S is cubic along an edge: 2 Gauss
/// points would do, 4 are used.
pub fn edge_line_force(edge: Edge, z: f64, a: f64, b: f64, f: [f64; 3]) -> [f64; 48] {
    let rule = GaussRule::legendre_on(INPLANE_POINTS, 0.0, 1.0);
    let mut q = [0.0; 48];
    for (&t, &w) in rule.points.iter().zip(&rule.weights) {
        let (xi, eta, len) = match edge {
            Edge::XiStart => (0.0, t, b),
            Edge::XiEnd => (1.0, t, b),
            Edge::EtaStart => (t, 0.0, a),
            Edge::EtaEnd => (t, 1.0, a),
        };
        let s = shape(xi, eta, z, a, b);
        for k in 0..16 {
            for c in 0..3 {
                q[3 * k + c] += w * len * s[k] * f[c];
            }
        }
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: f64 = 0.7;
    const B: f64 = 0.45;

    #[test]
    fn nodal_interpolation() {
        for (i, &(xi, eta)) in NODE_CORNERS.iter().enumerate() {
            let s = shape(xi, eta, 0.0, A, B);
            let sx = shape_dx(xi, eta, 0.0, A, B);
            let sy = shape_dy(xi, eta, 0.0, A, B);
            let sz = shape_dz(xi, eta);
            for k in 0..16 {
                let (node, vec) = (k / 4, k % 4);
                let d = |want: bool| if want { 1.0 } else { 0.0 };
                assert!((s[k] - d(node == i && vec == 0)).abs() < 1e-15, "S node {i} k {k}");
                assert!((sx[k] - d(node == i && vec == 1)).abs() < 1e-14, "Sx node {i} k {k}: {}", sx[k]);
                assert!((sy[k] - d(node == i && vec == 2)).abs() < 1e-14, "Sy node {i} k {k}: {}", sy[k]);
                assert!((sz[k] - d(node == i && vec == 3)).abs() < 1e-15, "Sz node {i} k {k}");
            }
        }
    }

    #[test]
    fn node_one_written_out() {
        let (xi, eta, z) = (0.31, 0.77, 0.013);
        let s = shape(xi, eta, z, A, B);
        let want = [
            (1.0 - xi) * (1.0 - eta) * (1.0 + xi + eta - 2.0 * xi * xi - 2.0 * eta * eta),
            A * xi * (1.0 - xi).powi(2) * (1.0 - eta),
            B * eta * (1.0 - eta).powi(2) * (1.0 - xi),
            z * (1.0 - xi) * (1.0 - eta),
            xi * (1.0 - eta) * (3.0 * xi - 2.0 * xi * xi + eta - 2.0 * eta * eta),
            -A * xi * xi * (1.0 - xi) * (1.0 - eta),
            B * xi * eta * (1.0 - eta).powi(2),
            z * xi * (1.0 - eta),
        ];
        for (k, w) in want.iter().enumerate() {
            assert!((s[k] - w).abs() < 1e-15, "k {k}: {} vs {w}", s[k]);
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let (xi, eta, z, h) = (0.37, 0.62, 0.021, 1e-6);
        let (dx, dy, dz) = (shape_dx(xi, eta, z, A, B), shape_dy(xi, eta, z, A, B), shape_dz(xi, eta));
        let (xp, xm) = (shape(xi + h / A, eta, z, A, B), shape(xi - h / A, eta, z, A, B));
        let (yp, ym) = (shape(xi, eta + h / B, z, A, B), shape(xi, eta - h / B, z, A, B));
        let (zp, zm) = (shape(xi, eta, z + h, A, B), shape(xi, eta, z - h, A, B));
        for k in 0..16 {
            assert!(((xp[k] - xm[k]) / (2.0 * h) - dx[k]).abs() < 1e-8, "dx {k}");
            assert!(((yp[k] - ym[k]) / (2.0 * h) - dy[k]).abs() < 1e-8, "dy {k}");
            assert!(((zp[k] - zm[k]) / (2.0 * h) - dz[k]).abs() < 1e-8, "dz {k}");
        }
    }

    /// The element reproduces any rigid placement exactly (positions and gradients), hence F = R.
    #[test]
    fn placed_reference_reproduces_the_frame() {
        let (c, s) = (0.6f64.cos(), 0.6f64.sin());
        // rotation about (1, 1, 1)/√3 by 0.6 rad
        let u = [1.0 / 3f64.sqrt(); 3];
        let frame: [[f64; 3]; 3] = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let cross = match (i, j) {
                    (0, 1) => -u[2],
                    (0, 2) => u[1],
                    (1, 0) => u[2],
                    (1, 2) => -u[0],
                    (2, 0) => -u[1],
                    (2, 1) => u[0],
                    _ => 0.0,
                };
                let id = if i == j { 1.0 } else { 0.0 };
                c * id + s * cross + (1.0 - c) * u[i] * u[j]
            })
        });
        let o = [0.3, -1.2, 0.5];
        let e = placed_reference(o, frame, A, B);
        for &(xi, eta, z) in &[(0.0, 0.0, 0.0), (0.3, 0.9, 0.05), (1.0, 0.2, -0.02), (0.77, 0.5, 0.01)] {
            let r = position(&e, xi, eta, z, A, B);
            let g = gradients(&e, xi, eta, z, A, B);
            for i in 0..3 {
                let want = o[i] + frame[i][0] * A * xi + frame[i][1] * B * eta + frame[i][2] * z;
                assert!((r[i] - want).abs() < 1e-14);
                for (col, gc) in g.iter().enumerate() {
                    assert!((gc[i] - frame[i][col]).abs() < 1e-14);
                }
            }
        }
    }

    #[test]
    fn param_layouts() {
        let p = isotropic_params(2.0, 1.0, &[(-0.1, 0.0, 1.0, 2.0), (0.0, 0.2, 3.0, 4.0)]);
        assert_eq!(p, vec![2.0, 1.0, -0.1, 0.0, 1.0, 2.0, 0.0, 0.2, 3.0, 4.0]);
        let mut c = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                c[i][j] = (1 + i.min(j) * 10 + i.max(j)) as f64;
            }
        }
        let p = anisotropic_params(2.0, 1.0, &[(-0.1, 0.1, c)]);
        assert_eq!(p.len(), n_params(ANISO_LAYER_PARAMS, 1));
        assert_eq!(&p[2..6], &[-0.1, 0.1, 1.0, 2.0]);
        assert_eq!(from_voigt_upper(&p[4..]), c);
        let p = split_params(2.0, 1.0, &[(-0.1, 0.1, c, c), (0.1, 0.2, c, c)]);
        assert_eq!(p.len(), n_params(SPLIT_LAYER_PARAMS, 2));
    }

    #[test]
    fn splits_add_up_and_condense() {
        let (e, nu) = (2.0e11, 0.3);
        let iso = crate::material::IsotropicSvk {
            youngs_modulus: e,
            poisson_ratio: nu,
            density: 1.0,
            plane: crate::material::Plane::Stress,
        };
        let c = iso.stiffness_3d();
        for (d0, dv) in [plane_stress_split(&c), diagonal_split(&c)] {
            for i in 0..6 {
                for j in 0..6 {
                    assert!((d0[i][j] + dv[i][j] - c[i][j]).abs() < 1e-6 * e);
                    assert_eq!(d0[i][j], d0[j][i]);
                }
            }
        }
        let (d0, _) = plane_stress_split(&c);
        // plate (plane-stress) stiffness E/(1 − ν²), νE/(1 − ν²), shear G
        assert!((d0[0][0] - e / (1.0 - nu * nu)).abs() < 1e-9 * e);
        assert!((d0[0][1] - nu * e / (1.0 - nu * nu)).abs() < 1e-9 * e);
        assert!((d0[5][5] - e / (2.0 * (1.0 + nu))).abs() < 1e-9 * e);
        let (d0, _) = diagonal_split(&c);
        assert!((d0[0][0] - e).abs() < 1e-9 * e && d0[0][1] == 0.0);
    }

    fn layers() -> Vec<(f64, f64, f64)> {
        vec![(-0.03, -0.01, 1200.0), (-0.01, 0.02, 7800.0), (0.02, 0.025, 2700.0)]
    }

    /// Total mass, first moments and the second moment ∫ ρ |X|² dV of a rigidly placed element are reproduced
    /// by M (exact integration), and gravity equals M times the uniform acceleration field.
    #[test]
    fn mass_matrix_and_gravity_are_exact() {
        let ls = layers();
        let m = mass_matrix(A, B, &ls);
        let mass: f64 = ls.iter().map(|(b, t, r)| r * (t - b)).sum::<f64>() * A * B;
        let sz: f64 = ls.iter().map(|(b, t, r)| r * 0.5 * (t * t - b * b)).sum::<f64>() * A * B;
        let szz: f64 = ls.iter().map(|(b, t, r)| r * (t.powi(3) - b.powi(3)) / 3.0).sum::<f64>() * A * B;
        let quad = |u: &[f64], v: &[f64]| -> f64 {
            (0..48).map(|r| (0..48).map(|c| u[r] * m[r * 48 + c] * v[c]).sum::<f64>()).sum()
        };
        for r in 0..48 {
            for c in 0..48 {
                assert_eq!(m[r * 48 + c], m[c * 48 + r]);
            }
        }
        let o = [0.4, 0.9, -0.2];
        let e = flat_reference(o, A, B);
        for dir in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.6, -0.8, 0.0]] {
            let mut u = [0.0; 48];
            for i in 0..4 {
                u[12 * i..12 * i + 3].copy_from_slice(&dir);
            }
            assert!((quad(&u, &u) - mass).abs() < 1e-13 * mass);
            // first moment: uᵀ M e = ∫ ρ dir·X dV
            let want =
                dir[0] * (o[0] + 0.5 * A) * mass + dir[1] * (o[1] + 0.5 * B) * mass + dir[2] * (o[2] * mass + sz);
            assert!((quad(&u, &e) - want).abs() < 1e-12 * mass, "{} vs {want}", quad(&u, &e));
        }
        // second moment about the origin of the element frame (node 1 at 0)
        let e0 = flat_reference([0.0; 3], A, B);
        let i2 = mass * (A * A + B * B) / 3.0 + szz;
        assert!((quad(&e0, &e0) - i2).abs() < 1e-12 * i2);
        let g = [0.3, -1.0, -9.81];
        let q = gravity_force(A, B, &ls, g);
        let mut acc = [0.0; 48];
        for i in 0..4 {
            acc[12 * i..12 * i + 3].copy_from_slice(&g);
        }
        for r in 0..48 {
            let mr: f64 = (0..48).map(|c| m[r * 48 + c] * acc[c]).sum();
            assert!((mr - q[r]).abs() < 1e-12 * mass * 10.0);
        }
    }

    #[test]
    fn point_and_line_forces() {
        let f = point_force(0.3, 0.6, 0.01, A, B, [2.0, -1.0, 0.5]);
        let s = shape(0.3, 0.6, 0.01, A, B);
        assert_eq!(f[3 * 5 + 1], -s[5]);
        // a uniform line load on the edge ξ = 1 sums to f·b on the positions and does virtual work f·δr
        let q = edge_line_force(Edge::XiEnd, 0.0, A, B, [0.0, 0.0, 3.0]);
        let total: f64 = (0..4).map(|i| q[12 * i + 2]).sum();
        assert!((total - 3.0 * B).abs() < 1e-14);
        assert!(q[2].abs() < 1e-15 && q[12 * 3 + 2].abs() < 1e-15);
        // the r_y multipliers on that edge carry ±b²/12 per unit load (cubic Hermite moments)
        assert!((q[12 + 6 + 2] - 3.0 * B * B / 12.0).abs() < 1e-14);
        assert!((q[24 + 6 + 2] + 3.0 * B * B / 12.0).abs() < 1e-14);
    }
}
