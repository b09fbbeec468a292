//! Planar laminated beam bodies (Beam2D12) along x, in three layouts:
//!
//! * [`Beam2dLayout::MultiLayerElement`] — one element per column integrating every layer's slab with its own
//!   material (the "multi-layer material model", Liu, Tian & Hu 2011). Node i at x = i·l_e, y = 0 with raw
//!   coordinates [r, r_x, r_y] ∈ R⁶ at 6i..6i+6, shared between columns. Kinematically connection type 1 with C1
//!   continuity; the fastest route, and what a type 1 + C1 scene runs by default.
//! * [`Beam2dLayout::Layers`] with [`Connection::Type1`] — each column a multi-layer element whose layers are
//!   separate Beam2D12 elements (kernel layer count 1), each with its own 12 raw coordinates (column j, layer k at
//!   12(jL + k)), its own reference line at its mid-height y_k and local y ∈ [−h_k/2, h_k/2]. Layers are tied at
//!   the two ends A (ξ = 0) and B (ξ = 1) of each interface line (C0: r, r_x; C1: also r_y). Neighbouring columns
//!   are joined at the laminate reference surface y = 0: equal r, r_x, r_y of the *reference layer* (the layer
//!   containing y = 0; the layer above when y = 0 is an interface) at (node, y = 0), and for C0 equal r_y of
//!   every other layer at the shared node (for C1 those rows would be redundant and are not added).
//! * [`Beam2dLayout::C0Column`] — connection type 1 with C0 continuity in the column's own independent
//!   coordinates: node i holds, at (6 + 2(L−1))·i, the reference surface's r, r_x, r_y (the reference layer's
//!   field at y = 0) and then r_y of every other layer in ascending order; column j reads nodes j and j+1 and is
//!   one C0 column kernel (generated per layer count, or the generic column). The interface ties are built into
//!   the coordinates ([`crate::kernel::generic::column`]) and neighbouring columns share the node, so the model has
//!   no tie rows at all — the same kinematics as `Layers { Type1, C0 }` with the global elimination, to round-off.
//!   Each layer's field is [`ColumnLayerShape`] in the laminate's y.
//! * [`Beam2dLayout::Layers`] with [`Connection::Type2`] — each layer an ordinary chain of Beam2D12 elements with
//!   shared nodes (layer k, node i at 6((N+1)k + i)), its own reference line and local y; layers tied at every
//!   interface node i (evaluated in element i at ξ = 0, the last node in the last element at ξ = 1).
//!
//! DOF count before supports, N columns, L layers: C1 → 6(N+1) (one layer's), C0 → (6 + 2(L−1))(N+1).
//!
//! Supports act on the reference surface at the body's ends; which rows they add is [`SupportLayers`]. Loads,
//! gravity and probes act on the layer element containing the material point (a point on an interface uses the
//! lower layer; both are tied there).
//!
//! The reference line is straight along x or a circular arc ([`ReferenceLine::Arc`], built by
//! [`Beam2dMesh::with_reference_line`]; every connection type 1 layout, and type 2 with one layer): material
//! points are then (s, y) with s the arc length from the start and y the offset along the normal, and the
//! elements run on the general-geometry kernel (parameters followed by each element's e0).

use std::sync::Arc;

use crate::constraints::{ConstraintRow, LinearConstraints};
use crate::element::beam2d12;
use crate::kernel::{ElementKernel, Geometry, MaterialKind};

use super::c0_column::ColumnLayerShape;
use super::laminate::{self, Beam2d12Shape, Connection, Continuity, Derivative, ElementPoint, ShapeEvaluator};
use super::reference_line::{CURVED_TYPE2, ReferenceLine};
use super::{ElementInstance, Model};
use crate::kernel::generic::column::{column_coords, layer_maps};

/// In-plane stiffness of a layer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Beam2dStiffness {
    /// Isotropic SVK: planar Lamé pair (plane stress: λ* = 2λμ/(λ+2μ)) and shear modulus μ.
    Isotropic {
        /// Planar λ.
        lambda: f64,
        /// Shear modulus μ.
        mu: f64,
    },
    /// General planar Voigt stiffness C (S_v = C E_v, Voigt [E11, E22, 2E12]), e.g. a rotated orthotropic ply.
    Voigt([[f64; 3]; 3]),
}

impl Beam2dStiffness {
    /// The planar Voigt stiffness.
    pub fn voigt(&self) -> [[f64; 3]; 3] {
        match *self {
            Beam2dStiffness::Isotropic { lambda: l, mu: m } => {
                [[l + 2.0 * m, l, 0.0], [l, l + 2.0 * m, 0.0], [0.0, 0.0, m]]
            }
            Beam2dStiffness::Voigt(c) => c,
        }
    }
}

/// One layer of a planar laminate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Beam2dLayer {
    /// Thickness (m), along y.
    pub thickness: f64,
    /// In-plane stiffness.
    pub stiffness: Beam2dStiffness,
    /// Density ρ.
    pub density: f64,
}

impl Beam2dLayer {
    /// An isotropic layer from its planar Lamé pair.
    pub fn isotropic(thickness: f64, lambda: f64, mu: f64, density: f64) -> Self {
        Beam2dLayer { thickness, stiffness: Beam2dStiffness::Isotropic { lambda, mu }, density }
    }
}

/// How the layers of a body become elements and constraints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Beam2dLayout {
    /// One element per column integrating all layers (type 1 + C1 kinematics, no layer ties).
    MultiLayerElement,
    /// One C0 column kernel per column on the column's independent coordinates (type 1 + C0, no layer ties).
    C0Column,
    /// Every layer its own Beam2D12 elements, tied by constraint rows.
    Layers {
        /// Connection type.
        connection: Connection,
        /// Continuity between neighbouring layers.
        continuity: Continuity,
    },
}

/// Which rows a support adds when the layers are separate elements (ignored by
/// [`Beam2dLayout::MultiLayerElement`], whose support fixes the shared node).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SupportLayers {
    /// "Careful": only the reference layer at y = 0 (clamped: r, r_x, r_y; pinned: r) plus, for a clamped C0
    /// laminate, every other layer's r_y (so the whole cross-section is held). The ties carry the rest: no
    /// redundant rows.
    Reference,
    /// "Naive": every layer's node is held — its r and its r_y — plus the reference layer's r_x at y = 0, where
    /// the support holds the whole cross-section (clamped). The rows that repeat what the ties already imply are
    /// redundant (consistent) and dropped by the elimination: 4(L−1) for C1 and 2(L−1) for C0. Same solution as
    /// [`Reference`](Self::Reference). A pinned support leaves the cross-section free to rotate and is held on
    /// the reference layer only (as `Reference`): every layer's r held would also fix r_y through the r ties
    /// ((h_k + h_{k+1})/2 · Δr_y = 0 with C1), turning the pin into a near clamp (measured: a pinned–pinned
    /// sandwich 4× too stiff). The default of a connection type 2 scene.
    EveryLayer,
    /// Every layer's nodal r, r_x and r_y held (the most naive clamp). This **over-constrains** (consistently,
    /// so silently): the r_x tie at the support node is evaluated off the layers' reference lines,
    /// r_x(0, y) = r_x^A + y (r_y^B − r_y^A)/l, so with every nodal r_x fixed it becomes an equation on the next
    /// node's r_y — 2(L−1) rows beyond the careful set for C0, 2 for C1 (whose r_y ties make the next node's
    /// r_y one vector); L = 1 is unaffected. Kept to show the failure; not reachable from a scene.
    EveryCoordinate,
}

/// Geometry and layup of a straight planar laminated beam along x from 0 to `length`.
#[derive(Clone, Debug)]
pub struct Beam2dBody {
    /// Length along x.
    pub length: f64,
    /// Out-of-plane width (z).
    pub width: f64,
    /// Element columns along x.
    pub elements: usize,
    /// Layers bottom to top (y = 0 is the laminate mid-surface).
    pub layers: Vec<Beam2dLayer>,
    /// Elements and ties.
    pub layout: Beam2dLayout,
    /// Rows a support adds (separate layer elements only).
    pub support_layers: SupportLayers,
}

impl Beam2dBody {
    /// Layers integrated by one element: L for the multi-layer element and the C0 column, 1 for separate layer
    /// elements.
    pub fn kernel_layers(&self) -> usize {
        match self.layout {
            Beam2dLayout::MultiLayerElement | Beam2dLayout::C0Column => self.layers.len(),
            Beam2dLayout::Layers { .. } => 1,
        }
    }

    /// The reference layer: the layer containing the laminate mid-surface y = 0 (the one above when y = 0 is an
    /// interface). Supports and the joins between type-1 columns act on its field at y = 0.
    pub fn reference_layer(&self) -> usize {
        let total: f64 = self.layers.iter().map(|l| l.thickness).sum();
        let tol = 1e-12 * total;
        let bounds = layer_bounds(&self.layers);
        bounds.iter().position(|&(_, top)| top > tol).unwrap_or(self.layers.len().saturating_sub(1))
    }

    /// Material model of the kernel: anisotropic as soon as one layer has a general Voigt stiffness (isotropic
    /// layers then enter through their Voigt matrix).
    pub fn material_kind(&self) -> MaterialKind {
        if self.layers.iter().any(|l| matches!(l.stiffness, Beam2dStiffness::Voigt(_))) {
            MaterialKind::SvkAnisotropic
        } else {
            MaterialKind::SvkIsotropic
        }
    }
}

/// Support of a whole cross-section.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Beam2dSupport {
    /// Position and both gradients fixed.
    Clamped,
    /// Position fixed.
    Pinned,
}

/// A run of layers integrated by one element per column, with the element's raw coordinates per column — or,
/// in a C0 column, one layer whose field is a combination of the column's coordinates.
#[derive(Clone, Debug)]
struct Slab {
    /// Laminate y of the elements' reference line (their local y = 0; 0 in a C0 column).
    y_ref: f64,
    /// Laminate y bounds of the slab.
    y_bot: f64,
    y_top: f64,
    /// Layers it integrates.
    first_layer: usize,
    layer_count: usize,
    /// Raw coordinate indices the slab's field reads in each column (its element's 12, or the column's).
    dofs: Vec<Vec<usize>>,
    /// The layer's field in the column's coordinates (C0 column only); `None`: the Beam2D12 element's own.
    column_shape: Option<ColumnLayerShape>,
}

impl Slab {
    /// Local y of the middle of the slab (where a layer's "own reference line" is).
    fn mid_local(&self) -> f64 {
        0.5 * (self.y_bot + self.y_top) - self.y_ref
    }
}

/// A meshed planar beam body and the model being built from it.
pub struct Beam2dMesh {
    /// The body.
    pub body: Beam2dBody,
    /// The model (elements, reference, constraints, external force).
    pub model: Model,
    slabs: Vec<Slab>,
    /// Slab holding the reference surface y = 0.
    reference_slab: usize,
    /// Beam2D12 shape functions of one element (length l_e).
    element_shape: Beam2d12Shape,
    /// Raw coordinates per node (6, or 6 + 2(L − 1) in a C0 column); nodes are contiguous blocks.
    node_block: usize,
    /// The reference line the nodes were placed on.
    line: ReferenceLine,
}

const COORD_NAMES: [&str; 6] = ["r.x", "r.y", "r_x.x", "r_x.y", "r_y.x", "r_y.y"];

impl Beam2dMesh {
    /// Mesh `body` with `kernel` for every element; its key must have
    /// [`kernel_layers`](Beam2dBody::kernel_layers) layers and [`material_kind`](Beam2dBody::material_kind)
    /// (checked when the model is assembled). Adds the layer ties and assembly conditions of the layout.
    pub fn new(body: Beam2dBody, kernel: Arc<dyn ElementKernel>) -> Self {
        Self::build(body, kernel, ReferenceLine::Straight)
    }

    /// [`new`](Self::new) on the reference line `line`, with a [`Geometry::General`] kernel for a curved line
    /// (its parameters get each element's reference coordinates appended). Every connection type 1 layout is
    /// available curved: the layers' own reference lines are the mid-surface element's field shifted along its
    /// normal (`offset_element`), so ties and joins hold exactly in the reference. Connection type 2 with more
    /// than one layer is an error: its layers share nodes along offset lines, whose gradients cannot match the
    /// neighbouring elements' shifted fields and the interface ties at once on an interpolated arc.
    pub fn with_reference_line(
        body: Beam2dBody,
        kernel: Arc<dyn ElementKernel>,
        line: ReferenceLine,
    ) -> Result<Self, String> {
        line.check(kernel.key().geometry)?;
        if line.is_curved()
            && matches!(body.layout, Beam2dLayout::Layers { connection: Connection::Type2, .. })
            && body.layers.len() > 1
        {
            return Err(CURVED_TYPE2.to_string());
        }
        Ok(Self::build(body, kernel, line))
    }

    fn build(body: Beam2dBody, kernel: Arc<dyn ElementKernel>, line: ReferenceLine) -> Self {
        let node_reference = |s: f64, y: f64| line.node_reference(s, y);
        let n = body.elements;
        let le = body.length / n as f64;
        let bounds = layer_bounds(&body.layers);
        let total: f64 = body.layers.iter().map(|l| l.thickness).sum();
        let l_count = body.layers.len();
        let reference_layer = body.reference_layer();
        let element_shape = Beam2d12Shape { length: le };
        let mut node_block = 6;
        let (slabs, n_coords, reference) = match body.layout {
            Beam2dLayout::MultiLayerElement => {
                let dofs = (0..n).map(|j| (6 * j..6 * j + 12).collect()).collect();
                let slab = Slab {
                    y_ref: 0.0,
                    y_bot: -0.5 * total,
                    y_top: 0.5 * total,
                    first_layer: 0,
                    layer_count: l_count,
                    dofs,
                    column_shape: None,
                };
                let mut reference = vec![0.0; 6 * (n + 1)];
                for i in 0..=n {
                    reference[6 * i..6 * i + 6].copy_from_slice(&node_reference(i as f64 * le, 0.0));
                }
                (vec![slab], 6 * (n + 1), reference)
            }
            Beam2dLayout::C0Column => {
                let per_column = column_coords(l_count);
                node_block = per_column / 2;
                let mut reference = vec![0.0; node_block * (n + 1)];
                for i in 0..=n {
                    let node = &mut reference[node_block * i..node_block * (i + 1)];
                    let mid = node_reference(i as f64 * le, 0.0);
                    node[..6].copy_from_slice(&mid);
                    for v in 3..node_block / 2 {
                        // every other layer's r_y = the reference surface's (its normal)
                        node[2 * v..2 * v + 2].copy_from_slice(&mid[4..6]);
                    }
                }
                let dofs: Vec<Vec<usize>> =
                    (0..n).map(|j| (node_block * j..node_block * j + per_column).collect()).collect();
                let slabs = layer_maps(le, &bounds, reference_layer)
                    .into_iter()
                    .zip(&bounds)
                    .enumerate()
                    .map(|(k, (map, &(bot, top)))| Slab {
                        y_ref: 0.0,
                        y_bot: bot,
                        y_top: top,
                        first_layer: k,
                        layer_count: 1,
                        dofs: dofs.clone(),
                        column_shape: Some(ColumnLayerShape { element: element_shape, map, vectors: per_column / 2 }),
                    })
                    .collect();
                (slabs, node_block * (n + 1), reference)
            }
            Beam2dLayout::Layers { connection: Connection::Type1, .. } => {
                let n_coords = 12 * l_count * n;
                let mut reference = vec![0.0; n_coords];
                let slabs = bounds
                    .iter()
                    .enumerate()
                    .map(|(k, &(bot, top))| {
                        let y_ref = 0.5 * (bot + top);
                        let dofs: Vec<Vec<usize>> =
                            (0..n).map(|j| (12 * (j * l_count + k)..12 * (j * l_count + k + 1)).collect()).collect();
                        for (j, d) in dofs.iter().enumerate() {
                            let (a, b) = (node_reference(j as f64 * le, 0.0), node_reference((j + 1) as f64 * le, 0.0));
                            let [ra, rb] = offset_element(&a, &b, le, y_ref);
                            reference[d[0]..d[0] + 6].copy_from_slice(&ra);
                            reference[d[6]..d[6] + 6].copy_from_slice(&rb);
                        }
                        Slab { y_ref, y_bot: bot, y_top: top, first_layer: k, layer_count: 1, dofs, column_shape: None }
                    })
                    .collect();
                (slabs, n_coords, reference)
            }
            Beam2dLayout::Layers { connection: Connection::Type2, .. } => {
                let n_coords = 6 * (n + 1) * l_count;
                let mut reference = vec![0.0; n_coords];
                let slabs = bounds
                    .iter()
                    .enumerate()
                    .map(|(k, &(bot, top))| {
                        let y_ref = 0.5 * (bot + top);
                        let base = 6 * (n + 1) * k;
                        for i in 0..=n {
                            reference[base + 6 * i..base + 6 * i + 6]
                                .copy_from_slice(&node_reference(i as f64 * le, y_ref));
                        }
                        let dofs = (0..n).map(|j| (base + 6 * j..base + 6 * j + 12).collect()).collect();
                        Slab { y_ref, y_bot: bot, y_top: top, first_layer: k, layer_count: 1, dofs, column_shape: None }
                    })
                    .collect();
                (slabs, n_coords, reference)
            }
        };
        let reference_slab = match body.layout {
            Beam2dLayout::MultiLayerElement => 0,
            Beam2dLayout::C0Column | Beam2dLayout::Layers { .. } => reference_layer,
        };
        let anisotropic = body.material_kind() == MaterialKind::SvkAnisotropic;
        // The slabs one kernel call integrates: a C0 column's kernel spans every layer (laminate y, y_ref = 0).
        let kernel_slabs = match body.layout {
            Beam2dLayout::C0Column => vec![Slab {
                y_ref: 0.0,
                y_bot: -0.5 * total,
                y_top: 0.5 * total,
                first_layer: 0,
                layer_count: l_count,
                dofs: slabs[0].dofs.clone(),
                column_shape: None,
            }],
            _ => slabs.clone(),
        };
        let mut elements = Vec::with_capacity(n * kernel_slabs.len());
        for (s, slab) in kernel_slabs.iter().enumerate() {
            let mut params = vec![le, body.width];
            let slab_layers = bounds.iter().zip(&body.layers).skip(slab.first_layer).take(slab.layer_count);
            for (&(bot, top), layer) in slab_layers {
                params.extend_from_slice(&[bot - slab.y_ref, top - slab.y_ref]);
                match (anisotropic, layer.stiffness) {
                    (false, Beam2dStiffness::Isotropic { lambda, mu }) => params.extend_from_slice(&[lambda, mu]),
                    (_, stiffness) => {
                        let c = stiffness.voigt();
                        params.extend_from_slice(&[c[0][0], c[0][1], c[0][2], c[1][1], c[1][2], c[2][2]]);
                    }
                }
            }
            for (j, d) in slab.dofs.iter().enumerate() {
                let label = match body.layout {
                    Beam2dLayout::MultiLayerElement => format!("element {j}"),
                    Beam2dLayout::C0Column => format!("column {j}"),
                    Beam2dLayout::Layers { .. } => format!("layer {s}, element {j}"),
                };
                // A general-geometry kernel reads the element's reference coordinates after its parameters.
                let mut params = params.clone();
                if kernel.key().geometry == Geometry::General {
                    params.extend(d.iter().map(|&i| reference.get(i).copied().unwrap_or(f64::NAN)));
                }
                elements.push(ElementInstance { dofs: d.clone(), params, kernel: kernel.clone(), label });
            }
        }
        let model = Model {
            n_coords,
            reference,
            elements,
            constraints: LinearConstraints::default(),
            external_force: vec![0.0; n_coords],
        };
        let mut mesh = Beam2dMesh { body, model, slabs, reference_slab, element_shape, node_block, line };
        mesh.add_layer_ties();
        mesh
    }

    /// Element length.
    pub fn element_length(&self) -> f64 {
        self.body.length / self.body.elements as f64
    }

    /// Total laminate thickness.
    pub fn thickness(&self) -> f64 {
        self.body.layers.iter().map(|l| l.thickness).sum()
    }

    /// Index of the reference layer: the layer containing y = 0 (the one above when y = 0 is an interface).
    /// For the multi-layer element, 0 (its single element holds every layer).
    pub fn reference_layer(&self) -> usize {
        self.reference_slab
    }

    /// Node index at x = 0 or x = L (the only cross-sections a support can hold).
    pub fn end_node(&self, at_end: bool) -> usize {
        if at_end { self.body.elements } else { 0 }
    }

    /// Shape functions of slab `s`'s field in the coordinates it reads.
    fn shape_of(&self, s: usize) -> &dyn ShapeEvaluator {
        match &self.slabs[s].column_shape {
            Some(column) => column,
            None => &self.element_shape,
        }
    }

    /// Slab `s`'s field at (column, ξ, local y).
    fn point(&self, s: usize, column: usize, xi: f64, y: f64) -> PointAt<'_> {
        PointAt { shape: self.shape_of(s), dofs: &self.slabs[s].dofs[column], point: [xi, y] }
    }

    /// Column and ξ at which node i is evaluated (element i at ξ = 0; the last node in the last element).
    fn node_place(&self, node: usize) -> (usize, f64) {
        if node < self.body.elements { (node, 0.0) } else { (self.body.elements - 1, 1.0) }
    }

    /// Local y of the laminate reference surface y = 0 in the reference slab.
    fn reference_local_y(&self) -> f64 {
        let slab = &self.slabs[self.reference_slab];
        let tol = 1e-12 * self.thickness();
        if slab.y_bot.abs() <= tol { slab.y_bot - slab.y_ref } else { -slab.y_ref }
    }

    /// Continuity between the layers, if each layer has its own field (separate elements or a C0 column).
    fn continuity(&self) -> Option<Continuity> {
        match self.body.layout {
            Beam2dLayout::MultiLayerElement => None,
            Beam2dLayout::C0Column => Some(Continuity::C0),
            Beam2dLayout::Layers { continuity, .. } => Some(continuity),
        }
    }

    fn push_rows(&mut self, rows: Vec<ConstraintRow>) {
        for row in rows {
            self.model.constraints.push(row);
        }
    }

    /// Rows r_β(a) − r_β(b) = 0 between (slab, column, ξ, local y) points.
    fn tie_points(&mut self, a: (usize, usize, f64, f64), b: (usize, usize, f64, f64), d: Derivative, label: &str) {
        let (pa, pb) = (self.point(a.0, a.1, a.2, a.3), self.point(b.0, b.1, b.2, b.3));
        let rows = laminate::tie(&pa.get(), &pb.get(), d, label);
        self.push_rows(rows);
    }

    /// Rows r_β(p) = r_β,reference(p) + offset at a (slab, column, ξ, local y) point.
    fn hold_point(&mut self, p: (usize, usize, f64, f64), d: Derivative, offset: [f64; 2], label: &str) {
        let at = self.point(p.0, p.1, p.2, p.3);
        let point = at.get();
        let value = laminate::evaluate(&point, d, &self.model.reference);
        let target = [value[0] + offset[0], value[1] + offset[1]];
        let rows = laminate::hold(&point, d, &target, label);
        self.push_rows(rows);
    }

    /// Interface ties and (type 1) the assembly conditions between columns.
    fn add_layer_ties(&mut self) {
        let Beam2dLayout::Layers { connection, continuity } = self.body.layout else { return };
        let derivatives = laminate::interface_derivatives(&self.element_shape, continuity);
        let n = self.body.elements;
        let half: Vec<f64> = self.body.layers.iter().map(|l| 0.5 * l.thickness).collect();
        let rho = self.reference_slab;
        match connection {
            Connection::Type1 => {
                for j in 0..n {
                    for k in 0..self.slabs.len().saturating_sub(1) {
                        for (end, xi) in [("A", 0.0), ("B", 1.0)] {
                            let label = format!("tie layers {k}/{}, column {j}, end {end}", k + 1);
                            for &d in &derivatives {
                                self.tie_points((k, j, xi, half[k]), (k + 1, j, xi, -half[k + 1]), d, &label);
                            }
                        }
                    }
                }
                let y0 = self.reference_local_y();
                for j in 0..n.saturating_sub(1) {
                    let label = format!("join columns {j}/{} at node {}, reference layer {rho} at y = 0", j + 1, j + 1);
                    for d in [Derivative::Value, Derivative::Dx, Derivative::Dy] {
                        self.tie_points((rho, j, 1.0, y0), (rho, j + 1, 0.0, y0), d, &label);
                    }
                    if continuity == Continuity::C0 {
                        for k in (0..self.slabs.len()).filter(|&k| k != rho) {
                            let label = format!("join columns {j}/{} at node {}, layer {k}", j + 1, j + 1);
                            self.tie_points((k, j, 1.0, 0.0), (k, j + 1, 0.0, 0.0), Derivative::Dy, &label);
                        }
                    }
                }
            }
            Connection::Type2 => {
                for i in 0..=n {
                    let (j, xi) = self.node_place(i);
                    for k in 0..self.slabs.len().saturating_sub(1) {
                        let label = format!("tie layers {k}/{}, node {i}", k + 1);
                        for &d in &derivatives {
                            self.tie_points((k, j, xi, half[k]), (k + 1, j, xi, -half[k + 1]), d, &label);
                        }
                    }
                }
            }
        }
    }

    /// Fix the cross-section at `node` to its reference state; `place` starts each row label. With separate
    /// layer elements the rows follow [`Beam2dBody::support_layers`].
    pub fn support(&mut self, node: usize, kind: Beam2dSupport, place: &str) {
        let Some(continuity) = self.continuity() else {
            let count = match kind {
                Beam2dSupport::Clamped => 6,
                Beam2dSupport::Pinned => 2,
            };
            for (c, name) in COORD_NAMES.iter().enumerate().take(count) {
                let index = 6 * node + c;
                self.model.constraints.push(ConstraintRow {
                    terms: vec![(index, 1.0)],
                    rhs: self.model.reference[index],
                    label: format!("{place}: node {node} {name}"),
                });
            }
            return;
        };
        let (j, xi) = self.node_place(node);
        let rho = self.reference_slab;
        let y0 = self.reference_local_y();
        let clamped = kind == Beam2dSupport::Clamped;
        let reference_label = format!("{place}: reference layer {rho} at y = 0, node {node}");
        let layer_label = |k: usize| format!("{place}: layer {k}, node {node}");
        let zero = [0.0; 2];
        match self.body.support_layers {
            SupportLayers::Reference => {
                self.hold_point((rho, j, xi, y0), Derivative::Value, zero, &reference_label);
                if clamped {
                    self.hold_point((rho, j, xi, y0), Derivative::Dx, zero, &reference_label);
                    self.hold_point((rho, j, xi, y0), Derivative::Dy, zero, &reference_label);
                    if continuity == Continuity::C0 {
                        for k in (0..self.slabs.len()).filter(|&k| k != rho) {
                            let y = self.slabs[k].mid_local();
                            self.hold_point((k, j, xi, y), Derivative::Dy, zero, &layer_label(k));
                        }
                    }
                }
            }
            SupportLayers::EveryLayer if !clamped => {
                self.hold_point((rho, j, xi, y0), Derivative::Value, zero, &reference_label);
            }
            SupportLayers::EveryLayer => {
                for k in 0..self.slabs.len() {
                    let y = self.slabs[k].mid_local();
                    self.hold_point((k, j, xi, y), Derivative::Value, zero, &layer_label(k));
                    self.hold_point((k, j, xi, y), Derivative::Dy, zero, &layer_label(k));
                }
                self.hold_point((rho, j, xi, y0), Derivative::Dx, zero, &reference_label);
            }
            SupportLayers::EveryCoordinate => {
                for k in 0..self.slabs.len() {
                    let y = self.slabs[k].mid_local();
                    for d in [Derivative::Value, Derivative::Dx, Derivative::Dy] {
                        if clamped || d == Derivative::Value {
                            self.hold_point((k, j, xi, y), d, zero, &layer_label(k));
                        }
                    }
                }
            }
        }
    }

    /// Prescribe r_β of layer `layer`'s element at `node` (on the layer's own reference line) to its reference
    /// value plus `offset` — a support with a prescribed displacement, for hand-built models. For the
    /// multi-layer element `layer` is ignored (one element holds every layer).
    pub fn prescribe_layer(
        &mut self,
        layer: usize,
        node: usize,
        derivative: Derivative,
        offset: [f64; 2],
        label: &str,
    ) {
        let s = layer.min(self.slabs.len() - 1);
        let (j, xi) = self.node_place(node.min(self.body.elements));
        let y = if self.continuity().is_some() { self.slabs[s].mid_local() } else { self.slabs[s].y_ref };
        self.hold_point((s, j, xi, y), derivative, offset, &format!("{label}: layer {layer}, node {node}"));
    }

    /// Element and ξ of the material point at x (x = L lies in the last element).
    pub fn locate(&self, x: f64) -> (usize, f64) {
        let le = self.element_length();
        let j = ((x / le).floor().max(0.0) as usize).min(self.body.elements - 1);
        (j, (x - j as f64 * le) / le)
    }

    /// Slab of the material point at laminate height y (a point on an interface: the lower layer).
    fn slab_at(&self, y: f64) -> usize {
        let tol = 1e-9 * self.thickness();
        self.slabs.iter().position(|s| y <= s.y_top + tol).unwrap_or(self.slabs.len() - 1)
    }

    /// Add a point force of fixed direction at the material point (x, y) to the external force.
    pub fn point_load(&mut self, x: f64, y: f64, force: [f64; 2]) {
        let (j, xi) = self.locate(x);
        let s = self.slab_at(y);
        // Virtual work f · δr(P): row c of r(P) weighted by f_c.
        let rows = self.point(s, j, xi, y - self.slabs[s].y_ref).get().rows(Derivative::Value);
        for (row, f) in rows.iter().zip(force) {
            for &(d, v) in row {
                self.model.external_force[d] += f * v;
            }
        }
    }

    /// Add the self-weight under acceleration `g` (∫ ρ Sᵀ g dV0 per element). On a curved line dV0 =
    /// det J0 · width dx dy of the reference field (the fibres towards the centre are shorter), applied as the
    /// virtual work of ρ g at every point of the exact mass rule ([`beam2d12::for_mass_points`]).
    pub fn gravity(&mut self, g: [f64; 2]) {
        if self.line != ReferenceLine::Straight {
            return self.gravity_on_reference(g);
        }
        let bounds = layer_bounds(&self.body.layers);
        let (le, width) = (self.element_length(), self.body.width);
        for slab in &self.slabs {
            let layers: Vec<(f64, f64, f64)> = (slab.first_layer..slab.first_layer + slab.layer_count)
                .map(|k| (bounds[k].0 - slab.y_ref, bounds[k].1 - slab.y_ref, self.body.layers[k].density))
                .collect();
            let q = beam2d12::gravity_force(le, width, &layers, g);
            // In a C0 column the layer's element coordinates are T_k q: its generalized force is T_kᵀ Q_k.
            let q = match &slab.column_shape {
                Some(column) => {
                    let mut t = vec![0.0; 2 * column.vectors];
                    column.map.add_transposed(&q, &mut t);
                    t
                }
                None => q.to_vec(),
            };
            for dofs in &slab.dofs {
                for (local, value) in q.iter().enumerate() {
                    self.model.external_force[dofs[local]] += value;
                }
            }
        }
    }

    /// [`gravity`](Self::gravity) with the reference's volume measure det J0, for any layout (through each slab's
    /// field, like [`point_load`](Self::point_load)).
    fn gravity_on_reference(&mut self, g: [f64; 2]) {
        let bounds = layer_bounds(&self.body.layers);
        let (le, width) = (self.element_length(), self.body.width);
        let mut force = vec![0.0; self.model.n_coords];
        for (s, slab) in self.slabs.iter().enumerate() {
            let layers: Vec<(f64, f64, f64)> = (slab.first_layer..slab.first_layer + slab.layer_count)
                .map(|k| (bounds[k].0 - slab.y_ref, bounds[k].1 - slab.y_ref, self.body.layers[k].density))
                .collect();
            let mut points = Vec::new();
            beam2d12::for_mass_points(le, width, &layers, |xi, y, w| points.push((xi, y, w)));
            for column in 0..slab.dofs.len() {
                for &(xi, y, w) in &points {
                    let at = self.point(s, column, xi, y);
                    let point = at.get();
                    let rx = laminate::evaluate(&point, Derivative::Dx, &self.model.reference);
                    let ry = laminate::evaluate(&point, Derivative::Dy, &self.model.reference);
                    let det = (rx[0] * ry[1] - rx[1] * ry[0]).abs();
                    for (row, gc) in point.rows(Derivative::Value).iter().zip(g) {
                        for &(d, v) in row {
                            force[d] += w * det * gc * v;
                        }
                    }
                }
            }
        }
        self.model.external_force.iter_mut().zip(&force).for_each(|(f, add)| *f += add);
    }

    /// Total mass of the body (of the true arc when curved: [`ReferenceLine::slab_volume_factor`]).
    pub fn mass(&self) -> f64 {
        let bounds = layer_bounds(&self.body.layers);
        let slabs = bounds.iter().zip(&self.body.layers);
        slabs.map(|(&(b, t), l)| l.density * self.line.slab_volume_factor(b, t)).sum::<f64>()
            * self.body.width
            * self.body.length
    }

    /// Displacement of the material point (x, y) for raw coordinates `e`.
    pub fn displacement(&self, e: &[f64], x: f64, y: f64) -> [f64; 2] {
        let (j, xi) = self.locate(x);
        let s = self.slab_at(y);
        let at = self.point(s, j, xi, y - self.slabs[s].y_ref);
        let point = at.get();
        let r = laminate::evaluate(&point, Derivative::Value, e);
        let r0 = laminate::evaluate(&point, Derivative::Value, &self.model.reference);
        [r[0] - r0[0], r[1] - r0[1]]
    }

    /// Gradient vectors [r_x, r_y] of the material point (x, y) for raw coordinates `e` (as for
    /// [`displacement`](Self::displacement); the reference's: `e` = the reference).
    pub fn gradients(&self, e: &[f64], x: f64, y: f64) -> [[f64; 2]; 2] {
        let (j, xi) = self.locate(x);
        let s = self.slab_at(y);
        let at = self.point(s, j, xi, y - self.slabs[s].y_ref);
        let point = at.get();
        [Derivative::Dx, Derivative::Dy].map(|d| {
            let g = laminate::evaluate(&point, d, e);
            [g[0], g[1]]
        })
    }

    /// Infinitesimal rigid-body modes of the reference state as raw vectors: translations along x and y
    /// (positions move, gradients do not) and the rotation about z (δv = ẑ × v for every nodal vector). Every
    /// layout stores nodes as contiguous blocks of vectors whose first is a position ([r, r_x, r_y], and in a
    /// C0 column the other layers' r_y after them).
    pub fn rigid_body_modes(&self) -> Vec<(String, Vec<f64>)> {
        let n = self.model.n_coords;
        let b = self.node_block;
        let mut tx = vec![0.0; n];
        let mut ty = vec![0.0; n];
        let mut rz = vec![0.0; n];
        for node in 0..n / b {
            tx[b * node] = 1.0;
            ty[b * node + 1] = 1.0;
            for v in 0..b / 2 {
                let (x, y) = (self.model.reference[b * node + 2 * v], self.model.reference[b * node + 2 * v + 1]);
                rz[b * node + 2 * v] = -y;
                rz[b * node + 2 * v + 1] = x;
            }
        }
        vec![("translation along x".into(), tx), ("translation along y".into(), ty), ("rotation about z".into(), rz)]
    }
}

/// Nodal blocks (A, B) of the element whose reference line is the line y = `y` of the element with mid-surface
/// blocks `a`, `b` and length `le`: r = r⁰ + y r_y⁰, r_x = r_x⁰ + y (r_y⁰,B − r_y⁰,A)/le, r_y = r_y⁰. Its field is
/// exactly the mid-surface element's field shifted by y (the Hermite interpolant of a linear function is that
/// function), so layer ties and joins hold exactly in the reference, also on a curved line; on a straight line
/// these are the offset line's own blocks.
fn offset_element(a: &[f64; 6], b: &[f64; 6], le: f64, y: f64) -> [[f64; 6]; 2] {
    let slope = [(b[4] - a[4]) / le, (b[5] - a[5]) / le];
    let block = |n: &[f64; 6]| [n[0] + y * n[4], n[1] + y * n[5], n[2] + y * slope[0], n[3] + y * slope[1], n[4], n[5]];
    [block(a), block(b)]
}

/// A slab's field at one local point, owned long enough to borrow as an [`ElementPoint`].
struct PointAt<'a> {
    shape: &'a dyn ShapeEvaluator,
    dofs: &'a [usize],
    point: [f64; 2],
}

impl PointAt<'_> {
    fn get(&self) -> ElementPoint<'_> {
        ElementPoint { shape: self.shape, dofs: self.dofs, point: &self.point }
    }
}

/// Laminate y bounds (bottom, top) of every layer, bottom to top, y = 0 the mid-surface.
fn layer_bounds(layers: &[Beam2dLayer]) -> Vec<(f64, f64)> {
    let total: f64 = layers.iter().map(|l| l.thickness).sum();
    let mut y = -0.5 * total;
    layers
        .iter()
        .map(|layer| {
            let bottom = y;
            y += layer.thickness;
            (bottom, y)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constraints::{DEFAULT_TOLERANCE, eliminate};
    use crate::kernel::{ElementKind, Geometry, Integration, KernelChoice, KernelKey, generic_column, select};

    fn mesh(thicknesses: &[f64], layout: Beam2dLayout, support_layers: SupportLayers) -> Beam2dMesh {
        let layers = thicknesses.iter().map(|&h| Beam2dLayer::isotropic(h, 1e9, 1e9, 1000.0 + h)).collect();
        let body = Beam2dBody { length: 0.7, width: 0.05, elements: 3, layers, layout, support_layers };
        let key = KernelKey {
            element: ElementKind::Beam2D12,
            material: MaterialKind::SvkIsotropic,
            integration: Integration::Full,
            layers: body.kernel_layers(),
            geometry: Geometry::Prismatic,
            column: None,
        };
        let kernel = match layout {
            Beam2dLayout::C0Column => generic_column(key, body.reference_layer()).expect("generic column"),
            _ => select(key, KernelChoice::Generic).expect("generic kernel").0,
        };
        Beam2dMesh::new(body, kernel)
    }

    /// A quarter circle of radius 0.5 with `thicknesses` on `layout`, general-geometry kernel.
    fn curved_mesh(thicknesses: &[f64], layout: Beam2dLayout, elements: usize) -> Result<Beam2dMesh, String> {
        let layers = thicknesses.iter().map(|&h| Beam2dLayer::isotropic(h, 1e9, 1e9, 1000.0)).collect();
        let length = 0.25 * std::f64::consts::PI;
        let support_layers = SupportLayers::Reference;
        let body = Beam2dBody { length, width: 0.05, elements, layers, layout, support_layers };
        let key = KernelKey {
            element: ElementKind::Beam2D12,
            material: MaterialKind::SvkIsotropic,
            integration: Integration::Full,
            layers: body.kernel_layers(),
            geometry: Geometry::General,
            column: None,
        };
        let kernel = match layout {
            Beam2dLayout::C0Column => generic_column(key, body.reference_layer()).expect("generic column"),
            _ => select(key, KernelChoice::Generic).expect("generic kernel").0,
        };
        Beam2dMesh::with_reference_line(body, kernel, ReferenceLine::Arc { radius: 0.5 })
    }

    /// Curved self-weight on every type 1 layout: the virtual work of the y translation is the weight of the
    /// curved body, Σ ρ_k g width L (h_k − (y_top² − y_bot²)/(2R)) (∫ (1 − y/R) dy over each layer), to 2e-4 at
    /// 40 elements (2.25° each). The interpolated reference is slightly thinner than the arc between nodes (its
    /// r_y is linear between the unit nodal normals, |r_y| = cos(θ_e/2) mid-element: −θ_e²/8 = −1.9e-4 here);
    /// the straight measure (no det J0) would be off by 1.7e-3.
    #[test]
    fn curved_gravity_is_the_weight_of_the_curved_body() {
        let h = [0.01, 0.004, 0.02];
        let rho = [1000.0, 7800.0, 2700.0];
        let radius = 0.5;
        for layout in
            layouts().into_iter().filter(|l| !matches!(l, Beam2dLayout::Layers { connection: Connection::Type2, .. }))
        {
            let mut m = curved_mesh(&h, layout, 40).expect("curved mesh");
            m.body.layers.iter_mut().zip(rho).for_each(|(l, r)| l.density = r);
            m.gravity([0.0, -10.0]);
            let work: f64 = m.rigid_body_modes()[1].1.iter().zip(&m.model.external_force).map(|(a, b)| a * b).sum();
            let bounds = layer_bounds(&m.body.layers);
            let weight: f64 = bounds
                .iter()
                .zip(rho)
                .map(|(&(b, t), r)| r * m.body.width * m.body.length * ((t - b) - (t * t - b * b) / (2.0 * radius)))
                .sum::<f64>()
                * -10.0;
            assert!((-10.0 * m.mass() - weight).abs() < 1e-12 * weight.abs(), "{layout:?}: mass() is the arc's");
            let straight = -10.0
                * m.body.layers.iter().map(|l| l.density * l.thickness).sum::<f64>()
                * m.body.width
                * m.body.length;
            println!("{layout:?}: weight {work:.6} vs {weight:.6}, rel {:.2e}", (work - weight) / weight);
            assert!((work - weight).abs() < 2e-4 * weight.abs(), "{layout:?}: {work} vs {weight}");
            assert!((straight - weight).abs() > 1e-3 * weight.abs(), "{layout:?}: the test does not see det J0");
        }
    }

    /// Curved laminates on every connection type 1 layout: the reference satisfies every tie, join and support
    /// row (to 1e-14 m), and every element is stress-free there (|Q(e0)| ≤ 1e-12 of the force of a 1% stretch).
    /// Type 2 with several layers is refused.
    #[test]
    fn curved_reference_satisfies_every_row_and_is_stress_free() {
        let h = [0.01, 0.004, 0.02];
        for layout in layouts() {
            let mesh = curved_mesh(&h, layout, 5);
            let Beam2dLayout::Layers { connection: Connection::Type2, .. } = layout else {
                let mut m = mesh.expect("curved type 1 mesh");
                m.support(0, Beam2dSupport::Clamped, "clamp");
                m.support(5, Beam2dSupport::Pinned, "pin");
                for row in &m.model.constraints.rows {
                    let v: f64 = row.terms.iter().map(|&(i, a)| a * m.model.reference[i]).sum();
                    assert!((v - row.rhs).abs() < 1e-14, "{layout:?}: {} violated by {:e}", row.label, v - row.rhs);
                }
                eliminate(m.model.n_coords, &m.model.constraints, DEFAULT_TOLERANCE).expect("consistent");
                for el in &m.model.elements {
                    let e0: Vec<f64> = el.dofs.iter().map(|&i| m.model.reference[i]).collect();
                    let stretched: Vec<f64> = e0.iter().map(|v| 1.01 * v).collect();
                    let n = el.kernel.n_coords();
                    let (mut q, mut q_ref) = (vec![0.0; n], vec![0.0; n]);
                    el.kernel.force(&e0, &el.params, &mut q);
                    el.kernel.force(&stretched, &el.params, &mut q_ref);
                    let scale = q_ref.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                    let worst = q.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                    assert!(worst <= 1e-12 * scale, "{layout:?} {}: |Q(e0)| {worst:e} vs {scale:e}", el.label);
                }
                continue;
            };
            assert!(mesh.is_err(), "{layout:?}");
        }
    }

    fn layouts() -> Vec<Beam2dLayout> {
        let mut v = vec![Beam2dLayout::MultiLayerElement, Beam2dLayout::C0Column];
        for connection in [Connection::Type1, Connection::Type2] {
            for continuity in [Continuity::C0, Continuity::C1] {
                v.push(Beam2dLayout::Layers { connection, continuity });
            }
        }
        v
    }

    #[test]
    fn reference_satisfies_every_row_and_dofs_follow_design() {
        let h = [0.01, 0.004, 0.02];
        for layout in layouts() {
            for support_layers in [SupportLayers::Reference, SupportLayers::EveryLayer, SupportLayers::EveryCoordinate]
            {
                let mut m = mesh(&h, layout, support_layers);
                let free = eliminate(m.model.n_coords, &m.model.constraints, DEFAULT_TOLERANCE).expect("consistent");
                let per_node = match layout {
                    Beam2dLayout::Layers { continuity: Continuity::C0, .. } | Beam2dLayout::C0Column => {
                        6 + 2 * (h.len() - 1)
                    }
                    _ => 6,
                };
                assert_eq!(free.n_reduced(), per_node * 4, "{layout:?}");
                assert_eq!(free.redundant(), 0, "{layout:?}");
                m.support(0, Beam2dSupport::Clamped, "clamp");
                m.support(3, Beam2dSupport::Pinned, "pin");
                for row in &m.model.constraints.rows {
                    let v: f64 = row.terms.iter().map(|&(i, a)| a * m.model.reference[i]).sum();
                    assert!((v - row.rhs).abs() < 1e-14, "{layout:?}: {} violated by {}", row.label, v - row.rhs);
                }
                eliminate(m.model.n_coords, &m.model.constraints, DEFAULT_TOLERANCE).expect("supports consistent");
            }
        }
    }

    #[test]
    fn reference_layer_is_the_one_containing_y0_or_above_it() {
        let sep = Beam2dLayout::Layers { connection: Connection::Type1, continuity: Continuity::C0 };
        assert_eq!(mesh(&[0.01, 0.01], sep, SupportLayers::Reference).reference_layer(), 1);
        assert_eq!(mesh(&[0.01, 0.01, 0.01], sep, SupportLayers::Reference).reference_layer(), 1);
        assert_eq!(mesh(&[0.03, 0.01, 0.01], sep, SupportLayers::Reference).reference_layer(), 0);
        assert_eq!(mesh(&[0.01, 0.01, 0.03], sep, SupportLayers::Reference).reference_layer(), 2);
        let m = mesh(&[0.01, 0.01], sep, SupportLayers::Reference);
        assert!((m.reference_local_y() + 0.005).abs() < 1e-15);
    }

    #[test]
    fn loads_and_gravity_land_on_the_layer_elements() {
        let h = [0.01, 0.004, 0.02];
        for layout in layouts() {
            let mut m = mesh(&h, layout, SupportLayers::Reference);
            m.gravity([0.0, -10.0]);
            m.point_load(0.7, 0.016, [3.0, 0.0]);
            // translation along y / x: the virtual work of the loads is the resultant
            let modes = m.rigid_body_modes();
            let work = |v: &[f64]| -> f64 { v.iter().zip(&m.model.external_force).map(|(a, b)| a * b).sum() };
            let weight = -10.0 * m.mass();
            assert!((work(&modes[1].1) - weight).abs() < 1e-12 * weight.abs(), "{layout:?}");
            assert!((work(&modes[0].1) - 3.0).abs() < 1e-12, "{layout:?}");
            // the top of the top layer displaces with its own element
            let mut e = m.model.reference.clone();
            for (x, t) in e.iter_mut().zip(&modes[1].1) {
                *x += 1e-3 * t; // every nodal position up by 1 mm
            }
            let d = m.displacement(&e, 0.35, 0.017);
            assert!((d[1] - 1e-3).abs() < 1e-15 && d[0].abs() < 1e-15, "{layout:?}: {d:?}");
        }
    }
}
