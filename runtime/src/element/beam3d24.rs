//! Beam3D24: spatial fully parameterized ANCF beam BE24 (Shabana & Yakoub 2001; Chrono's ChElementBeamANCF_3243).
//!
//! Two nodes A (ξ = 0) and B (ξ = 1), each with (r, r_x, r_y, r_z) ∈ R³, so
//! e = [r^A, r_x^A, r_y^A, r_z^A, r^B, r_x^B, r_y^B, r_z^B] and block k occupies e[3k..3k+3] (24 coordinates).
//! With ξ = x/l and (y, z) measured from the element's reference line (for a multi-layer element, the laminate
//! mid-surface y = 0 and the width centre z = 0):
//!
//! S1 = 1 − 3ξ² + 2ξ³, S2 = l(ξ − 2ξ² + ξ³), S3 = y(1 − ξ), S4 = z(1 − ξ),
//! S5 = 3ξ² − 2ξ³,     S6 = l(−ξ² + ξ³),     S7 = yξ,       S8 = zξ,        r(x, y, z) = Σₖ Sₖ eₖ.
//!
//! Everything here assumes a prismatic reference (straight, gradients orthonormal), so (x, y, z) is an orthonormal
//! frame of the reference, F = [r_x, r_y, r_z], E = ½(FᵀF − I) and dV0 = dx dy dz. Layers are stacked along y
//! (bottom to top), the width runs along z ∈ [−width/2, width/2].
//!
//! Kernel parameter layouts (shared by the generic and the generated kernels), p = [l, width, per layer …]:
//! - `SvkIsotropic`, `Full`: per layer y_bot, y_top, λ, μ (3D Lamé constants) — 2 + 4L;
//! - `SvkAnisotropic`, `Full`: per layer y_bot, y_top, then the 21 entries of the upper triangle, row-major, of
//!   the 6×6 Voigt stiffness C on [E11, E22, E33, 2E23, 2E13, 2E12] (stress [S11, S22, S33, S23, S13, S12]) —
//!   2 + 23L;
//! - `SvkAnisotropic`, `PoissonSplit`: per layer y_bot, y_top, D0 (the 6 diagonal values, Voigt order), Dv (its
//!   21-entry upper triangle) — 2 + 29L. The stress is S = D0 ε on the full rule plus Dv ε on the reduced rule;
//!   C = diag(D0) + Dv (see [`material::poisson_split`](crate::material::poisson_split)).
//! - a general (e.g. curved) reference, key geometry `general`: any layout above followed by the element's
//!   reference coordinates e0 (24 values); see [`general`](crate::kernel::generic::general).
//!
//! Loads: gravity and point forces are constant generalized forces (∫ ρ Sᵀ g dV0, S(P)ᵀ f). A moment at a
//! cross-section is the constant generalized force conjugate to the small-rotation measure [`rotation`]; see
//! [`moment_force`] for the definition and its limits.

use super::{Derivative, Element, Shape, law_block};
use crate::kernel::samples::{SampleRng, random_bounds, random_lame, random_ply};
use crate::kernel::{ElementKind, HEAD_PARAMS, Integration, KernelKey, MaterialKind};
use crate::material::poisson_split;
use crate::model::{ArcPlane, Layer, LayerMaterial, ReferenceLine};
use crate::quadrature::GaussRule;

/// Number of element coordinates.
pub const N_COORDS: usize = 24;
/// Coordinates per node (r, r_x, r_y, r_z, each in R³).
pub const NODE_COORDS: usize = 12;
/// Number of shape functions (one per 3-vector block of e).
pub const N_SHAPE: usize = 8;
/// Kernel parameters per layer, isotropic SVK: y_bot, y_top, λ, μ.
pub const LAYER_PARAMS: usize = 4;
/// Kernel parameters per layer, anisotropic SVK: y_bot, y_top, 21 stiffness entries.
pub const LAYER_PARAMS_ANISOTROPIC: usize = 23;
/// Kernel parameters per layer, Poisson split: y_bot, y_top, D0 (6), Dv upper triangle (21).
pub const LAYER_PARAMS_POISSON_SPLIT: usize = 29;

/// Length of the isotropic kernel parameter vector for `layers` layers: 2 + 4L.
pub const fn n_params(layers: usize) -> usize {
    HEAD_PARAMS + LAYER_PARAMS * layers
}

/// Length of the anisotropic (`Full`) kernel parameter vector: 2 + 23L.
pub const fn n_params_anisotropic(layers: usize) -> usize {
    HEAD_PARAMS + LAYER_PARAMS_ANISOTROPIC * layers
}

/// Length of the Poisson-split kernel parameter vector: 2 + 29L.
pub const fn n_params_poisson_split(layers: usize) -> usize {
    HEAD_PARAMS + LAYER_PARAMS_POISSON_SPLIT * layers
}

/// Shape functions S₁..S₈ at (ξ, y, z) for element length l.
pub fn shape(xi: f64, y: f64, z: f64, l: f64) -> [f64; 8] {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    [
        1.0 - 3.0 * x2 + 2.0 * x3,
        l * (xi - 2.0 * x2 + x3),
        y * (1.0 - xi),
        z * (1.0 - xi),
        3.0 * x2 - 2.0 * x3,
        l * (x3 - x2),
        y * xi,
        z * xi,
    ]
}

/// ∂Sₖ/∂x (physical x = lξ) at (ξ, y, z).
pub fn shape_dx(xi: f64, y: f64, z: f64, l: f64) -> [f64; 8] {
    let a = 6.0 * (xi * xi - xi) / l;
    [a, 1.0 - 4.0 * xi + 3.0 * xi * xi, -y / l, -z / l, -a, 3.0 * xi * xi - 2.0 * xi, y / l, z / l]
}

/// ∂Sₖ/∂y at ξ (the element is linear through the thickness and the width).
pub fn shape_dy(xi: f64) -> [f64; 8] {
    [0.0, 0.0, 1.0 - xi, 0.0, 0.0, 0.0, xi, 0.0]
}

/// ∂Sₖ/∂z at ξ.
pub fn shape_dz(xi: f64) -> [f64; 8] {
    [0.0, 0.0, 0.0, 1.0 - xi, 0.0, 0.0, 0.0, xi]
}

/// Where a `PoissonSplit` body samples the Poisson coupling Dv (see [`Beam3dOptions`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PoissonSampling {
    /// One point per ξ station on the section's neutral axis (one extra kernel region when L > 1). Default.
    #[default]
    NeutralAxis,
    /// One point per ξ station at every layer's centre line (the kernel's own layers; locks again for L > 1).
    LayerCentres,
}

/// Integration of a BE24 body ([`Integration`]): `Full` is the plain continuum on Chrono's 3 × 2 × 2 rule — it
/// shows Poisson locking for ν ≠ 0 (the cross-section vectors r_y, r_z cannot vary over the section, so the
/// transverse contraction that accompanies bending is suppressed and bending is too stiff by up to
/// (1 − ν)/((1 + ν)(1 − 2ν)), 35% at ν = 0.3). `PoissonSplit` is the remedy of Chrono's ChMaterialBeamANCF:
/// C = diag(D0) + Dv with D0 = diag(1/S_ii) (S = C⁻¹, the ν = 0 part) integrated fully and the Poisson coupling
/// Dv at one point per layer and ξ station, and — as Chrono does — the transverse shear moduli in D0
/// (Voigt 2E13, 2E12) multiplied by the layer's shear correction factor κ ([`Layer::shear_correction`]).
///
/// Where the Poisson coupling is sampled ([`PoissonSampling`]): the kernel samples each kernel layer's Dv at
/// that layer's centre line. For one layer that is the neutral axis, where bending strains vanish — the point of
/// the remedy. For several layers the centres lie off the neutral axis and the coupling locks again (measured:
/// one steel section split into 2 equal layers is 20.7% too stiff, 4 layers 24.6%, against 25.8% fully locked).
/// The default [`PoissonSampling::NeutralAxis`] therefore passes the kernel L + 1 integration regions: the L
/// layers with their D0 and Dv = 0, plus one region centred on the section's neutral axis y_n (E_x-weighted
/// centroid) with D0 = 0 and the thickness-weighted Poisson coupling Σ h_k Dv_k / (2d) (2d its height), whose
/// single reduced point per ξ station sits at y_n. A uniform strain state still sees exactly Σ h_k C_k, and
/// bending about either axis sees only D0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Beam3dOptions {
    /// `Full` or `PoissonSplit`.
    pub integration: Integration,
    /// Where `PoissonSplit` samples the Poisson coupling (ignored by `Full`).
    pub poisson_sampling: PoissonSampling,
}

impl Default for Beam3dOptions {
    fn default() -> Self {
        Beam3dOptions { integration: Integration::Full, poisson_sampling: PoissonSampling::NeutralAxis }
    }
}

impl Beam3dOptions {
    /// Whether a kernel of `layers` layers gets the extra neutral-axis region (PoissonSplit, NeutralAxis, L > 1).
    fn neutral_axis_region(&self, layers: usize) -> bool {
        self.integration == Integration::PoissonSplit
            && self.poisson_sampling == PoissonSampling::NeutralAxis
            && layers > 1
    }
}

/// Cowper's (1966) shear correction of a rectangular section, κ = 10(1 + ν)/(12 + 11ν) (5/6 at ν = 0), the
/// value Chrono's BE24 tests pass to ChMaterialBeamANCF as k1 = k2.
pub fn cowper(nu: f64) -> f64 {
    10.0 * (1.0 + nu) / (12.0 + 11.0 * nu)
}

/// A BE24 element of length `length` and width `width` (z ∈ [−width/2, width/2]); local point (ξ, y, z),
/// layers stacked along y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Beam3d24 {
    /// Element length l.
    pub length: f64,
    /// Width along z.
    pub width: f64,
}

impl Shape for Beam3d24 {
    fn n_shape(&self) -> usize {
        N_SHAPE
    }

    fn dim(&self) -> usize {
        3
    }

    fn shape(&self, point: &[f64], derivative: Derivative) -> Vec<f64> {
        let c = |i: usize| point.get(i).copied().unwrap_or(0.0);
        let (xi, y, z, l) = (c(0), c(1), c(2), self.length);
        match derivative {
            Derivative::Value => shape(xi, y, z, l).to_vec(),
            Derivative::Dx => shape_dx(xi, y, z, l).to_vec(),
            Derivative::Dy => shape_dy(xi).to_vec(),
            Derivative::Dz => shape_dz(xi).to_vec(),
        }
    }

    fn normal(&self) -> Derivative {
        Derivative::Dy
    }

    fn tangents(&self) -> &'static [Derivative] {
        &[Derivative::Dx, Derivative::Dz]
    }
}

/// An element's 24 coordinates from a slice (missing entries NaN: never a panic).
fn coords24(v: &[f64]) -> [f64; 24] {
    std::array::from_fn(|i| v.get(i).copied().unwrap_or(f64::NAN))
}

impl Element for Beam3d24 {
    const KIND: ElementKind = ElementKind::Beam3D24;
    const DIM: usize = 3;
    const N_SHAPE: usize = N_SHAPE;
    const NORMAL_AXIS: usize = 1;
    const SURFACE_DIMS: usize = 1;
    const SECTION_MOMENTS: bool = true;
    const FULL_RULE: [usize; 3] = [3, 2, 2];
    type Options = Beam3dOptions;

    /// The integration with the Poisson coupling sampled on the neutral axis.
    fn options(integration: Integration) -> Beam3dOptions {
        Beam3dOptions { integration, poisson_sampling: PoissonSampling::NeutralAxis }
    }

    /// Isotropic: [`cowper`]; an orthotropic ply: 5/6 (the ν = 0 value of Cowper's rectangle formula).
    fn shear_correction(poisson_ratio: Option<f64>) -> f64 {
        poisson_ratio.map_or(5.0 / 6.0, cowper)
    }

    fn sized(length: f64, width: f64, cells: [usize; 2]) -> Self {
        Beam3d24 { length: length / cells[0].max(1) as f64, width }
    }

    fn corners(&self) -> &'static [[f64; 3]] {
        &[[0.0; 3], [1.0, 0.0, 0.0]]
    }

    fn node_reference(line: &ReferenceLine, s: f64, _across: f64) -> Vec<f64> {
        line.spatial_node(ArcPlane::XY, s, 0.0).to_vec()
    }

    fn head(&self) -> [f64; HEAD_PARAMS] {
        [self.length, self.width]
    }

    fn mass_points(&self, layers: &[(f64, f64, f64)], f: &mut dyn FnMut([f64; 3], f64)) {
        for_mass_points(self.length, self.width, layers, |xi, y, z, w| f([xi, y, z], w));
    }

    /// `Full` with isotropic layers only → (SvkIsotropic, Full); `Full` with any anisotropic layer →
    /// (SvkAnisotropic, Full); `PoissonSplit` → (SvkAnisotropic, PoissonSplit) whatever the layers (the split
    /// always carries a D0/Dv block per region).
    fn kernel_kind(layers: &[Layer], options: &Beam3dOptions) -> Result<(MaterialKind, Integration), String> {
        if layers.iter().any(|l| matches!(l.material, LayerMaterial::Planar(_))) {
            return Err("a beam3d layer takes a spatial (6 × 6) stiffness".into());
        }
        if let Some(kind) = super::hyperelastic_kind(layers) {
            if options.integration == Integration::PoissonSplit {
                return Err("poisson_split is the SVK remedy; hyperelastic layers take sri or fbar".into());
            }
            return kind.map(|m| (m, options.integration));
        }
        let all_isotropic = layers.iter().all(|l| matches!(l.material, LayerMaterial::Isotropic { .. }));
        let material = match options.integration {
            Integration::Full | Integration::Reduced if all_isotropic => MaterialKind::SvkIsotropic,
            _ => MaterialKind::SvkAnisotropic,
        };
        super::svk_kind(material, options.integration)
    }

    fn kernel_layers(layers: &[Layer], options: &Beam3dOptions) -> usize {
        layers.len() + usize::from(options.neutral_axis_region(layers.len()))
    }

    fn material_blocks(
        layers: &[Layer],
        bounds: &[(f64, f64)],
        options: &Beam3dOptions,
        material: MaterialKind,
    ) -> Vec<(f64, f64, Vec<f64>)> {
        let zipped = layers.iter().zip(bounds);
        if options.integration != Integration::PoissonSplit {
            return zipped.map(|(l, &(b, t))| (b, t, law_block(l, material, 3).unwrap_or_default())).collect();
        }
        let nan = [[f64::NAN; 6]; 6];
        let splits: Vec<_> = layers
            .iter()
            .map(|l| {
                let (mut d0, dv) = poisson_split(&l.material.voigt6().unwrap_or(nan));
                d0[4] *= l.shear_correction;
                d0[5] *= l.shear_correction;
                (d0, dv)
            })
            .collect();
        let block = |d0: &[f64; 6], dv: &[[f64; 6]; 6]| [d0.as_slice(), &upper21(dv)].concat();
        if !options.neutral_axis_region(layers.len()) {
            return bounds.iter().zip(&splits).map(|(&(b, t), (d0, dv))| (b, t, block(d0, dv))).collect();
        }
        // L layers with Dv = 0, then the neutral-axis region with D0 = 0 and the summed coupling.
        let mut out: Vec<_> =
            bounds.iter().zip(&splits).map(|(&(b, t), (d0, _))| (b, t, block(d0, &[[0.0; 6]; 6]))).collect();
        let (mut ea, mut eay) = (0.0, 0.0);
        for (&(b, t), (d0, _)) in bounds.iter().zip(&splits) {
            ea += d0[0] * (t - b);
            eay += d0[0] * (t - b) * 0.5 * (b + t);
        }
        let half = 0.5 * layers.iter().map(|l| l.thickness).sum::<f64>();
        let yn = if ea > 0.0 { (eay / ea).clamp(-half, half) } else { 0.0 };
        let d = (half - yn.abs()).max(1e-6 * half);
        let mut dv_sum = [[0.0; 6]; 6];
        for (&(b, t), (_, dv)) in bounds.iter().zip(&splits) {
            for i in 0..6 {
                for j in 0..6 {
                    dv_sum[i][j] += (t - b) * dv[i][j] / (2.0 * d);
                }
            }
        }
        out.push((yn - d, yn + d, block(&[0.0; 6], &dv_sum)));
        out
    }

    /// Distinct layers (isotropic 3D Lamé pairs, or orthotropic plies turned about y so all 21 stiffness
    /// entries are non-zero; for `PoissonSplit` their D0/Dv split), a reference along a random direction with a
    /// random cross-section orientation.
    fn kernel_sample(key: &KernelKey, rng: &mut SampleRng, amplitude: f64) -> Option<(Vec<f64>, Vec<f64>)> {
        let (l, width, h) = (0.3 + 0.05 * rng.next(), 0.04 + 0.01 * rng.next(), 0.02);
        let bounds = random_bounds(rng, key.layers, h, 0.003);
        let ply = |rng: &mut SampleRng| random_ply(rng, 1);
        let p = match (key.material, key.integration) {
            (MaterialKind::SvkIsotropic, Integration::Full) => {
                let layers: Vec<_> = bounds.iter().map(|&(b, t)| random_lame(rng, b, t)).collect();
                param_vector(l, width, &layers)
            }
            (MaterialKind::SvkAnisotropic, Integration::Full) => {
                let layers: Vec<_> = bounds.iter().map(|&(b, t)| (b, t, upper21(&ply(rng)))).collect();
                param_vector_anisotropic(l, width, &layers)
            }
            (MaterialKind::SvkAnisotropic, Integration::PoissonSplit) => {
                let layers: Vec<_> = bounds
                    .iter()
                    .map(|&(b, t)| {
                        let (d0, dv) = poisson_split(&ply(rng));
                        (b, t, d0, upper21(&dv))
                    })
                    .collect();
                param_vector_poisson_split(l, width, &layers)
            }
            _ => return None,
        };
        let tangent = [1.0 + 0.3 * rng.next(), 0.4 * rng.next(), 0.4 * rng.next()];
        let normal = [0.5 * rng.next(), 1.0, 0.5 * rng.next()];
        let mut e = straight_reference([0.1, -0.2, 0.05], tangent, normal, l).to_vec();
        e.iter_mut().for_each(|v| *v += amplitude * rng.next());
        Some((e, p))
    }

    /// [`moment_force`] on the cross-section at ξ = `point[0]`.
    fn moment_force(&self, reference: &[f64], point: [f64; 3], moment: [f64; 3]) -> Option<Vec<f64>> {
        Some(moment_force(&coords24(reference), point[0], self.length, moment).to_vec())
    }

    /// [`rotation`] of the cross-section at ξ = `point[0]`.
    fn rotation(&self, e: &[f64], reference: &[f64], point: [f64; 3]) -> Option<[f64; 3]> {
        Some(rotation(&coords24(e), &coords24(reference), point[0], self.length))
    }
}

/// Σₖ sₖ eₖ for an 8-entry weight vector (shape values or their derivatives).
fn combine(e: &[f64; 24], s: &[f64; 8]) -> [f64; 3] {
    let mut r = [0.0; 3];
    for (k, sk) in s.iter().enumerate() {
        for (i, ri) in r.iter_mut().enumerate() {
            *ri += sk * e[3 * k + i];
        }
    }
    r
}

/// Position r(ξ, y, z) of a material point.
pub fn position(e: &[f64; 24], xi: f64, y: f64, z: f64, l: f64) -> [f64; 3] {
    combine(e, &shape(xi, y, z, l))
}

/// Gradients (r_x, r_y, r_z) at (ξ, y, z): the columns of F for a prismatic reference.
pub fn gradients(e: &[f64; 24], xi: f64, y: f64, z: f64, l: f64) -> [[f64; 3]; 3] {
    [combine(e, &shape_dx(xi, y, z, l)), combine(e, &shape_dy(xi)), combine(e, &shape_dz(xi))]
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn unit(a: [f64; 3]) -> Option<[f64; 3]> {
    let n = dot(&a, &a).sqrt();
    (n > 0.0 && n.is_finite()).then(|| [a[0] / n, a[1] / n, a[2] / n])
}

/// The orthonormal triad (t, n, b = t × n) of a straight element: t = `tangent` normalised, n = the part of
/// `normal` perpendicular to t, normalised. If `normal` is (nearly) parallel to t or zero, n is the normalised
/// t × e_k for the coordinate axis e_k least aligned with t. A zero `tangent` is read as e_x.
pub fn triad(tangent: [f64; 3], normal: [f64; 3]) -> [[f64; 3]; 3] {
    let t = unit(tangent).unwrap_or([1.0, 0.0, 0.0]);
    let tn = dot(&t, &normal);
    let projected = [normal[0] - tn * t[0], normal[1] - tn * t[1], normal[2] - tn * t[2]];
    let n = match unit(projected) {
        Some(n) if dot(&projected, &projected) > 1e-20 * dot(&normal, &normal) => n,
        _ => {
            let k = (0..3).min_by(|&a, &b| t[a].abs().total_cmp(&t[b].abs())).unwrap_or(0);
            let mut ek = [0.0; 3];
            ek[k] = 1.0;
            let c = cross(&ek, &t);
            let c = cross(&t, &c); // component of e_k perpendicular to t
            unit(c).unwrap_or([0.0, 1.0, 0.0])
        }
    };
    [t, n, cross(&t, &n)]
}

/// Reference coordinates of a straight element starting at `a` along `tangent` with length l, its y-axis the
/// part of `normal` perpendicular to the tangent (see [`triad`]): r^A = a, r_x = t, r_y = n, r_z = t × n,
/// r^B = a + l t. Any rigid placement; the gradient triad is orthonormal and right-handed.
pub fn straight_reference(a: [f64; 3], tangent: [f64; 3], normal: [f64; 3], l: f64) -> [f64; 24] {
    let [t, n, b] = triad(tangent, normal);
    let mut e = [0.0; 24];
    let node_b = [a[0] + l * t[0], a[1] + l * t[1], a[2] + l * t[2]];
    for (node, pos) in [(0, a), (1, node_b)] {
        for (k, v) in [pos, t, n, b].iter().enumerate() {
            e[12 * node + 3 * k..12 * node + 3 * k + 3].copy_from_slice(v);
        }
    }
    e
}

/// Isotropic kernel parameters p = [l, width, (y_bot, y_top, λ, μ) per layer bottom to top] (3D Lamé).
pub fn param_vector(l: f64, width: f64, layers: &[(f64, f64, f64, f64)]) -> Vec<f64> {
    let mut p = Vec::with_capacity(n_params(layers.len()));
    p.extend_from_slice(&[l, width]);
    for &(yb, yt, lam, mu) in layers {
        p.extend_from_slice(&[yb, yt, lam, mu]);
    }
    p
}

/// Anisotropic kernel parameters p = [l, width, (y_bot, y_top, C upper triangle (21)) per layer]: the 21 entries
/// are [`voigt_upper`](crate::material::voigt_upper) of the element-axes 6×6 stiffness.
pub fn param_vector_anisotropic(l: f64, width: f64, layers: &[(f64, f64, [f64; 21])]) -> Vec<f64> {
    let mut p = Vec::with_capacity(n_params_anisotropic(layers.len()));
    p.extend_from_slice(&[l, width]);
    for (yb, yt, c) in layers {
        p.extend_from_slice(&[*yb, *yt]);
        p.extend_from_slice(c);
    }
    p
}

/// Poisson-split kernel parameters p = [l, width, (y_bot, y_top, D0 (6), Dv upper triangle (21)) per layer].
pub fn param_vector_poisson_split(l: f64, width: f64, layers: &[(f64, f64, [f64; 6], [f64; 21])]) -> Vec<f64> {
    let mut p = Vec::with_capacity(n_params_poisson_split(layers.len()));
    p.extend_from_slice(&[l, width]);
    for (yb, yt, d0, dv) in layers {
        p.extend_from_slice(&[*yb, *yt]);
        p.extend_from_slice(d0);
        p.extend_from_slice(dv);
    }
    p
}

/// Upper triangle (row-major, 21 entries) of a symmetric 6×6 matrix as a fixed array.
pub fn upper21(c: &[[f64; 6]; 6]) -> [f64; 21] {
    let mut out = [0.0; 21];
    let mut k = 0;
    for (i, row) in c.iter().enumerate() {
        for v in &row[i..] {
            out[k] = *v;
            k += 1;
        }
    }
    out
}

/// Calls `f(ξ, y, z, w)` at every point of the exact mass rule, w = ρ · l w_ξ · (h/2) w_η · (width/2) w_ζ.
///
/// Gauss orders: ρ Sₐ S_b is degree 6 in ξ (4 points, exact to degree 7), degree ≤ 2 in y (S3, S7 are linear
/// in y; 2 points per layer, exact to degree 3) and degree ≤ 2 in z (2 points). ρ is constant per layer, so the
/// mass matrix, gravity force and their first moments are integrated exactly.
pub(crate) fn for_mass_points(l: f64, width: f64, layers: &[(f64, f64, f64)], mut f: impl FnMut(f64, f64, f64, f64)) {
    let rx = GaussRule::legendre_on(4, 0.0, 1.0);
    let ry = GaussRule::legendre(2);
    let rz = GaussRule::legendre_on(2, -0.5 * width, 0.5 * width);
    for &(yb, yt, rho) in layers {
        let (ym, hh) = (0.5 * (yb + yt), 0.5 * (yt - yb));
        for (&xi, &wx) in rx.points.iter().zip(&rx.weights) {
            for (&eta, &wy) in ry.points.iter().zip(&ry.weights) {
                for (&z, &wz) in rz.points.iter().zip(&rz.weights) {
                    f(xi, ym + hh * eta, z, rho * l * wx * hh * wy * wz);
                }
            }
        }
    }
}

/// Consistent mass matrix M = ∫ ρ SᵀS dV0 (row-major 24×24): the 8×8 scalar matrix ∫ ρ Sₐ S_b dV0 expanded by
/// ⊗ I₃. `layers` = (y_bot, y_top, ρ) per layer. Integrated exactly (Gauss 4 × 2 × 2 per layer, see above).
pub fn mass_matrix(l: f64, width: f64, layers: &[(f64, f64, f64)]) -> Vec<f64> {
    let mut m8 = [[0.0; 8]; 8];
    for_mass_points(l, width, layers, |xi, y, z, w| {
        let s = shape(xi, y, z, l);
        for a in 0..8 {
            let wa = w * s[a];
            for b in a..8 {
                m8[a][b] += wa * s[b];
            }
        }
    });
    let mut m = vec![0.0; 576];
    for a in 0..8 {
        for b in 0..8 {
            let v = m8[a.min(b)][a.max(b)]; // only the upper triangle was accumulated
            for i in 0..3 {
                m[(3 * a + i) * 24 + 3 * b + i] = v;
            }
        }
    }
    m
}

/// Generalised gravity force ∫ ρ Sᵀ g dV0 (constant); exact with the mass rule.
pub fn gravity_force(l: f64, width: f64, layers: &[(f64, f64, f64)], g: [f64; 3]) -> [f64; 24] {
    let mut q = [0.0; 24];
    for_mass_points(l, width, layers, |xi, y, z, w| {
        let s = shape(xi, y, z, l);
        for k in 0..8 {
            for i in 0..3 {
                q[3 * k + i] += w * s[k] * g[i];
            }
        }
    });
    q
}

/// Generalised force of a point force f (fixed direction) at the material point (ξ, y, z): S(ξ, y, z)ᵀ f.
pub fn point_force(xi: f64, y: f64, z: f64, l: f64, f: [f64; 3]) -> [f64; 24] {
    let s = shape(xi, y, z, l);
    let mut q = [0.0; 24];
    for k in 0..8 {
        for i in 0..3 {
            q[3 * k + i] = s[k] * f[i];
        }
    }
    q
}

/// Reference cross-section frame at ξ: (d_x, d_y, d_z) = the reference gradients there.
fn reference_frame(reference: &[f64; 24], xi: f64, l: f64) -> [[f64; 3]; 3] {
    gradients(reference, xi, 0.0, 0.0, l)
}

/// Small-rotation vector θ (radians, components about x, y, z) of the cross-section at ξ.
///
/// Definition: with d_y⁰, d_z⁰ the reference cross-section vectors (the reference r_y, r_z at ξ), d_x⁰ the
/// reference axis and r_y, r_z the current ones at ξ (independent of y, z for this element),
///
/// θ = P⁰ (d_y⁰ × r_y + d_z⁰ × r_z), P⁰ = I − ½ d_x⁰ d_x⁰ᵀ.
///
/// For a rigid rotation by a small θ (r_a = d_a⁰ + θ × d_a⁰) this returns θ exactly to first order; uniform
/// stretch or in-plane shear of the cross-section (r_y, r_z deformed symmetrically) gives no rotation, and r_x
/// is not used, so transverse shear does not enter: it is the cross-section rotation of Timoshenko theory. For a
/// finite rotation by φ about a single axis the component is sin φ (the measure saturates: use it for
/// small rotations). θ is linear in e; [`moment_force`] is exactly its conjugate.
pub fn rotation(e: &[f64; 24], reference: &[f64; 24], xi: f64, l: f64) -> [f64; 3] {
    let [dx, dy, dz] = reference_frame(reference, xi, l);
    let [_, ry, rz] = gradients(e, xi, 0.0, 0.0, l);
    let (a, b) = (cross(&dy, &ry), cross(&dz, &rz));
    let v = [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
    let vx = dot(&dx, &v);
    [v[0] - 0.5 * vx * dx[0], v[1] - 0.5 * vx * dx[1], v[2] - 0.5 * vx * dx[2]]
}

/// Generalised force of a moment M (N·m, fixed in space) acting on the cross-section at ξ: Q = ∂(M · θ(e))/∂e
/// with θ the small-rotation measure of [`rotation`], i.e. the virtual work M · δθ. Explicitly, with
/// m = P⁰ M: Q_{r_y} = m × d_y⁰, Q_{r_z} = m × d_z⁰ on the r_y, r_z blocks of the two nodes, weighted by 1 − ξ (A)
/// and ξ (B); nothing on positions and r_x.
///
/// This equals the generalized force of the classical end tractions of beam theory on the reference cross-section:
/// for a bending moment the linear normal stress (all of it on r_y resp. r_z: ∫ y t dA = (−M_z, 0, 0) on r_y,
/// ∫ z t dA = (M_y, 0, 0) on r_z), for a torque the Saint-Venant shear stress, whose resultants split the torque
/// equally between ∫ y t_z dA and −∫ z t_y dA (Prandtl stress function), so each vector carries M_x/2.
///
/// Limits: the force is constant (computed in the reference configuration), so it is neither a follower nor a
/// conservative moment under finite rotation; results are valid while the loaded cross-section rotates little
/// (|θ| ≪ 1). For large rotations apply forces instead.
pub fn moment_force(reference: &[f64; 24], xi: f64, l: f64, moment: [f64; 3]) -> [f64; 24] {
    let [dx, dy, dz] = reference_frame(reference, xi, l);
    let mx = dot(&dx, &moment);
    let m = [moment[0] - 0.5 * mx * dx[0], moment[1] - 0.5 * mx * dx[1], moment[2] - 0.5 * mx * dx[2]];
    let (qy, qz) = (cross(&m, &dy), cross(&m, &dz));
    let mut q = [0.0; 24];
    for (node, weight) in [(0, 1.0 - xi), (1, xi)] {
        for i in 0..3 {
            q[12 * node + 6 + i] = weight * qy[i];
            q[12 * node + 9 + i] = weight * qz[i];
        }
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;

    const L: f64 = 0.7;
    const W: f64 = 0.04;

    fn rot(axis: [f64; 3], angle: f64) -> [[f64; 3]; 3] {
        let a = unit(axis).unwrap();
        let (s, c) = angle.sin_cos();
        let k = [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]];
        let mut r = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let kk: f64 = (0..3).map(|m| k[i][m] * k[m][j]).sum();
                r[i][j] = if i == j { 1.0 } else { 0.0 } + s * k[i][j] + (1.0 - c) * kk;
            }
        }
        r
    }

    fn apply(r: &[[f64; 3]; 3], v: &[f64]) -> [f64; 3] {
        std::array::from_fn(|i| r[i][0] * v[0] + r[i][1] * v[1] + r[i][2] * v[2])
    }

    #[test]
    fn partition_of_unity_and_nodal_values() {
        for &xi in &[0.0, 0.2, 0.5, 0.9, 1.0] {
            let s = shape(xi, 0.03, -0.01, L);
            assert!((s[0] + s[4] - 1.0).abs() < 1e-15);
        }
        assert_eq!(shape(0.0, 0.0, 0.0, L), [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let s1 = shape(1.0, 0.0, 0.0, L);
        assert!((s1[4] - 1.0).abs() < 1e-15 && s1[0].abs() < 1e-15);
        assert_eq!(shape_dx(0.0, 0.0, 0.0, L)[1], 1.0);
        assert!((shape_dx(1.0, 0.0, 0.0, L)[5] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let (xi, y, z, h) = (0.37, 0.021, -0.013, 1e-6);
        let (dx, dy, dz) = (shape_dx(xi, y, z, L), shape_dy(xi), shape_dz(xi));
        let d = |a: [f64; 8], b: [f64; 8], k: usize| (a[k] - b[k]) / (2.0 * h);
        for k in 0..8 {
            let fx = d(shape(xi + h / L, y, z, L), shape(xi - h / L, y, z, L), k);
            let fy = d(shape(xi, y + h, z, L), shape(xi, y - h, z, L), k);
            let fz = d(shape(xi, y, z + h, L), shape(xi, y, z - h, L), k);
            assert!((fx - dx[k]).abs() < 1e-8 && (fy - dy[k]).abs() < 1e-8 && (fz - dz[k]).abs() < 1e-8, "{k}");
        }
    }

    #[test]
    fn straight_reference_reproduces_the_frame() {
        let a = [0.3, -1.2, 0.5];
        let e = straight_reference(a, [2.0, 1.0, -0.5], [0.3, 1.0, 0.7], L);
        let [t, n, b] = triad([2.0, 1.0, -0.5], [0.3, 1.0, 0.7]);
        assert!(dot(&t, &n).abs() < 1e-15 && dot(&t, &b).abs() < 1e-15 && dot(&n, &b).abs() < 1e-15);
        for v in [t, n, b] {
            assert!((dot(&v, &v) - 1.0).abs() < 1e-15);
        }
        for &(xi, y, z) in &[(0.0, 0.0, 0.0), (0.3, 0.05, -0.01), (1.0, -0.02, 0.02), (0.77, 0.01, 0.0)] {
            let r = position(&e, xi, y, z, L);
            let x = xi * L;
            for i in 0..3 {
                assert!((r[i] - (a[i] + x * t[i] + y * n[i] + z * b[i])).abs() < 1e-15);
            }
            let g = gradients(&e, xi, y, z, L);
            for i in 0..3 {
                assert!((g[0][i] - t[i]).abs() < 1e-14 && (g[1][i] - n[i]).abs() < 1e-14);
                assert!((g[2][i] - b[i]).abs() < 1e-14);
            }
        }
        // degenerate normal: any perpendicular unit vector
        let [t, n, _] = triad([0.0, 0.0, 3.0], [0.0, 0.0, 1.0]);
        assert_eq!(t, [0.0, 0.0, 1.0]);
        assert!(dot(&t, &n).abs() < 1e-15 && (dot(&n, &n) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn param_layouts() {
        let p = param_vector(2.0, 0.1, &[(-0.1, 0.0, 1.0, 2.0), (0.0, 0.2, 3.0, 4.0)]);
        assert_eq!(p, vec![2.0, 0.1, -0.1, 0.0, 1.0, 2.0, 0.0, 0.2, 3.0, 4.0]);
        assert_eq!(p.len(), n_params(2));
        let c: [f64; 21] = std::array::from_fn(|i| i as f64);
        let p = param_vector_anisotropic(2.0, 0.1, &[(-0.1, 0.0, c), (0.0, 0.2, c)]);
        assert_eq!(p.len(), n_params_anisotropic(2));
        assert_eq!(p[2 + 23 + 2 + 20], 20.0);
        let d0 = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let p = param_vector_poisson_split(2.0, 0.1, &[(-0.1, 0.1, d0, c)]);
        assert_eq!(p.len(), n_params_poisson_split(1));
        assert_eq!(&p[4..10], &d0);
        assert_eq!(p[10], 0.0);
        let mut m = [[0.0; 6]; 6];
        for i in 0..6 {
            for j in 0..6 {
                m[i][j] = (10 * i.min(j) + i.max(j)) as f64;
            }
        }
        assert_eq!(upper21(&m).to_vec(), crate::material::voigt_upper(&m));
    }

    fn layers() -> Vec<(f64, f64, f64)> {
        vec![(-0.03, -0.01, 1200.0), (-0.01, 0.02, 7800.0), (0.02, 0.025, 2700.0)]
    }

    /// Total mass and the first moment Σ ρ h y_mid · width · l of the layers.
    fn lam_mass(ls: &[(f64, f64, f64)]) -> (f64, f64) {
        let m: f64 = ls.iter().map(|(b, t, r)| r * (t - b)).sum::<f64>() * W * L;
        let sy: f64 = ls.iter().map(|(b, t, r)| r * (t - b) * 0.5 * (b + t)).sum::<f64>() * W * L;
        (m, sy)
    }

    /// Exact mass: uᵀMu = m for a uniform translation u, first moment uᵀ M e_ref = m u·X_c with the laminate's
    /// centre of mass X_c = a + (l/2) t + y_c n (z_c = 0), second moment e_refᵀ M e_ref = ∫ ρ |X|² dV0.
    #[test]
    fn mass_matrix_total_mass_and_moments() {
        let ls = layers();
        let m = mass_matrix(L, W, &ls);
        let (mass, sy) = lam_mass(&ls);
        for r in 0..24 {
            for c in 0..24 {
                assert_eq!(m[r * 24 + c], m[c * 24 + r]);
            }
        }
        let mul = |u: &[f64; 24], v: &[f64; 24]| -> f64 {
            (0..24).map(|r| u[r] * (0..24).map(|c| m[r * 24 + c] * v[c]).sum::<f64>()).sum()
        };
        let a = [0.4, 0.9, -0.3];
        let e = straight_reference(a, [0.6, -0.3, 0.2], [0.1, 1.0, 0.4], L);
        let [t, n, _] = triad([0.6, -0.3, 0.2], [0.1, 1.0, 0.4]);
        let yc = sy / mass;
        for dir in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.6, -0.48, 0.64]] {
            let mut u = [0.0; 24];
            u[..3].copy_from_slice(&dir);
            u[12..15].copy_from_slice(&dir);
            assert!((mul(&u, &u) - mass).abs() < 1e-13 * mass);
            let xc: [f64; 3] = std::array::from_fn(|i| a[i] + 0.5 * L * t[i] + yc * n[i]);
            let (got, want) = (mul(&u, &e), mass * dot(&dir, &xc));
            assert!((got - want).abs() < 1e-13 * mass, "{got} vs {want}");
        }
        // ∫ ρ |a + x t + y n + z b|² over the layers
        let mut i2 = 0.0;
        let (at, an) = (dot(&a, &t), dot(&a, &n)); // the z term 2z a·b integrates to 0
        for &(yb, yt, rho) in &ls {
            let h = yt - yb;
            let y1 = 0.5 * (yt * yt - yb * yb);
            let y2 = (yt.powi(3) - yb.powi(3)) / 3.0;
            let z2 = W.powi(3) / 12.0;
            i2 += rho
                * (W * (dot(&a, &a) * L * h + at * L * L * h + 2.0 * an * L * y1 + L.powi(3) / 3.0 * h + L * y2)
                    + L * h * z2);
        }
        assert!((mul(&e, &e) - i2).abs() < 1e-12 * i2, "{} vs {i2}", mul(&e, &e));
    }

    #[test]
    fn gravity_and_point_force() {
        let ls = layers();
        let g = [0.3, -9.81, 1.2];
        let q = gravity_force(L, W, &ls, g);
        let (mass, _) = lam_mass(&ls);
        for i in 0..3 {
            assert!((q[i] + q[12 + i] - mass * g[i]).abs() < 1e-12 * mass * 10.0);
        }
        // gravity equals M applied to the uniform acceleration field
        let m = mass_matrix(L, W, &ls);
        let mut acc = [0.0; 24];
        acc[..3].copy_from_slice(&g);
        acc[12..15].copy_from_slice(&g);
        for r in 0..24 {
            let mr: f64 = (0..24).map(|c| m[r * 24 + c] * acc[c]).sum();
            assert!((mr - q[r]).abs() < 1e-13 * mass * 10.0);
        }
        let f = point_force(0.3, 0.01, -0.02, L, [2.0, -1.0, 0.5]);
        let s = shape(0.3, 0.01, -0.02, L);
        assert_eq!(f[6], 2.0 * s[2]);
        assert_eq!(f[23], 0.5 * s[7]);
    }

    /// The rotation measure returns a small rigid rotation of any reference placement, ignores stretch and
    /// symmetric shear of the cross-section, and `moment_force` is its exact conjugate (Qᵀ δe = M · θ(δe)).
    #[test]
    fn rotation_measure_and_moment_are_conjugate() {
        let e0 = straight_reference([0.1, 0.2, 0.3], [0.5, 0.4, -0.7], [0.0, 0.0, 1.0], L);
        let theta = [0.8e-4, -1.3e-4, 0.5e-4];
        let small = rot(theta, (dot(&theta, &theta)).sqrt());
        let mut e = [0.0; 24];
        for k in 0..8 {
            let v = apply(&small, &e0[3 * k..3 * k + 3]);
            e[3 * k..3 * k + 3].copy_from_slice(&v);
        }
        for xi in [0.0, 0.4, 1.0] {
            let th = rotation(&e, &e0, xi, L);
            for i in 0..3 {
                // second-order terms of the rotation: |θ|² ≈ 3e-8
                assert!((th[i] - theta[i]).abs() < 1e-7, "{th:?} vs {theta:?}");
            }
            assert!(rotation(&e0, &e0, xi, L).iter().all(|v| v.abs() < 1e-15));
        }
        // stretch and symmetric shear of the cross-section: no rotation
        let [_, n, b] = triad([0.5, 0.4, -0.7], [0.0, 0.0, 1.0]);
        let mut d = e0;
        for node in 0..2 {
            for i in 0..3 {
                d[12 * node + 6 + i] = 1.01 * n[i] + 0.003 * b[i];
                d[12 * node + 9 + i] = 0.98 * b[i] + 0.003 * n[i];
            }
        }
        assert!(rotation(&d, &e0, 0.6, L).iter().all(|v| v.abs() < 1e-15));
        // conjugacy on arbitrary variations
        let m = [3.0, -2.0, 0.7];
        for xi in [0.0, 0.35, 1.0] {
            let q = moment_force(&e0, xi, L, m);
            let de: [f64; 24] = std::array::from_fn(|i| ((i * 7 + 3) % 11) as f64 * 0.1 - 0.5);
            let mut shifted = e0;
            for i in 0..24 {
                shifted[i] += de[i];
            }
            let th = rotation(&shifted, &e0, xi, L);
            let work: f64 = (0..24).map(|i| q[i] * de[i]).sum();
            assert!((work - dot(&m, &th)).abs() < 1e-13, "{work} vs {}", dot(&m, &th));
        }
        // beam along x: torque splits equally between r_y and r_z; bending moments go to one vector each
        let ex = straight_reference([0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], L);
        let q = moment_force(&ex, 1.0, L, [2.0, 0.0, 0.0]);
        assert_eq!(&q[18..21], &[0.0, 0.0, 1.0]);
        assert_eq!(&q[21..24], &[0.0, -1.0, 0.0]);
        let q = moment_force(&ex, 1.0, L, [0.0, 3.0, 5.0]);
        assert_eq!(&q[18..21], &[-5.0, 0.0, 0.0]);
        assert_eq!(&q[21..24], &[3.0, 0.0, 0.0]);
        assert!(q[..18].iter().all(|&v| v == 0.0));
    }
}
