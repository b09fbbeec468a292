//! Generic Beam2D12 kernel with St. Venant–Kirchhoff layers (isotropic or anisotropic) on a prismatic reference.
//!
//! Standard per-point finite-element form, the baseline the generated kernels are measured against. At every
//! Gauss point (ξ, y) of every layer, with G the 6×2 table of shape derivatives [∂Sₖ/∂x, ∂Sₖ/∂y] and
//! ē = [e₁ … e₆] the 2×6 matrix of nodal blocks:
//!
//! F = ē G, E = ½(FᵀF − I), S = λ tr(E) I + 2μ E (isotropic) or S_v = C E_v (anisotropic), P = F S,
//! Q̄ += w P Gᵀ (block k: w (∂Sₖ/∂x P₋₁ + ∂Sₖ/∂y P₋₂)),
//! K += w (Bᵀ C B + (Gₐ · S G_b) I₂) with B = ∂(E11, E22, 2E12)/∂e (3×12) and C the planar Voigt stiffness.
//!
//! The two materials share the loops through the private `Law` trait (monomorphised, so the isotropic path
//! is the same code as a dedicated kernel). Per-layer constants after (y_bot, y_top): isotropic (λ̄, μ);
//! anisotropic [C11, C12, C16, C22, C26, C66], the upper triangle row-major of C on Voigt [E11, E22, 2E12]
//! ([`voigt_upper`](crate::material::voigt_upper) of [`planar_stiffness`](crate::material::planar_stiffness)).
//!
//! w = width · l · w_ξ · (h_k/2) w_η. The ξ-only parts of G are tabulated at construction; l and the layer
//! bounds are runtime parameters, so their contribution is applied per call. No heap allocation per call.
//!
//! Poisson split ([`MaterialKind::SvkAnisotropic`], [`Integration::PoissonSplit`]): per layer [D0 diagonal (3),
//! Dv upper triangle (6)]; S = diag(D0) E_v on the full rule, S = Dv E_v at one point per layer and ξ station
//! with the layer's weight (h_k/2 · 2), on the reference line y = 0 for several layers (they share r_y), at the
//! layer's centre for one (so a C0 column's layers sample where their separate elements do) — see
//! [`Beam2dOptions`](crate::element::Beam2dOptions).
//!
//! [`Geometry::General`]: the same points, laws and layout followed by e0 (12 values); G is mapped to the local
//! frame of the reference at every point and w scaled by det J0 ([`general`](super::general)).

use nalgebra::{Matrix2, SMatrix};

use super::general::{Curved, PointMap, Prismatic};
use crate::element::beam2d12::{self, N_COORDS};
use crate::kernel::{ElementKernel, ElementKind, Geometry, Integration, KernelKey, KernelOrigin, MaterialKind};
use crate::quadrature::GaussRule;

type Nodal = SMatrix<f64, 2, 6>;
type Grad = SMatrix<f64, 6, 2>;

/// ξ-dependent shape-derivative coefficients at one point along the element.
#[derive(Clone, Copy, Debug)]
struct XiPoint {
    /// ξ ∈ [0, 1].
    xi: f64,
    /// Weight on [0, 1].
    w: f64,
    /// ∂S1/∂ξ = 6(ξ² − ξ) (∂S1/∂x = c0/l, ∂S4/∂x = −c0/l).
    c0: f64,
    /// ∂S2/∂x = 1 − 4ξ + 3ξ².
    c1: f64,
    /// ∂S5/∂x = 3ξ² − 2ξ.
    c4: f64,
}

/// Per-layer constitutive law of the kernel loops: reads its constants, gives S, the energy density and w C B.
trait Law: Copy {
    /// The constants of the layer whose material block starts at `b` (after y_bot, y_top).
    fn read(par: impl Fn(usize) -> f64, b: usize) -> Self;
    /// The law S_v = diag(d) E_v of the diagonal Voigt block d at `b` (the D0 half of the Poisson split); a
    /// law that cannot represent it is NaN, so misuse shows as non-finite output.
    fn read_diagonal(par: impl Fn(usize) -> f64, b: usize) -> Self;
    /// Second Piola–Kirchhoff stress for the Green–Lagrange strain `ee`.
    fn stress(&self, ee: &Matrix2<f64>) -> Matrix2<f64>;
    /// Strain energy density ½ S:E.
    fn energy_density(&self, ee: &Matrix2<f64>) -> f64;
    /// w C B for the rows b0, b1, b2 of B (∂E11, ∂E22, ∂(2E12)).
    fn weighted_cb(&self, w: f64, b: [&[f64; 12]; 3], cb: [&mut [f64; 12]; 3]);
}

/// Isotropic SVK layer: (λ̄, μ).
#[derive(Clone, Copy, Debug)]
struct Isotropic {
    lam: f64,
    mu: f64,
}

impl Law for Isotropic {
    #[inline(always)]
    fn read(par: impl Fn(usize) -> f64, b: usize) -> Self {
        Isotropic { lam: par(b), mu: par(b + 1) }
    }

    fn read_diagonal(_: impl Fn(usize) -> f64, _: usize) -> Self {
        Isotropic { lam: f64::NAN, mu: f64::NAN }
    }

    #[inline(always)]
    fn stress(&self, ee: &Matrix2<f64>) -> Matrix2<f64> {
        let ltr = self.lam * (ee[(0, 0)] + ee[(1, 1)]);
        let m2 = 2.0 * self.mu;
        Matrix2::new(ltr + m2 * ee[(0, 0)], m2 * ee[(0, 1)], m2 * ee[(1, 0)], ltr + m2 * ee[(1, 1)])
    }

    #[inline(always)]
    fn energy_density(&self, ee: &Matrix2<f64>) -> f64 {
        let tr = ee[(0, 0)] + ee[(1, 1)];
        0.5 * self.lam * tr * tr + self.mu * ee.norm_squared()
    }

    #[inline(always)]
    fn weighted_cb(&self, w: f64, [b0, b1, b2]: [&[f64; 12]; 3], [cb0, cb1, cb2]: [&mut [f64; 12]; 3]) {
        // C = [[λ+2μ, λ, 0], [λ, λ+2μ, 0], [0, 0, μ]].
        let (wl2m, wlam, wmu) = (w * (self.lam + 2.0 * self.mu), w * self.lam, w * self.mu);
        for c in 0..12 {
            cb0[c] = wl2m * b0[c] + wlam * b1[c];
            cb1[c] = wlam * b0[c] + wl2m * b1[c];
            cb2[c] = wmu * b2[c];
        }
    }
}

/// Anisotropic SVK layer: symmetric C on Voigt [E11, E22, 2E12], read as [C11, C12, C16, C22, C26, C66].
#[derive(Clone, Copy, Debug)]
struct Anisotropic {
    c: [[f64; 3]; 3],
}

impl Law for Anisotropic {
    #[inline(always)]
    fn read(par: impl Fn(usize) -> f64, b: usize) -> Self {
        let (c11, c12, c16, c22, c26, c66) = (par(b), par(b + 1), par(b + 2), par(b + 3), par(b + 4), par(b + 5));
        Anisotropic { c: [[c11, c12, c16], [c12, c22, c26], [c16, c26, c66]] }
    }

    #[inline(always)]
    fn read_diagonal(par: impl Fn(usize) -> f64, b: usize) -> Self {
        Anisotropic { c: [[par(b), 0.0, 0.0], [0.0, par(b + 1), 0.0], [0.0, 0.0, par(b + 2)]] }
    }

    #[inline(always)]
    fn stress(&self, ee: &Matrix2<f64>) -> Matrix2<f64> {
        let ev = [ee[(0, 0)], ee[(1, 1)], ee[(0, 1)] + ee[(1, 0)]];
        let sv: [f64; 3] = std::array::from_fn(|i| self.c[i][0] * ev[0] + self.c[i][1] * ev[1] + self.c[i][2] * ev[2]);
        Matrix2::new(sv[0], sv[2], sv[2], sv[1])
    }

    #[inline(always)]
    fn energy_density(&self, ee: &Matrix2<f64>) -> f64 {
        let s = self.stress(ee);
        0.5 * (s[(0, 0)] * ee[(0, 0)] + s[(1, 1)] * ee[(1, 1)] + 2.0 * s[(0, 1)] * ee[(0, 1)])
    }

    #[inline(always)]
    fn weighted_cb(&self, w: f64, [b0, b1, b2]: [&[f64; 12]; 3], [cb0, cb1, cb2]: [&mut [f64; 12]; 3]) {
        let wc: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| w * self.c[i][j]));
        for c in 0..12 {
            cb0[c] = wc[0][0] * b0[c] + wc[0][1] * b1[c] + wc[0][2] * b2[c];
            cb1[c] = wc[1][0] * b0[c] + wc[1][1] * b1[c] + wc[1][2] * b2[c];
            cb2[c] = wc[2][0] * b0[c] + wc[2][1] * b1[c] + wc[2][2] * b2[c];
        }
    }
}

/// Reference kernel for Beam2D12 with L SVK layers (any L ≥ 1, any Gauss rule), isotropic or anisotropic.
///
/// Parameters (see [`beam2d12`](crate::element::beam2d12)):
/// - [`MaterialKind::SvkIsotropic`]: p = [l, width, (y_bot, y_top, λ̄, μ) per layer], length 2 + 4L;
/// - [`MaterialKind::SvkAnisotropic`]: p = [l, width, (y_bot, y_top, C11, C12, C16, C22, C26, C66) per layer],
///   length 2 + 8L, C the planar Voigt stiffness on [E11, E22, 2E12] in element axes.
#[derive(Clone, Debug)]
pub struct GenericBeam2D12Svk {
    layers: usize,
    material: MaterialKind,
    integration: Integration,
    geometry: Geometry,
    xi: Vec<XiPoint>,
    /// Through-thickness rule on [−1, 1] (mapped per layer at run time).
    eta: Vec<(f64, f64)>,
}

impl GenericBeam2D12Svk {
    /// Full integration (exact for SVK on a prismatic element), isotropic layers: 5 Gauss points along ξ, 3
    /// through each layer. The integrand of U is degree 8 in ξ and 4 in y (force and Jacobian no higher), and n
    /// points are exact to 2n − 1.
    pub fn full(layers: usize) -> Self {
        Self::with_rule(layers, Integration::Full, 5, 3)
    }

    /// Full integration with anisotropic layers (same rule as [`full`](Self::full)).
    pub fn full_anisotropic(layers: usize) -> Self {
        Self::full(layers).with_material(MaterialKind::SvkAnisotropic)
    }

    /// The Poisson split (key `SvkAnisotropic`, `PoissonSplit`): D0 on 5 × 3 per layer, Dv on 5 × 1 per layer
    /// at y = 0.
    pub fn poisson_split(layers: usize) -> Self {
        Self::with_rule(layers, Integration::PoissonSplit, 5, 3).with_material(MaterialKind::SvkAnisotropic)
    }

    /// The same rule with another layer material model (it changes the parameter layout and the key).
    pub fn with_material(mut self, material: MaterialKind) -> Self {
        self.material = material;
        self
    }

    /// Layer material model.
    pub fn material(&self) -> MaterialKind {
        self.material
    }

    /// Any tensor Gauss rule, isotropic layers (see [`with_material`](Self::with_material)): `n_xi` points along
    /// ξ and `n_y` through each layer. `integration` is the key this rule is reported under (the caller states
    /// which scheme the orders realise, so reduced rules reuse this).
    pub fn with_rule(layers: usize, integration: Integration, n_xi: usize, n_y: usize) -> Self {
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
                c4: 3.0 * xi * xi - 2.0 * xi,
            })
            .collect();
        let ry = GaussRule::legendre(n_y);
        let eta = ry.points.iter().copied().zip(ry.weights.iter().copied()).collect();
        GenericBeam2D12Svk {
            layers,
            material: MaterialKind::SvkIsotropic,
            integration,
            geometry: Geometry::Prismatic,
            xi,
            eta,
        }
    }

    /// The same kernel on another reference geometry (`General` appends e0 to the parameters).
    pub fn with_geometry(mut self, geometry: Geometry) -> Self {
        self.geometry = geometry;
        self
    }

    /// Parameters of the prismatic layout (before e0 of a general kernel).
    fn prismatic_params(&self) -> usize {
        if self.integration == Integration::PoissonSplit {
            return crate::kernel::HEAD_PARAMS + beam2d12::LAYER_PARAMS_POISSON_SPLIT * self.layers;
        }
        match self.material {
            MaterialKind::SvkIsotropic => beam2d12::n_params(self.layers),
            MaterialKind::SvkAnisotropic => beam2d12::n_params_anisotropic(self.layers),
            MaterialKind::NeoHookean | MaterialKind::MooneyRivlin => KernelKey::element(
                ElementKind::Beam2D12,
                self.material,
                self.integration,
                self.layers,
                Geometry::Prismatic,
            )
            .prismatic_params(),
        }
    }

    /// Quadrature orders (points along ξ, points per layer).
    pub fn rule(&self) -> (usize, usize) {
        (self.xi.len(), self.eta.len())
    }

    /// Strain energy U = ∫ ½ S:E dV0 (isotropic: ∫ (½ λ tr(E)² + μ E:E) dV0; Q = ∂U/∂e; used by tests and
    /// diagnostics).
    pub fn energy(&self, e: &[f64], p: &[f64]) -> f64 {
        let curved = Curved::<2, 6>::from_params(p, self.prismatic_params());
        match (self.material, self.geometry) {
            (MaterialKind::SvkIsotropic, Geometry::Prismatic) => self.energy_with::<Isotropic>(e, p, &Prismatic),
            (MaterialKind::SvkAnisotropic, Geometry::Prismatic) => self.energy_with::<Anisotropic>(e, p, &Prismatic),
            (MaterialKind::SvkIsotropic, Geometry::General) => self.energy_with::<Isotropic>(e, p, &curved),
            (MaterialKind::SvkAnisotropic, Geometry::General) => self.energy_with::<Anisotropic>(e, p, &curved),
            (MaterialKind::NeoHookean | MaterialKind::MooneyRivlin, _) => f64::NAN,
        }
    }

    fn energy_with<M: Law>(&self, e: &[f64], p: &[f64], map: &impl PointMap<2, 6>) -> f64 {
        let en = load_nodal(e);
        let mut u = 0.0;
        self.for_points(p, map, |g, w, law: &M| {
            let f = en * g;
            u += w * law.energy_density(&green(&f));
        });
        u
    }

    /// Q̄ and, if `JAC`, the upper triangle of K for the kernel's material.
    #[inline(always)]
    fn dispatch<const JAC: bool>(&self, e: &[f64], p: &[f64], q: &mut Nodal, kk: &mut [f64; 144]) {
        match (self.material, self.geometry) {
            (MaterialKind::SvkIsotropic, Geometry::Prismatic) => {
                self.evaluate::<JAC, Isotropic>(e, p, &Prismatic, q, kk)
            }
            (MaterialKind::SvkAnisotropic, Geometry::Prismatic) => {
                self.evaluate::<JAC, Anisotropic>(e, p, &Prismatic, q, kk)
            }
            (MaterialKind::NeoHookean | MaterialKind::MooneyRivlin, _) => {
                q.fill(f64::NAN);
                kk.fill(f64::NAN);
            }
            (material, Geometry::General) => {
                let curved = Curved::<2, 6>::from_params(p, self.prismatic_params());
                match material {
                    MaterialKind::SvkIsotropic => self.evaluate::<JAC, Isotropic>(e, p, &curved, q, kk),
                    _ => self.evaluate::<JAC, Anisotropic>(e, p, &curved, q, kk),
                }
            }
        }
    }

    /// Calls `f(G, w, law)` at every quadrature point, G and w mapped by `map` (the identity for a prismatic
    /// reference); for the Poisson split the D0 points, then the layer's Dv points. Missing parameters read as
    /// NaN (never a panic) so a malformed call shows up as non-finite output.
    #[inline(always)]
    fn for_points<M: Law>(&self, p: &[f64], map: &impl PointMap<2, 6>, mut f: impl FnMut(&Grad, f64, &M)) {
        let par = |i: usize| p.get(i).copied().unwrap_or(f64::NAN);
        let (l, width) = (par(0), par(1));
        let inv_l = 1.0 / l;
        let wl = width * l;
        let split = self.integration == Integration::PoissonSplit;
        let stride = (self.prismatic_params() - crate::kernel::HEAD_PARAMS) / self.layers.max(1);
        // The points y = centre + hh η of `rule` with law `law`, weight (width l w_ξ) · hh w_η.
        let mut at = |centre: f64, hh: f64, rule: &[(f64, f64)], law: &M| {
            for xp in &self.xi {
                let a = xp.c0 * inv_l;
                let wx = wl * xp.w * hh;
                for &(eta, weta) in rule {
                    let yl = (centre + hh * eta) * inv_l;
                    #[rustfmt::skip]
                    let mut g = Grad::new(
                        a,      0.0,
                        xp.c1,  0.0,
                        -yl,    1.0 - xp.xi,
                        -a,     0.0,
                        xp.c4,  0.0,
                        yl,     xp.xi,
                    );
                    let det = map.map(&mut g);
                    f(&g, wx * weta * det, law);
                }
            }
        };
        for k in 0..self.layers {
            let b = crate::kernel::HEAD_PARAMS + stride * k;
            let (yb, yt) = (par(b), par(b + 1));
            let (ym, hh) = (0.5 * (yb + yt), 0.5 * (yt - yb));
            if split {
                // D0 on the layer's points; Dv at one point with the layer's weight (weight 2 on [−1, 1]): on the
                // reference line y = 0 when several layers share r_y, else (one layer: also a C0 column's layer)
                // at the layer's centre.
                at(ym, hh, &self.eta, &M::read_diagonal(par, b + 2));
                at(if self.layers > 1 { 0.0 } else { ym }, hh, &[(0.0, 2.0)], &M::read(par, b + 5));
            } else {
                at(ym, hh, &self.eta, &M::read(par, b + 2));
            }
        }
    }

    /// Accumulates Q̄ (2×6, block k in column k) and, if `JAC`, the upper triangle of K (row-major 12×12).
    #[inline(always)]
    fn evaluate<const JAC: bool, M: Law>(
        &self,
        e: &[f64],
        p: &[f64],
        map: &impl PointMap<2, 6>,
        q: &mut Nodal,
        kk: &mut [f64; 144],
    ) {
        let en = load_nodal(e);
        self.for_points(p, map, |g, w, law: &M| {
            let f = en * g;
            let ws = law.stress(&green(&f)) * w;
            let wp = f * ws;
            *q += wp * g.transpose(); // q̄ᵢₖ += Σⱼ wPᵢⱼ Gₖⱼ
            if JAC {
                // B columns c = 2k + i: ∂E11 = F_i1 G_k1, ∂E22 = F_i2 G_k2, ∂(2E12) = F_i1 G_k2 + F_i2 G_k1.
                let mut b0 = [0.0; 12];
                let mut b1 = [0.0; 12];
                let mut b2 = [0.0; 12];
                for k in 0..6 {
                    let (gx, gy) = (g[(k, 0)], g[(k, 1)]);
                    for i in 0..2 {
                        let c = 2 * k + i;
                        b0[c] = f[(i, 0)] * gx;
                        b1[c] = f[(i, 1)] * gy;
                        b2[c] = f[(i, 0)] * gy + f[(i, 1)] * gx;
                    }
                }
                let mut cb0 = [0.0; 12];
                let mut cb1 = [0.0; 12];
                let mut cb2 = [0.0; 12];
                law.weighted_cb(w, [&b0, &b1, &b2], [&mut cb0, &mut cb1, &mut cb2]);
                for r in 0..12 {
                    let (br0, br1, br2) = (b0[r], b1[r], b2[r]);
                    let row = &mut kk[r * 12..r * 12 + 12];
                    for c in r..12 {
                        row[c] += br0 * cb0[c] + br1 * cb1[c] + br2 * cb2[c];
                    }
                }
                // Geometric part: (Gₐ · wS G_b) I₂.
                let sg = g * ws; // 6×2, row b = (wS G_b)ᵀ (S symmetric)
                for a in 0..6 {
                    let (gax, gay) = (g[(a, 0)], g[(a, 1)]);
                    for bb in a..6 {
                        let h = gax * sg[(bb, 0)] + gay * sg[(bb, 1)];
                        kk[(2 * a) * 12 + 2 * bb] += h;
                        kk[(2 * a + 1) * 12 + 2 * bb + 1] += h;
                    }
                }
            }
        });
    }
}

/// e (12 entries) as the 2×6 matrix of nodal blocks; missing entries read as NaN.
#[inline(always)]
fn load_nodal(e: &[f64]) -> Nodal {
    debug_assert_eq!(e.len(), N_COORDS);
    Nodal::from_fn(|i, k| e.get(2 * k + i).copied().unwrap_or(f64::NAN))
}

/// Green–Lagrange strain ½(FᵀF − I).
#[inline(always)]
fn green(f: &Matrix2<f64>) -> Matrix2<f64> {
    (f.tr_mul(f) - Matrix2::identity()) * 0.5
}

/// Writes Q̄ (2×6) into q in element order (q[2k + i] = Q̄ᵢₖ); never panics on a short slice.
#[inline(always)]
fn store_force(qn: &Nodal, q: &mut [f64]) {
    debug_assert_eq!(q.len(), N_COORDS);
    // Column-major storage of a 2×6 matrix is exactly the element order.
    for (dst, src) in q.iter_mut().zip(qn.as_slice()) {
        *dst = *src;
    }
}

impl ElementKernel for GenericBeam2D12Svk {
    fn key(&self) -> KernelKey {
        KernelKey {
            element: ElementKind::Beam2D12,
            material: self.material,
            integration: self.integration,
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
        let mut unused = [0.0; 144];
        self.dispatch::<false>(e, p, &mut qn, &mut unused);
        store_force(&qn, q);
    }

    fn force_jacobian(&self, e: &[f64], p: &[f64], q: &mut [f64], k: &mut [f64]) {
        debug_assert_eq!(k.len(), N_COORDS * N_COORDS);
        let mut qn = Nodal::zeros();
        let mut kk = [0.0; 144];
        self.dispatch::<true>(e, p, &mut qn, &mut kk);
        store_force(&qn, q);
        for r in 0..12 {
            for c in 0..r {
                kk[r * 12 + c] = kk[c * 12 + r];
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
    use crate::element::beam2d12::{
        param_vector, param_vector_anisotropic, param_vector_poisson_split, split_block, straight_reference,
    };
    use crate::kernel::generic::checks::{Rng, assert_force_is_energy_gradient, assert_jacobian_matches_fd, max_abs};
    use crate::material::{OrthotropicPly, Plane, planar_stiffness, voigt_upper};

    const LEN: f64 = 0.8;
    const WIDTH: f64 = 0.05;

    /// L = 1: one layer [−h/2, h/2]; L = 3: unequal layers with different λ, μ, off-centre reference line.
    fn params(layers: usize) -> Vec<f64> {
        match layers {
            1 => param_vector(LEN, WIDTH, &[(-0.02, 0.02, 115.0, 77.0)]),
            3 => param_vector(
                LEN,
                WIDTH,
                &[(-0.03, -0.01, 40.0, 12.0), (-0.01, 0.015, 115.0, 77.0), (0.015, 0.02, 300.0, 150.0)],
            ),
            _ => unreachable!(),
        }
    }

    /// Planar stiffness upper triangle of a glass/epoxy-like ply (scaled to O(100)) turned by `angle_deg` in
    /// the x–y plane, plane stress: all six entries non-zero for a generic angle.
    fn rotated_ply(angle_deg: f64, scale: f64) -> [f64; 6] {
        let ply = OrthotropicPly {
            youngs_modulus: [400.0 * scale, 90.0 * scale, 90.0 * scale],
            poisson_ratio: [0.28, 0.28, 0.4],
            shear_modulus: [45.0 * scale, 45.0 * scale, 32.0 * scale],
            density: 1.0,
        };
        let u = voigt_upper(&planar_stiffness(&ply.element_stiffness(2, angle_deg), Plane::Stress));
        std::array::from_fn(|i| u[i])
    }

    /// Anisotropic layers: L = 1 one rotated ply; L = 3 distinct angles and moduli, off-centre reference line.
    fn aniso_params(layers: usize) -> Vec<f64> {
        match layers {
            1 => param_vector_anisotropic(LEN, WIDTH, &[(-0.02, 0.02, rotated_ply(30.0, 1.0))]),
            3 => param_vector_anisotropic(
                LEN,
                WIDTH,
                &[
                    (-0.03, -0.01, rotated_ply(-45.0, 0.5)),
                    (-0.01, 0.015, rotated_ply(20.0, 1.0)),
                    (0.015, 0.02, rotated_ply(75.0, 2.0)),
                ],
            ),
            _ => unreachable!(),
        }
    }

    /// The anisotropic layers of [`aniso_params`] as Poisson-split blocks.
    fn split_params(layers: usize) -> Vec<f64> {
        let p = aniso_params(layers);
        let split: Vec<_> = (0..layers)
            .map(|k| {
                let b = &p[2 + 8 * k..2 + 8 * k + 8];
                let c = [[b[2], b[3], b[4]], [b[3], b[5], b[6]], [b[4], b[6], b[7]]];
                (b[0], b[1], c)
            })
            .collect();
        param_vector_poisson_split(LEN, WIDTH, &split)
    }

    /// Isotropic, anisotropic and Poisson-split kernels with L = 1 and 3, and their parameters.
    fn cases() -> Vec<(GenericBeam2D12Svk, Vec<f64>)> {
        let mut v = Vec::new();
        for layers in [1, 3] {
            v.push((GenericBeam2D12Svk::full(layers), params(layers)));
            v.push((GenericBeam2D12Svk::full_anisotropic(layers), aniso_params(layers)));
            v.push((GenericBeam2D12Svk::poisson_split(layers), split_params(layers)));
        }
        v
    }

    /// Typical force scale (shear stiffness)·A (force per unit strain).
    fn force_scale(kern: &GenericBeam2D12Svk, p: &[f64]) -> f64 {
        let (stride, shear) = match (kern.material(), kern.key().integration) {
            (MaterialKind::SvkIsotropic, _) => (4, 3),
            (_, Integration::PoissonSplit) => (11, 4),
            _ => (8, 7),
        };
        let layers = (p.len() - 2) / stride;
        (0..layers).map(|k| p[2 + stride * k + shear] * p[1] * (p[2 + stride * k + 1] - p[2 + stride * k])).sum()
    }

    fn deformed(rng: &mut Rng) -> [f64; 12] {
        let th = 0.3 + rng.next();
        let mut e = straight_reference([0.1, -0.2], [th.cos(), th.sin()], LEN);
        for v in e.iter_mut() {
            *v += 0.15 * rng.next();
        }
        e
    }

    #[test]
    fn key_and_sizes() {
        let k = GenericBeam2D12Svk::full(3);
        let key = k.key();
        assert_eq!(key.to_string(), "beam2d12-svk-full-L3-prismatic");
        assert_eq!(k.origin(), KernelOrigin::Generic);
        assert_eq!((k.n_coords(), k.n_params()), (12, 14));
        assert_eq!(k.rule(), (5, 3));
        let s = GenericBeam2D12Svk::poisson_split(3);
        assert_eq!(s.key().to_string(), "beam2d12-svk_aniso-poisson_split-L3-prismatic");
        assert_eq!(s.n_params(), split_params(3).len());
        assert_eq!(s.n_params(), KernelKey { ..s.key() }.n_params());
        let a = GenericBeam2D12Svk::full_anisotropic(3);
        assert_eq!(a.key().to_string(), "beam2d12-svk_aniso-full-L3-prismatic");
        assert_eq!(a.key().material, MaterialKind::SvkAnisotropic);
        assert_eq!((a.n_coords(), a.n_params()), (12, 26));
        assert_eq!(a.n_params(), aniso_params(3).len());
    }

    /// The anisotropic path with C = [[λ+2μ, λ, 0], [λ, λ+2μ, 0], [0, 0, μ]] is the isotropic kernel.
    #[test]
    fn anisotropic_with_isotropic_stiffness_equals_isotropic() {
        let mut rng = Rng(0x0BAD_5EED_1234_5678);
        for layers in [1, 3] {
            let p = params(layers);
            let mut ls = Vec::new();
            for k in 0..layers {
                let b = 2 + 4 * k;
                let (lam, mu) = (p[b + 2], p[b + 3]);
                ls.push((p[b], p[b + 1], [lam + 2.0 * mu, lam, 0.0, lam + 2.0 * mu, 0.0, mu]));
            }
            let pa = param_vector_anisotropic(LEN, WIDTH, &ls);
            let (iso, aniso) = (GenericBeam2D12Svk::full(layers), GenericBeam2D12Svk::full_anisotropic(layers));
            for _ in 0..5 {
                let e = deformed(&mut rng);
                let (mut q1, mut k1, mut q2, mut k2) = ([0.0; 12], [0.0; 144], [0.0; 12], [0.0; 144]);
                iso.force_jacobian(&e, &p, &mut q1, &mut k1);
                aniso.force_jacobian(&e, &pa, &mut q2, &mut k2);
                let (sq, sk) = (max_abs(&q1), max_abs(&k1));
                for i in 0..12 {
                    assert!((q1[i] - q2[i]).abs() <= 1e-12 * sq, "L={layers} Q[{i}]: {} vs {}", q1[i], q2[i]);
                }
                for i in 0..144 {
                    assert!((k1[i] - k2[i]).abs() <= 1e-12 * sk, "L={layers} K[{i}]: {} vs {}", k1[i], k2[i]);
                }
                let (u1, u2) = (iso.energy(&e, &p), aniso.energy(&e, &pa));
                assert!((u1 - u2).abs() <= 1e-12 * u1);
            }
        }
        // and through the material module: plane stress and strain isotropic stiffness_3d → planar_stiffness
        for plane in [Plane::Stress, Plane::Strain] {
            let m = crate::material::IsotropicSvk { youngs_modulus: 200.0, poisson_ratio: 0.3, density: 1.0, plane };
            let (lam, mu) = m.planar_lame();
            let u = voigt_upper(&planar_stiffness(&m.stiffness_3d(), plane));
            let pa = param_vector_anisotropic(LEN, WIDTH, &[(-0.02, 0.02, std::array::from_fn(|i| u[i]))]);
            let p = param_vector(LEN, WIDTH, &[(-0.02, 0.02, lam, mu)]);
            let e = deformed(&mut rng);
            let (mut q1, mut q2) = ([0.0; 12], [0.0; 12]);
            GenericBeam2D12Svk::full(1).force(&e, &p, &mut q1);
            GenericBeam2D12Svk::full_anisotropic(1).force(&e, &pa, &mut q2);
            for i in 0..12 {
                assert!((q1[i] - q2[i]).abs() <= 1e-12 * max_abs(&q1), "{plane:?} Q[{i}]");
            }
        }
    }

    /// A rotated ply really is anisotropic in the kernel: shear coupling makes a pure stretch produce a
    /// transverse force, and turning the ply by 180° changes nothing while mirroring the angle does.
    #[test]
    fn rotated_ply_couples_stretch_and_shear() {
        let kern = GenericBeam2D12Svk::full_anisotropic(1);
        let p = |th: f64| param_vector_anisotropic(LEN, WIDTH, &[(-0.02, 0.02, rotated_ply(th, 1.0))]);
        let mut e = straight_reference([0.0, 0.0], [1.0, 0.0], LEN);
        // uniform stretch along x: E11 only
        let eps = 0.01;
        e[6] *= 1.0 + eps;
        e[2] = 1.0 + eps;
        e[8] = 1.0 + eps;
        let force = |pp: &[f64]| {
            let mut q = [0.0; 12];
            kern.force(&e, pp, &mut q);
            q
        };
        let (q0, q30, q210, qm30) = (force(&p(0.0)), force(&p(30.0)), force(&p(210.0)), force(&p(-30.0)));
        let s = max_abs(&q30);
        // at 0° no shear stress: the r_y blocks see no x-component
        assert!(q0[4].abs() <= 1e-12 * max_abs(&q0) && q0[10].abs() <= 1e-12 * max_abs(&q0));
        // at 30° S12 = C16 E11 ≠ 0 loads the r_y blocks along x
        assert!(q30[4].abs() > 1e-3 * s);
        for i in 0..12 {
            assert!((q30[i] - q210[i]).abs() <= 1e-12 * s);
        }
        assert!((q30[4] + qm30[4]).abs() <= 1e-12 * s);
    }

    /// Jacobian vs central differences of the force, force vs central differences of the energy (tolerances in
    /// [`checks`](crate::kernel::generic::checks)).
    #[test]
    fn jacobian_and_force_match_finite_differences() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        for (kern, p) in cases() {
            let label = kern.key().to_string();
            for _ in 0..5 {
                let e = deformed(&mut rng);
                assert_jacobian_matches_fd(&kern, &e, &p, &label);
                assert_force_is_energy_gradient(&kern, |x| kern.energy(x, &p), &e, &p, &label);
            }
        }
    }

    #[test]
    fn rigid_body_motion_gives_zero_force() {
        for (kern, p) in cases() {
            let layers = kern.key();
            let fs = force_scale(&kern, &p);
            let th0 = 0.7f64;
            let e0 = straight_reference([0.3, 0.4], [th0.cos(), th0.sin()], LEN);
            for &(th, d) in &[(0.0, [0.0, 0.0]), (0.0, [1.3, -2.1]), (2.345, [0.0, 0.0]), (-1.1, [5.0, 3.0])] {
                let (c, s) = (f64::cos(th), f64::sin(th));
                let mut e = [0.0; 12];
                for k in 0..6 {
                    let (x, y) = (e0[2 * k], e0[2 * k + 1]);
                    let pos = k == 0 || k == 3;
                    let (tx, ty) = if pos { (d[0], d[1]) } else { (0.0, 0.0) };
                    e[2 * k] = c * x - s * y + tx;
                    e[2 * k + 1] = s * x + c * y + ty;
                }
                let (mut q, mut k) = ([0.0; 12], [0.0; 144]);
                kern.force_jacobian(&e, &p, &mut q, &mut k);
                assert!(max_abs(&q) <= 1e-9 * fs, "{layers} th={th}: |Q| = {:e}", max_abs(&q));
                assert!(kern.energy(&e, &p).abs() <= 1e-18 * fs);
            }
        }
    }

    /// Uniform axial stretch with r_y unchanged (E11 = ε + ε²/2, E22 = E12 = 0): the axial force at B is
    /// N = (1 + ε) S11 A with S11 = (λ̄ + 2μ) E11, and A = width·h. Hand values for E = 200, ν = 0.3, ε = 0.01:
    /// plane strain λ + 2μ = E(1 − ν)/((1 + ν)(1 − 2ν)) = 269.2307…, plane stress λ* + 2μ = E/(1 − ν²) = 219.7802….
    #[test]
    fn uniform_axial_stretch() {
        use crate::material::{IsotropicSvk, Plane};
        let eps = 0.01;
        let e11 = eps + 0.5 * eps * eps;
        for (plane, modulus) in [(Plane::Strain, 200.0 * 0.7 / (1.3 * 0.4)), (Plane::Stress, 200.0 / (1.0 - 0.09))] {
            let m = IsotropicSvk { youngs_modulus: 200.0, poisson_ratio: 0.3, density: 1.0, plane };
            let (lam, mu) = m.planar_lame();
            assert!((lam + 2.0 * mu - modulus).abs() < 1e-12 * modulus);
            // one layer and the same material split into three layers around an off-centre line
            for layers in
                [vec![(-0.02, 0.02, lam, mu)], vec![(-0.01, 0.0, lam, mu), (0.0, 0.01, lam, mu), (0.01, 0.03, lam, mu)]]
            {
                let kern = GenericBeam2D12Svk::full(layers.len());
                let p = param_vector(LEN, WIDTH, &layers);
                let area = WIDTH * (layers.last().unwrap().1 - layers[0].0);
                let th = 0.4f64;
                let (t, n) = ([th.cos(), th.sin()], [-th.sin(), th.cos()]);
                let mut e = straight_reference([0.2, 0.1], t, LEN);
                e[6] = e[0] + (1.0 + eps) * LEN * t[0];
                e[7] = e[1] + (1.0 + eps) * LEN * t[1];
                for k in [1, 4] {
                    e[2 * k] = (1.0 + eps) * t[0];
                    e[2 * k + 1] = (1.0 + eps) * t[1];
                }
                let mut q = [0.0; 12];
                kern.force(&e, &p, &mut q);
                let nb = (1.0 + eps) * modulus * e11 * area;
                let qb = q[6] * t[0] + q[7] * t[1];
                assert!((qb - nb).abs() < 1e-12 * nb, "{plane:?}: {qb} vs {nb}");
                assert!((q[6] * n[0] + q[7] * n[1]).abs() < 1e-12 * nb);
                assert!((q[0] + q[6]).abs() < 1e-12 * nb && (q[1] + q[7]).abs() < 1e-12 * nb);
                // energy = S11 E11 / 2 · V
                let u = 0.5 * modulus * e11 * e11 * area * LEN;
                assert!((kern.energy(&e, &p) - u).abs() < 1e-12 * u);
            }
        }
    }

    /// The Poisson split against `full` on the same plies: equal when the stiffness is diagonal (ν = 0: Dv = 0),
    /// equal for strain states constant through the thickness (D0 + Dv = C; uniform stretch along x, thickness
    /// stretch, shear — the split's Dv point sits at y = 0 with the layer's weight), and softer in bending when
    /// ν ≠ 0. One centred layer and three layers around an off-centre reference line.
    #[test]
    fn poisson_split_against_full() {
        let close = |a: &[f64], b: &[f64], what: &str| {
            let s = max_abs(a).max(max_abs(b));
            for i in 0..a.len() {
                assert!((a[i] - b[i]).abs() <= 1e-12 * s, "{what} [{i}]: {} vs {}", a[i], b[i]);
            }
        };
        let run = |kern: &GenericBeam2D12Svk, e: &[f64; 12], p: &[f64]| {
            let (mut q, mut k) = ([0.0; 12], [0.0; 144]);
            kern.force_jacobian(e, p, &mut q, &mut k);
            (q, k)
        };
        let iso = |nu: f64| {
            let m = crate::material::IsotropicSvk {
                youngs_modulus: 200.0,
                poisson_ratio: nu,
                density: 1.0,
                plane: Plane::Stress,
            };
            m.planar_voigt_stiffness()
        };
        for bounds in [vec![(-0.02, 0.02)], vec![(-0.01, 0.0), (0.0, 0.012), (0.012, 0.03)]] {
            let layers = bounds.len();
            let (full, split) =
                (GenericBeam2D12Svk::full_anisotropic(layers), GenericBeam2D12Svk::poisson_split(layers));
            for nu in [0.0, 0.3] {
                let c = iso(nu);
                let upper: [f64; 6] = std::array::from_fn(|i| voigt_upper(&c)[i]);
                let pf = param_vector_anisotropic(
                    LEN,
                    WIDTH,
                    &bounds.iter().map(|&(b, t)| (b, t, upper)).collect::<Vec<_>>(),
                );
                let ps =
                    param_vector_poisson_split(LEN, WIDTH, &bounds.iter().map(|&(b, t)| (b, t, c)).collect::<Vec<_>>());
                // Uniform states: stretch along x by 1 + a, thickness stretch by 1 + b, shear r_y += s r_x.
                for (a, b, sh) in [(0.01, 0.0, 0.0), (0.0, 0.02, 0.0), (0.0, 0.0, 0.015), (0.01, -0.004, 0.01)] {
                    let mut e = straight_reference([0.0, 0.0], [1.0, 0.0], LEN);
                    for node in 0..2 {
                        e[6 * node] *= 1.0 + a;
                        e[6 * node + 2] = 1.0 + a;
                        e[6 * node + 4] = sh;
                        e[6 * node + 5] = 1.0 + b;
                    }
                    // The force too for the centred layer. (K differs: it also answers perturbations that vary
                    // through the thickness; off-centre layers differ in the first moment of the Poisson stress,
                    // ∫ y Dv ε dy, which the split moves to y = 0 — the tension–bending coupling then is
                    // ∫ y D0 dy, the σ22 = 0 one of laminate theory.)
                    if layers == 1 {
                        let ((qf, _), (qs, _)) = (run(&full, &e, &pf), run(&split, &e, &ps));
                        close(&qf, &qs, &format!("ν {nu} uniform ({a}, {b}, {sh}) Q"));
                    }
                    let (uf, us) = (full.energy(&e, &pf), split.energy(&e, &ps));
                    assert!((uf - us).abs() <= 1e-12 * uf, "L{layers} ν {nu} uniform energy {uf} vs {us}");
                }
                // Bending and shear (r_y turned apart at the ends): equal at ν = 0, softer with ν ≠ 0.
                let mut e = straight_reference([0.0, 0.0], [1.0, 0.0], LEN);
                e[4] = -0.05;
                e[10] = 0.05;
                let (uf, us) = (full.energy(&e, &pf), split.energy(&e, &ps));
                if nu == 0.0 {
                    close(&run(&full, &e, &pf).0, &run(&split, &e, &ps).0, "ν = 0 bending Q");
                    assert!((uf - us).abs() <= 1e-12 * uf);
                } else {
                    // The y-linear E11 sees D0_11 = E < C11 = E/(1 − ν²) (the beam validation measures it).
                    assert!(us < (1.0 - 1e-4) * uf, "L{layers}: split {us} vs full {uf}");
                }
            }
        }
        // The split block is [D0 diagonal, Dv upper] with D0 + Dv = C.
        let c = iso(0.3);
        let b = split_block(&c);
        assert_eq!(b.len(), 9);
        assert!((b[0] - 200.0).abs() < 1e-12 * 200.0, "plane stress D0_11 = E: {}", b[0]);
        assert!((b[0] + b[3] - c[0][0]).abs() < 1e-12 * c[0][0] && (b[4] - c[0][1]).abs() < 1e-12 * c[0][0]);
    }

    /// "Full" is exact: a rule with more points gives the same force and Jacobian to round-off.
    #[test]
    fn full_rule_is_exact() {
        let mut rng = Rng(0x1234_5678_9ABC_DEF1);
        for layers in [1, 3] {
            let p = params(layers);
            let full = GenericBeam2D12Svk::full(layers);
            let more = GenericBeam2D12Svk::with_rule(layers, Integration::Full, 8, 5);
            let e = deformed(&mut rng);
            let (mut q1, mut k1, mut q2, mut k2) = ([0.0; 12], [0.0; 144], [0.0; 12], [0.0; 144]);
            full.force_jacobian(&e, &p, &mut q1, &mut k1);
            more.force_jacobian(&e, &p, &mut q2, &mut k2);
            let (sq, sk) = (max_abs(&q1), max_abs(&k1));
            for i in 0..12 {
                assert!((q1[i] - q2[i]).abs() < 1e-12 * sq);
            }
            for i in 0..144 {
                assert!((k1[i] - k2[i]).abs() < 1e-12 * sk);
            }
            // and a rule one short along ξ is not
            let less = GenericBeam2D12Svk::with_rule(layers, Integration::Full, 4, 3);
            assert!((less.energy(&e, &p) - full.energy(&e, &p)).abs() > 1e-10 * full.energy(&e, &p));
        }
    }
}
