//! Element formulations as the generator sees them: quadrature points, and at each the shape-function
//! gradients ∂S_k/∂X_α and the volume weight, with the polynomial parts evaluated to numbers and the element
//! sizes and layer bounds kept as symbols.
//!
//! On a prismatic reference the gradients are affine in the thickness coordinates of a point (Beam2D12: y;
//! Beam3D24: y, z; Plate48: z): ∇S_k(p) = G0_k + Σ_m t_m(p) Gm_k at every point of one station (one ξ, or
//! one in-plane point), with the same G's for all of its points, whatever their layer. [`station_geometry`]
//! gives the G's, [`Formulation::thickness`] a point's t_m and weight, so the kernel can sum over the thickness
//! before the element-sized work.

pub mod beam2d12;
pub mod beam2d3q;
pub mod beam3d24;
pub mod beam3d3q;
pub mod plate48;

use crate::expr::{ExprId, Graph};
use crate::quadrature::{gauss_legendre, gauss_legendre_unit};
use crate::spec::{Element, KernelSpec};

/// A quadrature point: numbers known at build time.
#[derive(Clone, Copy, Debug)]
pub struct Point {
    /// In-element coordinates of the point (ξ along the beam; unused entries 0).
    pub xi: [f64; 2],
    /// Through-thickness abscissa on [−1, 1] within `layer`.
    pub t: f64,
    /// Beams in 3D: abscissa across the width (z) on [−1, 1]; 0 otherwise.
    pub s: f64,
    /// Numeric Gauss weight of the station (on [0, 1] along the element; plates: the in-plane product).
    pub station_weight: f64,
    /// Numeric Gauss weight within the station (on [−1, 1] through the thickness, and across the width).
    pub thickness_weight: f64,
    /// Layer the point belongs to.
    pub layer: usize,
    /// Which part of the constitutive law is integrated at this point.
    pub part: LawPart,
}

/// Part of the constitutive law integrated at a point: all of it, one half of the Poisson-locking split
/// (the ν = 0 part on the full rule, the Poisson coupling on reduced points), or one half of a decoupled
/// hyperelastic law (the isochoric energy on the full rule, the volumetric energy on the SRI / F-bar points).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum LawPart {
    /// The whole law.
    Whole,
    /// S = D0 ε with D0 diagonal (the ν = 0 part).
    NuZero,
    /// S = Dv ε (the Poisson coupling).
    Poisson,
    /// The isochoric energy Ψ_iso of a hyperelastic law (Ψ without U(J)).
    Isochoric,
    /// The volumetric energy U(J) = (κ/2)(J − 1)² of a hyperelastic law.
    Volumetric,
}

impl LawPart {
    /// Every part, in index order (`part as usize`).
    pub const ALL: [LawPart; 5] =
        [LawPart::Whole, LawPart::NuZero, LawPart::Poisson, LawPart::Isochoric, LawPart::Volumetric];
}

/// Points per direction of an element's tensor Gauss rule.
#[derive(Clone, Copy, Debug)]
pub struct Order {
    /// Gauss points along each in-element direction of the stations (ξ; a plate's ξ and η).
    pub stations: usize,
    /// Gauss points along each thickness coordinate, through one layer (and across a spatial beam's width).
    pub cross: usize,
}

/// A tensor Gauss rule: its stations (in-element coordinates, Gauss weight on [0, 1] per direction) and the
/// points `(t, s, weight)` through one layer (and across the width).
struct Rule {
    /// `(xi, weight)` of each station, in order (ξ-major).
    stations: Vec<([f64; 2], f64)>,
    /// `(t, s, weight)` of each point of a station within one layer, in order (t-major).
    cross: Vec<(f64, f64, f64)>,
}

impl Rule {
    /// The rule of `order` of `formulation`.
    fn of(formulation: &dyn Formulation, order: Order) -> Rule {
        Rule { stations: stations(formulation, order.stations), cross: cross(formulation, order.cross) }
    }
}

/// The stations of `n` Gauss points per direction: along ξ on a beam, over (ξ, η) on a plate (ξ-major).
fn stations(formulation: &dyn Formulation, n: usize) -> Vec<([f64; 2], f64)> {
    let line = gauss_legendre_unit(n);
    match formulation.station_dims() {
        1 => line.iter().map(|&(xi, w)| ([xi, 0.0], w)).collect(),
        _ => line.iter().flat_map(|&(xi, wx)| line.iter().map(move |&(eta, wy)| ([xi, eta], wx * wy))).collect(),
    }
}

/// The points `(t, s, weight)` of `n` Gauss points per thickness coordinate through one layer: (t, 0) for one
/// coordinate, a (t, s) square (t-major) for two.
fn cross(formulation: &dyn Formulation, n: usize) -> Vec<(f64, f64, f64)> {
    let line = gauss_legendre(n);
    match formulation.thickness_coords() {
        1 => line.iter().map(|&(t, w)| (t, 0.0, w)).collect(),
        _ => line.iter().flat_map(|&(t, wt)| line.iter().map(move |&(s, ws)| (t, s, wt * ws))).collect(),
    }
}

/// The quadrature points of `spec`, in a fixed order (deterministic output): station-major, then layer, then
/// the layer's points (its extra point last), from the element's full and reduced rules
/// ([`Formulation::full_rule`], [`Formulation::reduced_rule`]; the contract is the doc of
/// [`Integration`](crate::spec::Integration)):
///
/// * full: the full rule, whole law;
/// * poisson_split: the full rule with the ν = 0 part, plus at every station the one-point rule of each layer
///   (t = s = 0, the layer's exact weight 2 or 4) with the Poisson coupling — where the element places it is
///   its [`Formulation::thickness`];
/// * reduced: the reduced rule, whole law;
/// * sri: the full rule with the isochoric part, plus at every station one volumetric point per layer at
///   its mid-thickness (t = s = 0) carrying the layer's whole thickness weight (the full rule's weights summed);
/// * fbar: the full rule with the isochoric part, plus one station at the centre (ξ = ½, a plate's (½, ½); its
///   weight: the sum of the station weights) with one volumetric point per layer at t = s = 0 carrying the
///   layer's thickness weight — U(J_centre) times the layer element's reference volume, the F-bar energy of the
///   decoupled laws (on a general reference the kernel weights it by Σ w det U over the layer's full rule
///   instead, `kernel::moments`).
pub fn points(spec: &KernelSpec) -> Vec<Point> {
    use crate::spec::Integration;
    let formulation = formulation(spec.element);
    let full = Rule::of(formulation, formulation.full_rule());
    let point = |(xi, station_weight): ([f64; 2], f64), layer: usize, (t, s, thickness_weight), part| Point {
        xi,
        t,
        s,
        station_weight,
        thickness_weight,
        layer,
        part,
    };
    let through: f64 = full.cross.iter().map(|c| c.2).sum();
    let mid = (0.0, 0.0, through);
    let (rule, part, extra) = match spec.integration {
        Integration::Full => (full, LawPart::Whole, Vec::new()),
        Integration::PoissonSplit => {
            let one = cross(formulation, 1).into_iter().map(|c| (c, LawPart::Poisson)).collect();
            (full, LawPart::NuZero, one)
        }
        Integration::Reduced => (Rule::of(formulation, formulation.reduced_rule()), LawPart::Whole, Vec::new()),
        Integration::Sri => (full, LawPart::Isochoric, vec![(mid, LawPart::Volumetric)]),
        Integration::Fbar => (full, LawPart::Isochoric, Vec::new()),
    };
    let mut out = Vec::new();
    for &station in &rule.stations {
        for layer in 0..spec.layers {
            out.extend(rule.cross.iter().map(|&c| point(station, layer, c, part)));
            out.extend(extra.iter().map(|&(c, part)| point(station, layer, c, part)));
        }
    }
    if spec.integration == Integration::Fbar {
        let volume: f64 = rule.stations.iter().map(|s| s.1).sum();
        let centre = if formulation.station_dims() == 1 { [0.5, 0.0] } else { [0.5, 0.5] };
        out.extend((0..spec.layers).map(|layer| point((centre, volume), layer, mid, LawPart::Volumetric)));
    }
    out
}

/// What the kernel needs at one quadrature point.
pub struct PointGeometry {
    /// `grads[k][α]` = ∂S_k/∂X_α in material coordinates.
    pub grads: Gradients,
    /// dV0 of the point: numeric weight × element sizes × layer thickness.
    pub weight: ExprId,
}

/// The numbers that depend on the station (shape-function polynomials at ξ, the station's Gauss weight):
/// baked into the DAG as constants, or (one code for every station) read from runtime slots
/// `Param(base + k)`, in the order the element asks for them — the same order at every station.
#[derive(Clone, Debug)]
pub struct StationNumbers {
    base: Option<usize>,
    next: usize,
    /// The values of the slots, in slot order (empty when baked).
    pub values: Vec<f64>,
}

impl StationNumbers {
    /// Numbers baked in as constants.
    pub fn baked() -> Self {
        StationNumbers { base: None, next: 0, values: Vec::new() }
    }

    /// Numbers read from `Param(base..)`.
    pub fn slots(base: usize) -> Self {
        StationNumbers { base: Some(base), next: 0, values: Vec::new() }
    }

    /// A station-dependent number.
    pub fn number(&mut self, g: &mut Graph, v: f64) -> ExprId {
        let Some(base) = self.base else { return g.constant(v) };
        let k = self.next;
        self.next += 1;
        match self.values.get(k) {
            Some(&old) => assert_eq!(old.to_bits(), v.to_bits(), "station number {k} asked for with two values"),
            None => self.values.push(v),
        }
        g.param(base + k)
    }

    /// Start the same sequence of numbers again (another evaluation at the same station gets the same slots).
    pub fn rewind(&mut self) {
        self.next = 0;
    }
}

/// The affine decomposition of the gradients over one station: `basis[m][k][α]` is G0 for m = 0 and the
/// coefficient of the m-th thickness coordinate for m ≥ 1.
pub struct StationGeometry {
    /// `basis[m][k][α]`.
    pub basis: Vec<Vec<Vec<ExprId>>>,
}

/// Gradients `[k][α]` = ∂S_k/∂X_α of the shape functions at one point.
pub type Gradients = Vec<Vec<ExprId>>;

/// One element as the generator sees it: a unit type in the element's file, whose impl holds the element's
/// code. [`formulation`] is the one place an [`Element`] kind becomes one.
pub trait Formulation: Sync {
    /// Number of shape functions (nodal vectors).
    fn shapes(&self) -> usize;
    /// In-element directions of the stations: beams 1 (ξ), plates 2 (ξ, η).
    fn station_dims(&self) -> usize {
        1
    }
    /// Number of thickness coordinates (beams in the plane and plates: 1; beams in space: y and z, 2).
    fn thickness_coords(&self) -> usize {
        1
    }
    /// The full rule ([`points`]: `full`, and the main points of `poisson_split`, `sri`, `fbar`).
    fn full_rule(&self) -> Order;
    /// The reduced rule ([`points`]: `reduced`).
    fn reduced_rule(&self) -> Order;
    /// A point's thickness coordinates t_1.. (physical, in the element's frame: parameter expressions) and its
    /// dV0 without the station's Gauss weight [`Point::station_weight`]; the layer's bounds are
    /// `Param(layer_base)`, `Param(layer_base + 1)`.
    fn thickness(&self, g: &mut Graph, spec: &KernelSpec, pt: &Point, layer_base: usize) -> (Vec<ExprId>, ExprId);
    /// Gradients `[k][α]` at the station `xi` for thickness coordinates `coords` (affine in them); the numbers
    /// that depend on ξ come from `numbers`.
    fn gradients(&self, g: &mut Graph, xi: [f64; 2], coords: &[ExprId], numbers: &mut StationNumbers) -> Gradients;
}

/// The generator's formulation of `element`.
pub fn formulation(element: Element) -> &'static dyn Formulation {
    match element {
        Element::Beam2D12 => &beam2d12::Beam2d12,
        Element::Beam2D3Q => &beam2d3q::Beam2d3q,
        Element::Beam3D24 => &beam3d24::Beam3d24,
        Element::Beam3D3Q => &beam3d3q::Beam3d3q,
        Element::Plate48 => &plate48::Plate48,
    }
}

/// Gradients and weight at `pt`; the layer's bounds are `Param(layer_base)`, `Param(layer_base + 1)`.
pub fn point_geometry(g: &mut Graph, spec: &KernelSpec, pt: &Point, layer_base: usize) -> PointGeometry {
    let formulation = formulation(spec.element);
    let (coords, volume) = formulation.thickness(g, spec, pt, layer_base);
    let grads = formulation.gradients(g, pt.xi, &coords, &mut StationNumbers::baked());
    PointGeometry { grads, weight: g.scale(pt.station_weight, volume) }
}

/// G0 (the gradients at zero thickness coordinates) and Gm = ∇S(t = e_m) − G0 at the station `xi`: exact
/// because the gradients are affine in the thickness coordinates (checked by this module's tests). Leaves
/// `numbers` after the gradients' numbers (the caller takes the station weight next).
pub fn station_geometry(
    g: &mut Graph,
    spec: &KernelSpec,
    xi: [f64; 2],
    numbers: &mut StationNumbers,
) -> StationGeometry {
    let formulation = formulation(spec.element);
    let m = formulation.thickness_coords();
    let zero = g.zero();
    let one = g.one();
    numbers.rewind();
    let g0 = formulation.gradients(g, xi, &vec![zero; m], numbers);
    let mut basis = vec![g0.clone()];
    for k in 0..m {
        let unit: Vec<ExprId> = (0..m).map(|j| if j == k { one } else { zero }).collect();
        numbers.rewind();
        let at = formulation.gradients(g, xi, &unit, numbers);
        let gm = at.iter().zip(&g0).map(|(r, r0)| r.iter().zip(r0).map(|(&x, &x0)| g.sub(x, x0)).collect()).collect();
        basis.push(gm);
    }
    StationGeometry { basis }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::{Geometry, Integration, Material};

    /// ∇S(p) = G0 + Σ_m t_m(p) Gm at every point of every element, numerically (random parameters).
    #[test]
    fn gradients_are_affine_in_the_thickness_coordinates() {
        for element in [Element::Beam2D12, Element::Beam2D3Q, Element::Beam3D24, Element::Beam3D3Q, Element::Plate48] {
            for integration in [Integration::Full, Integration::PoissonSplit] {
                let spec = KernelSpec {
                    element,
                    material: Material::SvkAnisotropic,
                    integration,
                    layers: 3,
                    geometry: Geometry::Prismatic,
                    column: None,
                };
                let params: Vec<f64> = (0..spec.n_params()).map(|i| 0.3 + 0.17 * ((i * 7919) % 13) as f64).collect();
                for pt in points(&spec) {
                    let mut g = Graph::new();
                    let base = crate::spec::HEAD_PARAMS + pt.layer * spec.layer_params();
                    let geo = point_geometry(&mut g, &spec, &pt, base);
                    let mut numbers = StationNumbers::baked();
                    let station = station_geometry(&mut g, &spec, pt.xi, &mut numbers);
                    let (t, volume) = formulation(element).thickness(&mut g, &spec, &pt, base);
                    let weight = g.scale(pt.station_weight, volume);
                    assert_eq!(weight, geo.weight);
                    // The same station with its numbers in runtime slots after the parameters.
                    let mut slots = StationNumbers::slots(params.len());
                    let symbolic = station_geometry(&mut g, &spec, pt.xi, &mut slots);
                    let w_slot = slots.number(&mut g, pt.station_weight);
                    let w_symbolic = g.mul(w_slot, volume);
                    let mut extended = params.clone();
                    extended.extend_from_slice(&slots.values);
                    let (w, w_baked) = (g.eval(&[w_symbolic], &[], &extended)[0], g.eval(&[weight], &[], &params)[0]);
                    assert!((w - w_baked).abs() <= 1e-15 * w.abs(), "{element:?} {pt:?} weight");
                    for (m, basis) in station.basis.iter().enumerate() {
                        for (k, row) in basis.iter().enumerate() {
                            for (alpha, &baked) in row.iter().enumerate() {
                                let (a, b) = (
                                    g.eval(&[baked], &[], &params)[0],
                                    g.eval(&[symbolic.basis[m][k][alpha]], &[], &extended)[0],
                                );
                                assert!(
                                    (a - b).abs() <= 1e-15 * (1.0 + a.abs()),
                                    "{element:?} {pt:?} G{m} k {k} α {alpha}"
                                );
                                assert_eq!(
                                    g.as_constant(baked) == Some(0.0),
                                    g.as_constant(symbolic.basis[m][k][alpha]) == Some(0.0),
                                    "zero pattern"
                                );
                            }
                        }
                    }
                    let tv = g.eval(&t, &[], &params);
                    for (k, row) in geo.grads.iter().enumerate() {
                        for (alpha, &direct) in row.iter().enumerate() {
                            let want = g.eval(&[direct], &[], &params)[0];
                            let mut got = g.eval(&[station.basis[0][k][alpha]], &[], &params)[0];
                            for (m, tm) in tv.iter().enumerate() {
                                got += tm * g.eval(&[station.basis[m + 1][k][alpha]], &[], &params)[0];
                            }
                            assert!(
                                (got - want).abs() <= 1e-13 * (1.0 + want.abs()),
                                "{element:?} {pt:?} k {k} α {alpha}"
                            );
                        }
                    }
                }
            }
        }
    }
}

/// The stacking coordinate mid + t·h/2 of a point at normalised thickness `t` ∈ [−1, 1] in the layer whose bounds
/// are the parameters at `layer_base`, `layer_base + 1`, and the layer's half height h/2 (its dt Jacobian).
pub fn layer_coordinate(g: &mut Graph, t: f64, layer_base: usize) -> (ExprId, ExprId) {
    let (bottom, top) = (g.param(layer_base), g.param(layer_base + 1));
    let height = g.sub(top, bottom);
    let half_height = g.scale(0.5, height);
    let mid = {
        let s = g.add(bottom, top);
        g.scale(0.5, s)
    };
    let offset = g.scale(t, half_height);
    (g.add(mid, offset), half_height)
}
