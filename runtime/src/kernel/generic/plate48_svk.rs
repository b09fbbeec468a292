//! Generic Plate48 kernel with St. Venant–Kirchhoff layers (isotropic, anisotropic, Poisson split) on a
//! prismatic reference: the correctness reference and the benchmark baseline for the generated Plate48 kernels.
//!
//! # Rule
//!
//! In-plane 4 × 4 Gauss points on [0, 1]² (ξ-major, then η). Per in-plane point, per layer k (bottom to top)
//! with z_m = (z_bot + z_top)/2, h/2 = (z_top − z_bot)/2:
//!
//! - `Full`: 2 Gauss points z = z_m ± (h/2)/√3, weight a b w_ξ w_η (h/2), stiffness C of the layer;
//! - `PoissonSplit`: the same 2 points with D0, plus one point at the element mid-surface z = 0 (the laminate
//!   mid-surface, not the layer's z_m) with weight a b w_ξ w_η h and the layer's Dv.
//!
//! At every point S = D ε (ε = [E11, E22, E33, 2E23, 2E13, 2E12], E = ½(FᵀF − I)), energy density ½ ε·D ε.
//!
//! # Evaluation (why it is cheap)
//!
//! With Sₖ = Pₖ(x, y) + z Bₖ(x, y) (P for the r, r_x, r_y multipliers, B the bilinear weight of r_z), the
//! deformation gradient at an in-plane point is F(z) = [a₁ + z b₁, a₂ + z b₂, f₃] with the five vectors
//! g = (a₁, a₂, b₁, b₂, f₃) = Λ e, a₁ = Σ ∂ₓPₖ eₖ, a₂ = Σ ∂ᵧPₖ eₖ, b₁ = Σ ∂ₓBᵢ r_z,i, b₂ = Σ ∂ᵧBᵢ r_z,i,
//! f₃ = Σ Bᵢ r_z,i. All thickness points of all layers of one in-plane point are first accumulated into
//! ∂W/∂g (5 × 3) and ∂²W/∂g² (15 × 15) with W = Σ w ψ(F(z)), ∂ψ/∂F = F S and
//! ∂²ψ/∂F_ia∂F_jc = δᵢⱼ S_ac + Σ_bd F_ib C_badc F_jd; then Q̄ₖ += Σ_α Λ_αk ∂W/∂g_α and
//! Kₖₗ += Σ_αβ Λ_αk Λ_βl ∂²W/∂g_α∂g_β (3 × 3 blocks; Λ has 2 entries per P column and 3 per B column). The
//! element-sized work per in-plane point is thus independent of the layer count. The normalised shape tables
//! are built at construction; a, b and the layer data are runtime parameters read per call; no heap
//! allocation per call.
//!
//! # General geometry
//!
//! [`Geometry::General`]: the same points, weights and layer blocks followed by e0 (48 values). J0 varies
//! through the thickness of a curved shell, so the g-vector shortcut (which needs F linear in z) does not hold:
//! every point is evaluated on its own, G (16 × 3, from [`plate48::shape_dx`] etc.) mapped to the local frame of
//! the reference and w scaled by det J0 ([`general`](super::general)), through the per-point 3D update the BE24
//! kernel uses. The energy of both geometries is computed that way.

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::beam3d24_svk::{General, energy_density, point as solid_point};
use super::general::{Curved, PointMap, Prismatic};
use crate::element::plate48::{self, N_COORDS};
use crate::kernel::{ElementKernel, ElementKind, Geometry, Integration, KernelKey, KernelOrigin, MaterialKind};
use crate::quadrature::GaussRule;

/// Normalised shape data at one in-plane point (see [`plate48::normalized`]).
#[derive(Clone, Copy, Debug)]
struct InPlanePoint {
    xi: f64,
    eta: f64,
    /// w_ξ w_η on [0, 1]².
    w: f64,
    n: [[f64; 12]; 4],
}

/// Material of one integration point: a full 6×6 Voigt stiffness.
type Voigt = [[f64; 6]; 6];

/// Voigt index of the tensor pair (i, j) in [11, 22, 33, 23, 13, 12].
const VOIGT: [[usize; 3]; 3] = [[0, 5, 4], [5, 1, 3], [4, 3, 2]];

/// Index of each g vector: a₁, a₂, b₁, b₂, f₃.
const A1: usize = 0;
const A2: usize = 1;
const B1: usize = 2;
const B2: usize = 3;
const F3: usize = 4;

/// Reference kernel for Plate48 with L SVK layers (any L ≥ 1).
///
/// Parameters: p = [a, b, per layer z_bot, z_top, material block], see [`plate48`](crate::element::plate48).
#[derive(Clone, Debug)]
pub struct GenericPlate48Svk {
    layers: usize,
    material: MaterialKind,
    integration: Integration,
    geometry: Geometry,
    inplane: Vec<InPlanePoint>,
    /// Through-thickness rule of the full part on [−1, 1].
    thick: Vec<(f64, f64)>,
}

/// One layer's data read from p.
struct LayerData {
    zb: f64,
    zt: f64,
    full: Voigt,
    /// Dv of `PoissonSplit` (evaluated at the mid-surface z = 0).
    mid: Option<Voigt>,
}

impl GenericPlate48Svk {
    /// The kernel for `material` × `integration` with `layers` layers; `None` for combinations without a
    /// parameter layout (`PoissonSplit` takes `SvkAnisotropic` blocks only).
    pub fn new(layers: usize, material: MaterialKind, integration: Integration) -> Option<Self> {
        if matches!((material, integration), (MaterialKind::SvkIsotropic, Integration::PoissonSplit)) {
            return None;
        }
        Some(Self::with_rule(layers, material, integration, plate48::INPLANE_POINTS, plate48::THICKNESS_POINTS))
    }

    /// `Full` isotropic kernel ([λ, μ] per layer).
    pub fn isotropic(layers: usize) -> Self {
        Self::with_rule(
            layers,
            MaterialKind::SvkIsotropic,
            Integration::Full,
            plate48::INPLANE_POINTS,
            plate48::THICKNESS_POINTS,
        )
    }

    /// Any tensor rule: `n_inplane` × `n_inplane` in-plane and `n_thick` per layer for the full part (the
    /// reported key is unchanged; used by tests to compare against richer rules). A `PoissonSplit` kernel
    /// always puts Dv at one point per layer at z = 0.
    pub fn with_rule(
        layers: usize,
        material: MaterialKind,
        integration: Integration,
        n_inplane: usize,
        n_thick: usize,
    ) -> Self {
        let r = GaussRule::legendre_on(n_inplane, 0.0, 1.0);
        let mut inplane = Vec::with_capacity(n_inplane * n_inplane);
        for (&xi, &wx) in r.points.iter().zip(&r.weights) {
            for (&eta, &wy) in r.points.iter().zip(&r.weights) {
                inplane.push(InPlanePoint { xi, eta, w: wx * wy, n: plate48::normalized(xi, eta) });
            }
        }
        let rz = GaussRule::legendre(n_thick);
        let thick = rz.points.iter().copied().zip(rz.weights.iter().copied()).collect();
        GenericPlate48Svk { layers, material, integration, geometry: Geometry::Prismatic, inplane, thick }
    }

    /// The same kernel on another reference geometry (`General` appends e0 to the parameters).
    pub fn with_geometry(mut self, geometry: Geometry) -> Self {
        self.geometry = geometry;
        self
    }

    /// Parameters of the prismatic layout (before e0 of a general kernel).
    fn prismatic_params(&self) -> usize {
        plate48::n_params(self.layer_params(), self.layers)
    }

    /// Per-layer parameter count of this kernel's layout.
    fn layer_params(&self) -> usize {
        match (self.material, self.integration) {
            (MaterialKind::SvkIsotropic, _) => plate48::ISO_LAYER_PARAMS,
            (MaterialKind::SvkAnisotropic, Integration::Full) => plate48::ANISO_LAYER_PARAMS,
            (MaterialKind::SvkAnisotropic, Integration::PoissonSplit) => plate48::SPLIT_LAYER_PARAMS,
            _ => plate48::ANISO_LAYER_PARAMS,
        }
    }

    /// Layer `k` from p; missing parameters read as NaN (never a panic).
    #[inline(always)]
    fn layer(&self, p: &[f64], k: usize) -> LayerData {
        let base = crate::kernel::HEAD_PARAMS + self.layer_params() * k;
        let par = |i: usize| p.get(base + i).copied().unwrap_or(f64::NAN);
        let (zb, zt) = (par(0), par(1));
        let tail = p.get(base + 2..).unwrap_or(&[]);
        match (self.material, self.integration) {
            (MaterialKind::SvkIsotropic, _) => {
                let (lam, mu) = (par(2), par(3));
                let mut c = [[0.0; 6]; 6];
                for i in 0..3 {
                    for j in 0..3 {
                        c[i][j] = lam;
                    }
                    c[i][i] = lam + 2.0 * mu;
                    c[i + 3][i + 3] = mu;
                }
                LayerData { zb, zt, full: c, mid: None }
            }
            (MaterialKind::SvkAnisotropic, Integration::Full) => {
                LayerData { zb, zt, full: plate48::from_voigt_upper(tail), mid: None }
            }
            (MaterialKind::SvkAnisotropic, Integration::PoissonSplit) => LayerData {
                zb,
                zt,
                full: plate48::from_voigt_upper(tail),
                mid: Some(plate48::from_voigt_upper(tail.get(21..).unwrap_or(&[]))),
            },
            _ => LayerData { zb, zt, full: [[f64::NAN; 6]; 6], mid: None },
        }
    }

    /// Calls `f(ξ, η, z, w, D)` at every integration point in kernel order (in-plane point, layer, thickness;
    /// the Dv point of a split layer after its two full points).
    fn for_points(&self, p: &[f64], mut f: impl FnMut(f64, f64, f64, f64, &Voigt)) {
        let par = |i: usize| p.get(i).copied().unwrap_or(f64::NAN);
        let ab = par(0) * par(1);
        for ip in &self.inplane {
            for k in 0..self.layers {
                let layer = self.layer(p, k);
                let (zm, hh) = (0.5 * (layer.zb + layer.zt), 0.5 * (layer.zt - layer.zb));
                for &(zeta, wz) in &self.thick {
                    f(ip.xi, ip.eta, zm + hh * zeta, ab * ip.w * hh * wz, &layer.full);
                }
                if let Some(dv) = &layer.mid {
                    f(ip.xi, ip.eta, 0.0, ab * ip.w * 2.0 * hh, dv);
                }
            }
        }
    }

    /// Strain energy U = Σ w ½ ε·D ε over the kernel's rule, computed point by point from the element's shape
    /// functions (independently of the prismatic force path; Q = ∂U/∂e).
    pub fn energy(&self, e: &[f64], p: &[f64]) -> f64 {
        match self.geometry {
            Geometry::Prismatic => self.energy_mapped(e, p, &Prismatic),
            Geometry::General => self.energy_mapped(e, p, &Curved::<3, 16>::from_params(p, self.prismatic_params())),
        }
    }

    fn energy_mapped(&self, e: &[f64], p: &[f64], map: &impl PointMap<3, 16>) -> f64 {
        let (a, b) = (p.first().copied().unwrap_or(f64::NAN), p.get(1).copied().unwrap_or(f64::NAN));
        let en = load_nodal(e);
        let mut u = 0.0;
        self.for_points(p, |xi, eta, z, w, d| {
            let mut g = shape_gradients(xi, eta, z, a, b);
            let det = map.map(&mut g);
            u += w * det * energy_density(&(en * g), &General { c: *d });
        });
        u
    }

    /// General geometry: Q̄ (3 × 16) and, if `JAC`, the upper triangle of K (row-major 48 × 48), point by point.
    fn evaluate_general<const JAC: bool>(&self, e: &[f64], p: &[f64], q: &mut SMatrix<f64, 3, 16>, kk: &mut [f64]) {
        let (a, b) = (p.first().copied().unwrap_or(f64::NAN), p.get(1).copied().unwrap_or(f64::NAN));
        let map = Curved::<3, 16>::from_params(p, self.prismatic_params());
        let en = load_nodal(e);
        self.for_points(p, |xi, eta, z, w, d| {
            let mut g = shape_gradients(xi, eta, z, a, b);
            let det = map.map(&mut g);
            solid_point::<JAC, General, 16, N_COORDS>(&en, &g, w * det, &General { c: *d }, q, kk);
        });
    }

    /// Q̄ (block k = shape k) and, if `JAC`, the full 48×48 K row-major (upper blocks computed, then mirrored).
    #[inline(always)]
    fn evaluate<const JAC: bool>(&self, e: &[f64], p: &[f64], q: &mut [Vector3<f64>; 16], kk: &mut [f64]) {
        debug_assert_eq!(e.len(), N_COORDS);
        let par = |i: usize| p.get(i).copied().unwrap_or(f64::NAN);
        let (a, b) = (par(0), par(1));
        let (ia, ib, ab) = (1.0 / a, 1.0 / b, a * b);
        let node_vec = |k: usize| {
            Vector3::new(
                e.get(3 * k).copied().unwrap_or(f64::NAN),
                e.get(3 * k + 1).copied().unwrap_or(f64::NAN),
                e.get(3 * k + 2).copied().unwrap_or(f64::NAN),
            )
        };
        let ev: [Vector3<f64>; 16] = std::array::from_fn(node_vec);
        // Λ per shape: (g index, coefficient), up to 3 entries.
        let mut lam = [[(0usize, 0.0f64); 3]; 16];
        let mut nlam = [0usize; 16];
        for ip in &self.inplane {
            // Physical-coordinate coefficients at this point.
            for i in 0..4 {
                let v = &ip.n[i];
                lam[4 * i] = [(A1, v[4] * ia), (A2, v[5] * ib), (0, 0.0)];
                lam[4 * i + 1] = [(A1, v[6]), (A2, a * ib * v[7]), (0, 0.0)];
                lam[4 * i + 2] = [(A1, b * ia * v[8]), (A2, v[9]), (0, 0.0)];
                lam[4 * i + 3] = [(B1, v[10] * ia), (B2, v[11] * ib), (F3, v[3])];
                nlam[4 * i] = 2;
                nlam[4 * i + 1] = 2;
                nlam[4 * i + 2] = 2;
                nlam[4 * i + 3] = 3;
            }
            let mut g = [Vector3::zeros(); 5];
            for k in 0..16 {
                for &(alpha, c) in &lam[k][..nlam[k]] {
                    g[alpha] += ev[k] * c;
                }
            }
            // Accumulate ∂W/∂g and ∂²W/∂g² over all thickness points of all layers.
            let mut dw = [Vector3::<f64>::zeros(); 5];
            let mut hw = [[Matrix3::<f64>::zeros(); 5]; 5];
            for k in 0..self.layers {
                let layer = self.layer(p, k);
                let (zm, hh) = (0.5 * (layer.zb + layer.zt), 0.5 * (layer.zt - layer.zb));
                for &(zeta, wz) in &self.thick {
                    let z = zm + hh * zeta;
                    point::<JAC>(&g, z, ab * ip.w * hh * wz, &layer.full, &mut dw, &mut hw);
                }
                if let Some(dv) = &layer.mid {
                    point::<JAC>(&g, 0.0, ab * ip.w * 2.0 * hh, dv, &mut dw, &mut hw);
                }
            }
            for k in 0..16 {
                for &(alpha, c) in &lam[k][..nlam[k]] {
                    q[k] += dw[alpha] * c;
                }
            }
            if JAC {
                // T_kβ = Σ_α Λ_αk H_αβ, then K_kl = Σ_β T_kβ Λ_βl for l ≥ k.
                for k in 0..16 {
                    let mut t = [Matrix3::<f64>::zeros(); 5];
                    for &(alpha, c) in &lam[k][..nlam[k]] {
                        for (tb, h) in t.iter_mut().zip(&hw[alpha]) {
                            *tb += h * c;
                        }
                    }
                    for l in k..16 {
                        let mut blk = Matrix3::<f64>::zeros();
                        for &(beta, c) in &lam[l][..nlam[l]] {
                            blk += t[beta] * c;
                        }
                        for i in 0..3 {
                            let row = &mut kk[(3 * k + i) * 48 + 3 * l..(3 * k + i) * 48 + 3 * l + 3];
                            for (j, x) in row.iter_mut().enumerate() {
                                *x += blk[(i, j)];
                            }
                        }
                    }
                }
            }
        }
        if JAC {
            for r in 0..48 {
                for c in 0..r {
                    kk[r * 48 + c] = kk[c * 48 + r];
                }
            }
        }
    }
}

/// One integration point at height z with weight w and stiffness d: adds w ∂ψ/∂g to `dw` and (if `JAC`)
/// w ∂²ψ/∂g² to `hw`.
#[inline(always)]
fn point<const JAC: bool>(
    g: &[Vector3<f64>; 5],
    z: f64,
    w: f64,
    d: &Voigt,
    dw: &mut [Vector3<f64>; 5],
    hw: &mut [[Matrix3<f64>; 5]; 5],
) {
    let cols = [g[A1] + g[B1] * z, g[A2] + g[B2] * z, g[F3]];
    let f = Matrix3::from_columns(&cols);
    let eps = voigt_strain(&f);
    let sv = mul6(d, &eps);
    let s = Matrix3::new(sv[0], sv[5], sv[4], sv[5], sv[1], sv[3], sv[4], sv[3], sv[2]);
    let pk = f * s; // first Piola–Kirchhoff, ∂ψ/∂F
    let (p0, p1, p2) = (pk.column(0).into_owned(), pk.column(1).into_owned(), pk.column(2).into_owned());
    dw[A1] += p0 * w;
    dw[B1] += p0 * (w * z);
    dw[A2] += p1 * w;
    dw[B2] += p1 * (w * z);
    dw[F3] += p2 * w;
    if !JAC {
        return;
    }
    // Column c of F ↦ (g index of its constant part, g index of its z part).
    const MAP: [(usize, Option<usize>); 3] = [(A1, Some(B1)), (A2, Some(B2)), (F3, None)];
    let ft = f.transpose();
    for ca in 0..3 {
        for cc in ca..3 {
            // M_bd = C_{b ca d cc}
            let m = Matrix3::from_fn(|bb, dd| d[VOIGT[bb][ca]][VOIGT[dd][cc]]);
            let mut h = f * m * ft;
            h[(0, 0)] += s[(ca, cc)];
            h[(1, 1)] += s[(ca, cc)];
            h[(2, 2)] += s[(ca, cc)];
            let (ra, za) = MAP[ca];
            let (rc, zc) = MAP[cc];
            let mut add = |x: usize, y: usize, factor: f64| {
                let hf = h * (w * factor);
                hw[x][y] += hf;
                if ca != cc {
                    hw[y][x] += hf.transpose();
                }
            };
            add(ra, rc, 1.0);
            if let Some(zc) = zc {
                add(ra, zc, z);
            }
            if let Some(za) = za {
                add(za, rc, z);
                if let Some(zc) = zc {
                    add(za, zc, z * z);
                }
            }
        }
    }
}

use super::beam3d24_svk::voigt_strain;

/// The parametric shape-gradient table [∂Sₖ/∂x, ∂Sₖ/∂y, ∂Sₖ/∂z] (16 × 3) at (ξ, η, z).
fn shape_gradients(xi: f64, eta: f64, z: f64, a: f64, b: f64) -> SMatrix<f64, 16, 3> {
    let (dx, dy, dz) =
        (plate48::shape_dx(xi, eta, z, a, b), plate48::shape_dy(xi, eta, z, a, b), plate48::shape_dz(xi, eta));
    SMatrix::from_fn(|k, c| match c {
        0 => dx[k],
        1 => dy[k],
        _ => dz[k],
    })
}

/// e (48 entries) as the 3 × 16 matrix of coordinate blocks; missing entries read as NaN.
fn load_nodal(e: &[f64]) -> SMatrix<f64, 3, 16> {
    SMatrix::from_fn(|i, k| e.get(3 * k + i).copied().unwrap_or(f64::NAN))
}

#[inline(always)]
fn mul6(d: &Voigt, v: &[f64; 6]) -> [f64; 6] {
    std::array::from_fn(|i| (0..6).map(|j| d[i][j] * v[j]).sum())
}

/// Writes Q̄ into q in element order (q[3k + i] = Q̄ₖ,ᵢ); never panics on a short slice.
fn store_force(qn: &[Vector3<f64>; 16], q: &mut [f64]) {
    debug_assert_eq!(q.len(), N_COORDS);
    for (dst, src) in q.iter_mut().zip(qn.iter().flat_map(|v| v.iter())) {
        *dst = *src;
    }
}

impl ElementKernel for GenericPlate48Svk {
    fn key(&self) -> KernelKey {
        KernelKey {
            element: ElementKind::Plate48,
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
        if self.geometry == Geometry::General {
            let mut qn = SMatrix::<f64, 3, 16>::zeros();
            self.evaluate_general::<false>(e, p, &mut qn, &mut []);
            q.iter_mut().zip(qn.as_slice()).for_each(|(dst, src)| *dst = *src);
            return;
        }
        let mut qn = [Vector3::zeros(); 16];
        self.evaluate::<false>(e, p, &mut qn, &mut []);
        store_force(&qn, q);
    }

    fn force_jacobian(&self, e: &[f64], p: &[f64], q: &mut [f64], k: &mut [f64]) {
        let mut qn = [Vector3::zeros(); 16];
        if k.len() < N_COORDS * N_COORDS {
            // Malformed call: report non-finite values instead of panicking.
            q.iter_mut().for_each(|x| *x = f64::NAN);
            k.iter_mut().for_each(|x| *x = f64::NAN);
            return;
        }
        k.iter_mut().for_each(|x| *x = 0.0);
        if self.geometry == Geometry::General {
            let mut qg = SMatrix::<f64, 3, 16>::zeros();
            self.evaluate_general::<true>(e, p, &mut qg, k);
            q.iter_mut().zip(qg.as_slice()).for_each(|(dst, src)| *dst = *src);
            for r in 0..N_COORDS {
                for c in 0..r {
                    k[r * N_COORDS + c] = k[c * N_COORDS + r];
                }
            }
            return;
        }
        self.evaluate::<true>(e, p, &mut qn, k);
        store_force(&qn, q);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::plate48::{
        anisotropic_params, diagonal_split, isotropic_params, placed_reference, plane_stress_split, split_params,
    };
    use crate::kernel::generic::checks::{Rng, assert_force_is_energy_gradient, assert_jacobian_matches_fd, max_abs};
    use crate::material::OrthotropicPly;

    const A: f64 = 0.6;
    const B: f64 = 0.4;

    fn ply(angle: f64) -> [[f64; 6]; 6] {
        OrthotropicPly {
            youngs_modulus: [140.0, 10.0, 9.0],
            poisson_ratio: [0.3, 0.28, 0.4],
            shear_modulus: [5.0, 4.5, 3.5],
            density: 1.0,
        }
        .element_stiffness(2, angle)
    }

    /// Kernels under test with their parameters: isotropic L = 1 and 3, anisotropic L = 3, both splits L = 2.
    fn cases() -> Vec<(GenericPlate48Svk, Vec<f64>)> {
        let iso3 = [(-0.03, -0.01, 40.0, 12.0), (-0.01, 0.015, 115.0, 77.0), (0.015, 0.02, 300.0, 150.0)];
        let bounds = [(-0.03, -0.01), (-0.01, 0.015), (0.015, 0.02)];
        let angles = [0.0, 35.0, 90.0];
        let aniso: Vec<_> = bounds.iter().zip(angles).map(|(&(b, t), ang)| (b, t, ply(ang))).collect();
        let split: Vec<_> = [(-0.02, 0.0, 20.0), (0.0, 0.025, -60.0)]
            .iter()
            .map(|&(b, t, ang)| {
                let (d0, dv) = plane_stress_split(&ply(ang));
                (b, t, d0, dv)
            })
            .collect();
        let diag: Vec<_> = [(-0.02, 0.01, 10.0)]
            .iter()
            .map(|&(b, t, ang)| {
                let (d0, dv) = diagonal_split(&ply(ang));
                (b, t, d0, dv)
            })
            .collect();
        vec![
            (GenericPlate48Svk::isotropic(1), isotropic_params(A, B, &[(-0.02, 0.02, 115.0, 77.0)])),
            (GenericPlate48Svk::isotropic(3), isotropic_params(A, B, &iso3)),
            (
                GenericPlate48Svk::new(3, MaterialKind::SvkAnisotropic, Integration::Full).unwrap(),
                anisotropic_params(A, B, &aniso),
            ),
            (
                GenericPlate48Svk::new(2, MaterialKind::SvkAnisotropic, Integration::PoissonSplit).unwrap(),
                split_params(A, B, &split),
            ),
            (
                GenericPlate48Svk::new(1, MaterialKind::SvkAnisotropic, Integration::PoissonSplit).unwrap(),
                split_params(A, B, &diag),
            ),
        ]
    }

    fn rotation(rng: &mut Rng) -> [[f64; 3]; 3] {
        // Rodrigues rotation about a random axis
        let mut u = [rng.next(), rng.next(), rng.next() + 0.1];
        let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
        u.iter_mut().for_each(|x| *x /= n);
        let th = 3.0 * rng.next();
        let (c, s) = (th.cos(), th.sin());
        std::array::from_fn(|i| {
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
                c * if i == j { 1.0 } else { 0.0 } + s * cross + (1.0 - c) * u[i] * u[j]
            })
        })
    }

    fn deformed(rng: &mut Rng) -> [f64; 48] {
        let r = rotation(rng);
        let mut e = placed_reference([0.1, -0.2, 0.3], r, A, B);
        for v in e.iter_mut() {
            *v += 0.1 * rng.next();
        }
        e
    }

    #[test]
    fn keys_and_sizes() {
        let k = GenericPlate48Svk::isotropic(3);
        assert_eq!(k.key().to_string(), "plate48-svk-full-L3-prismatic");
        assert_eq!((k.n_coords(), k.n_params()), (48, 14));
        let k = GenericPlate48Svk::new(2, MaterialKind::SvkAnisotropic, Integration::Full).unwrap();
        assert_eq!(k.n_params(), 2 + 46);
        let k = GenericPlate48Svk::new(2, MaterialKind::SvkAnisotropic, Integration::PoissonSplit).unwrap();
        assert_eq!(k.key().to_string(), "plate48-svk_aniso-poisson_split-L2-prismatic");
        assert_eq!(k.n_params(), 2 + 88);
        assert!(GenericPlate48Svk::new(1, MaterialKind::SvkIsotropic, Integration::PoissonSplit).is_none());
    }

    /// Jacobian vs central differences of the force (and symmetric), force vs central differences of the energy
    /// (tolerances in [`checks`](crate::kernel::generic::checks)).
    #[test]
    fn jacobian_and_force_match_finite_differences() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        for (kern, p) in cases() {
            let label = kern.key().to_string();
            for _ in 0..2 {
                let e = deformed(&mut rng);
                assert_jacobian_matches_fd(&kern, &e, &p, &label);
                assert_force_is_energy_gradient(&kern, |x| kern.energy(x, &p), &e, &p, &label);
            }
        }
    }

    /// Rigid placements of the flat reference (random rotation and translation) give zero force and energy,
    /// relative to the force of a 1% stretch.
    #[test]
    fn rigid_body_motion_gives_zero_force() {
        let mut rng = Rng(0x1234_5678_9ABC_DEF1);
        for (kern, p) in cases() {
            let mut stretched = plate48::flat_reference([0.0; 3], A, B);
            stretched.iter_mut().for_each(|x| *x *= 1.01);
            let mut q_ref = [0.0; 48];
            kern.force(&stretched, &p, &mut q_ref);
            let scale = max_abs(&q_ref);
            for _ in 0..4 {
                let r = rotation(&mut rng);
                let o = [5.0 * rng.next(), 5.0 * rng.next(), 5.0 * rng.next()];
                let e = placed_reference(o, r, A, B);
                let (mut q, mut k) = ([0.0; 48], vec![0.0; 2304]);
                kern.force_jacobian(&e, &p, &mut q, &mut k);
                assert!(max_abs(&q) <= 1e-10 * scale, "{}: |Q| {:e} vs {scale:e}", kern.key(), max_abs(&q));
                assert!(kern.energy(&e, &p).abs() <= 1e-20 * scale);
            }
        }
    }

    /// Uniform stretch of a flat element (F = diag(1 + ε, 1, 1)): the force on the x = a edge sums to
    /// S11 (1 + ε) b H with S11 = C11 E11 (isotropic: (λ + 2μ) E11), and U = ½ C11 E11² a b H.
    #[test]
    fn uniform_stretch() {
        let eps = 0.01;
        let e11 = eps + 0.5 * eps * eps;
        for (kern, p) in cases() {
            let mut e = plate48::flat_reference([0.0; 3], A, B);
            for i in 0..4 {
                e[12 * i] *= 1.0 + eps;
                e[12 * i + 3] = 1.0 + eps;
            }
            let layers = (p.len() - 2) / kern.layer_params();
            let mut c11h = 0.0;
            let mut h_total = 0.0;
            for k in 0..layers {
                let l = kern.layer(&p, k);
                let c11 = l.full[0][0] + l.mid.map_or(0.0, |m| m[0][0]);
                c11h += c11 * (l.zt - l.zb);
                h_total += l.zt - l.zb;
            }
            let mut q = [0.0; 48];
            kern.force(&e, &p, &mut q);
            let fx = q[12] + q[24];
            let want = c11h * e11 * (1.0 + eps) * B;
            assert!((fx - want).abs() < 1e-12 * want, "{}: {fx} vs {want}", kern.key());
            assert!((q[0] + q[36] + fx).abs() < 1e-12 * want);
            let u = 0.5 * c11h * e11 * e11 * A * B;
            assert!((kern.energy(&e, &p) - u).abs() < 1e-12 * u, "h {h_total}");
        }
    }
}
