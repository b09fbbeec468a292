//! Generic Beam3D24 (BE24) kernel with St. Venant–Kirchhoff layers on a prismatic reference: isotropic,
//! anisotropic, and the Poisson-split remedy for Poisson locking.
//!
//! Standard per-point finite-element form, the baseline the generated kernels are measured against. At every
//! Gauss point (ξ, y, z), with G the 8×3 table of shape derivatives [∂Sₖ/∂x, ∂Sₖ/∂y, ∂Sₖ/∂z] and ē the 3×8
//! matrix of nodal blocks:
//!
//! F = ē G, E = ½(FᵀF − I), ε = [E11, E22, E33, 2E23, 2E13, 2E12], S_v = C ε, P = F S,
//! Q̄ += w P Gᵀ, K += w (Bᵀ C B + (Gₐ · S G_b) I₃) with B = ∂ε/∂e (6×24).
//!
//! Quadrature (Chrono's BE24 rule; the ordering is shared with the generated kernels): 3 Gauss points along
//! ξ ∈ [0, 1] × 2 through each layer's y-range × 2 across z ∈ [−width/2, width/2], ordered ξ-major, then layer,
//! then y, then z; w = l w_ξ · (h_k/2) w_η · (width/2) w_ζ. This rule integrates the stiffness of the reference
//! state exactly (B₀ᵀ C B₀ is degree 4 in ξ and 2 in y and z) but not the nonlinear terms (U is degree 8 in ξ,
//! 4 in y and z); the generic kernel, like Chrono's, accepts that under-integration, and the tests use it.
//!
//! Layer laws (parameter layouts in [`beam3d24`](crate::element::beam3d24)):
//! - isotropic (λ, μ): S = λ tr(E) I + 2μ E at the full rule;
//! - anisotropic: the 21-entry upper triangle of C at the full rule;
//! - Poisson split (key material `SvkAnisotropic`, integration `PoissonSplit`): D0 (diagonal, 6) on the full rule
//!   plus Dv (21) on the reduced rule 3 × 1 × 1 (one point per ξ station at each layer's mid-height and z = 0,
//!   weight l w_ξ · h_k · width). Per ξ station and layer the four full points come first, then the reduced one.
//!   The energy is U = ∫_full ½ εᵀ D0 ε + ∫_reduced ½ εᵀ Dv ε, so Q = ∂U/∂e and K = ∂Q/∂e stay consistent.
//!
//! The ξ-only parts of G are tabulated at construction; l, width and the layer bounds are runtime parameters.
//! No heap allocation per call.
//!
//! [`Geometry::General`]: the same points, laws and layouts followed by e0 (24 values); G is mapped to the
//! local frame of the reference at every point (the reduced points too) and w scaled by det J0
//! ([`general`](super::general)). The 3D laws and the per-point update are shared with the general Plate48
//! path (generic over the shape count).

use nalgebra::{Matrix3, SMatrix};

use super::general::{Curved, PointMap, Prismatic};
use crate::element::beam3d24::{self, N_COORDS};
use crate::kernel::{ElementKernel, ElementKind, Geometry, Integration, KernelKey, KernelOrigin, MaterialKind};
use crate::quadrature::GaussRule;

type Nodal = SMatrix<f64, 3, 8>;
type Grad = SMatrix<f64, 8, 3>;

const NN: usize = N_COORDS * N_COORDS;

/// ξ-dependent shape-derivative coefficients at one station along the element.
#[derive(Clone, Copy, Debug)]
struct XiPoint {
    /// ξ ∈ [0, 1].
    xi: f64,
    /// Weight on [0, 1].
    w: f64,
    /// ∂S1/∂ξ = 6(ξ² − ξ) (∂S1/∂x = c0/l, ∂S5/∂x = −c0/l).
    c0: f64,
    /// ∂S2/∂x = 1 − 4ξ + 3ξ².
    c1: f64,
    /// ∂S6/∂x = 3ξ² − 2ξ.
    c5: f64,
}

/// Which parameter layout and stress law the kernel evaluates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Beam3dLayout {
    /// (λ, μ) per layer, full rule.
    Isotropic,
    /// 21 stiffness entries per layer, full rule.
    Anisotropic,
    /// D0 (6) on the full rule + Dv (21) on the reduced rule, per layer.
    PoissonSplit,
}

/// Per-point constitutive law: stress and w C B from the Voigt strain (any element coordinate count NC).
pub(super) trait Law: Copy {
    /// Voigt stress [S11, S22, S33, S23, S13, S12] of the Voigt strain ε.
    fn stress(&self, ev: &[f64; 6]) -> [f64; 6];
    /// cb = w C b (rows of B in Voigt order).
    fn weighted_cb<const NC: usize>(&self, w: f64, b: &[[f64; NC]; 6], cb: &mut [[f64; NC]; 6]);
}

/// Isotropic SVK: (λ, μ).
#[derive(Clone, Copy, Debug)]
struct Isotropic {
    lam: f64,
    mu: f64,
}

impl Law for Isotropic {
    #[inline(always)]
    fn stress(&self, ev: &[f64; 6]) -> [f64; 6] {
        let ltr = self.lam * (ev[0] + ev[1] + ev[2]);
        let m2 = 2.0 * self.mu;
        [ltr + m2 * ev[0], ltr + m2 * ev[1], ltr + m2 * ev[2], self.mu * ev[3], self.mu * ev[4], self.mu * ev[5]]
    }

    #[inline(always)]
    fn weighted_cb<const NC: usize>(&self, w: f64, b: &[[f64; NC]; 6], cb: &mut [[f64; NC]; 6]) {
        let (wl, wm2, wm) = (w * self.lam, 2.0 * w * self.mu, w * self.mu);
        for c in 0..NC {
            let t = wl * (b[0][c] + b[1][c] + b[2][c]);
            cb[0][c] = t + wm2 * b[0][c];
            cb[1][c] = t + wm2 * b[1][c];
            cb[2][c] = t + wm2 * b[2][c];
            cb[3][c] = wm * b[3][c];
            cb[4][c] = wm * b[4][c];
            cb[5][c] = wm * b[5][c];
        }
    }
}

/// Diagonal stiffness (the D0 part of the Poisson split).
#[derive(Clone, Copy, Debug)]
struct Diagonal {
    d: [f64; 6],
}

impl Law for Diagonal {
    #[inline(always)]
    fn stress(&self, ev: &[f64; 6]) -> [f64; 6] {
        std::array::from_fn(|i| self.d[i] * ev[i])
    }

    #[inline(always)]
    fn weighted_cb<const NC: usize>(&self, w: f64, b: &[[f64; NC]; 6], cb: &mut [[f64; NC]; 6]) {
        for m in 0..6 {
            let wd = w * self.d[m];
            for c in 0..NC {
                cb[m][c] = wd * b[m][c];
            }
        }
    }
}

/// General symmetric 6×6 Voigt stiffness.
#[derive(Clone, Copy, Debug)]
pub(super) struct General {
    /// The stiffness, symmetric.
    pub(super) c: [[f64; 6]; 6],
}

impl General {
    /// From the 21-entry upper triangle (row-major) starting at parameter `b`.
    #[inline(always)]
    fn read(par: &impl Fn(usize) -> f64, b: usize) -> Self {
        let mut c = [[0.0; 6]; 6];
        let mut k = b;
        for i in 0..6 {
            for j in i..6 {
                c[i][j] = par(k);
                c[j][i] = c[i][j];
                k += 1;
            }
        }
        General { c }
    }
}

impl Law for General {
    #[inline(always)]
    fn stress(&self, ev: &[f64; 6]) -> [f64; 6] {
        std::array::from_fn(|i| (0..6).map(|j| self.c[i][j] * ev[j]).sum())
    }

    #[inline(always)]
    fn weighted_cb<const NC: usize>(&self, w: f64, b: &[[f64; NC]; 6], cb: &mut [[f64; NC]; 6]) {
        let wc: [[f64; 6]; 6] = std::array::from_fn(|i| std::array::from_fn(|j| w * self.c[i][j]));
        for m in 0..6 {
            let row = &wc[m];
            for c in 0..NC {
                cb[m][c] = row[0] * b[0][c]
                    + row[1] * b[1][c]
                    + row[2] * b[2][c]
                    + row[3] * b[3][c]
                    + row[4] * b[4][c]
                    + row[5] * b[5][c];
            }
        }
    }
}

/// A layer's material block: the law at the full points and, for the split, the law at the reduced point.
trait LayerModel {
    /// Parameters per layer, including y_bot, y_top.
    const LAYER_PARAMS: usize;
    /// Whether the reduced-rule law is used.
    const SPLIT: bool;
    /// Law at the full points.
    type Full: Law;
    /// Law at the reduced point (unused unless `SPLIT`).
    type Reduced: Law;
    /// Reads the material block starting at `b` (after y_bot, y_top).
    fn read(par: &impl Fn(usize) -> f64, b: usize) -> (Self::Full, Self::Reduced);
}

struct IsoModel;
impl LayerModel for IsoModel {
    const LAYER_PARAMS: usize = beam3d24::LAYER_PARAMS;
    const SPLIT: bool = false;
    type Full = Isotropic;
    type Reduced = Isotropic;
    #[inline(always)]
    fn read(par: &impl Fn(usize) -> f64, b: usize) -> (Isotropic, Isotropic) {
        let law = Isotropic { lam: par(b), mu: par(b + 1) };
        (law, law)
    }
}

struct AnisoModel;
impl LayerModel for AnisoModel {
    const LAYER_PARAMS: usize = beam3d24::LAYER_PARAMS_ANISOTROPIC;
    const SPLIT: bool = false;
    type Full = General;
    type Reduced = General;
    #[inline(always)]
    fn read(par: &impl Fn(usize) -> f64, b: usize) -> (General, General) {
        let law = General::read(par, b);
        (law, law)
    }
}

struct SplitModel;
impl LayerModel for SplitModel {
    const LAYER_PARAMS: usize = beam3d24::LAYER_PARAMS_POISSON_SPLIT;
    const SPLIT: bool = true;
    type Full = Diagonal;
    type Reduced = General;
    #[inline(always)]
    fn read(par: &impl Fn(usize) -> f64, b: usize) -> (Diagonal, General) {
        (Diagonal { d: std::array::from_fn(|i| par(b + i)) }, General::read(par, b + 6))
    }
}

/// Reference kernel for Beam3D24 with L SVK layers (any L ≥ 1), isotropic, anisotropic or Poisson split.
///
/// Parameters: see [`beam3d24`](crate::element::beam3d24) (2 + 4L, 2 + 23L, 2 + 29L).
#[derive(Clone, Debug)]
pub struct GenericBeam3D24Svk {
    layers: usize,
    layout: Beam3dLayout,
    geometry: Geometry,
    xi: Vec<XiPoint>,
    /// Through-thickness rule on [−1, 1] (mapped per layer at run time).
    eta: Vec<(f64, f64)>,
    /// Across-width rule on [−1, 1] (mapped to ±width/2 at run time).
    zeta: Vec<(f64, f64)>,
}

impl GenericBeam3D24Svk {
    /// Isotropic layers (λ, μ) on Chrono's BE24 rule 3 × 2 × 2 (key `SvkIsotropic`, `Full`).
    pub fn full(layers: usize) -> Self {
        Self::with_rule(layers, Beam3dLayout::Isotropic, 3, 2, 2)
    }

    /// Anisotropic layers (21 entries) on the 3 × 2 × 2 rule (key `SvkAnisotropic`, `Full`).
    pub fn full_anisotropic(layers: usize) -> Self {
        Self::with_rule(layers, Beam3dLayout::Anisotropic, 3, 2, 2)
    }

    /// Poisson split: D0 on 3 × 2 × 2, Dv on 3 × 1 × 1 (key `SvkAnisotropic`, `PoissonSplit`).
    pub fn poisson_split(layers: usize) -> Self {
        Self::with_rule(layers, Beam3dLayout::PoissonSplit, 3, 2, 2)
    }

    /// The kernel serving `key`, if it is a Beam3D24 combination this kernel implements: (SvkIsotropic, Full),
    /// (SvkAnisotropic, Full), (SvkAnisotropic, PoissonSplit), on either geometry.
    pub fn for_key(key: &KernelKey) -> Option<Self> {
        if key.element != ElementKind::Beam3D24 || key.layers == 0 {
            return None;
        }
        match (key.material, key.integration) {
            (MaterialKind::SvkIsotropic, Integration::Full) => Some(Self::full(key.layers)),
            (MaterialKind::SvkAnisotropic, Integration::Full) => Some(Self::full_anisotropic(key.layers)),
            (MaterialKind::SvkAnisotropic, Integration::PoissonSplit) => Some(Self::poisson_split(key.layers)),
            _ => None,
        }
        .map(|k| k.with_geometry(key.geometry))
    }

    /// Any tensor Gauss rule for the full points: `n_xi` along ξ, `n_y` through each layer, `n_z` across the
    /// width (the Poisson split's reduced rule stays n_xi × 1 × 1). The key still reports the layout's
    /// integration (tests use other orders to measure the quadrature error).
    pub fn with_rule(layers: usize, layout: Beam3dLayout, n_xi: usize, n_y: usize, n_z: usize) -> Self {
        let rx = GaussRule::legendre_on(n_xi, 0.0, 1.0);
        let xi = rx
            .points
            .iter()
            .zip(&rx.weights)
            .map(|(&xi, &w)| XiPoint {
                xi,
                w,
                c0: 6.0 * (xi * xi - xi),
                c1: 1.0 - 4.0 * xi + 3.0 * xi * xi,
                c5: 3.0 * xi * xi - 2.0 * xi,
            })
            .collect();
        let pairs = |r: GaussRule| r.points.iter().copied().zip(r.weights.iter().copied()).collect();
        GenericBeam3D24Svk {
            layers,
            layout,
            geometry: Geometry::Prismatic,
            xi,
            eta: pairs(GaussRule::legendre(n_y)),
            zeta: pairs(GaussRule::legendre(n_z)),
        }
    }

    /// The same kernel on another reference geometry (`General` appends e0 to the parameters).
    pub fn with_geometry(mut self, geometry: Geometry) -> Self {
        self.geometry = geometry;
        self
    }

    /// Parameters of the prismatic layout (before e0 of a general kernel).
    fn prismatic_params(&self) -> usize {
        match self.layout {
            Beam3dLayout::Isotropic => beam3d24::n_params(self.layers),
            Beam3dLayout::Anisotropic => beam3d24::n_params_anisotropic(self.layers),
            Beam3dLayout::PoissonSplit => beam3d24::n_params_poisson_split(self.layers),
        }
    }

    /// Layer law and parameter layout.
    pub fn layout(&self) -> Beam3dLayout {
        self.layout
    }

    /// Quadrature orders of the full points (along ξ, per layer in y, across z).
    pub fn rule(&self) -> (usize, usize, usize) {
        (self.xi.len(), self.eta.len(), self.zeta.len())
    }

    /// Strain energy U = Σ w ½ S:E over the kernel's points (Q = ∂U/∂e; used by tests and diagnostics).
    pub fn energy(&self, e: &[f64], p: &[f64]) -> f64 {
        let mut v = EnergyVisitor { en: load_nodal(e), u: 0.0 };
        self.visit_all(p, &mut v);
        v.u
    }

    /// [`for_points`](Self::for_points) with the kernel's layout and geometry.
    #[inline(always)]
    fn visit_all<V: Visitor>(&self, p: &[f64], v: &mut V) {
        match self.geometry {
            Geometry::Prismatic => self.visit_mapped(p, &Prismatic, v),
            Geometry::General => self.visit_mapped(p, &Curved::<3, 8>::from_params(p, self.prismatic_params()), v),
        }
    }

    #[inline(always)]
    fn visit_mapped<V: Visitor>(&self, p: &[f64], map: &impl PointMap<3, 8>, v: &mut V) {
        match self.layout {
            Beam3dLayout::Isotropic => self.for_points::<IsoModel, V>(p, map, v),
            Beam3dLayout::Anisotropic => self.for_points::<AnisoModel, V>(p, map, v),
            Beam3dLayout::PoissonSplit => self.for_points::<SplitModel, V>(p, map, v),
        }
    }

    /// Visits every full point with the layer's full-rule law and, for the split, every reduced point with its
    /// reduced-rule law, in the documented order, G and w mapped by `map` (the identity for a prismatic
    /// reference). Missing parameters read as NaN (never a panic), so a malformed call shows up as non-finite
    /// output.
    #[inline(always)]
    fn for_points<M: LayerModel, V: Visitor>(&self, p: &[f64], map: &impl PointMap<3, 8>, v: &mut V) {
        let par = |i: usize| p.get(i).copied().unwrap_or(f64::NAN);
        let (l, width) = (par(0), par(1));
        let inv_l = 1.0 / l;
        let hw = 0.5 * width;
        for xp in &self.xi {
            let a = xp.c0 * inv_l;
            let (s0, s1) = (1.0 - xp.xi, xp.xi);
            let wx = l * xp.w;
            let grad = |y: f64, z: f64| {
                let (yl, zl) = (y * inv_l, z * inv_l);
                // Columns ∂S/∂x, ∂S/∂y, ∂S/∂z (nalgebra storage is column-major).
                let mut g = Grad::from_array_storage(nalgebra::ArrayStorage([
                    [a, xp.c1, -yl, -zl, -a, xp.c5, yl, zl],
                    [0.0, 0.0, s0, 0.0, 0.0, 0.0, s1, 0.0],
                    [0.0, 0.0, 0.0, s0, 0.0, 0.0, 0.0, s1],
                ]));
                let det = map.map(&mut g);
                (g, det)
            };
            for k in 0..self.layers {
                let b = crate::kernel::HEAD_PARAMS + M::LAYER_PARAMS * k;
                let (yb, yt) = (par(b), par(b + 1));
                let (law_full, law_reduced) = M::read(&par, b + 2);
                let (ym, hh) = (0.5 * (yb + yt), 0.5 * (yt - yb));
                for &(eta, weta) in &self.eta {
                    let y = ym + hh * eta;
                    let wy = wx * hh * weta;
                    for &(zeta, wzeta) in &self.zeta {
                        let (g, det) = grad(y, hw * zeta);
                        v.visit(&g, wy * hw * wzeta * det, &law_full);
                    }
                }
                if M::SPLIT {
                    let (g, det) = grad(ym, 0.0);
                    v.visit(&g, wx * 2.0 * hh * width * det, &law_reduced);
                }
            }
        }
    }

    /// Q̄ (3×8, block k in column k) and, if `JAC`, the upper triangle of K (row-major 24×24).
    #[inline(always)]
    fn dispatch<const JAC: bool>(&self, e: &[f64], p: &[f64], q: &mut Nodal, kk: &mut [f64; NN]) {
        let mut v = ForceVisitor::<JAC> { en: load_nodal(e), q, kk };
        self.visit_all(p, &mut v);
    }
}

/// What [`GenericBeam3D24Svk::for_points`] does at each point (generic over the law, so each law is inlined).
trait Visitor {
    fn visit<L: Law>(&mut self, g: &Grad, w: f64, law: &L);
}

/// Accumulates the strain energy Σ w ½ S:E.
struct EnergyVisitor {
    en: Nodal,
    u: f64,
}

impl Visitor for EnergyVisitor {
    #[inline(always)]
    fn visit<L: Law>(&mut self, g: &Grad, w: f64, law: &L) {
        self.u += w * energy_density(&(self.en * g), law);
    }
}

/// Strain energy density ½ S:E of the deformation gradient `f`.
#[inline(always)]
pub(super) fn energy_density<L: Law>(f: &Matrix3<f64>, law: &L) -> f64 {
    let ev = voigt_strain(f);
    let sv = law.stress(&ev);
    0.5 * (0..6).map(|i| sv[i] * ev[i]).sum::<f64>()
}

/// Accumulates Q̄ and, if `JAC`, the upper triangle of K.
struct ForceVisitor<'a, const JAC: bool> {
    en: Nodal,
    q: &'a mut Nodal,
    kk: &'a mut [f64; NN],
}

impl<const JAC: bool> Visitor for ForceVisitor<'_, JAC> {
    #[inline(always)]
    fn visit<L: Law>(&mut self, g: &Grad, w: f64, law: &L) {
        point::<JAC, L, 8, N_COORDS>(&self.en, g, w, law, self.q, self.kk);
    }
}

/// ε = [E11, E22, E33, 2E23, 2E13, 2E12] of F.
#[inline(always)]
pub(super) fn voigt_strain(f: &Matrix3<f64>) -> [f64; 6] {
    let c = f.tr_mul(f);
    [0.5 * (c[(0, 0)] - 1.0), 0.5 * (c[(1, 1)] - 1.0), 0.5 * (c[(2, 2)] - 1.0), c[(1, 2)], c[(0, 2)], c[(0, 1)]]
}

/// One quadrature point of a 3D element with NS shape functions and NC = 3 NS coordinates: Q̄ += w P Gᵀ and, if
/// `JAC`, the upper triangle of w (BᵀCB + (Gₐ · S G_b) I₃) into the row-major NC × NC `kk`.
#[inline(always)]
pub(super) fn point<const JAC: bool, L: Law, const NS: usize, const NC: usize>(
    en: &SMatrix<f64, 3, NS>,
    g: &SMatrix<f64, NS, 3>,
    w: f64,
    law: &L,
    q: &mut SMatrix<f64, 3, NS>,
    kk: &mut [f64],
) {
    let f = en * g;
    let sv = law.stress(&voigt_strain(&f));
    #[rustfmt::skip]
    let ws = Matrix3::new(
        sv[0], sv[5], sv[4],
        sv[5], sv[1], sv[3],
        sv[4], sv[3], sv[2],
    ) * w;
    let wp = f * ws;
    *q += wp * g.transpose(); // q̄ᵢₖ += Σⱼ wPᵢⱼ Gₖⱼ
    if !JAC {
        return;
    }
    // B columns c = 3k + i: ∂εₘ/∂e_{k,i} with ∂E_ab = ½(G_ka F_ib + F_ia G_kb).
    let mut b = [[0.0; NC]; 6];
    for k in 0..NS {
        let (gx, gy, gz) = (g[(k, 0)], g[(k, 1)], g[(k, 2)]);
        for i in 0..3 {
            let c = 3 * k + i;
            let (f1, f2, f3) = (f[(i, 0)], f[(i, 1)], f[(i, 2)]);
            b[0][c] = f1 * gx;
            b[1][c] = f2 * gy;
            b[2][c] = f3 * gz;
            b[3][c] = f2 * gz + f3 * gy;
            b[4][c] = f1 * gz + f3 * gx;
            b[5][c] = f1 * gy + f2 * gx;
        }
    }
    let mut cb = [[0.0; NC]; 6];
    law.weighted_cb(w, &b, &mut cb);
    for r in 0..NC {
        let br = [b[0][r], b[1][r], b[2][r], b[3][r], b[4][r], b[5][r]];
        let row = &mut kk[r * NC..r * NC + NC];
        for c in r..NC {
            row[c] += br[0] * cb[0][c]
                + br[1] * cb[1][c]
                + br[2] * cb[2][c]
                + br[3] * cb[3][c]
                + br[4] * cb[4][c]
                + br[5] * cb[5][c];
        }
    }
    // Geometric part: (Gₐ · wS G_b) I₃.
    let sg = g * ws; // NS×3, row b = (wS G_b)ᵀ (S symmetric)
    for a in 0..NS {
        let (gax, gay, gaz) = (g[(a, 0)], g[(a, 1)], g[(a, 2)]);
        for bb in a..NS {
            let h = gax * sg[(bb, 0)] + gay * sg[(bb, 1)] + gaz * sg[(bb, 2)];
            for i in 0..3 {
                kk[(3 * a + i) * NC + 3 * bb + i] += h;
            }
        }
    }
}

/// e (24 entries) as the 3×8 matrix of nodal blocks; missing entries read as NaN.
#[inline(always)]
fn load_nodal(e: &[f64]) -> Nodal {
    debug_assert_eq!(e.len(), N_COORDS);
    Nodal::from_fn(|i, k| e.get(3 * k + i).copied().unwrap_or(f64::NAN))
}

/// Writes Q̄ (3×8) into q in element order (q[3k + i] = Q̄ᵢₖ); never panics on a short slice.
#[inline(always)]
fn store_force(qn: &Nodal, q: &mut [f64]) {
    debug_assert_eq!(q.len(), N_COORDS);
    // Column-major storage of a 3×8 matrix is exactly the element order.
    for (dst, src) in q.iter_mut().zip(qn.as_slice()) {
        *dst = *src;
    }
}

impl ElementKernel for GenericBeam3D24Svk {
    fn key(&self) -> KernelKey {
        let (material, integration) = match self.layout {
            Beam3dLayout::Isotropic => (MaterialKind::SvkIsotropic, Integration::Full),
            Beam3dLayout::Anisotropic => (MaterialKind::SvkAnisotropic, Integration::Full),
            Beam3dLayout::PoissonSplit => (MaterialKind::SvkAnisotropic, Integration::PoissonSplit),
        };
        KernelKey {
            element: ElementKind::Beam3D24,
            material,
            integration,
            layers: self.layers,
            geometry: self.geometry,
            column: None,
        }
    }

    fn origin(&self) -> KernelOrigin {
        KernelOrigin::Generic
    }

    fn n_coords(&self) -> usize {
        N_COORDS
    }

    fn n_params(&self) -> usize {
        match self.geometry {
            Geometry::Prismatic => self.prismatic_params(),
            Geometry::General => self.prismatic_params() + N_COORDS,
        }
    }

    fn force(&self, e: &[f64], p: &[f64], q: &mut [f64]) {
        let mut qn = Nodal::zeros();
        let mut unused = [0.0; NN];
        self.dispatch::<false>(e, p, &mut qn, &mut unused);
        store_force(&qn, q);
    }

    fn force_jacobian(&self, e: &[f64], p: &[f64], q: &mut [f64], k: &mut [f64]) {
        debug_assert_eq!(k.len(), NN);
        let mut qn = Nodal::zeros();
        let mut kk = [0.0; NN];
        self.dispatch::<true>(e, p, &mut qn, &mut kk);
        store_force(&qn, q);
        for r in 0..24 {
            for c in 0..r {
                kk[r * 24 + c] = kk[c * 24 + r];
            }
        }
        for (dst, src) in k.iter_mut().zip(kk.iter()) {
            *dst = *src;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::beam3d24::{
        param_vector, param_vector_anisotropic, param_vector_poisson_split, straight_reference, upper21,
    };
    use crate::kernel::generic::checks::{Rng, assert_force_is_energy_gradient, assert_jacobian_matches_fd, max_abs};
    use crate::material::{IsotropicSvk, OrthotropicPly, Plane, poisson_split};

    const LEN: f64 = 0.8;
    const WIDTH: f64 = 0.05;

    fn layer_bounds(layers: usize) -> Vec<(f64, f64)> {
        match layers {
            1 => vec![(-0.02, 0.02)],
            _ => vec![(-0.03, -0.01), (-0.01, 0.015), (0.015, 0.02)],
        }
    }

    fn ply(k: usize) -> [[f64; 6]; 6] {
        let p = OrthotropicPly {
            youngs_modulus: [140.0 + 20.0 * k as f64, 10.0, 12.0],
            poisson_ratio: [0.3, 0.25, 0.4],
            shear_modulus: [5.0, 4.5, 3.5 + k as f64],
            density: 1.0,
        };
        p.element_stiffness(1, 25.0 + 30.0 * k as f64)
    }

    /// Kernel and parameters for a layout with 1 or 3 distinct layers (off-centre reference line for 3).
    fn setup(layout: Beam3dLayout, layers: usize) -> (GenericBeam3D24Svk, Vec<f64>) {
        let bounds = layer_bounds(layers);
        let iso = |k: usize| (115.0 + 40.0 * k as f64, 77.0 - 10.0 * k as f64);
        match layout {
            Beam3dLayout::Isotropic => {
                let ls: Vec<_> = bounds.iter().enumerate().map(|(k, &(b, t))| (b, t, iso(k).0, iso(k).1)).collect();
                (GenericBeam3D24Svk::full(layers), param_vector(LEN, WIDTH, &ls))
            }
            Beam3dLayout::Anisotropic => {
                let ls: Vec<_> = bounds.iter().enumerate().map(|(k, &(b, t))| (b, t, upper21(&ply(k)))).collect();
                (GenericBeam3D24Svk::full_anisotropic(layers), param_vector_anisotropic(LEN, WIDTH, &ls))
            }
            Beam3dLayout::PoissonSplit => {
                let ls: Vec<_> = bounds
                    .iter()
                    .enumerate()
                    .map(|(k, &(b, t))| {
                        let (d0, dv) = poisson_split(&ply(k));
                        (b, t, d0, upper21(&dv))
                    })
                    .collect();
                (GenericBeam3D24Svk::poisson_split(layers), param_vector_poisson_split(LEN, WIDTH, &ls))
            }
        }
    }

    const LAYOUTS: [Beam3dLayout; 3] = [Beam3dLayout::Isotropic, Beam3dLayout::Anisotropic, Beam3dLayout::PoissonSplit];

    fn deformed(rng: &mut Rng) -> [f64; 24] {
        let t = [1.0 + 0.3 * rng.next(), 0.4 * rng.next(), 0.4 * rng.next()];
        let mut e = straight_reference([0.1, -0.2, 0.3], t, [rng.next(), 1.0, rng.next()], LEN);
        for v in e.iter_mut() {
            *v += 0.15 * rng.next();
        }
        e
    }

    #[test]
    fn keys_sizes_and_selection() {
        let k = GenericBeam3D24Svk::full(3);
        assert_eq!(k.key().to_string(), "beam3d24-svk-full-L3-prismatic");
        assert_eq!((k.n_coords(), k.n_params(), k.rule()), (24, 14, (3, 2, 2)));
        let k = GenericBeam3D24Svk::full_anisotropic(2);
        assert_eq!(k.key().to_string(), "beam3d24-svk_aniso-full-L2-prismatic");
        assert_eq!(k.n_params(), 2 + 46);
        let k = GenericBeam3D24Svk::poisson_split(1);
        assert_eq!(k.key().to_string(), "beam3d24-svk_aniso-poisson_split-L1-prismatic");
        assert_eq!(k.n_params(), 31);
        assert_eq!(GenericBeam3D24Svk::for_key(&k.key()).map(|g| g.layout()), Some(Beam3dLayout::PoissonSplit));
        let bad = KernelKey { material: MaterialKind::SvkIsotropic, ..k.key() };
        assert!(GenericBeam3D24Svk::for_key(&bad).is_none());
    }

    /// Jacobian vs central differences of the force, force vs central differences of the energy (tolerances in
    /// [`checks`](crate::kernel::generic::checks)).
    #[test]
    fn jacobian_and_force_match_finite_differences() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        for layout in LAYOUTS {
            for layers in [1, 3] {
                let (kern, p) = setup(layout, layers);
                let label = format!("{layout:?} L={layers}");
                for _ in 0..3 {
                    let e = deformed(&mut rng);
                    assert_jacobian_matches_fd(&kern, &e, &p, &label);
                    assert_force_is_energy_gradient(&kern, |x| kern.energy(x, &p), &e, &p, &label);
                }
            }
        }
    }

    fn rotation_matrix(axis: [f64; 3], angle: f64) -> Matrix3<f64> {
        let a = nalgebra::Unit::new_normalize(nalgebra::Vector3::from(axis));
        *nalgebra::Rotation3::from_axis_angle(&a, angle).matrix()
    }

    /// Zero force and energy under finite rigid rotations and translations of a rotated reference (tolerance
    /// relative to the force of a 1% stretch).
    #[test]
    fn rigid_body_motion_gives_zero_force() {
        for layout in LAYOUTS {
            for layers in [1, 3] {
                let (kern, p) = setup(layout, layers);
                let e0 = straight_reference([0.3, 0.4, -0.1], [0.7, 0.2, -0.3], [0.0, 1.0, 1.0], LEN);
                let mut stretched = e0;
                stretched.iter_mut().for_each(|v| *v *= 1.01);
                let mut q_ref = [0.0; 24];
                kern.force(&stretched, &p, &mut q_ref);
                let fs = max_abs(&q_ref);
                for (axis, angle, d) in [
                    ([1.0, 0.0, 0.0], 0.0, [1.3, -2.1, 0.4]),
                    ([0.3, -1.0, 0.5], 2.345, [0.0, 0.0, 0.0]),
                    ([1.0, 1.0, 1.0], -1.1, [5.0, 3.0, -2.0]),
                ] {
                    let r = rotation_matrix(axis, angle);
                    let mut e = [0.0; 24];
                    for k in 0..8 {
                        let v = r * nalgebra::Vector3::new(e0[3 * k], e0[3 * k + 1], e0[3 * k + 2]);
                        let t = if k == 0 || k == 4 { d } else { [0.0; 3] };
                        for i in 0..3 {
                            e[3 * k + i] = v[i] + t[i];
                        }
                    }
                    let (mut q, mut k) = ([0.0; 24], [0.0; NN]);
                    kern.force_jacobian(&e, &p, &mut q, &mut k);
                    assert!(max_abs(&q) <= 1e-12 * fs, "{layout:?} L={layers}: |Q| = {:e}", max_abs(&q));
                    assert!(kern.energy(&e, &p).abs() <= 1e-16 * fs);
                }
            }
        }
    }

    /// Uniform axial stretch ε with the cross-section free to contract by the Poisson ratio of an isotropic
    /// material (r_y, r_z scaled by 1 + ε_t with the Green strain E22 = E33 = −ν E11): the state of uniaxial stress,
    /// S11 = E · E11, S22 = S33 = 0. The axial nodal force is N = (1 + ε) S11 A. Isotropic (λ, μ), the same
    /// material as 21 anisotropic entries, and its Poisson split must all give it exactly (a constant strain
    /// state is integrated exactly by both rules).
    #[test]
    fn uniaxial_stress_state_for_every_layout() {
        let m = IsotropicSvk { youngs_modulus: 200.0, poisson_ratio: 0.3, density: 1.0, plane: Plane::Stress };
        let (lam, mu) = m.lame();
        let c = m.stiffness_3d();
        let (d0, dv) = poisson_split(&c);
        let eps: f64 = 0.01;
        let e11 = eps + 0.5 * eps * eps;
        let et = -0.3 * e11; // E22 = E33
        let st = (1.0 + 2.0 * et).sqrt(); // stretch of r_y, r_z
        for bounds in [vec![(-0.02, 0.02)], vec![(-0.01, 0.0), (0.0, 0.01), (0.01, 0.03)]] {
            let n = bounds.len();
            let kernels = [
                (
                    GenericBeam3D24Svk::full(n),
                    param_vector(LEN, WIDTH, &bounds.iter().map(|&(b, t)| (b, t, lam, mu)).collect::<Vec<_>>()),
                ),
                (
                    GenericBeam3D24Svk::full_anisotropic(n),
                    param_vector_anisotropic(
                        LEN,
                        WIDTH,
                        &bounds.iter().map(|&(b, t)| (b, t, upper21(&c))).collect::<Vec<_>>(),
                    ),
                ),
                (
                    GenericBeam3D24Svk::poisson_split(n),
                    param_vector_poisson_split(
                        LEN,
                        WIDTH,
                        &bounds.iter().map(|&(b, t)| (b, t, d0, upper21(&dv))).collect::<Vec<_>>(),
                    ),
                ),
            ];
            let area = WIDTH * (bounds[n - 1].1 - bounds[0].0);
            let (t, nrm) = ([0.6, 0.8, 0.0], [0.0, 0.0, 1.0]);
            let e0 = straight_reference([0.2, 0.1, -0.3], t, nrm, LEN);
            let mut e = e0;
            for i in 0..3 {
                e[12 + i] = e0[i] + (1.0 + eps) * LEN * t[i];
                for node in 0..2 {
                    e[12 * node + 3 + i] = (1.0 + eps) * e0[12 * node + 3 + i];
                    e[12 * node + 6 + i] = st * e0[12 * node + 6 + i];
                    e[12 * node + 9 + i] = st * e0[12 * node + 9 + i];
                }
            }
            let nb = (1.0 + eps) * 200.0 * e11 * area;
            for (kern, p) in &kernels {
                let mut q = [0.0; 24];
                kern.force(&e, p, &mut q);
                let qb = q[12] * t[0] + q[13] * t[1] + q[14] * t[2];
                assert!((qb - nb).abs() < 1e-12 * nb, "{:?}: {qb} vs {nb}", kern.layout());
                // r_z carries no force (S22 = S33 = 0 and ∫ z dA = 0); nor does r_y about a centred section
                assert!(q[9..12].iter().chain(&q[21..24]).all(|v| v.abs() < 1e-12 * nb), "{:?}", kern.layout());
                if n == 1 {
                    assert!(q[6..9].iter().chain(&q[18..21]).all(|v| v.abs() < 1e-12 * nb), "{:?}", kern.layout());
                }
                let u = 0.5 * 200.0 * e11 * e11 * area * LEN;
                assert!((kern.energy(&e, p) - u).abs() < 1e-12 * u);
            }
        }
    }

    /// The isotropic law and the same stiffness given as 21 anisotropic entries are the same kernel; the split
    /// of an isotropic ν = 0 material equals both (Dv = 0).
    #[test]
    fn layouts_agree_where_they_must() {
        let mut rng = Rng(0x1234_5678_9ABC_DEF1);
        for nu in [0.0, 0.3] {
            let m = IsotropicSvk { youngs_modulus: 200.0, poisson_ratio: nu, density: 1.0, plane: Plane::Stress };
            let (lam, mu) = m.lame();
            let c = m.stiffness_3d();
            let bounds = layer_bounds(3);
            let iso = param_vector(LEN, WIDTH, &bounds.iter().map(|&(b, t)| (b, t, lam, mu)).collect::<Vec<_>>());
            let ani = param_vector_anisotropic(
                LEN,
                WIDTH,
                &bounds.iter().map(|&(b, t)| (b, t, upper21(&c))).collect::<Vec<_>>(),
            );
            let (d0, dv) = poisson_split(&c);
            let spl = param_vector_poisson_split(
                LEN,
                WIDTH,
                &bounds.iter().map(|&(b, t)| (b, t, d0, upper21(&dv))).collect::<Vec<_>>(),
            );
            let e = deformed(&mut rng);
            let run = |k: GenericBeam3D24Svk, p: &[f64]| {
                let (mut q, mut kk) = ([0.0; 24], [0.0; NN]);
                k.force_jacobian(&e, p, &mut q, &mut kk);
                (q, kk)
            };
            let (q1, k1) = run(GenericBeam3D24Svk::full(3), &iso);
            let (q2, k2) = run(GenericBeam3D24Svk::full_anisotropic(3), &ani);
            let (q3, k3) = run(GenericBeam3D24Svk::poisson_split(3), &spl);
            let (sq, sk) = (max_abs(&q1), max_abs(&k1));
            for i in 0..24 {
                assert!((q1[i] - q2[i]).abs() < 1e-12 * sq);
            }
            for i in 0..NN {
                assert!((k1[i] - k2[i]).abs() < 1e-12 * sk);
            }
            let split_differs = (0..24).any(|i| (q1[i] - q3[i]).abs() > 1e-6 * sq);
            assert_eq!(split_differs, nu != 0.0, "ν = {nu}");
            if nu == 0.0 {
                for i in 0..NN {
                    assert!((k1[i] - k3[i]).abs() < 1e-12 * sk);
                }
            }
        }
    }

    /// The 3 × 2 × 2 rule integrates the reference stiffness exactly: K at the reference equals that of a
    /// 6 × 4 × 4 rule to round-off; the nonlinear force of a deformed state does not (under-integrated in ξ).
    #[test]
    fn full_rule_is_exact_for_the_linear_stiffness() {
        for layout in [Beam3dLayout::Isotropic, Beam3dLayout::Anisotropic] {
            let (kern, p) = setup(layout, 3);
            let more = GenericBeam3D24Svk::with_rule(3, layout, 6, 4, 4);
            let e0 = straight_reference([0.1, 0.0, 0.2], [1.0, 0.5, 0.2], [0.0, 0.3, 1.0], LEN);
            let (mut q1, mut k1, mut q2, mut k2) = ([0.0; 24], [0.0; NN], [0.0; 24], [0.0; NN]);
            kern.force_jacobian(&e0, &p, &mut q1, &mut k1);
            more.force_jacobian(&e0, &p, &mut q2, &mut k2);
            let sk = max_abs(&k1);
            for i in 0..NN {
                assert!((k1[i] - k2[i]).abs() < 1e-12 * sk, "{layout:?} K[{i}]");
            }
            let e = deformed(&mut Rng(77));
            assert!((kern.energy(&e, &p) - more.energy(&e, &p)).abs() > 1e-8 * more.energy(&e, &p));
        }
    }
}
