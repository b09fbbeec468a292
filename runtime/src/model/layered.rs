//! Separate layer elements for the spatial elements — Beam3D24 (layers stacked along y) and Plate48 (layers
//! stacked along z) — written once for both (design §4, the paper's Fig. 2). [`super::Beam3dMesh`] and
//! [`super::PlateMesh`] use it for every layout but the combined multi-layer element.
//!
//! Both elements store each node as the 12 numbers [r, r_x, r_y, r_z] and an element's coordinates as its nodes'
//! blocks in element node order, so one description serves both: the laminate reference surface is meshed into
//! *cells* (beam: the N columns along x; plate: the nx × ny cells) over shared *nodes*; every layer k has one
//! single-layer element per cell (kernel layer count 1, the layer's own material) with its own reference surface
//! at the layer's mid-height o_k and its local normal coordinate in [−h_k/2, h_k/2].
//!
//! * [`Connection::Type1`]: each cell is a column of L elements with their own nodes (cell c, layer k at raw
//!   12·n_e·(cL + k), n_e nodes per element). Layers are tied at the interface points of the column — its n_e
//!   corner nodes (beam: ends A, B; plate: the 4 corners) — by the rows of [`laminate::interface_derivatives`]
//!   (C0: r and the interface tangents; C1: also the normal gradient). Neighbouring cells are joined at the
//!   laminate reference surface (normal coordinate 0): equal r, r_x, r_y, r_z of the *reference layer* (the layer
//!   containing 0; the one above when 0 is an interface) at (node, 0), and for C0 equal normal gradient of every
//!   other layer at the shared node. Every cell touching a node is joined to that node's *home cell* (the last,
//!   highest-index cell containing it: beam node i → column i, ξ = 0, the last node → the last column, ξ = 1; plate
//!   node (i, j) → cell (i, j), its corner 1, the far edges in the last cells). A star, not a ring: joining cells
//!   pairwise around an interior plate node would repeat 12 rows (C0: 12 + 3(L − 1)) per node, all redundant.
//! * [`Connection::Type2`]: every layer an ordinary mesh with shared nodes (layer k, node n at raw 12(N_n·k + n));
//!   layers tied at every interface node, evaluated in the node's home cell.
//!
//! No tie or join row is redundant: the 4 (beam: 2) corner states r, r_x, r_y, r_z at a fixed normal coordinate
//! determine an element's coordinates (the map is triangular: r_z, then r, r_x, r_y), so each column has exactly
//! one layer's coordinates (C1; C0: plus 3 per extra layer and node) and the home-cell joins make them shared.
//! DOF count before supports, N_n nodes, L layers: C1 → 12·N_n (one layer's), C0 → (12 + 3(L − 1))·N_n.
//!
//! Supports act on the laminate reference surface at a node; which rows they add is [`SupportLayers`] — see
//! [`LayeredMesh::support`] for the rows and for which of them are redundant. Loads, gravity and probes act on the
//! layer element containing the material point (a point on an interface: the lower layer; both are tied there).

use std::sync::Arc;

use crate::kernel::{ElementKernel, Geometry};

use super::laminate::{self, Connection, Continuity, Derivative, ElementPoint, ShapeEvaluator};
use super::{ElementInstance, Model, SupportLayers};

/// Coordinates per node of Beam3D24 and Plate48: r, r_x, r_y, r_z ∈ R³.
pub const NODE_COORDS: usize = 12;

/// Coordinate names within a node block, for row labels.
pub(crate) const COORD_NAMES: [&str; 12] =
    ["r.x", "r.y", "r.z", "r_x.x", "r_x.y", "r_x.z", "r_y.x", "r_y.y", "r_y.z", "r_z.x", "r_z.y", "r_z.z"];

/// How the layers of a Beam3D24 or Plate48 body become elements and constraints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LayerLayout {
    /// One element per cell integrating every layer (type 1 + C1 kinematics, no layer ties): the fast route.
    MultiLayerElement,
    /// Every layer its own single-layer elements, tied by constraint rows.
    Layers {
        /// Connection type.
        connection: Connection,
        /// Continuity between neighbouring layers.
        continuity: Continuity,
    },
}

/// What a clamped cross-section or edge node holds: r and every gradient, all components.
pub(crate) const CLAMPED: [(Derivative, [bool; 3]); 4] = [
    (Derivative::Value, [true; 3]),
    (Derivative::Dx, [true; 3]),
    (Derivative::Dy, [true; 3]),
    (Derivative::Dz, [true; 3]),
];

/// Every nodal vector of a node block, in block order.
const ALL: [Derivative; 4] = [Derivative::Value, Derivative::Dx, Derivative::Dy, Derivative::Dz];

/// What a pinned cross-section or edge node holds: r.
pub(crate) const PINNED: [(Derivative, [bool; 3]); 1] = [(Derivative::Value, [true; 3])];

/// The laminate reference surface meshed into cells: shared by every layer.
pub(crate) struct SurfaceMesh {
    /// Reference position of every node on the laminate reference surface.
    pub nodes: Vec<[f64; 3]>,
    /// Global node of each element node, per cell, in element node order.
    pub cells: Vec<Vec<usize>>,
    /// Element-local point of each element node (normal entry 0).
    pub corners: Vec<[f64; 3]>,
    /// Label of each cell, e.g. `element 3` or `element (1, 2)`.
    pub labels: Vec<String>,
    /// Mid-surface reference blocks [r, r_x, r_y, r_z] of every node (a curved body); `None`: flat, the
    /// nodes' positions with unit gradients.
    pub reference: Option<Vec<f64>>,
}

/// One layer's elements.
#[derive(Clone, Debug)]
struct Slab {
    /// Laminate normal coordinate of the layer's reference surface (its local 0).
    offset: f64,
    /// Laminate normal bounds of the layer.
    bottom: f64,
    top: f64,
    /// Raw coordinate indices of the layer's element in each cell.
    dofs: Vec<Vec<usize>>,
}

/// A point of one layer element: (layer, cell, element-local point with the layer's local normal coordinate).
type LayerPoint = (usize, usize, [f64; 3]);

/// Separate layer elements of one body: the layout, the ties already added to the model, and the geometry that
/// supports, loads and probes need.
pub struct LayeredMesh<S: ShapeEvaluator> {
    shape: S,
    /// Index of the stacking direction in local points and in space (beam: 1 = y; plate: 2 = z).
    normal_axis: usize,
    connection: Connection,
    continuity: Continuity,
    support_layers: SupportLayers,
    slabs: Vec<Slab>,
    reference_layer: usize,
    /// Local normal coordinate of the laminate reference surface in the reference layer.
    reference_local: f64,
    /// Element-local corner points, in element node order.
    corners: Vec<[f64; 3]>,
    /// Global node of each element node, per cell.
    cell_nodes: Vec<Vec<usize>>,
    /// Home cell of each node and the node's index within that cell.
    home: Vec<(usize, usize)>,
    labels: Vec<String>,
    thickness: f64,
}

impl<S: ShapeEvaluator> LayeredMesh<S> {
    /// Lay out the layers' elements over `surface` and build the model: raw coordinates and reference, one element
    /// per (layer, cell) with `kernel` and that layer's `params[k]`, the layer ties and (type 1) the joins.
    /// `bounds` are the layers' (bottom, top) normal coordinates about the laminate mid-surface.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn build(
        shape: S,
        normal_axis: usize,
        surface: SurfaceMesh,
        bounds: &[(f64, f64)],
        params: Vec<Vec<f64>>,
        kernel: Arc<dyn ElementKernel>,
        (connection, continuity): (Connection, Continuity),
        support_layers: SupportLayers,
    ) -> (Self, Model) {
        let l_count = bounds.len();
        let n_nodes = surface.nodes.len();
        let per_element = surface.corners.len() * NODE_COORDS;
        let thickness: f64 = bounds.iter().map(|(b, t)| t - b).sum();
        let tol = 1e-12 * thickness;
        let reference_layer = bounds.iter().position(|&(_, top)| top > tol).unwrap_or(l_count.saturating_sub(1));
        let n_coords = match connection {
            Connection::Type1 => per_element * l_count * surface.cells.len(),
            Connection::Type2 => NODE_COORDS * n_nodes * l_count,
        };
        let mut reference = vec![0.0; n_coords];
        let mut slabs = Vec::with_capacity(l_count);
        for (k, &(bottom, top)) in bounds.iter().enumerate() {
            let offset = 0.5 * (bottom + top);
            let dofs: Vec<Vec<usize>> = surface
                .cells
                .iter()
                .enumerate()
                .map(|(c, nodes)| match connection {
                    Connection::Type1 => (0..per_element).map(|a| per_element * (c * l_count + k) + a).collect(),
                    Connection::Type2 => nodes
                        .iter()
                        .flat_map(|&n| {
                            let base = NODE_COORDS * (n_nodes * k + n);
                            base..base + NODE_COORDS
                        })
                        .collect(),
                })
                .collect();
            for (cell, d) in surface.cells.iter().zip(&dofs) {
                let Some(mid) = &surface.reference else {
                    for (a, &n) in cell.iter().enumerate() {
                        let mut p = surface.nodes[n];
                        p[normal_axis] += offset;
                        let base = d[NODE_COORDS * a];
                        reference[base..base + 3].copy_from_slice(&p);
                        for v in 0..3 {
                            reference[base + 3 * (v + 1) + v] = 1.0;
                        }
                    }
                    continue;
                };
                // The layer element's nodal blocks are the mid-surface element's field and gradients at the
                // corners shifted by `offset` along the normal: its field is then exactly that field shifted (the
                // normal gradient is linear along the beam / bilinear over the plate cell, which the position
                // shape functions reproduce), so ties and joins hold exactly in the reference, also curved.
                let mid_element: Vec<f64> = cell
                    .iter()
                    .flat_map(|&n| (0..NODE_COORDS).map(move |c| NODE_COORDS * n + c))
                    .map(|i| mid.get(i).copied().unwrap_or(f64::NAN))
                    .collect();
                let local: Vec<usize> = (0..per_element).collect();
                for (a, corner) in surface.corners.iter().enumerate() {
                    let mut point = *corner;
                    point[normal_axis] = offset;
                    let at = ElementPoint { shape: &shape, dofs: &local, point: &point };
                    let base = d[NODE_COORDS * a];
                    for (v, derivative) in ALL.into_iter().enumerate() {
                        let value = laminate::evaluate(&at, derivative, &mid_element);
                        reference[base + 3 * v..base + 3 * v + 3].copy_from_slice(&value[..3]);
                    }
                }
            }
            slabs.push(Slab { offset, bottom, top, dofs });
        }
        let mut home = vec![(0, 0); n_nodes];
        for (c, cell) in surface.cells.iter().enumerate() {
            for (a, &n) in cell.iter().enumerate() {
                home[n] = (c, a);
            }
        }
        let general = kernel.key().geometry == Geometry::General;
        let mut elements = Vec::with_capacity(l_count * surface.cells.len());
        for (k, slab) in slabs.iter().enumerate() {
            for (d, label) in slab.dofs.iter().zip(&surface.labels) {
                let mut params = params.get(k).cloned().unwrap_or_default();
                // A general-geometry kernel reads the element's reference coordinates after its parameters.
                if general {
                    params.extend(d.iter().map(|&i| reference.get(i).copied().unwrap_or(f64::NAN)));
                }
                elements.push(ElementInstance {
                    dofs: d.clone(),
                    params,
                    kernel: kernel.clone(),
                    label: format!("layer {k}, {label}"),
                });
            }
        }
        let reference_local = match slabs.get(reference_layer) {
            Some(rho) if rho.bottom.abs() <= tol => rho.bottom - rho.offset,
            Some(rho) => -rho.offset,
            None => 0.0,
        };
        let mesh = LayeredMesh {
            shape,
            normal_axis,
            connection,
            continuity,
            support_layers,
            slabs,
            reference_layer,
            reference_local,
            corners: surface.corners,
            cell_nodes: surface.cells,
            home,
            labels: surface.labels,
            thickness,
        };
        let mut model = Model {
            n_coords,
            reference,
            elements,
            constraints: Default::default(),
            external_force: vec![0.0; n_coords],
        };
        mesh.add_layer_ties(&mut model);
        (mesh, model)
    }

    /// The layout these elements realise.
    pub fn layout(&self) -> LayerLayout {
        LayerLayout::Layers { connection: self.connection, continuity: self.continuity }
    }

    /// Connection type.
    pub fn connection(&self) -> Connection {
        self.connection
    }

    /// Continuity of the layer ties.
    pub fn continuity(&self) -> Continuity {
        self.continuity
    }

    /// Index of the reference layer: the layer containing the laminate reference surface (the one above when the
    /// surface is an interface).
    pub fn reference_layer(&self) -> usize {
        self.reference_layer
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.labels.len()
    }

    /// Element-local point of `corner` (an element node) with local normal coordinate `normal`.
    fn corner_point(&self, corner: usize, normal: f64) -> [f64; 3] {
        let mut p = self.corners.get(corner).copied().unwrap_or_default();
        p[self.normal_axis] = normal;
        p
    }

    /// The layer point of node `node` at local normal coordinate `normal` of layer `layer`, in the node's home
    /// cell.
    fn node_point(&self, layer: usize, node: usize, normal: f64) -> LayerPoint {
        let (cell, corner) = self.home.get(node).copied().unwrap_or_default();
        (layer, cell, self.corner_point(corner, normal))
    }

    fn element_point<'a>(&'a self, p: &'a LayerPoint) -> ElementPoint<'a> {
        let dofs = self.slabs.get(p.0).and_then(|s| s.dofs.get(p.1)).map(Vec::as_slice).unwrap_or_default();
        ElementPoint { shape: &self.shape, dofs, point: &p.2 }
    }

    fn tie(&self, model: &mut Model, a: LayerPoint, b: LayerPoint, d: Derivative, label: &str) {
        for row in laminate::tie(&self.element_point(&a), &self.element_point(&b), d, label) {
            model.constraints.push(row);
        }
    }

    /// Rows r_β(p) = r_β,reference(p) for the components in `mask`.
    fn hold(&self, model: &mut Model, p: LayerPoint, d: Derivative, directions: &[[f64; 3]], label: &str) {
        let point = self.element_point(&p);
        let value = laminate::evaluate(&point, d, &model.reference);
        for row in laminate::hold_along(&point, d, &value, directions, label) {
            model.constraints.push(row);
        }
    }

    /// Interface ties and (type 1) the joins of every cell to each node's home cell.
    fn add_layer_ties(&self, model: &mut Model) {
        let derivatives = laminate::interface_derivatives(&self.shape, self.continuity);
        let normal = self.shape.normal();
        let half: Vec<f64> = self.slabs.iter().map(|s| 0.5 * (s.top - s.bottom)).collect();
        let interfaces = self.slabs.len().saturating_sub(1);
        let axis = ["x", "y", "z"][self.normal_axis];
        match self.connection {
            Connection::Type1 => {
                for c in 0..self.cells() {
                    for k in 0..interfaces {
                        for corner in 0..self.corners.len() {
                            let label = format!("tie layers {k}/{}, {}, corner {corner}", k + 1, self.labels[c]);
                            let a = (k, c, self.corner_point(corner, half[k]));
                            let b = (k + 1, c, self.corner_point(corner, -half[k + 1]));
                            for &d in &derivatives {
                                self.tie(model, a, b, d, &label);
                            }
                        }
                    }
                }
                let rho = self.reference_layer;
                let all = ALL;
                for c in 0..self.cells() {
                    for corner in 0..self.corners.len() {
                        let Some(&n) = self.node_of(c, corner) else { continue };
                        let (home, home_corner) = self.home[n];
                        if home == c {
                            continue;
                        }
                        let label = format!(
                            "join {}/{} at node {n}, reference layer {rho} at {axis} = 0",
                            self.labels[home], self.labels[c]
                        );
                        let a = (rho, home, self.corner_point(home_corner, self.reference_local));
                        let b = (rho, c, self.corner_point(corner, self.reference_local));
                        for d in all {
                            self.tie(model, a, b, d, &label);
                        }
                        if self.continuity == Continuity::C0 {
                            for k in (0..self.slabs.len()).filter(|&k| k != rho) {
                                let label =
                                    format!("join {}/{} at node {n}, layer {k}", self.labels[home], self.labels[c]);
                                let a = (k, home, self.corner_point(home_corner, 0.0));
                                let b = (k, c, self.corner_point(corner, 0.0));
                                self.tie(model, a, b, normal, &label);
                            }
                        }
                    }
                }
            }
            Connection::Type2 => {
                for n in 0..self.home.len() {
                    for k in 0..interfaces {
                        let label = format!("tie layers {k}/{}, node {n}", k + 1);
                        let a = self.node_point(k, n, half[k]);
                        let b = self.node_point(k + 1, n, -half[k + 1]);
                        for &d in &derivatives {
                            self.tie(model, a, b, d, &label);
                        }
                    }
                }
            }
        }
    }

    /// Global node of element node `corner` of cell `c`.
    fn node_of(&self, c: usize, corner: usize) -> Option<&usize> {
        self.cell_nodes.get(c).and_then(|nodes| nodes.get(corner))
    }

    /// Hold the quantities `held` — (derivative, components) pairs — at `node` of the laminate reference surface
    /// to their reference values; `place` starts each row label. Rows by [`SupportLayers`]:
    ///
    /// * `Reference`: the reference layer at (node, normal coordinate 0), plus, when the normal gradient is held
    ///   and the continuity is C0, every other layer's normal gradient (so the whole cross-section is held). The
    ///   ties carry the rest: no redundant rows.
    /// * `EveryLayer` (the naive choice, default of type 2): where the support holds the whole cross-section (the
    ///   normal gradient is held: clamped), r and the normal gradient of every layer at its own node and the
    ///   tangent gradients of the reference layer at 0. Redundant, measured for L layers: 6(L − 1) per node with
    ///   C1 (the r and normal-gradient ties), 3(L − 1) with C0 (the r ties); same solution as `Reference`. A
    ///   support that leaves the cross-section free to rotate (pinned, simply supported) is held on the reference
    ///   layer only, as `Reference`: holding every layer's r there would also fix the through-thickness fibre
    ///   through the r ties ((h_k + h_{k+1})/2 · Δr_n = 0 with C1) — a silently stiffer support (measured: a
    ///   simply supported 2-layer plate lost 36 of 244 DOFs and was 9% stiffer).
    /// * `EveryCoordinate`: every held quantity of every layer at its own node (over-constrains through the
    ///   tangent ties; kept to show the failure).
    pub fn support(&self, model: &mut Model, node: usize, held: &[(Derivative, [bool; 3])], place: &str) {
        let axes = |mask: [bool; 3]| -> Vec<[f64; 3]> {
            (0..self.shape.dim()).filter(|&c| mask[c]).map(laminate::axis_unit::<3>).collect()
        };
        let held: Vec<(Derivative, Vec<[f64; 3]>)> = held.iter().map(|&(d, mask)| (d, axes(mask))).collect();
        self.support_along(model, node, &held, place);
    }

    /// [`support`](Self::support) holding the components of each derivative along the given unit directions
    /// (e.g. a curved plate edge's normal and tangent), in that order.
    pub fn support_along(&self, model: &mut Model, node: usize, held: &[(Derivative, Vec<[f64; 3]>)], place: &str) {
        let rho = self.reference_layer;
        let normal = self.shape.normal();
        let axis = ["x", "y", "z"][self.normal_axis];
        let reference_label = format!("{place}: reference layer {rho} at {axis} = 0, node {node}");
        let layer_label = |k: usize| format!("{place}: layer {k}, node {node}");
        let at_reference = self.node_point(rho, node, self.reference_local);
        let whole_section = held.iter().any(|&(d, _)| d == normal);
        for (d, directions) in held {
            let d = *d;
            let every_layer = match self.support_layers {
                SupportLayers::Reference => false,
                SupportLayers::EveryLayer => whole_section && (d == Derivative::Value || d == normal),
                SupportLayers::EveryCoordinate => true,
            };
            if every_layer {
                for k in 0..self.slabs.len() {
                    self.hold(model, self.node_point(k, node, 0.0), d, directions, &layer_label(k));
                }
                continue;
            }
            self.hold(model, at_reference, d, directions, &reference_label);
            if d == normal && self.continuity == Continuity::C0 {
                for k in (0..self.slabs.len()).filter(|&k| k != rho) {
                    self.hold(model, self.node_point(k, node, 0.0), d, directions, &layer_label(k));
                }
            }
        }
    }

    /// Local normal coordinate of the laminate reference surface (normal coordinate 0) in the reference layer.
    pub fn reference_local(&self) -> f64 {
        self.reference_local
    }

    /// Layer containing the laminate normal coordinate `normal` (a point on an interface: the lower layer).
    pub fn layer_at(&self, normal: f64) -> usize {
        let tol = 1e-9 * self.thickness;
        self.slabs.iter().position(|s| normal <= s.top + tol).unwrap_or(self.slabs.len().saturating_sub(1))
    }

    /// The layer element point of the material point `point` of cell `cell` (element-local, with the laminate's
    /// normal coordinate in the normal entry).
    fn material_point(&self, cell: usize, point: [f64; 3]) -> LayerPoint {
        let k = self.layer_at(point[self.normal_axis]);
        let mut local = point;
        local[self.normal_axis] -= self.slabs.get(k).map_or(0.0, |s| s.offset);
        (k, cell.min(self.cells().saturating_sub(1)), local)
    }

    /// Add the element-local generalized force `q` of layer `layer`'s element in cell `cell`.
    pub fn add_element_force(&self, model: &mut Model, layer: usize, cell: usize, q: &[f64]) {
        if let Some(dofs) = self.slabs.get(layer).and_then(|s| s.dofs.get(cell)) {
            for (&d, value) in dofs.iter().zip(q) {
                model.external_force[d] += value;
            }
        }
    }

    /// Add `q` (an element-local generalized force, e.g. the layer's self-weight) to every element of `layer`.
    pub fn add_to_every_cell(&self, model: &mut Model, layer: usize, q: &[f64]) {
        for cell in 0..self.cells() {
            self.add_element_force(model, layer, cell, q);
        }
    }

    /// A point force of fixed direction at the material point `point` of cell `cell` (element-local, laminate
    /// normal coordinate): S(P)ᵀ f on the layer element containing it.
    pub fn point_load(&self, model: &mut Model, cell: usize, point: [f64; 3], force: [f64; 3]) {
        let (k, c, local) = self.material_point(cell, point);
        let s = self.shape.shape(&local, Derivative::Value);
        let q: Vec<f64> = s.iter().flat_map(|sk| force.map(|f| sk * f)).collect();
        self.add_element_force(model, k, c, &q);
    }

    /// Displacement of the material point `point` of cell `cell` (as for [`point_load`](Self::point_load)) for raw
    /// coordinates `e`, against the reference `reference`.
    pub fn displacement(&self, reference: &[f64], e: &[f64], cell: usize, point: [f64; 3]) -> [f64; 3] {
        let p = self.material_point(cell, point);
        let point = self.element_point(&p);
        let r = laminate::evaluate(&point, Derivative::Value, e);
        let r0 = laminate::evaluate(&point, Derivative::Value, reference);
        std::array::from_fn(|c| r.get(c).copied().unwrap_or(f64::NAN) - r0.get(c).copied().unwrap_or(0.0))
    }

    /// Gradient vectors [r_x, r_y, r_z] at the material point `point` of cell `cell` (as for
    /// [`displacement`](Self::displacement)) for raw coordinates `e` (the reference's: `e` = the reference).
    pub fn gradients(&self, e: &[f64], cell: usize, point: [f64; 3]) -> [[f64; 3]; 3] {
        let p = self.material_point(cell, point);
        let point = self.element_point(&p);
        [Derivative::Dx, Derivative::Dy, Derivative::Dz].map(|d| {
            let g = laminate::evaluate(&point, d, e);
            std::array::from_fn(|c| g.get(c).copied().unwrap_or(f64::NAN))
        })
    }

    /// The coordinates of layer `layer`'s element in cell `cell` read from the raw vector `v` (missing: NaN).
    pub fn element_coords(&self, v: &[f64], layer: usize, cell: usize) -> Vec<f64> {
        let dofs = self.slabs.get(layer).and_then(|s| s.dofs.get(cell)).map(Vec::as_slice).unwrap_or_default();
        dofs.iter().map(|&d| v.get(d).copied().unwrap_or(f64::NAN)).collect()
    }
}

/// Infinitesimal rigid-body modes of a reference state stored as nodal blocks [r, r_x, r_y, r_z] (Beam3D24 and
/// Plate48, every layout): translations along x, y, z (positions move, gradients do not) and rotations about x,
/// y, z (δv = ω × v for every nodal vector: positions and gradients).
pub(crate) fn rigid_body_modes(reference: &[f64]) -> Vec<(String, Vec<f64>)> {
    let n = reference.len();
    let axes = ["x", "y", "z"];
    let mut modes = Vec::with_capacity(6);
    for (c, name) in axes.iter().enumerate() {
        let mut t = vec![0.0; n];
        for node in 0..n / NODE_COORDS {
            t[NODE_COORDS * node + c] = 1.0;
        }
        modes.push((format!("translation along {name}"), t));
    }
    for (c, name) in axes.iter().enumerate() {
        let mut w = [0.0; 3];
        w[c] = 1.0;
        let mut r = vec![0.0; n];
        for v in 0..n / 3 {
            let x = &reference[3 * v..3 * v + 3];
            r[3 * v] = w[1] * x[2] - w[2] * x[1];
            r[3 * v + 1] = w[2] * x[0] - w[0] * x[2];
            r[3 * v + 2] = w[0] * x[1] - w[1] * x[0];
        }
        modes.push((format!("rotation about {name}"), r));
    }
    modes
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constraints::{DEFAULT_TOLERANCE, eliminate};
    use crate::kernel::{Integration, generic};
    use crate::model::{
        Beam3dBody, Beam3dLayer, Beam3dMesh, Beam3dStiffness, Beam3dSupport, PlateBody, PlateEdge, PlateIntegration,
        PlateLayer, PlateMesh, PlateStiffness, PlateSupport, PoissonSampling,
    };

    const H: [f64; 3] = [0.01, 0.004, 0.02];

    fn layouts() -> Vec<(Connection, Continuity)> {
        let mut v = Vec::new();
        for connection in [Connection::Type1, Connection::Type2] {
            for continuity in [Continuity::C0, Continuity::C1] {
                v.push((connection, continuity));
            }
        }
        v
    }

    fn beam(layout: (Connection, Continuity), support_layers: SupportLayers) -> Beam3dMesh {
        let layers = H
            .iter()
            .map(|&h| Beam3dLayer {
                thickness: h,
                stiffness: Beam3dStiffness::Isotropic { lambda: 1e9, mu: 1e9 },
                density: 1000.0 + 1e4 * h,
                shear_correction: 1.0,
            })
            .collect();
        let body = Beam3dBody {
            length: 0.7,
            width: 0.05,
            elements: 3,
            layers,
            integration: Integration::Full,
            poisson_sampling: PoissonSampling::NeutralAxis,
        };
        let kernel = generic(body.layer_kernel_key()).expect("generic kernel");
        let (connection, continuity) = layout;
        Beam3dMesh::with_layout(body, LayerLayout::Layers { connection, continuity }, support_layers, kernel)
    }

    fn plate(layout: (Connection, Continuity), support_layers: SupportLayers) -> PlateMesh {
        let layers = H
            .iter()
            .map(|&h| PlateLayer {
                thickness: h,
                stiffness: PlateStiffness::Isotropic { lambda: 1e9, mu: 1e9 },
                density: 1000.0 + 1e4 * h,
            })
            .collect();
        let body = PlateBody { length: 0.6, width: 0.4, elements: [3, 2], layers, integration: PlateIntegration::Full };
        let kernel = generic(body.layer_kernel_key()).expect("generic kernel");
        let (connection, continuity) = layout;
        PlateMesh::with_layout(body, LayerLayout::Layers { connection, continuity }, support_layers, kernel)
            .expect("valid plate")
    }

    /// Every row holds in the reference state; (dofs, redundant) after elimination.
    fn check(model: &Model, what: &str) -> (usize, usize) {
        for row in &model.constraints.rows {
            let v: f64 = row.terms.iter().map(|&(i, a)| a * model.reference[i]).sum();
            assert!((v - row.rhs).abs() < 1e-13, "{what}: {} violated by {}", row.label, v - row.rhs);
        }
        let red = eliminate(model.n_coords, &model.constraints, DEFAULT_TOLERANCE).expect("consistent");
        (red.n_reduced(), red.redundant())
    }

    #[test]
    fn dofs_follow_the_design_and_no_tie_is_redundant() {
        let extra = 3 * (H.len() - 1);
        for layout in layouts() {
            let per_node = if layout.1 == Continuity::C0 { 12 + extra } else { 12 };
            let b = beam(layout, SupportLayers::Reference);
            assert_eq!(check(&b.model, "beam"), (per_node * 4, 0), "beam {layout:?}");
            let p = plate(layout, SupportLayers::Reference);
            assert_eq!(check(&p.model, "plate"), (per_node * 12, 0), "plate {layout:?}");
        }
    }

    #[test]
    fn supports_hold_the_reference_surface_and_naive_rows_are_redundant() {
        let l1 = H.len() - 1;
        for layout in layouts() {
            let per_node = if layout.1 == Continuity::C0 { 12 + 3 * l1 } else { 12 };
            let naive = if layout.1 == Continuity::C0 { 3 * l1 } else { 6 * l1 };
            for (support_layers, redundant) in [(SupportLayers::Reference, 0), (SupportLayers::EveryLayer, naive)] {
                let mut b = beam(layout, support_layers);
                b.support(0, Beam3dSupport::Clamped, "clamp");
                assert_eq!(check(&b.model, "beam"), (per_node * 3, redundant), "beam {layout:?} {support_layers:?}");
                let mut p = plate(layout, support_layers);
                p.support(PlateEdge::XStart, PlateSupport::Clamped, "clamp");
                let held = 3 * redundant;
                assert_eq!(check(&p.model, "plate"), (per_node * 9, held), "plate {layout:?} {support_layers:?}");
                p.support(PlateEdge::XEnd, PlateSupport::SimplySupported, "ss");
                check(&p.model, "plate ss");
            }
        }
    }

    #[test]
    fn loads_and_probes_land_on_the_layer_elements() {
        for layout in layouts() {
            let mut b = beam(layout, SupportLayers::Reference);
            b.gravity([0.0, -10.0, 0.0]);
            b.point_load(0.7, 0.016, 0.01, [3.0, 0.0, 0.0]);
            let mut p = plate(layout, SupportLayers::Reference);
            p.gravity([0.0, 0.0, -10.0]);
            p.point_load(0.3, 0.4, 0.016, [3.0, 0.0, 0.0]);
            for (model, modes, mass, axis) in
                [(&b.model, b.rigid_body_modes(), b.mass(), 1), (&p.model, p.rigid_body_modes(), p.mass(), 2)]
            {
                let work = |v: &[f64]| -> f64 { v.iter().zip(&model.external_force).map(|(a, b)| a * b).sum() };
                assert!((work(&modes[axis].1) + 10.0 * mass).abs() < 1e-12 * mass, "{layout:?}");
                assert!((work(&modes[0].1) - 3.0).abs() < 1e-12, "{layout:?}");
                // every nodal position moved 1 mm along the stacking direction: every material point follows
                let mut e = model.reference.clone();
                for (i, x) in e.iter_mut().enumerate() {
                    if i % 12 == axis {
                        *x += 1e-3;
                    }
                }
                let d =
                    if axis == 1 { b.displacement(&e, 0.35, 0.017, 0.02) } else { p.displacement(&e, 0.5, 0.1, 0.017) };
                assert!((d[axis] - 1e-3).abs() < 1e-15 && d[0].abs() < 1e-15, "{layout:?}: {d:?}");
            }
        }
    }
}
