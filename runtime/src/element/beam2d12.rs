//! Beam2D12: planar fully parameterized ANCF beam (Omar & Shabana 2001).
//!
//! Two nodes A (ξ = 0) and B (ξ = 1), each with (r, r_x, r_y) ∈ R², so
//! e = [r^A, r_x^A, r_y^A, r^B, r_x^B, r_y^B] and block k occupies e\[2k\], e\[2k+1\]. With ξ = x/l and y measured
//! from the element's reference line (the laminate mid-surface for a multi-layer element):
//!
//! S1 = 1 − 3ξ² + 2ξ³, S2 = l(ξ − 2ξ² + ξ³), S3 = y(1 − ξ), S4 = 3ξ² − 2ξ³, S5 = l(−ξ² + ξ³), S6 = yξ,
//! r(x, y) = Σₖ Sₖ eₖ.
//!
//! Everything in this module assumes a prismatic reference (straight, gradients orthonormal): the material coordinates
//! (x, y) are then an orthonormal frame of the reference, so F = [∂r/∂x, ∂r/∂y] and dV0 = width dx dy.
//!
//! Kernel parameter layout (shared by generic and generated kernels):
//! p = [l, width, then per layer k (bottom to top): y_bot_k, y_top_k, λ_k, μ_k], length 2 + 4L.
//! Anisotropic SVK: per layer y_bot_k, y_top_k, C11, C12, C16, C22, C26, C66 (Voigt [E11, E22, 2E12]), 2 + 8L.
//! Poisson split (`SvkAnisotropic`, `PoissonSplit`): per layer y_bot, y_top, D0 (3: the diagonal, Voigt order),
//! Dv (6: its upper triangle), C = diag(D0) + Dv ([`material::poisson_split`](crate::material::poisson_split)),
//! 2 + 11L; see [`Beam2dOptions`].
//! A general (e.g. curved) reference, key geometry `general`: any layout followed by the element's reference
//! coordinates e0 (12 values); see [`general`](crate::kernel::generic::general) for the frame the material acts in.

use super::{Derivative, Element, Shape, law_block};
use crate::kernel::samples::{SampleRng, from_upper3};
use crate::kernel::{ElementKind, HEAD_PARAMS, Integration, KernelKey, MaterialKind};
use crate::material::{OrthotropicPly, Plane, planar_stiffness, poisson_split, voigt_upper};
use crate::model::{Layer, LayerMaterial, ReferenceLine, VectorMap};
use crate::quadrature::GaussRule;

/// Number of element coordinates.
pub const N_COORDS: usize = 12;
/// Coordinates per node (r, r_x, r_y, each in R²).
pub const NODE_COORDS: usize = 6;
/// Number of shape functions (one per 2-vector block of e).
pub const N_SHAPE: usize = 6;
/// Kernel parameters per layer: y_bot, y_top, λ, μ.
pub const LAYER_PARAMS: usize = 4;

/// Length of the kernel parameter vector for `layers` layers: 2 + 4L.
pub const fn n_params(layers: usize) -> usize {
    HEAD_PARAMS + LAYER_PARAMS * layers
}

/// Shape functions S₁..S₆ at (ξ, y) for element length l.
pub fn shape(xi: f64, y: f64, l: f64) -> [f64; 6] {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    [1.0 - 3.0 * x2 + 2.0 * x3, l * (xi - 2.0 * x2 + x3), y * (1.0 - xi), 3.0 * x2 - 2.0 * x3, l * (x3 - x2), y * xi]
}

/// ∂Sₖ/∂x (physical x = lξ) at (ξ, y).
pub fn shape_dx(xi: f64, y: f64, l: f64) -> [f64; 6] {
    let a = 6.0 * (xi * xi - xi) / l;
    [a, 1.0 - 4.0 * xi + 3.0 * xi * xi, -y / l, -a, 3.0 * xi * xi - 2.0 * xi, y / l]
}

/// Integration of a Beam2D12 body ([`Integration`]).
///
/// `Full` is the plain continuum on 5 × 3 points per layer, exact for SVK, and it locks in bending when ν ≠ 0:
/// r_y is constant through the thickness, so the thickness strain E22 cannot vary linearly with y as the
/// transverse contraction of bending needs, and a bent layer is as stiff as C11 (plane stress E/(1 − ν²),
/// plane strain E(1 − ν)/((1 + ν)(1 − 2ν)), where beam theory has E and E/(1 − ν²)). `PoissonSplit` is the
/// remedy (ARCHITECTURE.md §9.3): C = diag(D0) + Dv with D0 = diag(1/S_ii), S = C⁻¹ (σ22 = σ12 = 0: the
/// uniaxial modulus, E in plane stress and E/(1 − ν²) in plane strain), on the full rule; the Poisson coupling
/// Dv on one point per layer and ξ station with the layer's weight, on the element's reference line y = 0 when the
/// layers share r_y (a multi-layer element), at the layer's centre otherwise (one layer, a C0 column's layers). A
/// strain state constant through the thickness (tension, thickness stretch, shear) sees D0 + Dv = C, as with
/// `Full`; the part of the strain linear in y (bending) sees D0 only. With ν = 0 (a diagonal C) Dv = 0 and the
/// split is `Full`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Beam2dOptions {
    /// `Full` or `PoissonSplit` (SVK); `Full`, `Reduced`, `Sri` or `Fbar` (hyperelastic); `Reduced` (any law).
    pub integration: Integration,
}

impl Default for Beam2dOptions {
    /// `Full` at the model level; a scene's default is [`BodyKind::default_integration`](crate::problem::BodyKind::default_integration).
    fn default() -> Self {
        Beam2dOptions { integration: Integration::Full }
    }
}

/// A Beam2D12 element of length `length` and out-of-plane width `width` (z); local point (ξ, y), y from the
/// element's own reference line, layers stacked along y.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Beam2d12 {
    /// Element length l.
    pub length: f64,
    /// Out-of-plane width.
    pub width: f64,
}

impl Shape for Beam2d12 {
    fn n_shape(&self) -> usize {
        N_SHAPE
    }

    fn dim(&self) -> usize {
        2
    }

    fn shape(&self, point: &[f64], derivative: Derivative) -> Vec<f64> {
        let xi = point.first().copied().unwrap_or(0.0);
        let y = point.get(1).copied().unwrap_or(0.0);
        let l = self.length;
        match derivative {
            Derivative::Value => shape(xi, y, l).to_vec(),
            Derivative::Dx => shape_dx(xi, y, l).to_vec(),
            Derivative::Dy => shape_dy(xi, y, l).to_vec(),
            Derivative::Dz => vec![0.0; N_SHAPE], // a planar field does not vary along z
        }
    }

    fn normal(&self) -> Derivative {
        Derivative::Dy
    }

    fn tangents(&self) -> &'static [Derivative] {
        &[Derivative::Dx]
    }
}

impl Element for Beam2d12 {
    const KIND: ElementKind = ElementKind::Beam2D12;
    const DIM: usize = 2;
    const N_SHAPE: usize = N_SHAPE;
    const NORMAL_AXIS: usize = 1;
    const SURFACE_DIMS: usize = 1;
    const LAYER_MAJOR_SUPPORTS: bool = true;
    const FULL_RULE: [usize; 3] = [5, 3, 1];
    type Options = Beam2dOptions;

    fn options(integration: Integration) -> Beam2dOptions {
        Beam2dOptions { integration }
    }

    fn sized(length: f64, width: f64, cells: [usize; 2]) -> Self {
        Beam2d12 { length: length / cells[0] as f64, width }
    }

    fn corners(&self) -> &'static [[f64; 3]] {
        &[[0.0; 3], [1.0, 0.0, 0.0]]
    }

    fn node_reference(line: &ReferenceLine, s: f64, _across: f64) -> Vec<f64> {
        line.node_reference(s, 0.0).to_vec()
    }

    /// The closed form of the shifted element: r = r⁰ + y r_y⁰, r_x = r_x⁰ + y (r_y⁰,B − r_y⁰,A)/l, r_y = r_y⁰ per
    /// node (the Hermite interpolant of a linear function is that function).
    fn offset_reference(&self, mid: &[f64], y: f64) -> Vec<f64> {
        let at = |i: usize| mid.get(i).copied().unwrap_or(f64::NAN);
        let slope = [(at(10) - at(4)) / self.length, (at(11) - at(5)) / self.length];
        let block = |n: usize| {
            let b = 6 * n;
            [at(b) + y * at(b + 4), at(b + 1) + y * at(b + 5), at(b + 2) + y * slope[0], at(b + 3) + y * slope[1]]
                .into_iter()
                .chain([at(b + 4), at(b + 5)])
        };
        block(0).chain(block(1)).collect()
    }

    fn head(&self) -> [f64; HEAD_PARAMS] {
        [self.length, self.width]
    }

    fn mass_points(&self, layers: &[(f64, f64, f64)], f: &mut dyn FnMut([f64; 3], f64)) {
        for_mass_points(self.length, self.width, layers, |xi, y, w| f([xi, y, 0.0], w));
    }

    /// Hyperelastic layers: their law (`hyperelastic_kind`, plane strain) on the options' integration
    /// (not `poisson_split`, which splits an SVK stiffness). SVK: `PoissonSplit` is (SvkAnisotropic,
    /// PoissonSplit) whatever the layers (the split always carries a D0/Dv block per layer); otherwise anisotropic
    /// as soon as one layer has a general planar Voigt stiffness (isotropic layers then enter through their Voigt
    /// matrix), on `full` or `reduced`.
    fn kernel_kind(layers: &[Layer], options: &Beam2dOptions) -> Result<(MaterialKind, Integration), String> {
        if layers.iter().any(|l| matches!(l.material, LayerMaterial::Spatial(_))) {
            return Err("a beam2d layer takes a planar (3 × 3) stiffness".into());
        }
        if let Some(kind) = super::hyperelastic_kind(layers) {
            if options.integration == Integration::PoissonSplit {
                return Err(
                    "poisson_split splits an SVK stiffness: hyperelastic layers take full, reduced, sri or fbar".into(),
                );
            }
            return kind.map(|m| (m, options.integration));
        }
        let planar = layers.iter().any(|l| matches!(l.material, LayerMaterial::Planar(_)));
        let svk = if planar { MaterialKind::SvkAnisotropic } else { MaterialKind::SvkIsotropic };
        match options.integration {
            Integration::PoissonSplit => Ok((MaterialKind::SvkAnisotropic, Integration::PoissonSplit)),
            other => super::svk_kind(svk, other),
        }
    }

    fn material_blocks(
        layers: &[Layer],
        bounds: &[(f64, f64)],
        options: &Beam2dOptions,
        material: MaterialKind,
    ) -> Vec<(f64, f64, Vec<f64>)> {
        let block = |l: &Layer| match options.integration {
            Integration::PoissonSplit => split_block(&l.material.voigt3().unwrap_or([[f64::NAN; 3]; 3])),
            _ => law_block(l, material, 2).unwrap_or_default(),
        };
        layers.iter().zip(bounds).map(|(l, &(b, t))| (b, t, block(l))).collect()
    }

    /// The SVK samples: isotropic Lamé pairs, or distinct orthotropic plies turned in the x–y plane (normal z)
    /// so every entry of the planar stiffness, C16 and C26 included, is non-zero (plane stress; for
    /// `PoissonSplit` their D0/Dv split); a reference at a random angle.
    fn kernel_sample(key: &KernelKey, rng: &mut SampleRng, amplitude: f64) -> Option<(Vec<f64>, Vec<f64>)> {
        match key.material {
            MaterialKind::SvkIsotropic => {
                let l = 0.3 + 0.05 * rng.next();
                let h = 0.02;
                let mut y = -0.5 * h * key.layers as f64 + 0.003 * rng.next();
                let layers: Vec<(f64, f64, f64, f64)> = (0..key.layers)
                    .map(|_| {
                        let t = h * (1.0 + 0.3 * rng.next());
                        let b = (y, y + t, 1.0e9 * (2.0 + rng.next()), 0.8e9 * (2.0 + rng.next()));
                        y += t;
                        b
                    })
                    .collect();
                let p = param_vector(l, 0.05, &layers);
                let angle = 0.4 * rng.next();
                let mut e = straight_reference([0.1, -0.2], [angle.cos(), angle.sin()], l).to_vec();
                e.iter_mut().for_each(|v| *v += amplitude * rng.next());
                Some((e, p))
            }
            MaterialKind::SvkAnisotropic => {
                let l = 0.3 + 0.05 * rng.next();
                let h = 0.02;
                let mut y = -0.5 * h * key.layers as f64 + 0.003 * rng.next();
                let layers: Vec<(f64, f64, [f64; 6])> = (0..key.layers)
                    .map(|_| {
                        let t = h * (1.0 + 0.3 * rng.next());
                        let ply = OrthotropicPly {
                            youngs_modulus: [1.0e10 * (4.0 + rng.next()), 1.0e9 * (2.0 + rng.next()), 1.0e9 * 2.0],
                            poisson_ratio: [0.25 + 0.05 * rng.next(), 0.25, 0.4],
                            shear_modulus: [0.8e9 * (2.0 + rng.next()), 1.5e9, 0.7e9],
                            density: 1500.0,
                        };
                        let c = planar_stiffness(&ply.element_stiffness(2, 90.0 * rng.next()), Plane::Stress);
                        let upper = voigt_upper(&c);
                        let b = (y, y + t, std::array::from_fn(|i| upper.get(i).copied().unwrap_or(0.0)));
                        y += t;
                        b
                    })
                    .collect();
                let p = if key.integration == Integration::PoissonSplit {
                    // The same plies as their D0/Dv split.
                    let split: Vec<_> = layers.iter().map(|&(b, t, c)| (b, t, from_upper3(&c))).collect();
                    param_vector_poisson_split(l, 0.05, &split)
                } else {
                    param_vector_anisotropic(l, 0.05, &layers)
                };
                let angle = 0.4 * rng.next();
                let mut e = straight_reference([0.1, -0.2], [angle.cos(), angle.sin()], l).to_vec();
                e.iter_mut().for_each(|v| *v += amplitude * rng.next());
                Some((e, p))
            }
            _ => None,
        }
    }

    fn column_maps(&self, bounds: &[(f64, f64)], reference: usize) -> Option<Vec<VectorMap>> {
        let vectors = crate::kernel::generic::column::column_coords(bounds.len()) / 2;
        let maps = crate::kernel::generic::column::layer_maps(self.length, bounds, reference);
        Some(maps.into_iter().map(|m| VectorMap { blocks: m.blocks.to_vec(), vectors }).collect())
    }
}

/// ∂Sₖ/∂y at ξ (independent of y and l: the element is linear through the thickness).
pub fn shape_dy(xi: f64, _y: f64, _l: f64) -> [f64; 6] {
    [0.0, 0.0, 1.0 - xi, 0.0, 0.0, xi]
}

/// Σₖ sₖ eₖ for a 6-entry weight vector (shape values or their derivatives).
fn combine(e: &[f64; 12], s: &[f64; 6]) -> [f64; 2] {
    let mut r = [0.0; 2];
    for (k, sk) in s.iter().enumerate() {
        r[0] += sk * e[2 * k];
        r[1] += sk * e[2 * k + 1];
    }
    r
}

/// Position r(ξ, y) of the material point (ξ, y).
pub fn position(e: &[f64; 12], xi: f64, y: f64, l: f64) -> [f64; 2] {
    combine(e, &shape(xi, y, l))
}

/// Gradients (r_x, r_y) at (ξ, y): the two columns of F for a prismatic reference.
pub fn gradients(e: &[f64; 12], xi: f64, y: f64, l: f64) -> ([f64; 2], [f64; 2]) {
    (combine(e, &shape_dx(xi, y, l)), combine(e, &shape_dy(xi, y, l)))
}

/// Reference coordinates of a straight element starting at `a` with tangent `t` and length l:
/// r^A = a, r_x = t, r_y = n = (−t_y, t_x), r^B = a + l t. `t` is normalised (a zero `t` is used as given).
pub fn straight_reference(a: [f64; 2], t: [f64; 2], l: f64) -> [f64; 12] {
    let norm = t[0].hypot(t[1]);
    let t = if norm > 0.0 { [t[0] / norm, t[1] / norm] } else { t };
    let n = [-t[1], t[0]];
    [a[0], a[1], t[0], t[1], n[0], n[1], a[0] + l * t[0], a[1] + l * t[1], t[0], t[1], n[0], n[1]]
}

/// Kernel parameter vector p = [l, width, (y_bot, y_top, λ, μ) per layer bottom to top].
pub fn param_vector(l: f64, width: f64, layers: &[(f64, f64, f64, f64)]) -> Vec<f64> {
    let mut p = Vec::with_capacity(n_params(layers.len()));
    p.push(l);
    p.push(width);
    for &(yb, yt, lam, mu) in layers {
        p.extend_from_slice(&[yb, yt, lam, mu]);
    }
    p
}

/// Kernel parameters per layer for anisotropic SVK (`MaterialKind::SvkAnisotropic`):
/// y_bot, y_top, C11, C12, C16, C22, C26, C66.
pub const LAYER_PARAMS_ANISOTROPIC: usize = 8;

/// Length of the anisotropic kernel parameter vector for `layers` layers: 2 + 8L.
pub const fn n_params_anisotropic(layers: usize) -> usize {
    HEAD_PARAMS + LAYER_PARAMS_ANISOTROPIC * layers
}

/// Anisotropic kernel parameter vector p = [l, width, (y_bot, y_top, C11, C12, C16, C22, C26, C66) per layer
/// bottom to top]: each layer's 6 entries are the upper triangle row-major of its planar stiffness on Voigt
/// [E11, E22, 2E12] in element axes (`material::voigt_upper(&material::planar_stiffness(..))`).
pub fn param_vector_anisotropic(l: f64, width: f64, layers: &[(f64, f64, [f64; 6])]) -> Vec<f64> {
    let mut p = Vec::with_capacity(n_params_anisotropic(layers.len()));
    p.push(l);
    p.push(width);
    for (yb, yt, c) in layers {
        p.extend_from_slice(&[*yb, *yt]);
        p.extend_from_slice(c);
    }
    p
}

/// Kernel parameters per layer for the Poisson split (`SvkAnisotropic`, `PoissonSplit`): y_bot, y_top, D0 (3),
/// Dv (6).
pub const LAYER_PARAMS_POISSON_SPLIT: usize = 11;

/// The split material block [D0 diagonal (3), Dv upper triangle (6)] of a planar Voigt stiffness `c`
/// ([`poisson_split`]); NaN entries if `c` is singular.
pub fn split_block(c: &[[f64; 3]; 3]) -> Vec<f64> {
    let (d0, dv) = poisson_split(c);
    [d0.as_slice(), &voigt_upper(&dv)].concat()
}

/// Poisson-split kernel parameter vector p = [l, width, (y_bot, y_top, D0 (3), Dv (6)) per layer bottom to top]
/// from each layer's planar stiffness `c` ([`split_block`]).
pub fn param_vector_poisson_split(l: f64, width: f64, layers: &[(f64, f64, [[f64; 3]; 3])]) -> Vec<f64> {
    let mut p = Vec::with_capacity(HEAD_PARAMS + LAYER_PARAMS_POISSON_SPLIT * layers.len());
    p.push(l);
    p.push(width);
    for (yb, yt, c) in layers {
        p.extend_from_slice(&[*yb, *yt]);
        p.extend(split_block(c));
    }
    p
}

/// Gauss rules that integrate ρ Sₐ S_b exactly: Sₐ S_b is degree 6 in ξ (4 points, exact to degree 7) and
/// degree 2 in y (2 points per layer, exact to degree 3); ρ is constant per layer.
fn mass_rules() -> (GaussRule, GaussRule) {
    (GaussRule::legendre_on(4, 0.0, 1.0), GaussRule::legendre(2))
}

/// Calls `f(ξ, y, w)` for every point of the exact mass rule, w = ρ · width · l · w_ξ · (h/2) w_η (on a curved
/// reference multiply by det J0, linear in y and cubic in ξ: the rule stays exact).
pub fn for_mass_points(l: f64, width: f64, layers: &[(f64, f64, f64)], mut f: impl FnMut(f64, f64, f64)) {
    let (rx, ry) = mass_rules();
    for &(yb, yt, rho) in layers {
        let (ym, hh) = (0.5 * (yb + yt), 0.5 * (yt - yb));
        for (&xi, &wx) in rx.points.iter().zip(&rx.weights) {
            for (&eta, &wy) in ry.points.iter().zip(&ry.weights) {
                f(xi, ym + hh * eta, rho * width * l * wx * hh * wy);
            }
        }
    }
}

/// Consistent mass matrix M = ∫ ρ SᵀS dV0 (row-major 12×12), i.e. the 6×6 scalar matrix ∫ ρ Sₐ S_b dV0
/// expanded by ⊗ I₂. `layers` = (y_bot, y_top, ρ) per layer. Integrated exactly (see the Gauss orders above).
pub fn mass_matrix(l: f64, width: f64, layers: &[(f64, f64, f64)]) -> [f64; 144] {
    let mut m6 = [[0.0; 6]; 6];
    for_mass_points(l, width, layers, |xi, y, w| {
        let s = shape(xi, y, l);
        for a in 0..6 {
            let wa = w * s[a];
            for b in a..6 {
                m6[a][b] += wa * s[b];
            }
        }
    });
    let mut m = [0.0; 144];
    for a in 0..6 {
        for b in 0..6 {
            let v = m6[a.min(b)][a.max(b)]; // only the upper triangle was accumulated
            m[(2 * a) * 12 + 2 * b] = v;
            m[(2 * a + 1) * 12 + 2 * b + 1] = v;
        }
    }
    m
}

/// Generalised gravity force ∫ ρ Sᵀ g dV0 (constant). `layers` = (y_bot, y_top, ρ); exact with the mass rule.
pub fn gravity_force(l: f64, width: f64, layers: &[(f64, f64, f64)], g: [f64; 2]) -> [f64; 12] {
    let mut q = [0.0; 12];
    for_mass_points(l, width, layers, |xi, y, w| {
        let s = shape(xi, y, l);
        for k in 0..6 {
            q[2 * k] += w * s[k] * g[0];
            q[2 * k + 1] += w * s[k] * g[1];
        }
    });
    q
}

/// Generalised force of a point force f applied at the material point (ξ, y): S(ξ, y)ᵀ f.
pub fn point_force(xi: f64, y: f64, l: f64, f: [f64; 2]) -> [f64; 12] {
    let s = shape(xi, y, l);
    let mut q = [0.0; 12];
    for k in 0..6 {
        q[2 * k] = s[k] * f[0];
        q[2 * k + 1] = s[k] * f[1];
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;

    const L: f64 = 0.7;

    #[test]
    fn partition_of_unity_and_nodal_values() {
        for &xi in &[0.0, 0.2, 0.5, 0.9, 1.0] {
            let s = shape(xi, 0.03, L);
            assert!((s[0] + s[3] - 1.0).abs() < 1e-15);
        }
        let s0 = shape(0.0, 0.0, L);
        assert_eq!(s0, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let s1 = shape(1.0, 0.0, L);
        assert!((s1[3] - 1.0).abs() < 1e-15 && s1[0].abs() < 1e-15);
        assert_eq!(shape_dx(0.0, 0.0, L)[1], 1.0);
        assert!((shape_dx(1.0, 0.0, L)[4] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let (xi, y, h) = (0.37, 0.021, 1e-6);
        let dx = shape_dx(xi, y, L);
        let dy = shape_dy(xi, y, L);
        let (sp, sm) = (shape(xi + h / L, y, L), shape(xi - h / L, y, L));
        let (tp, tm) = (shape(xi, y + h, L), shape(xi, y - h, L));
        for k in 0..6 {
            assert!(((sp[k] - sm[k]) / (2.0 * h) - dx[k]).abs() < 1e-8, "dx {k}");
            assert!(((tp[k] - tm[k]) / (2.0 * h) - dy[k]).abs() < 1e-8, "dy {k}");
        }
    }

    #[test]
    fn straight_reference_reproduces_the_frame() {
        let (a, th) = ([0.3, -1.2], 0.8f64);
        let t = [th.cos(), th.sin()];
        let e = straight_reference(a, [2.0 * t[0], 2.0 * t[1]], L);
        let n = [-t[1], t[0]];
        for &(xi, y) in &[(0.0, 0.0), (0.3, 0.05), (1.0, -0.02), (0.77, 0.01)] {
            let r = position(&e, xi, y, L);
            let x = xi * L;
            assert!((r[0] - (a[0] + x * t[0] + y * n[0])).abs() < 1e-15);
            assert!((r[1] - (a[1] + x * t[1] + y * n[1])).abs() < 1e-15);
            let (rx, ry) = gradients(&e, xi, y, L);
            for i in 0..2 {
                assert!((rx[i] - t[i]).abs() < 1e-14 && (ry[i] - n[i]).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn param_layout() {
        let p = param_vector(2.0, 0.1, &[(-0.1, 0.0, 1.0, 2.0), (0.0, 0.2, 3.0, 4.0)]);
        assert_eq!(p, vec![2.0, 0.1, -0.1, 0.0, 1.0, 2.0, 0.0, 0.2, 3.0, 4.0]);
        assert_eq!(p.len(), n_params(2));
    }

    fn layers() -> Vec<(f64, f64, f64)> {
        vec![(-0.03, -0.01, 1200.0), (-0.01, 0.02, 7800.0), (0.02, 0.025, 2700.0)]
    }

    fn lam_mass(width: f64, l: f64, ls: &[(f64, f64, f64)]) -> (f64, f64) {
        // total mass and Σ ρ h y_mid (first moment in y)
        let m: f64 = ls.iter().map(|(b, t, r)| r * (t - b)).sum::<f64>() * width * l;
        let sy: f64 = ls.iter().map(|(b, t, r)| r * (t - b) * 0.5 * (b + t)).sum::<f64>() * width * l;
        (m, sy)
    }

    #[test]
    fn mass_matrix_total_mass_and_first_moment() {
        let (width, ls) = (0.05, layers());
        let m = mass_matrix(L, width, &ls);
        let (mass, sy) = lam_mass(width, L, &ls);
        for r in 0..12 {
            for c in 0..12 {
                assert_eq!(m[r * 12 + c], m[c * 12 + r]);
            }
        }
        let mul = |u: &[f64; 12], v: &[f64; 12]| {
            let mut s = 0.0;
            for r in 0..12 {
                for c in 0..12 {
                    s += u[r] * m[r * 12 + c] * v[c];
                }
            }
            s
        };
        for dir in [[1.0, 0.0], [0.0, 1.0], [0.6, -0.8]] {
            let mut u = [0.0; 12];
            u[0] = dir[0];
            u[1] = dir[1];
            u[6] = dir[0];
            u[7] = dir[1];
            assert!((mul(&u, &u) - mass).abs() < 1e-13 * mass);
            // first moment: uᵀ M e_ref = m u·x_c with x_c = a + (l/2) t + y_c n
            let (a, th) = ([0.4, 0.9], -0.6f64);
            let t = [th.cos(), th.sin()];
            let n = [-t[1], t[0]];
            let e = straight_reference(a, t, L);
            let yc = sy / mass;
            let xc = [a[0] + 0.5 * L * t[0] + yc * n[0], a[1] + 0.5 * L * t[1] + yc * n[1]];
            let got = mul(&u, &e);
            let want = mass * (dir[0] * xc[0] + dir[1] * xc[1]);
            assert!((got - want).abs() < 1e-13 * mass, "{got} vs {want}");
            // second moment: e_refᵀ M e_ref = ∫ ρ |X|² dV
            let mut i2 = 0.0;
            for &(b, tp, rho) in &ls {
                // ∫∫ |a + x t + y n|² dx dy over [0,l]×[b,tp]
                let a2 = a[0] * a[0] + a[1] * a[1];
                let at = a[0] * t[0] + a[1] * t[1];
                let an = a[0] * n[0] + a[1] * n[1];
                let h = tp - b;
                let y1 = 0.5 * (tp * tp - b * b);
                let y2 = (tp.powi(3) - b.powi(3)) / 3.0;
                i2 += rho
                    * width
                    * (a2 * L * h + 2.0 * at * 0.5 * L * L * h + 2.0 * an * L * y1 + L.powi(3) / 3.0 * h + L * y2);
            }
            assert!((mul(&e, &e) - i2).abs() < 1e-12 * i2);
        }
    }

    #[test]
    fn gravity_and_point_force() {
        let (width, ls) = (0.05, layers());
        let g = [0.3, -9.81];
        let q = gravity_force(L, width, &ls, g);
        let (mass, _) = lam_mass(width, L, &ls);
        for dir in [[1.0, 0.0], [0.0, 1.0], [0.6, -0.8]] {
            let w = dir[0] * (q[0] + q[6]) + dir[1] * (q[1] + q[7]);
            assert!((w - mass * (dir[0] * g[0] + dir[1] * g[1])).abs() < 1e-13 * mass * 10.0);
        }
        // gravity equals M applied to the uniform acceleration field
        let m = mass_matrix(L, width, &ls);
        let acc = [g[0], g[1], 0.0, 0.0, 0.0, 0.0, g[0], g[1], 0.0, 0.0, 0.0, 0.0];
        for r in 0..12 {
            let mr: f64 = (0..12).map(|c| m[r * 12 + c] * acc[c]).sum();
            assert!((mr - q[r]).abs() < 1e-13 * mass * 10.0);
        }
        // a point force does virtual work f·δr(ξ, y)
        let f = point_force(0.3, 0.01, L, [2.0, -1.0]);
        let s = shape(0.3, 0.01, L);
        assert_eq!(f[4], 2.0 * s[2]);
        assert_eq!(f[11], -s[5]);
    }
}
