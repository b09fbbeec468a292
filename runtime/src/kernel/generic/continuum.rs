//! One generic continuum kernel for every element whose law or point set the per-element SVK kernels do not
//! serve: the hyperelastic laws (Neo-Hookean, Mooney–Rivlin) on every integration, SVK under `reduced`, and every
//! key of Beam2D3Q (its SVK `full` and `poisson_split` too: D0 on the full rule, Dv on the cross-section axes at
//! order 1 — the layer's centre, or the reference line of a multi-layer element; Beam2D3Q's rule is 2 × 3), and
//! every key of Beam3D3Q (its rule 2 × 2 × 2; Dv at each region's centre, as BE24).
//!
//! # Division of labour
//!
//! The **element** supplies its parametric axes (interval, physical length, Gauss order of the full rule, and
//! whether the axis is a cross-section axis: [`Element::continuum_axes`]), its shape-function gradients at a
//! local point ([`Element::shape_gradients`]), whether this kernel serves its SVK keys
//! ([`Element::CONTINUUM_SVK`]) and where a multi-layer element's Poisson points sit
//! ([`Element::SHARED_POISSON_CENTRE`]); the kernel is generic over the element type, which the registry
//! turns a key's element into with its fixed sizes ([`BodyKind::dispatch_sized`]); the **law** supplies energy, second Piola–Kirchhoff stress and tangent at a point's
//! Green–Lagrange strain (`PointLaw`, the closed forms of [`crate::material::hyperelastic`]); the
//! **integration** picks the point sets and which part of the law each evaluates (`point_sets`). The per-point
//! update is the standard one, shared by all:
//!
//! F = ē G (G mapped to the reference's local frame on a curved reference, weight × det J0, §6 of
//! ARCHITECTURE.md), ε = Voigt(½(FᵀF − I)), (Ψ, S, ℂ) = law(ε, part), U += w Ψ, Q̄ += w F S Gᵀ,
//! K += w (Bᵀ ℂ B + (G_a · S G_b) I) with B = ∂ε/∂e.
//!
//! Beam2D12 is planar with plane strain (F33 = 1): the law sees [E11, E22, 2E12] and returns the matching parts
//! of its 3D response; the volume element carries the width.
//!
//! # Point sets (per layer; n the full rule's order along an axis)
//!
//! | integration | points (law part) | Beam2D12 | BE24 | Plate48 |
//! |---|---|---|---|---|
//! | full | full rule (whole) | 5 × 3 | 3 × 2 × 2 | 4 × 4 × 2 |
//! | reduced | n − 1 along every axis (whole) | 4 × 2 | 2 × 1 × 1 | 3 × 3 × 1 |
//! | sri | full rule (isochoric) + cross-section axes at order 1 (volumetric) | + 5 × 1 | + 3 × 1 × 1 | + 4 × 4 × 1 |
//! | fbar | full rule (isochoric) + the layer element's centre (volumetric, weight V) | + 1 | + 1 | + 1 |
//!
//! F-bar: F̄ = (J̄/J)^(1/3) F with J̄ = J(centre) gives det F̄ = J̄ and the same isochoric part as F, so for the
//! decoupled laws Ψ(F̄) = Ψ_iso(F) + U(J̄) and the layer's energy is ∫ Ψ_iso(F) dV0 + U(J_centre) V, V = Σ of the
//! full rule's weights (× det J0 on a curved reference) — the reference volume the full rule integrates. Its
//! exact gradient and Hessian (what this kernel returns) are the consistently linearised F-bar force and
//! tangent, the centre-point coupling included: the volumetric term is one more point with weight V.
//!
//! SRI and F-bar need a volumetric part, so they exist for the hyperelastic laws only (an SVK layer has its own
//! remedy, `poisson_split`). Missing parameters read as NaN, a non-deformation (det C ≤ 0) gives NaN: the
//! output is then non-finite and the assembly names the element.

use nalgebra::SMatrix;

use super::general::{Curved, PointMap, Prismatic};
use crate::element::{BodyKind, Element, ParametricAxis as Axis, SizedElementFn};
use crate::kernel::{ElementKernel, Geometry, Integration, KernelKey, KernelOrigin, MaterialKind};
use crate::material::{Hyperelastic, LawPart, Response};
use crate::quadrature::GaussRule;

/// One quadrature point of a layer: local point, weight (prismatic volume element), law part, and whether its
/// weight is the layer's reference volume V (F-bar's centre point: not scaled by its own det J0).
#[derive(Clone, Copy, Debug)]
struct Point {
    at: [f64; 3],
    w: f64,
    part: LawPart,
    volume: bool,
    /// The Poisson coupling Dv of a split SVK layer (else its D0, or the whole law).
    poisson: bool,
}

/// The tensor Gauss points of `orders` over `axes` (unused axes have order 1 at 0), weight × `factor`.
fn tensor_points(axes: &[Axis; 3], orders: [usize; 3], factor: f64, part: LawPart, out: &mut Vec<Point>) {
    let rules: [GaussRule; 3] = std::array::from_fn(|i| GaussRule::legendre(orders[i]));
    for (i0, t0) in rules[0].points.iter().enumerate() {
        for (i1, t1) in rules[1].points.iter().enumerate() {
            for (i2, t2) in rules[2].points.iter().enumerate() {
                let t = [*t0, *t1, *t2];
                let wt = [rules[0].weights[i0], rules[1].weights[i1], rules[2].weights[i2]];
                let mut at = [0.0; 3];
                let mut w = factor;
                for a in 0..3 {
                    let ax = &axes[a];
                    at[a] = ax.lo + 0.5 * (ax.hi - ax.lo) * (t[a] + 1.0);
                    w *= 0.5 * wt[a] * ax.length;
                }
                out.push(Point { at, w, part, volume: false, poisson: false });
            }
        }
    }
}

/// The points of one layer for `integration` ([module table](self)); `dims` axes are used. `shared`: the
/// layer shares its cross-section vectors with others (a multi-layer element), so its Poisson points sit on
/// the element's reference line (normal coordinate 0) rather than at the layer's centre (ARCHITECTURE.md §9.3).
fn point_sets(
    axes: &[Axis; 3],
    dims: usize,
    factor: f64,
    integration: Integration,
    shared: bool,
    out: &mut Vec<Point>,
) {
    out.clear();
    let full: [usize; 3] = std::array::from_fn(|a| if a < dims { axes[a].order } else { 1 });
    match integration {
        Integration::Full => tensor_points(axes, full, factor, LawPart::Whole, out),
        Integration::PoissonSplit => {
            tensor_points(axes, full, factor, LawPart::Whole, out);
            let start = out.len();
            let cross = std::array::from_fn(|a| if a < dims && !axes[a].cross { axes[a].order } else { 1 });
            tensor_points(axes, cross, factor, LawPart::Whole, out);
            for pt in &mut out[start..] {
                pt.poisson = true;
                if shared {
                    for (a, axis) in axes.iter().enumerate() {
                        if axis.cross && a < dims {
                            pt.at[a] = 0.0;
                        }
                    }
                }
            }
        }
        Integration::Reduced => {
            let reduced = std::array::from_fn(|a| if a < dims { axes[a].order.saturating_sub(1).max(1) } else { 1 });
            tensor_points(axes, reduced, factor, LawPart::Whole, out);
        }
        Integration::Sri => {
            tensor_points(axes, full, factor, LawPart::Isochoric, out);
            let vol = std::array::from_fn(|a| if a < dims && !axes[a].cross { axes[a].order } else { 1 });
            tensor_points(axes, vol, factor, LawPart::Volumetric, out);
        }
        Integration::Fbar => {
            tensor_points(axes, full, factor, LawPart::Isochoric, out);
            let at = std::array::from_fn(|a| 0.5 * (axes[a].lo + axes[a].hi));
            out.push(Point { at, w: 0.0, part: LawPart::Volumetric, volume: true, poisson: false });
        }
    }
}

/// A layer's law at a point, in `NV` Voigt components (3 planar, 6 spatial).
#[derive(Clone, Copy, Debug)]
enum PointLaw {
    /// SVK with a symmetric Voigt stiffness (isotropic: built from λ, μ).
    Svk([[f64; 6]; 6]),
    /// The Poisson split of an SVK stiffness: D0 (diagonal) and the coupling Dv, each on its own points.
    Split([[f64; 6]; 6], [[f64; 6]; 6]),
    /// A decoupled hyperelastic law.
    Hyper(Hyperelastic),
}

impl PointLaw {
    /// The law a point evaluates: a split law's D0 or (`poisson`) Dv half, any other law itself.
    fn half(self, poisson: bool) -> Self {
        match self {
            PointLaw::Split(d0, dv) => PointLaw::Svk(if poisson { dv } else { d0 }),
            other => other,
        }
    }

    /// Reads layer constants `c` of `material` under `integration` in `nv` Voigt components.
    fn read(material: MaterialKind, integration: Integration, nv: usize, c: &[f64]) -> Self {
        let at = |i: usize| c.get(i).copied().unwrap_or(f64::NAN);
        if integration == Integration::PoissonSplit {
            // [D0 diagonal (nv), Dv upper triangle]
            let d0 = std::array::from_fn(|i| std::array::from_fn(|j| if i == j && i < nv { at(i) } else { 0.0 }));
            let PointLaw::Svk(dv) =
                PointLaw::read(MaterialKind::SvkAnisotropic, Integration::Full, nv, &c[nv.min(c.len())..])
            else {
                unreachable!("an SVK law")
            };
            return PointLaw::Split(d0, dv);
        }
        match material {
            MaterialKind::SvkIsotropic => {
                let (lam, mu) = (at(0), at(1));
                let normal = if nv == 3 { 2 } else { 3 };
                PointLaw::Svk(std::array::from_fn(|i| {
                    std::array::from_fn(|j| match (i < normal, j < normal) {
                        (true, true) => lam + if i == j { 2.0 * mu } else { 0.0 },
                        _ if i == j => mu,
                        _ => 0.0,
                    })
                }))
            }
            MaterialKind::SvkAnisotropic => {
                let mut d = [[0.0; 6]; 6];
                let mut k = 0;
                for i in 0..nv {
                    for j in i..nv {
                        d[i][j] = at(k);
                        d[j][i] = d[i][j];
                        k += 1;
                    }
                }
                PointLaw::Svk(d)
            }
            MaterialKind::NeoHookean => PointLaw::Hyper(Hyperelastic::neo_hookean(at(0), at(1))),
            MaterialKind::MooneyRivlin => PointLaw::Hyper(Hyperelastic::mooney_rivlin(at(0), at(1), at(2))),
        }
    }

    /// Energy, stress and tangent at the Voigt strain `eps` (NV = 3: plane strain [11, 22, 12]).
    #[inline]
    fn response<const NV: usize>(&self, eps: &[f64; NV], part: LawPart) -> Response<NV> {
        match self {
            PointLaw::Split(..) => unreachable!("a split law is evaluated through its halves (PointLaw::half)"),
            PointLaw::Svk(d) => {
                let stress: [f64; NV] = std::array::from_fn(|i| (0..NV).map(|j| d[i][j] * eps[j]).sum());
                let energy = 0.5 * (0..NV).map(|i| stress[i] * eps[i]).sum::<f64>();
                Response { energy, stress, tangent: std::array::from_fn(|i| std::array::from_fn(|j| d[i][j])) }
            }
            PointLaw::Hyper(h) => {
                if NV == 3 {
                    let r = h.response_plane_strain(&[eps[0], eps[1], eps[2]], part);
                    Response {
                        energy: r.energy,
                        stress: std::array::from_fn(|i| r.stress[i]),
                        tangent: std::array::from_fn(|i| std::array::from_fn(|j| r.tangent[i][j])),
                    }
                } else {
                    let r = h.response(&std::array::from_fn(|i| eps[i]), part);
                    Response {
                        energy: r.energy,
                        stress: std::array::from_fn(|i| r.stress[i]),
                        tangent: std::array::from_fn(|i| std::array::from_fn(|j| r.tangent[i][j])),
                    }
                }
            }
        }
    }
}

/// One evaluation of the kernel for its key's element type: (kernel, e, p, q, k, u), q and k accumulated when
/// non-empty.
type Eval = fn(&GenericContinuum, &[f64], &[f64], &mut [f64], &mut [f64], &mut f64);

/// The generic continuum kernel of one key (see the [module documentation](self)).
#[derive(Clone)]
pub struct GenericContinuum {
    key: KernelKey,
    /// `mapped` for the key's element type, without and with the Jacobian.
    eval: [Eval; 2],
}

impl std::fmt::Debug for GenericContinuum {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GenericContinuum").field("key", &self.key).finish_non_exhaustive()
    }
}

/// Builds the kernel of `key` for element `E` (`check`: only if the kernel serves the key).
struct Build {
    key: KernelKey,
    check: bool,
}

impl SizedElementFn for Build {
    type Output = Option<GenericContinuum>;

    fn call<E: Element, const D: usize, const NS: usize, const NC: usize, const NV: usize>(
        self,
    ) -> Option<GenericContinuum> {
        let key = self.key;
        debug_assert!(D == E::DIM && NS == E::N_SHAPE && NC == D * NS && NV == D * (D + 1) / 2);
        let serves = match key.integration {
            // The per-element SVK kernels serve the other elements' full and split SVK keys.
            Integration::Full | Integration::PoissonSplit if E::CONTINUUM_SVK => {
                key.integration == Integration::Full || key.material == MaterialKind::SvkAnisotropic
            }
            Integration::Full | Integration::Sri | Integration::Fbar => key.material.is_hyperelastic(),
            Integration::Reduced => true,
            Integration::PoissonSplit => false,
        };
        (serves || !self.check).then_some(GenericContinuum {
            key,
            eval: [
                GenericContinuum::mapped::<E, false, D, NS, NC, NV>,
                GenericContinuum::mapped::<E, true, D, NS, NC, NV>,
            ],
        })
    }
}

impl GenericContinuum {
    /// The kernel for `key` if it serves it: a hyperelastic law on `full`, `reduced`, `sri` or `fbar`, an SVK
    /// law on `reduced`, and the SVK `full` and `poisson_split` keys of an element with
    /// [`Element::CONTINUUM_SVK`]; any registered element, layer count ≥ 1 and geometry (no C0 column: those
    /// wrap single layers).
    pub fn for_key(key: &KernelKey) -> Option<Self> {
        if key.layers == 0 || key.column.is_some() {
            return None;
        }
        BodyKind::of_element(key.element)?.dispatch_sized(Build { key: *key, check: true })
    }

    /// The kernel for `key` whether or not [`for_key`](Self::for_key) serves it (tests: SVK on the full rule).
    #[cfg(test)]
    fn unchecked(key: &KernelKey) -> Self {
        BodyKind::of_element(key.element)
            .and_then(|kind| kind.dispatch_sized(Build { key: *key, check: false }))
            .expect("a registered element")
    }

    /// Strain energy U = Σ w Ψ over the kernel's points (Q = ∂U/∂e).
    pub fn energy(&self, e: &[f64], p: &[f64]) -> f64 {
        let mut u = 0.0;
        (self.eval[0])(self, e, p, &mut [], &mut [], &mut u);
        u
    }

    /// [`run`](Self::run) on the key's reference geometry.
    fn mapped<E: Element, const JAC: bool, const D: usize, const NS: usize, const NC: usize, const NV: usize>(
        &self,
        e: &[f64],
        p: &[f64],
        q: &mut [f64],
        k: &mut [f64],
        u: &mut f64,
    ) {
        match self.key.geometry {
            Geometry::Prismatic => self.run::<E, JAC, D, NS, NC, NV>(e, p, &Prismatic, q, k, u),
            Geometry::General => {
                let map = Curved::<D, NS>::from_params(p, self.key.prismatic_params());
                self.run::<E, JAC, D, NS, NC, NV>(e, p, &map, q, k, u)
            }
        }
    }

    /// Every layer's points; q and k are accumulated when non-empty (k: upper triangle, mirrored by the caller).
    #[allow(clippy::too_many_arguments)]
    fn run<E: Element, const JAC: bool, const D: usize, const NS: usize, const NC: usize, const NV: usize>(
        &self,
        e: &[f64],
        p: &[f64],
        map: &impl PointMap<D, NS>,
        q: &mut [f64],
        k: &mut [f64],
        u: &mut f64,
    ) {
        let par = |i: usize| p.get(i).copied().unwrap_or(f64::NAN);
        let layout = self.key.params();
        let element = E::from_head([par(0), par(1)]);
        let ebar = SMatrix::<f64, D, NS>::from_fn(|i, a| e.get(D * a + i).copied().unwrap_or(f64::NAN));
        let pairs: &[(usize, usize)] =
            if D == 2 { &[(0, 0), (1, 1), (0, 1)] } else { &[(0, 0), (1, 1), (2, 2), (1, 2), (0, 2), (0, 1)] };
        let want_force = !q.is_empty();
        let mut points = Vec::with_capacity(64);
        let mut b = [[0.0; NC]; NV];
        // A multi-layer element's Poisson points on its reference line, unless the element samples each layer's
        // centre (Beam3D3Q, as BE24).
        let shared = self.key.layers > 1 && E::SHARED_POISSON_CENTRE;
        for layer in 0..self.key.layers {
            let start = layout.layer_start(layer);
            let (bottom, top) = (par(start), par(start + 1));
            let constants: Vec<f64> = (0..layout.material_params).map(|i| par(start + 2 + i)).collect();
            let law = PointLaw::read(self.key.material, self.key.integration, NV, &constants);
            let (axes, factor) = element.continuum_axes(bottom, top);
            point_sets(&axes, D, factor, self.key.integration, shared, &mut points);
            let mut volume = 0.0;
            for pt in &points {
                let mut g = SMatrix::<f64, NS, D>::zeros();
                element.shape_gradients(&pt.at, g.as_mut_slice());
                let det = map.map(&mut g);
                let w = if pt.volume { volume } else { pt.w * det };
                if !pt.volume && pt.part != LawPart::Volumetric {
                    volume += w; // the full rule's reference volume (F-bar's centre weight)
                }
                let f = ebar * g;
                let c = f.transpose() * f;
                let eps: [f64; NV] = std::array::from_fn(|m| {
                    let (i, j) = pairs[m];
                    if i == j { 0.5 * (c[(i, i)] - 1.0) } else { c[(i, j)] }
                });
                let r = law.half(pt.poisson).response::<NV>(&eps, pt.part);
                *u += w * r.energy;
                if !want_force {
                    continue;
                }
                let mut s = SMatrix::<f64, D, D>::zeros();
                for (m, &(i, j)) in pairs.iter().enumerate() {
                    s[(i, j)] = w * r.stress[m];
                    s[(j, i)] = w * r.stress[m];
                }
                let pg = f * s * g.transpose(); // D × NS: w F S Gᵀ
                for a in 0..NS {
                    for i in 0..D {
                        q[D * a + i] += pg[(i, a)];
                    }
                }
                if !JAC {
                    continue;
                }
                for (m, &(i, j)) in pairs.iter().enumerate() {
                    for a in 0..NS {
                        for c in 0..D {
                            b[m][D * a + c] = if i == j {
                                g[(a, i)] * f[(c, i)]
                            } else {
                                g[(a, i)] * f[(c, j)] + g[(a, j)] * f[(c, i)]
                            };
                        }
                    }
                }
                let mut db = [[0.0; NC]; NV];
                for m in 0..NV {
                    for n in 0..NV {
                        let t = w * r.tangent[m][n];
                        if t != 0.0 {
                            for col in 0..NC {
                                db[m][col] += t * b[n][col];
                            }
                        }
                    }
                }
                let gs = g * s * g.transpose(); // NS × NS: G_a · (w S) G_b
                for row in 0..NC {
                    let kr = &mut k[row * NC..(row + 1) * NC];
                    for m in 0..NV {
                        let bm = b[m][row];
                        if bm != 0.0 {
                            for col in row..NC {
                                kr[col] += bm * db[m][col];
                            }
                        }
                    }
                    let (a, c) = (row / D, row % D);
                    for bb in a..NS {
                        kr[D * bb + c] += gs[(a, bb)];
                    }
                }
            }
        }
    }
}

impl ElementKernel for GenericContinuum {
    fn key(&self) -> KernelKey {
        self.key
    }

    fn origin(&self) -> KernelOrigin {
        KernelOrigin::Generic
    }

    fn n_coords(&self) -> usize {
        self.key.n_coords()
    }

    fn n_params(&self) -> usize {
        self.key.params().n_params()
    }

    fn force(&self, e: &[f64], p: &[f64], q: &mut [f64]) {
        q.fill(0.0);
        let mut u = 0.0;
        (self.eval[0])(self, e, p, q, &mut [], &mut u);
    }

    fn force_jacobian(&self, e: &[f64], p: &[f64], q: &mut [f64], k: &mut [f64]) {
        q.fill(0.0);
        k.fill(0.0);
        let mut u = 0.0;
        (self.eval[1])(self, e, p, q, k, &mut u);
        let n = self.n_coords();
        for r in 0..n {
            for c in 0..r {
                k[r * n + c] = k[c * n + r];
            }
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    //! The continuum kernel on prismatic references (curved ones: the shared tests of
    //! [`general`](super::super::general)): K = central differences of Q, Q = central differences of U, zero
    //! force under finite rigid motion; with an SVK law on the full rule it is the per-element SVK kernel (the
    //! shared point machinery, weights and B); at the reference a Neo-Hookean layer has the tangent of the SVK
    //! layer with the same small-strain constants (λ = κ − 2μ/3).

    use super::*;
    use crate::element::{Beam2d3q, Beam3d3q, ElementFn};
    use crate::kernel::generic::checks::{Rng, assert_force_is_energy_gradient, assert_jacobian_matches_fd, max_abs};
    use crate::kernel::samples::{SampleRng, sample};
    use crate::kernel::{ElementKind, generic};

    /// Every registered element's kernel kind.
    fn elements() -> Vec<ElementKind> {
        BodyKind::ALL.iter().map(|k| k.facts().kind).collect()
    }

    /// Whether the continuum kernel serves `kind`'s SVK keys.
    fn continuum_svk(kind: ElementKind) -> bool {
        struct Svk;
        impl ElementFn for Svk {
            type Output = bool;
            fn call<E: Element>(self) -> bool {
                E::CONTINUUM_SVK
            }
        }
        BodyKind::of_element(kind).expect("registered").dispatch(Svk)
    }

    /// `kind`'s continuum axes of layer [bottom, top] for head `head`.
    fn axes_of(kind: ElementKind, head: [f64; 2], bottom: f64, top: f64) -> ([Axis; 3], f64) {
        struct Axes([f64; 2], f64, f64);
        impl ElementFn for Axes {
            type Output = ([Axis; 3], f64);
            fn call<E: Element>(self) -> ([Axis; 3], f64) {
                E::from_head(self.0).continuum_axes(self.1, self.2)
            }
        }
        BodyKind::of_element(kind).expect("registered").dispatch(Axes(head, bottom, top))
    }

    /// Every prismatic key this kernel serves, 1 and 3 layers.
    pub(crate) fn served_keys(geometry: Geometry) -> Vec<KernelKey> {
        let mut out = Vec::new();
        for element in elements() {
            for layers in [1, 3] {
                for (material, integration) in [
                    (MaterialKind::NeoHookean, Integration::Full),
                    (MaterialKind::NeoHookean, Integration::Reduced),
                    (MaterialKind::NeoHookean, Integration::Sri),
                    (MaterialKind::NeoHookean, Integration::Fbar),
                    (MaterialKind::MooneyRivlin, Integration::Full),
                    (MaterialKind::MooneyRivlin, Integration::Reduced),
                    (MaterialKind::MooneyRivlin, Integration::Sri),
                    (MaterialKind::MooneyRivlin, Integration::Fbar),
                    (MaterialKind::SvkIsotropic, Integration::Reduced),
                    (MaterialKind::SvkAnisotropic, Integration::Reduced),
                ] {
                    out.push(KernelKey { element, material, integration, layers, geometry, column: None });
                }
                if continuum_svk(element) {
                    // Its SVK keys too: no per-element SVK kernel serves them.
                    for (material, integration) in [
                        (MaterialKind::SvkIsotropic, Integration::Full),
                        (MaterialKind::SvkAnisotropic, Integration::Full),
                        (MaterialKind::SvkAnisotropic, Integration::PoissonSplit),
                    ] {
                        out.push(KernelKey { element, material, integration, layers, geometry, column: None });
                    }
                }
            }
        }
        out
    }

    fn eval(k: &dyn ElementKernel, e: &[f64], p: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = k.n_coords();
        let (mut q, mut kk) = (vec![0.0; n], vec![0.0; n * n]);
        k.force_jacobian(e, p, &mut q, &mut kk);
        (q, kk)
    }

    #[test]
    fn serves_exactly_the_new_combinations() {
        for key in served_keys(Geometry::Prismatic) {
            let k = GenericContinuum::for_key(&key).expect("served");
            assert_eq!((k.key(), k.n_params(), k.n_coords()), (key, key.params().n_params(), key.n_coords()));
            assert!(generic(key).is_some(), "{key}");
        }
        for (material, integration) in [
            (MaterialKind::SvkIsotropic, Integration::Full),
            (MaterialKind::SvkAnisotropic, Integration::PoissonSplit),
            (MaterialKind::SvkIsotropic, Integration::Sri),
            (MaterialKind::SvkAnisotropic, Integration::Fbar),
            (MaterialKind::NeoHookean, Integration::PoissonSplit),
        ] {
            let key = KernelKey::element(ElementKind::Plate48, material, integration, 2, Geometry::Prismatic);
            assert!(GenericContinuum::for_key(&key).is_none(), "{key}");
        }
    }

    /// K = central differences of Q and Q = central differences of U at random deformed states.
    #[test]
    fn jacobian_and_force_match_finite_differences() {
        let mut rng = SampleRng::new(0x5eed_1234_abcd_0042);
        for key in served_keys(Geometry::Prismatic) {
            let kern = GenericContinuum::for_key(&key).expect("served");
            for _ in 0..2 {
                let (e, p) = sample(&key, &mut rng, 0.05).expect("sample");
                let label = key.to_string();
                assert_jacobian_matches_fd(&kern, &e, &p, &label);
                assert_force_is_energy_gradient(&kern, |x| kern.energy(x, &p), &e, &p, &label);
            }
        }
    }

    /// The sample reference (a rigidly placed straight element) moved by a finite rotation and translation of
    /// every block (positions also translated): Q = 0 and U = 0 to round-off, relative to a 1% stretch.
    #[test]
    fn rigid_body_motion_gives_zero_force() {
        let mut rng = SampleRng::new(0x0dd_ba11);
        let mut angles = Rng(0x1357_9bdf_2468_ace0);
        for key in served_keys(Geometry::Prismatic) {
            let kern = GenericContinuum::for_key(&key).expect("served");
            let (e0, p) = sample(&key, &mut rng, 0.0).expect("sample");
            let stretched: Vec<f64> = e0.iter().map(|v| 1.01 * v).collect();
            let scale = max_abs(&eval(&kern, &stretched, &p).0);
            let d = key.element.dim();
            let (t, angle) = (2.0 * angles.next(), 2.5 * angles.next());
            let axis = nalgebra::Unit::new_normalize(nalgebra::Vector3::new(0.3, -1.0, 0.5));
            let r = if d == 2 {
                *nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), angle).matrix()
            } else {
                *nalgebra::Rotation3::from_axis_angle(&axis, angle).matrix()
            };
            let nodes = BodyKind::of_element(key.element).expect("registered").facts().nodes;
            let per_node = key.n_coords() / d / nodes;
            let mut e = e0.clone();
            for (blk, chunk) in e.chunks_mut(d).enumerate() {
                let v = nalgebra::Vector3::new(chunk[0], chunk[1], if d == 3 { chunk[2] } else { 0.0 });
                let w = r * v;
                for i in 0..d {
                    chunk[i] = w[i] + if blk % per_node == 0 { t } else { 0.0 };
                }
            }
            let (q, _) = eval(&kern, &e, &p);
            assert!(max_abs(&q) <= 1e-10 * scale, "{key}: |Q| = {:e} vs {scale:e}", max_abs(&q));
            assert!(kern.energy(&e, &p).abs() <= 1e-14 * scale, "{key}");
        }
    }

    /// The full rule with an SVK law through this kernel equals the per-element SVK kernel to 1e-12 (Q and K,
    /// relative to the largest entry), for every element, isotropic and anisotropic, 1 and 3 layers.
    #[test]
    fn svk_on_the_full_rule_is_the_element_kernel() {
        let mut rng = SampleRng::new(0xfeed_beef);
        for element in elements() {
            for material in [MaterialKind::SvkIsotropic, MaterialKind::SvkAnisotropic] {
                for layers in [1, 3] {
                    let key = KernelKey::element(element, material, Integration::Full, layers, Geometry::Prismatic);
                    let ours = GenericContinuum::unchecked(&key);
                    let theirs = generic(key).expect("svk kernel");
                    let (e, p) = sample(&key, &mut rng, 0.05).expect("sample");
                    let (q1, k1) = eval(&ours, &e, &p);
                    let (q2, k2) = eval(theirs.as_ref(), &e, &p);
                    let (sq, sk) = (max_abs(&q2), max_abs(&k2));
                    for i in 0..q1.len() {
                        assert!((q1[i] - q2[i]).abs() <= 1e-12 * sq, "{key}: Q[{i}] {} vs {}", q1[i], q2[i]);
                    }
                    for i in 0..k1.len() {
                        assert!((k1[i] - k2[i]).abs() <= 1e-12 * sk, "{key}: K[{i}]");
                    }
                }
            }
        }
    }

    /// At the reference state every hyperelastic scheme that integrates the volumetric part exactly for a
    /// linear field (full, sri, fbar all integrate a constant J exactly) has the tangent of the SVK layer with
    /// λ = κ − 2μ/3 on the *same* points: for `full`, K(NH, full) = K(SVK, full) to 1e-12.
    #[test]
    fn reference_tangent_is_the_linear_elastic_one() {
        let mut rng = SampleRng::new(0xabc);
        for element in elements() {
            let key = KernelKey::element(element, MaterialKind::NeoHookean, Integration::Full, 2, Geometry::Prismatic);
            let (e0, p) = sample(&key, &mut rng, 0.0).expect("sample");
            let layout = key.params();
            let mut p_svk = p.clone();
            for k in 0..2 {
                let s = layout.layer_start(k) + 2;
                let (mu, kappa) = (p[s], p[s + 1]);
                p_svk[s] = kappa - 2.0 * mu / 3.0;
                p_svk[s + 1] = mu;
            }
            let svk = generic(KernelKey { material: MaterialKind::SvkIsotropic, ..key }).expect("svk");
            let nh = GenericContinuum::for_key(&key).expect("nh");
            let (q1, k1) = eval(&nh, &e0, &p);
            let (_, k2) = eval(svk.as_ref(), &e0, &p_svk);
            let sk = max_abs(&k2);
            assert!(max_abs(&q1) <= 1e-12 * sk * 1e-2, "{key}: reference is not stress-free");
            for i in 0..k1.len() {
                assert!((k1[i] - k2[i]).abs() <= 1e-12 * sk, "{key}: K[{i}] {} vs {}", k1[i], k2[i]);
            }
        }
    }

    /// Beam2D3Q's split: D0 on 2 × 3 points, Dv on 2 × 1 per layer (at the layer centre alone, on the reference
    /// line y = 0 in a multi-layer element), every set with the layer's volume; with ν = 0 (Dv = 0, D0 = C) the
    /// split kernel is the full one to 1e-12.
    #[test]
    fn beam2d3q_poisson_split_points_and_nu_zero() {
        let (axes, factor) = Beam2d3q::from_head([0.3, 0.2]).continuum_axes(0.01, 0.04);
        for shared in [false, true] {
            let mut pts = Vec::new();
            point_sets(&axes, 2, factor, Integration::PoissonSplit, shared, &mut pts);
            let (d0, dv): (Vec<&Point>, Vec<&Point>) = pts.iter().partition(|p| !p.poisson);
            assert_eq!((d0.len(), dv.len()), (6, 2));
            for set in [&d0, &dv] {
                let v: f64 = set.iter().map(|p| p.w).sum();
                assert!((v - 0.3 * 0.03 * 0.2).abs() < 1e-15, "{v}");
            }
            let want = if shared { 0.0 } else { 0.025 };
            assert!(dv.iter().all(|p| (p.at[1] - want).abs() < 1e-15), "{dv:?}");
        }
        let mut rng = SampleRng::new(0x3a);
        let full = KernelKey::element(
            ElementKind::Beam2D3Q,
            MaterialKind::SvkAnisotropic,
            Integration::Full,
            2,
            Geometry::Prismatic,
        );
        let (e, p) = sample(&full, &mut rng, 0.05).expect("sample");
        let split_key = KernelKey { integration: Integration::PoissonSplit, ..full };
        // A diagonal C (ν = 0): the full rule with C, the split with D0 = its diagonal and Dv = 0.
        let (layout, split_layout) = (full.params(), split_key.params());
        let mut diagonal_p = p.clone();
        let mut p_diag_split = vec![0.0; split_layout.n_params()];
        p_diag_split[..2].copy_from_slice(&p[..2]);
        for k in 0..2 {
            let (s, t) = (layout.layer_start(k), split_layout.layer_start(k));
            for i in [1, 2, 4] {
                diagonal_p[s + 2 + i] = 0.0; // C12, C16, C26 of [C11, C12, C16, C22, C26, C66]
            }
            p_diag_split[t..t + 2].copy_from_slice(&p[s..s + 2]);
            p_diag_split[t + 2..t + 5].copy_from_slice(&[p[s + 2], p[s + 5], p[s + 7]]);
        }
        let a = eval(&GenericContinuum::for_key(&full).expect("full"), &e, &diagonal_p);
        let b = eval(&GenericContinuum::for_key(&split_key).expect("split"), &e, &p_diag_split);
        let (sq, sk) = (max_abs(&a.0), max_abs(&a.1));
        assert!(a.0.iter().zip(&b.0).all(|(x, y)| (x - y).abs() <= 1e-12 * sq));
        assert!(a.1.iter().zip(&b.1).all(|(x, y)| (x - y).abs() <= 1e-12 * sk));
    }

    /// Beam3D3Q's split: D0 on 2 × 2 × 2 points, Dv on 2 × 1 × 1 per layer at the layer's centre (y_mid, z = 0),
    /// each set with the layer's volume (`run` keeps the centre for any layer count: BE24's sampling, where a
    /// multi-layer body's neutral-axis region is one more layer); its three-region split key is served.
    #[test]
    fn beam3d3q_poisson_points_sit_at_the_layer_centre() {
        let (axes, factor) = Beam3d3q::from_head([0.3, 0.2]).continuum_axes(0.01, 0.04);
        let mut pts = Vec::new();
        point_sets(&axes, 3, factor, Integration::PoissonSplit, false, &mut pts);
        let (d0, dv): (Vec<&Point>, Vec<&Point>) = pts.iter().partition(|p| !p.poisson);
        assert_eq!((d0.len(), dv.len()), (8, 2));
        for set in [&d0, &dv] {
            let v: f64 = set.iter().map(|p| p.w).sum();
            assert!((v - 0.3 * 0.03 * 0.2).abs() < 1e-15, "{v}");
        }
        assert!(dv.iter().all(|p| (p.at[1] - 0.025).abs() < 1e-15 && p.at[2] == 0.0), "{dv:?}");
        let key = KernelKey::element(
            ElementKind::Beam3D3Q,
            MaterialKind::SvkAnisotropic,
            Integration::PoissonSplit,
            3,
            Geometry::Prismatic,
        );
        assert!(GenericContinuum::for_key(&key).is_some());
    }

    /// The point sets have the documented sizes (the module table), and every registered element's sets weigh
    /// the layer's reference volume (F-bar's centre weight too).
    #[test]
    fn point_set_sizes() {
        let documented = [
            (ElementKind::Beam2D12, [15, 8, 15 + 5, 15 + 1]),
            (ElementKind::Beam2D3Q, [6, 2, 6 + 2, 6 + 1]),
            (ElementKind::Beam3D24, [12, 2, 12 + 3, 12 + 1]),
            (ElementKind::Beam3D3Q, [8, 1, 8 + 2, 8 + 1]),
            (ElementKind::Plate48, [32, 9, 32 + 16, 32 + 1]),
        ];
        for kind in elements() {
            let sizes = documented.iter().find(|(k, _)| *k == kind).map(|(_, s)| *s);
            let (axes, factor) = axes_of(kind, [0.3, 0.2], -0.01, 0.02);
            let dims = kind.dim();
            let mut pts = Vec::new();
            for (i, integration) in
                [Integration::Full, Integration::Reduced, Integration::Sri, Integration::Fbar].into_iter().enumerate()
            {
                point_sets(&axes, dims, factor, integration, false, &mut pts);
                if let Some(sizes) = sizes {
                    assert_eq!(pts.len(), sizes[i], "{kind} {integration}");
                }
                let volume: f64 = pts.iter().filter(|p| p.part != LawPart::Volumetric).map(|p| p.w).sum();
                let want = 0.3 * 0.03 * 0.2;
                assert!((volume - want).abs() < 1e-15, "{kind} {integration}: {volume}");
                if integration == Integration::Sri {
                    let v: f64 = pts.iter().filter(|p| p.part == LawPart::Volumetric).map(|p| p.w).sum();
                    assert!((v - want).abs() < 1e-15);
                }
            }
        }
    }
}
