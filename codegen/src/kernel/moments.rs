//! Thickness moments: the points of one ξ station summed through the thickness before the element-sized work.
//!
//! Over a station the gradients are affine in the thickness coordinates t_m (t_0 ≡ 1,
//! [`crate::element::station_geometry`]): ∇S_a,α(p) = Σ_m t_m(p) Gm_aα. So F(p) = Σ_m t_m(p) Fm, and the
//! points' weighted stresses and tangents enter the contraction only through the moments
//! P̂_c,(m,α) = Σ_p t_m(p) P(p)_cα and Â_(m,α,c),(n,δ,dd) = Σ_p t_m(p) t_n(p) Ã(p)_(α,c),(δ,dd), contracted
//! once per station with the extended gradients Gm ([`station_moments`]).

use super::continuum::{LayerLaws, PointKernel, Response, contract, deformation_gradient, response};
use crate::element::{
    LawPart, Point, StationGeometry, StationNumbers, formulation, point_geometry, points, station_geometry,
};
use crate::expr::{ExprId, Graph};
use crate::reference::{local_frame, pull_back, to_local};
use crate::spec::{HEAD_PARAMS, Integration, KernelSpec};

/// The thickness moments of some points of one station, and the extended gradients they contract with.
pub(super) struct Moments {
    /// `ext[k][(m, α)]` = Gm_kα.
    pub(super) ext: Vec<Vec<ExprId>>,
    /// P̂_c,(m,α).
    pub(super) p_hat: Vec<Vec<ExprId>>,
    /// Â, symmetric (empty for the force alone).
    pub(super) a_hat: Vec<Vec<ExprId>>,
}

impl Moments {
    /// The station's Q (and K): [`contract`] of the moments over the extended gradient slots ([`station_moments`]).
    pub(super) fn contract(&self, g: &mut Graph, d: usize, jacobian: bool) -> PointKernel {
        contract(g, d, &self.ext, &self.p_hat, jacobian.then_some(&self.a_hat), 0..self.ext.len())
    }
}

/// The station's gradient basis and its Gauss weight (the number after the gradients' numbers).
pub(super) fn station_with_weight(
    g: &mut Graph,
    spec: &KernelSpec,
    pt: &Point,
    numbers: &mut StationNumbers,
) -> (StationGeometry, ExprId) {
    let station = station_geometry(g, spec, pt.xi, numbers);
    let weight = numbers.number(g, pt.station_weight);
    (station, weight)
}

/// The extended gradients `ext[k][(m, α)]` = Gm_kα and which slots are not zero for every shape.
pub(super) fn extended(g: &mut Graph, station: &StationGeometry) -> (Vec<Vec<ExprId>>, Vec<bool>) {
    let nm = station.basis.len();
    let shapes = station.basis[0].len();
    let ext: Vec<Vec<ExprId>> =
        (0..shapes).map(|k| (0..nm).flat_map(|m| station.basis[m][k].iter().copied()).collect()).collect();
    let zero = g.zero();
    let slots = ext[0].len();
    let active = (0..slots).map(|j| ext.iter().any(|row| row[j] != zero)).collect();
    (ext, active)
}

/// The points `pts` of one station (same ξ, any layers and law parts) with the thickness summed first: their
/// moments P̂ and Â (Â only with `jacobian`), which [`Moments::contract`] turns into the station's Q and K.
///
/// With ∇S_a,α(p) = Σ_m t_m(p) Gm_aα (t_0 ≡ 1, [`station_geometry`]): F(p) = Σ_m t_m(p) Fm with
/// Fm = Σ_k e_k ⊗ Gm_k, and
/// Q_(a,c) = Σ_(m,α) Gm_aα P̂_c,(m,α),       P̂_c,(m,α) = Σ_p t_m(p) P(p)_cα,
/// K_(a,c),(b,dd) = Σ_(m,α),(n,δ) Gm_aα Gn_bδ Â_(m,α,c),(n,δ,dd),  Â = Σ_p t_m(p) t_n(p) Ã(p)_(α,c),(δ,dd),
/// i.e. [`contract`] over the extended gradient slots (m, α), once per station instead of once per point.
/// Slots whose G column is zero for every shape (most Gm columns) are never formed.
///
/// Flops of force + Jacobian against contracting every point (the previous generator): Beam2D12 L1 5870 →
/// 3703, L4 22925 → 10423, its C0 column L2 14154 → 9625; BE24 18568 → 10327, BE24 Poisson split L1
/// 23054 → 12500, L3 68498 → 30194; Plate48 L1 263182 → 160286. No element is cheaper per point.
///
/// With `reference` (general geometry: the element's reference coordinates e0) each point's response is formed in
/// its local frame and pulled back to the parametric gradients ([`crate::reference`]), so the moments contract
/// exactly as on a prismatic element.
#[allow(clippy::too_many_arguments)]
pub(super) fn station_moments(
    g: &mut Graph,
    spec: &KernelSpec,
    laws: &LayerLaws,
    pts: &[Point],
    coords: &[ExprId],
    reference: Option<&[ExprId]>,
    jacobian: bool,
    numbers: &mut StationNumbers,
) -> Moments {
    let d = spec.dim();
    let (station, station_weight) = station_with_weight(g, spec, &pts[0], numbers);
    let nm = station.basis.len();
    let slots = nm * d;
    let (ext, active) = extended(g, &station);
    let zero = g.zero();
    let one = g.one();
    let fm: Vec<Vec<Vec<ExprId>>> =
        station.basis.iter().map(|basis| deformation_gradient(g, d, basis, coords)).collect();
    // J0 = Σ_m t_m J0m over the station, like F.
    let j0m: Option<Vec<Vec<Vec<ExprId>>>> =
        reference.map(|e0| station.basis.iter().map(|basis| deformation_gradient(g, d, basis, e0)).collect());
    let n_hat = slots * d;
    // Running sums over the points (each point's terms are consumed where they are computed).
    let mut p_hat: Vec<Vec<ExprId>> = vec![vec![zero; slots]; d];
    let mut a_hat: Vec<Vec<ExprId>> = vec![vec![zero; n_hat]; if jacobian { n_hat } else { 0 }];
    for pt in pts {
        let layer_base = HEAD_PARAMS + pt.layer * spec.layer_params();
        debug_assert_eq!(pt.station_weight.to_bits(), pts[0].station_weight.to_bits());
        let (t, volume) = formulation(spec.element).thickness(g, spec, pt, layer_base);
        let weight = g.mul(station_weight, volume);
        let tt: Vec<ExprId> = std::iter::once(one).chain(t).collect();
        let f = at_thickness(g, &tt, &fm);
        let law = laws.get(pt.layer, pt.part);
        let r = match (&j0m, reference) {
            (Some(j0m), Some(e0)) => {
                let j0 = at_thickness(g, &tt, j0m);
                let (a, det) = local_frame(g, &j0);
                let f_local = to_local(g, &f, &a);
                let weight = if is_fbar_centre(spec, pt) {
                    fbar_layer_volume(g, spec, pt.layer, e0)
                } else {
                    g.mul(weight, det)
                };
                let r = response(g, d, law, &f_local, weight, jacobian);
                let (p, a_tilde) = pull_back(g, &a, &r.p, &r.a_tilde);
                Response { p, a_tilde }
            }
            _ => response(g, d, law, &f, weight, jacobian),
        };
        for (c, row) in p_hat.iter_mut().enumerate() {
            for j in (0..slots).filter(|&j| active[j]) {
                let (m, alpha) = (j / d, j % d);
                let term = g.mul(tt[m], r.p[c][alpha]);
                row[j] = g.accumulate(row[j], term);
            }
        }
        if !jacobian {
            continue;
        }
        for i in (0..n_hat).filter(|&i| active[i / d]) {
            let (m, alpha, c) = (i / (d * d), (i / d) % d, i % d);
            for j in (i..n_hat).filter(|&j| active[j / d]) {
                let (n, delta, dd) = (j / (d * d), (j / d) % d, j % d);
                let s = g.mul(tt[m], tt[n]);
                let term = g.mul(s, r.a_tilde[alpha * d + c][delta * d + dd]);
                a_hat[i][j] = g.accumulate(a_hat[i][j], term);
            }
        }
    }
    for i in 0..a_hat.len() {
        for j in 0..i {
            a_hat[i][j] = a_hat[j][i];
        }
    }
    Moments { ext, p_hat, a_hat }
}

/// Whether `pt` is F-bar's centre point (the volumetric energy U(J_centre) of its layer).
fn is_fbar_centre(spec: &KernelSpec, pt: &Point) -> bool {
    spec.integration == Integration::Fbar && pt.part == LawPart::Volumetric
}

/// F-bar's centre weight on a general reference: the layer element's reference volume
/// V = Σ_p w_p det U(p) over the full rule's points p of `layer` (the isochoric points of the scheme), the
/// volume the full rule integrates and the generic kernel's definition. (Σ w)·det U(centre) would differ
/// wherever det J0 is not affine over the element. The terms depend on the parameters only (e0, sizes, layer
/// bounds): no derivative of Q or K reaches them. On a prismatic reference det U = 1 and V = (Σ w) × the
/// layer's thickness weight, the prismatic centre weight.
fn fbar_layer_volume(g: &mut Graph, spec: &KernelSpec, layer: usize, e0: &[ExprId]) -> ExprId {
    let d = spec.dim();
    let layer_base = HEAD_PARAMS + layer * spec.layer_params();
    let terms: Vec<ExprId> = points(spec)
        .iter()
        .filter(|p| p.layer == layer && p.part == LawPart::Isochoric)
        .map(|p| {
            let geo = point_geometry(g, spec, p, layer_base);
            let j0 = deformation_gradient(g, d, &geo.grads, e0);
            let (_, det) = local_frame(g, &j0);
            g.mul(geo.weight, det)
        })
        .collect();
    g.sum(&terms)
}

/// `Σ_m tt[m] fm[m]` of d × d tables.
pub(super) fn at_thickness(g: &mut Graph, tt: &[ExprId], fm: &[Vec<Vec<ExprId>>]) -> Vec<Vec<ExprId>> {
    let d = fm[0].len();
    (0..d)
        .map(|c| {
            (0..d)
                .map(|beta| {
                    let terms: Vec<ExprId> = (0..tt.len()).map(|m| g.mul(tt[m], fm[m][c][beta])).collect();
                    g.sum(&terms)
                })
                .collect()
        })
        .collect()
}

/// An entry of the moments array of a split station: P̂_c,j, or Â_i,j (i ≤ j).
#[derive(Clone, Copy)]
pub(super) enum MomentEntry {
    /// P̂_c,j.
    P(usize, usize),
    /// Â_i,j, i ≤ j.
    A(usize, usize),
}

/// The non-zero moments of a station, in a fixed order.
pub(super) fn moment_layout(spec: &KernelSpec, pt: &Point) -> Vec<MomentEntry> {
    let d = spec.dim();
    let mut g = Graph::new();
    let (station, _) = station_with_weight(&mut g, spec, pt, &mut StationNumbers::slots(spec.n_params()));
    let (_, active) = extended(&mut g, &station);
    let slots = active.len();
    let mut layout = Vec::new();
    for c in 0..d {
        layout.extend((0..slots).filter(|&j| active[j]).map(|j| MomentEntry::P(c, j)));
    }
    let n_hat = slots * d;
    for i in (0..n_hat).filter(|&i| active[i / d]) {
        layout.extend((i..n_hat).filter(|&j| active[j / d]).map(|j| MomentEntry::A(i, j)));
    }
    layout
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::point_geometry;
    use crate::kernel::continuum::layer_laws;
    use crate::kernel::partition::stations;
    use crate::spec::{Element, Geometry, Integration, Material};

    fn spec(element: Element, material: Material, integration: Integration, layers: usize) -> KernelSpec {
        KernelSpec { element, material, integration, layers, geometry: Geometry::Prismatic, column: None }
    }

    /// Parameters of `spec` (stacked layers, stiff-ish constants) and, on a general geometry, a slightly
    /// curved Beam2D12 reference.
    fn parameters(spec: &KernelSpec) -> Vec<f64> {
        let mut p = vec![1.3, 0.4];
        let h = 0.07;
        for layer in 0..spec.layers {
            let bottom = -0.5 * h * spec.layers as f64 + h * layer as f64;
            p.extend([bottom, bottom + h]);
            p.extend((0..spec.layer_params() - 2).map(|k| 1.0 + 0.37 * ((k * 7 + layer * 3) % 5) as f64));
        }
        if spec.geometry == Geometry::General {
            assert_eq!(spec.element, Element::Beam2D12, "the test has a reference for Beam2D12 only");
            p.extend([0.0, 0.0, 1.0, 0.1, -0.05, 1.0, 1.3, 0.08, 0.98, -0.12, 0.04, 1.0]);
        }
        p
    }

    /// One station's force and Jacobian through the thickness moments ([`station_moments`]) against the
    /// same station contracted point by point, with each point's own gradients (the generator before the
    /// moments), evaluated numerically.
    #[test]
    fn thickness_moments_equal_point_by_point_summation() {
        let specs = [
            spec(Element::Beam2D12, Material::SvkIsotropic, Integration::Full, 2),
            spec(Element::Beam2D12, Material::SvkAnisotropic, Integration::Full, 3),
            spec(Element::Beam3D24, Material::SvkAnisotropic, Integration::PoissonSplit, 1),
            spec(Element::Plate48, Material::SvkIsotropic, Integration::Full, 1),
            KernelSpec {
                geometry: Geometry::General,
                ..spec(Element::Beam2D12, Material::SvkIsotropic, Integration::Full, 2)
            },
            // The moments regroup a sum over points whose responses are each formed at their own F, so they are
            // exact for laws that are not polynomial in the thickness coordinate too.
            spec(Element::Beam2D12, Material::MooneyRivlin, Integration::Sri, 2),
            spec(Element::Beam3D24, Material::NeoHookean, Integration::Fbar, 1),
            KernelSpec {
                geometry: Geometry::General,
                ..spec(Element::Beam2D12, Material::NeoHookean, Integration::Full, 2)
            },
        ];
        for spec in specs {
            let (n, d) = (spec.n_coords(), spec.dim());
            let shapes = crate::element::formulation(spec.element).shapes();
            let laws = layer_laws(&spec);
            let station = &stations(&crate::element::points(&spec))[1];
            let mut g = Graph::new();
            let coords: Vec<ExprId> = (0..n).map(|i| g.input(i)).collect();
            let base = spec.prismatic_params();
            let e0: Option<Vec<ExprId>> =
                (spec.geometry == Geometry::General).then(|| (0..n).map(|i| g.param(base + i)).collect());
            let moments = station_moments(
                &mut g,
                &spec,
                &laws,
                station,
                &coords,
                e0.as_deref(),
                true,
                &mut StationNumbers::baked(),
            )
            .contract(&mut g, d, true);
            let zero = g.zero();
            let mut force = vec![zero; n];
            let mut upper = vec![vec![zero; n]; n];
            for pt in station {
                let layer_base = HEAD_PARAMS + pt.layer * spec.layer_params();
                let geo = point_geometry(&mut g, &spec, pt, layer_base);
                let f = deformation_gradient(&mut g, d, &geo.grads, &coords);
                let law = laws.get(pt.layer, pt.part);
                let r = match &e0 {
                    None => response(&mut g, d, law, &f, geo.weight, true),
                    Some(e0) => {
                        let j0 = deformation_gradient(&mut g, d, &geo.grads, e0);
                        let (a, det) = local_frame(&mut g, &j0);
                        let f_local = to_local(&mut g, &f, &a);
                        let weight = g.mul(geo.weight, det);
                        let r = response(&mut g, d, law, &f_local, weight, true);
                        let (p, a_tilde) = pull_back(&mut g, &a, &r.p, &r.a_tilde);
                        Response { p, a_tilde }
                    }
                };
                let c = contract(&mut g, d, &geo.grads, &r.p, Some(&r.a_tilde), 0..shapes);
                for (i, v) in c.force.into_iter().enumerate() {
                    force[i] = g.add(force[i], v);
                }
                for (i, j, v) in c.upper {
                    upper[i][j] = g.add(upper[i][j], v);
                }
            }
            let params = parameters(&spec);
            // A hyperelastic law needs det F > 0: near the straight element (r = X) on a prismatic reference.
            let straight: Vec<f64> = match (spec.material.is_hyperelastic(), spec.geometry, spec.element) {
                (true, Geometry::Prismatic, Element::Beam2D12) => {
                    vec![0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.3, 0.0, 1.0, 0.0, 0.0, 1.0]
                }
                (true, Geometry::Prismatic, Element::Beam3D24) => {
                    let node = |x: f64| [x, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
                    [node(0.0), node(1.3)].concat()
                }
                _ => vec![0.0; n],
            };
            let e: Vec<f64> = (0..n)
                .map(|i| params.get(base + i).copied().unwrap_or(0.0) + straight[i] + 0.01 * ((i * 37) % 11) as f64)
                .collect();
            let q_moments = g.eval(&moments.force, &e, &params);
            let q_points = g.eval(&force, &e, &params);
            let scale = q_points.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert!(scale > 0.0, "{spec}: a vanishing force tests nothing");
            for i in 0..n {
                assert!(
                    (q_moments[i] - q_points[i]).abs() <= 1e-12 * scale,
                    "{spec}: Q[{i}] {} vs {}",
                    q_moments[i],
                    q_points[i]
                );
            }
            assert_eq!(moments.upper.len(), n * (n + 1) / 2, "{spec}: the upper triangle");
            let k_points: Vec<ExprId> = moments.upper.iter().map(|&(i, j, _)| upper[i][j]).collect();
            let k_moments: Vec<ExprId> = moments.upper.iter().map(|&(_, _, v)| v).collect();
            let (a, b) = (g.eval(&k_moments, &e, &params), g.eval(&k_points, &e, &params));
            let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (k, &(i, j, _)) in moments.upper.iter().enumerate() {
                assert!((a[k] - b[k]).abs() <= 1e-12 * scale, "{spec}: K[{i}][{j}] {} vs {}", a[k], b[k]);
            }
        }
    }

    /// The layout of a split station's moments lists every moment the contraction reads exactly once.
    #[test]
    fn moment_layout_lists_each_active_moment_once() {
        let spec = spec(Element::Beam3D24, Material::SvkAnisotropic, Integration::PoissonSplit, 3);
        let pt = crate::element::points(&spec)[0];
        let layout = moment_layout(&spec, &pt);
        let mut seen = std::collections::BTreeSet::new();
        for entry in &layout {
            let key = match *entry {
                MomentEntry::P(c, j) => (0, c, j),
                MomentEntry::A(i, j) => {
                    assert!(i <= j, "Â entries are of the upper triangle");
                    (1, i, j)
                }
            };
            assert!(seen.insert(key), "moment {key:?} listed twice");
        }
        let mut g = Graph::new();
        let (station, _) = station_with_weight(&mut g, &spec, &pt, &mut StationNumbers::baked());
        let (_, active) = extended(&mut g, &station);
        let m = active.iter().filter(|&&a| a).count();
        let d = spec.dim();
        assert_eq!(layout.len(), d * m + (d * m) * (d * m + 1) / 2);
    }
}
