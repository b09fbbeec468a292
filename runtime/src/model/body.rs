//! One laminated body over any [`Element`] (ARCHITECTURE.md §7.3, the paper's Fig. 2): the mesh, every layout, the
//! layer ties and assembly conditions, supports, loads, probes, mass and rigid-body modes — written once.
//!
//! The laminate's reference surface is meshed into a grid of *cells* (beams: N columns along x; plates:
//! nx × ny) over shared *nodes* (beams: node i at x = i·l_e, or i·l_e/2 for an element with a mid-node, Beam2D3Q;
//! plates: node (i, j) at (i·a, j·b), index n = j(nx + 1) + i; cell (i, j) has nodes (i, j), (i + 1, j),
//! (i + 1, j + 1), (i, j + 1), the element's nodes 1–4). Node blocks hold [r, r_x, r_y(, r_z)] (vector v, component c at block + dim·v + c).
//!
//! A *field* is what one element per cell describes: a run of layers with the element's own reference surface
//! at normal offset o (its local normal coordinate is the laminate's minus o), the raw coordinates it reads in
//! every cell and, in a C0 column, the map from the column's coordinates to the layer element's. By
//! [`Layout`]:
//!
//! * `MultiLayerElement` — one field integrating every layer (o = 0); nodes shared between cells. Kinematically
//!   connection type 1 with C1 continuity; no tie rows. DOFs before supports: one layer's.
//! * `C0Column` — connection type 1 with C0 continuity in the column's own independent coordinates (elements
//!   with [`Element::column_maps`], Beam2D12): node blocks [r, r_x, r_y of the reference surface, then r_y of
//!   every other layer], one kernel per cell spanning every layer; layer k's field is the element's composed
//!   with its map (o = 0). The ties are built into the coordinates: no tie rows.
//! * `Layers { Type1, .. }` — every cell a column of L single-layer elements with their own nodes (cell c,
//!   layer k at raw n_e·(cL + k), n_e the element's coordinates), o_k the layer's mid-height. Layers are tied
//!   at the column's interface points — its corner nodes — by the rows of
//!   [`laminate::interface_derivatives`] (C0: r and the interface tangents; C1: also the normal gradient).
//!   Neighbouring cells are joined at the laminate reference surface: equal r and every gradient of the
//!   reference layer at (node, 0), and for C0 equal normal gradient of every other layer at the shared node.
//!   Every cell touching a node is joined to that node's *home cell* (the last cell containing it) — a star,
//!   not a ring: joining cells pairwise around an interior plate node would repeat rows, all redundant.
//! * `Layers { Type2, .. }` — every layer an ordinary mesh with shared nodes (layer k, node n at raw
//!   block·(N_n k + n)); layers tied at every interface node, evaluated in the node's home cell.
//!
//! No tie or join row is redundant: the corner states at a fixed normal coordinate determine an element's
//! coordinates, so each column has exactly one layer's coordinates (C1; C0: plus the normal gradient per
//! extra layer and node) and the home-cell joins make them shared. DOF count before supports, N_n nodes, L
//! layers, d the dimension: C1 → one layer's, C0 → (block + d(L − 1))·N_n.
//!
//! On a curved reference line ([`ReferenceLine::Arc`]) the mid-surface nodes lie on the arc and each layer
//! element's nodal blocks are the mid-surface element's field and gradients at its corners shifted by o along
//! the normal: its field is then exactly that field shifted (the normal gradient is linear along the beam /
//! bilinear over the plate cell, which the position shape functions reproduce), so ties and joins hold exactly
//! in the reference. Connection type 2 with more than one layer is refused curved: its layers share nodes along
//! offset surfaces, whose gradients cannot match the neighbouring elements' shifted fields and the ties at once.
//! The kernels are then the general-geometry ones (parameters followed by each element's e0).
//!
//! Supports act on the reference surface at a node ([`SupportLayers`] says which rows); loads, gravity and
//! probes act on the field containing the material point (a point on an interface: the lower layer; both are
//! tied there); a BE24 moment and rotation probe use the reference layer's cross-section.

use std::ops::Range;
use std::sync::Arc;

use crate::constraints::ConstraintRow;
use crate::element::{Derivative, Element, Shape};
use crate::error::Error;
use crate::kernel::{ElementKernel, Geometry, KernelKey, MaterialKind};

use super::layout::{FieldShape, Laminate, Layer, Layout, SupportLayers, VectorMap, law_groups};
use super::ties::{self as laminate, Connection, Continuity, ElementPoint, axis_unit};
use super::{ElementInstance, Model};

/// Support of a whole cross-section (beams) or edge (plates).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Support {
    /// Position and every gradient fixed.
    Clamped,
    /// Position fixed.
    Pinned,
    /// Plates: the transverse displacement, the displacement along the edge and the transverse component of the
    /// along-edge tangent (so w = 0 along the whole edge, not only at the nodes); the rotation about the edge
    /// and the in-plane motion normal to it stay free. On a cylindrical panel transverse and along-edge are the
    /// reference surface's normal and the edge's tangent at each node.
    SimplySupported,
}

/// A boundary of the reference surface: beams have the ends x = 0 and x = L; plates also y = 0 and y = W.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Edge {
    /// x = 0.
    XStart,
    /// x = L.
    XEnd,
    /// y = 0.
    YStart,
    /// y = W.
    YEnd,
}

/// One field: a run of layers with one element per cell (see the module documentation).
#[derive(Clone, Debug)]
struct Field {
    /// Laminate normal coordinate of the element's reference surface (its local 0).
    offset: f64,
    /// Laminate normal bounds of the field.
    bottom: f64,
    top: f64,
    /// Layers it holds.
    layers: Range<usize>,
    /// Raw coordinate indices it reads in each cell.
    dofs: Vec<Vec<usize>>,
    /// The layer's map from the column's coordinates (C0 column).
    map: Option<VectorMap>,
}

impl Field {
    /// Local normal coordinate of the middle of the field (a layer's "own reference surface").
    fn mid_local(&self) -> f64 {
        0.5 * (self.bottom + self.top) - self.offset
    }
}

/// A point of one field: (field, cell, element-local point with the field's local normal coordinate).
type FieldPoint = (usize, usize, [f64; 3]);

/// A meshed laminated body of element `E` and the model being built from it.
pub struct Body<E: Element> {
    /// The laminate.
    pub laminate: Laminate<E>,
    /// The model (elements, reference, constraints, external force).
    pub model: Model,
    element: E,
    fields: Vec<Field>,
    /// The field holding the laminate reference surface and the local normal coordinate of that surface in it.
    reference_field: usize,
    reference_local: f64,
    /// The cells and nodes of the reference surface.
    mesh: Mesh,
    /// Raw coordinates per node block.
    node_block: usize,
}

/// The mesh of the laminate reference surface: cells over shared nodes (see the module documentation).
struct Mesh {
    /// Nodes along x and y.
    grid: [usize; 2],
    /// Global node of each element node, per cell (cell (i, j) at index j·nx + i).
    cells: Vec<Vec<usize>>,
    /// Label of each cell, for row and error labels.
    labels: Vec<String>,
    /// Home cell of each node and the node's index within that cell.
    home: Vec<(usize, usize)>,
    /// Mid-surface reference block of every node.
    nodes: Vec<Vec<f64>>,
}

const COMPONENTS: [&str; 3] = ["x", "y", "z"];

impl<E: Element> Body<E> {
    /// Mesh `laminate` with `kernel` for every element and add the layer ties and assembly conditions of its
    /// layout. The kernel's key must be [`Laminate::kernel_key`]; an empty mesh or layup, a kernel of another
    /// key, a bad reference line and a curved connection type 2 laminate of several layers are
    /// [`Error::InvalidModel`].
    pub fn new(laminate: Laminate<E>, kernel: Arc<dyn ElementKernel>) -> Result<Self, Error> {
        let given = kernel.key();
        Self::with_kernels(laminate, kernel, &mut |key| {
            Err(format!("kernel {given} given, the body also needs {key} (a laminate of two law families)"))
        })
    }

    /// [`new`](Self::new) for a laminate whose layers may belong to two law families (SVK faces on a
    /// hyperelastic core): every element integrating layers of both families is evaluated as one element per
    /// family over the same coordinates, each integrating its own layers at their bounds — the element's
    /// energy is the sum over its layers, so this is exact. `kernel` serves the family of the first layer
    /// ([`Laminate::kernel_key`]); `other` returns the kernel of any other key. A C0 column of two families is
    /// [`Error::InvalidModel`] (its kernel wraps one layer law).
    pub fn with_kernels(
        laminate: Laminate<E>,
        kernel: Arc<dyn ElementKernel>,
        other: &mut dyn FnMut(KernelKey) -> Result<Arc<dyn ElementKernel>, String>,
    ) -> Result<Self, Error> {
        let invalid = |message: String| Error::InvalidModel { place: "laminated body".into(), message };
        let [nx, ny] = laminate.elements;
        let l_count = laminate.layers.len();
        if nx == 0 || ny == 0 || l_count == 0 {
            return Err(invalid(format!("needs nx, ny ≥ 1 and a layer (got [{nx}, {ny}], {l_count})")));
        }
        laminate.line.check(kernel.key().geometry).map_err(invalid)?;
        laminate.check_line().map_err(invalid)?;
        let key = laminate.kernel_key().map_err(invalid)?;
        if kernel.key() != key {
            return Err(invalid(format!("kernel {} given, the body needs {key}", kernel.key())));
        }
        // The mesh, the fields of the layout over it, one element per kernel field, law family and cell, the
        // surface the supports act on; then the rows that tie the layers.
        let element = laminate.element();
        let mesh = Mesh::new(&laminate, element.corners());
        let (fields, reference, node_block) = layout_fields(&laminate, &element, &mesh).map_err(invalid)?;
        let elements =
            element_instances(&laminate, &element, &mesh, &fields, &reference, &kernel, other).map_err(invalid)?;
        let (reference_field, reference_local) = reference_surface(&laminate, &fields);
        let n_coords = reference.len();
        let model = Model {
            n_coords,
            reference,
            elements,
            constraints: Default::default(),
            external_force: vec![0.0; n_coords],
        };
        let mut body = Body { laminate, model, element, fields, reference_field, reference_local, mesh, node_block };
        body.add_layer_ties();
        Ok(body)
    }
}

impl Mesh {
    /// Mesh the reference surface of `laminate` into its nx × ny cells (beams: ny = 1) for an element with
    /// `corners`. An element with an interior node at ξ = 1/m (Beam2D3Q's mid-node: m = 2) puts m node
    /// intervals into each cell, so a beam of N cells has m·N + 1 nodes, node i at x = i·l_e/m; node (i, j) has
    /// index j·(m·nx + 1) + i. A node's home cell is the last cell containing it.
    fn new<E: Element>(laminate: &Laminate<E>, corners: &[[f64; 3]]) -> Self {
        let [nx, ny] = laminate.elements;
        let rows = if E::SURFACE_DIMS > 1 { ny } else { 1 };
        let order = corners.iter().filter(|c| c[0] > 0.0).map(|c| (1.0 / c[0]).round() as usize).max().unwrap_or(1);
        let grid = [order * nx + 1, if E::SURFACE_DIMS > 1 { ny + 1 } else { 1 }];
        let (a, b) = (laminate.length / nx as f64, laminate.width / ny as f64);
        let cell_ij: Vec<(usize, usize)> = (0..rows).flat_map(|j| (0..nx).map(move |i| (i, j))).collect();
        let at = |i: usize, c: f64| order * i + (c * order as f64).round() as usize;
        let cells: Vec<Vec<usize>> = cell_ij
            .iter()
            .map(|&(i, j)| corners.iter().map(|c| (j + c[1] as usize) * grid[0] + at(i, c[0])).collect())
            .collect();
        let labels = cell_ij
            .iter()
            .map(|&(i, j)| if E::SURFACE_DIMS > 1 { format!("element ({i}, {j})") } else { format!("element {i}") })
            .collect();
        let nodes: Vec<Vec<f64>> = (0..grid[0] * grid[1])
            .map(|n| {
                E::node_reference(&laminate.line, (n % grid[0]) as f64 * a / order as f64, (n / grid[0]) as f64 * b)
            })
            .collect();
        let mut home = vec![(0, 0); nodes.len()];
        for (c, cell) in cells.iter().enumerate() {
            for (k, &n) in cell.iter().enumerate() {
                home[n] = (c, k);
            }
        }
        Mesh { grid, cells, labels, home, nodes }
    }

    /// The raw coordinates every cell reads when node n's block of `size` coordinates starts at base + size·n.
    fn cell_dofs(&self, size: usize, base: usize) -> Vec<Vec<usize>> {
        let node_dofs = |cell: &Vec<usize>| -> Vec<usize> {
            cell.iter().flat_map(|&n| base + size * n..base + size * (n + 1)).collect()
        };
        self.cells.iter().map(node_dofs).collect()
    }
}

/// The fields of `laminate`'s layout over `mesh`, the reference coordinates they read and the raw coordinates
/// per node block (the layouts: see the module documentation).
fn layout_fields<E: Element>(
    laminate: &Laminate<E>,
    element: &E,
    mesh: &Mesh,
) -> Result<(Vec<Field>, Vec<f64>, usize), String> {
    let bounds = laminate.layer_bounds();
    let block = element.node_coords();
    match laminate.layout {
        Layout::MultiLayerElement => {
            // One element over every layer on the shared nodes: the reference is the nodes' own blocks.
            let (bottom, top) = (bounds[0].0, bounds[bounds.len() - 1].1);
            let dofs = mesh.cell_dofs(block, 0);
            let field = Field { offset: 0.0, bottom, top, layers: 0..bounds.len(), dofs, map: None };
            Ok((vec![field], mesh.nodes.concat(), block))
        }
        Layout::C0Column => c0_column_fields(laminate, element, mesh, &bounds),
        Layout::Layers { connection, .. } => Ok(layer_fields(laminate, element, mesh, &bounds, connection)),
    }
}

/// A C0 column: node blocks [r, r_x, r_y of the reference surface, then r_y of every other layer] (in the
/// reference every layer's normal gradient is the reference surface's), layer k's field the column's
/// coordinates through the element's map k, at offset 0.
fn c0_column_fields<E: Element>(
    laminate: &Laminate<E>,
    element: &E,
    mesh: &Mesh,
    bounds: &[(f64, f64)],
) -> Result<(Vec<Field>, Vec<f64>, usize), String> {
    let maps = element
        .column_maps(bounds, laminate.reference_layer())
        .ok_or_else(|| format!("{} has no C0 column kernels", E::KIND))?;
    let dim = element.dim();
    let node_block = element.node_coords() + dim * (bounds.len() - 1);
    let normal = dim * (E::NORMAL_AXIS + 1);
    let mut reference = Vec::with_capacity(node_block * mesh.nodes.len());
    for mid in &mesh.nodes {
        reference.extend_from_slice(mid);
        for _ in 1..bounds.len() {
            reference.extend_from_slice(&mid[normal..normal + dim]);
        }
    }
    let dofs = mesh.cell_dofs(node_block, 0);
    let fields = maps
        .into_iter()
        .zip(bounds)
        .enumerate()
        .map(|(k, (map, &(bottom, top)))| Field {
            offset: 0.0,
            bottom,
            top,
            layers: k..k + 1,
            dofs: dofs.clone(),
            map: Some(map),
        })
        .collect();
    Ok((fields, reference, node_block))
}

/// Separate layer elements: layer k's element has its reference surface at the layer's mid-height
/// o_k = (b_k + t_k)/2 and its reference coordinates are the mid-surface element's shifted by o_k
/// ([`shifted_blocks`]). Connection type 1: its own n_e coordinates in every cell, cell c from n_e·(cL + k) on;
/// type 2: layer k's own mesh of shared nodes, node n's block from block·(N_n k + n) on.
fn layer_fields<E: Element>(
    laminate: &Laminate<E>,
    element: &E,
    mesh: &Mesh,
    bounds: &[(f64, f64)],
    connection: Connection,
) -> (Vec<Field>, Vec<f64>, usize) {
    let (block, l_count, n_nodes) = (element.node_coords(), bounds.len(), mesh.nodes.len());
    let per_element = element.corners().len() * block;
    let n_coords = match connection {
        Connection::Type1 => per_element * l_count * mesh.cells.len(),
        Connection::Type2 => block * n_nodes * l_count,
    };
    let mut reference = vec![0.0; n_coords];
    let mut fields = Vec::with_capacity(l_count);
    for (k, &(bottom, top)) in bounds.iter().enumerate() {
        let offset = 0.5 * (bottom + top);
        let dofs: Vec<Vec<usize>> = match connection {
            Connection::Type1 => (0..mesh.cells.len())
                .map(|c| (per_element * (c * l_count + k)..per_element * (c * l_count + k + 1)).collect())
                .collect(),
            Connection::Type2 => mesh.cell_dofs(block, block * n_nodes * k),
        };
        for (cell, d) in mesh.cells.iter().zip(&dofs) {
            for (&i, value) in d.iter().zip(shifted_blocks(element, laminate, &mesh.nodes, cell, offset)) {
                reference[i] = value;
            }
        }
        fields.push(Field { offset, bottom, top, layers: k..k + 1, dofs, map: None });
    }
    (fields, reference, block)
}

/// The element instances, in this order: every kernel field (each field; a C0 column's one kernel spans every
/// layer), every law family of its layers, every cell. An element's energy is the sum over its layers, so a field
/// whose layers belong to two law families is exactly one element per family over the same coordinates, each
/// integrating its own layers at their bounds in the element's local normal coordinate.
fn element_instances<E: Element>(
    laminate: &Laminate<E>,
    element: &E,
    mesh: &Mesh,
    fields: &[Field],
    reference: &[f64],
    kernel: &Arc<dyn ElementKernel>,
    other: &mut dyn FnMut(KernelKey) -> Result<Arc<dyn ElementKernel>, String>,
) -> Result<Vec<ElementInstance>, String> {
    let (bounds, key) = (laminate.layer_bounds(), kernel.key());
    let general = key.geometry == Geometry::General;
    let kernel_fields: Vec<(Range<usize>, f64, &Vec<Vec<usize>>)> = match laminate.layout {
        Layout::C0Column => vec![(0..bounds.len(), 0.0, &fields[0].dofs)],
        _ => fields.iter().map(|f| (f.layers.clone(), f.offset, &f.dofs)).collect(),
    };
    let families = law_groups(&laminate.layers);
    let mut elements = Vec::with_capacity(kernel_fields.len() * mesh.cells.len());
    for (layers, offset, dofs) in kernel_fields {
        let local: Vec<(f64, f64)> = match laminate.layout {
            // a layer element's own bounds, as the layer laminated alone: (−h/2, −h/2 + h)
            Layout::Layers { .. } => laminate.layers[layers.clone()]
                .iter()
                .map(|l| (-0.5 * l.thickness, -0.5 * l.thickness + l.thickness))
                .collect(),
            _ => bounds[layers.clone()].iter().map(|&(b, t)| (b - offset, t - offset)).collect(),
        };
        for group in law_groups(&laminate.layers[layers.clone()]) {
            let group_layers: Vec<Layer> = group.iter().map(|&i| laminate.layers[layers.start + i]).collect();
            let group_local: Vec<(f64, f64)> = group.iter().map(|&i| local[i]).collect();
            let (group_key, group_kernel) = match families.len() {
                1 => (key, kernel.clone()),
                _ => family_kernel(laminate, &families, layers.start + group[0], &group_layers, kernel, other)?,
            };
            let blocks = E::material_blocks(&group_layers, &group_local, &laminate.options, group_key.material);
            for (d, label) in dofs.iter().zip(&mesh.labels) {
                let e0: Vec<f64> = if general { d.iter().map(|&i| reference[i]).collect() } else { Vec::new() };
                let label = match laminate.layout {
                    Layout::Layers { .. } => format!("layer {}, {label}", layers.start),
                    _ => label.to_string(),
                };
                let params = element.params(&group_key, &blocks, &e0);
                elements.push(ElementInstance { dofs: d.clone(), params, kernel: group_kernel.clone(), label });
            }
        }
    }
    Ok(elements)
}

/// The key and kernel of the elements integrating `group_layers`, the layers of one law family in a field of a
/// laminate of two families whose first is laminate layer `first`: the family's material is that of all its
/// layers in the laminate (as for a one-family body); `kernel` serves its own key, `other` any other.
fn family_kernel<E: Element>(
    laminate: &Laminate<E>,
    families: &[Vec<usize>],
    first: usize,
    group_layers: &[Layer],
    kernel: &Arc<dyn ElementKernel>,
    other: &mut dyn FnMut(KernelKey) -> Result<Arc<dyn ElementKernel>, String>,
) -> Result<(KernelKey, Arc<dyn ElementKernel>), String> {
    if laminate.layout == Layout::C0Column {
        return Err("a C0 column of SVK and hyperelastic layers is not available (its kernel wraps one layer law): \
                    use layer_elements = \"separate\" or connection = \"type2\""
            .into());
    }
    let family: Vec<Layer> = families
        .iter()
        .find(|f| f.contains(&first))
        .map(|f| f.iter().map(|&i| laminate.layers[i]).collect())
        .unwrap_or_else(|| group_layers.to_vec());
    let (material, integration) = E::kernel_kind(&family, &laminate.options)?;
    let layers = E::kernel_layers(group_layers, &laminate.options);
    let group_key = KernelKey { material, integration, layers, ..kernel.key() };
    let group_kernel = if group_key == kernel.key() { kernel.clone() } else { other(group_key)? };
    Ok((group_key, group_kernel))
}

/// The field holding the laminate reference surface (the multi-layer element's one field, else the reference
/// layer's) and that surface's local normal coordinate in it: the field's bottom when the surface lies there
/// (within round-off), else the laminate's 0.
fn reference_surface<E: Element>(laminate: &Laminate<E>, fields: &[Field]) -> (usize, f64) {
    let field = if laminate.layout == Layout::MultiLayerElement { 0 } else { laminate.reference_layer() };
    let tol = 1e-12 * laminate.thickness();
    let f = &fields[field];
    (field, if f.bottom.abs() <= tol { f.bottom - f.offset } else { -f.offset })
}

impl<E: Element> Body<E> {
    /// The element of one cell.
    pub fn element(&self) -> &E {
        &self.element
    }

    /// Number of cells (beams: columns).
    pub fn cells(&self) -> usize {
        self.mesh.cells.len()
    }

    /// Index of the reference layer (the field holding the laminate reference surface; 0 for the multi-layer
    /// element, whose one element holds every layer).
    pub fn reference_layer(&self) -> usize {
        self.reference_field
    }

    /// Local normal coordinate of the laminate reference surface in the reference layer.
    pub fn reference_local(&self) -> f64 {
        self.reference_local
    }

    /// Node index of node (i, j) (beams: j = 0).
    pub fn node(&self, i: usize, j: usize) -> usize {
        j * self.mesh.grid[0] + i
    }

    /// Nodes on an edge, in increasing i or j (beams: the end node of x = 0 or x = L; none on y edges).
    pub fn edge_nodes(&self, edge: Edge) -> Vec<usize> {
        let [gx, gy] = self.mesh.grid;
        if E::SURFACE_DIMS == 1 && matches!(edge, Edge::YStart | Edge::YEnd) {
            return Vec::new();
        }
        match edge {
            Edge::XStart => (0..gy).map(|j| self.node(0, j)).collect(),
            Edge::XEnd => (0..gy).map(|j| self.node(gx - 1, j)).collect(),
            Edge::YStart => (0..gx).map(|i| self.node(i, 0)).collect(),
            Edge::YEnd => (0..gx).map(|i| self.node(i, gy - 1)).collect(),
        }
    }

    /// Element (cell index) and element-local point of the material point `at` (x[, y], normal[, z]): the
    /// in-plane coordinates become ξ (, η) in the cell containing them (points on the far edges lie in the last
    /// cells, points outside are clamped to the nearest cell's edge); the other entries are kept.
    pub fn locate(&self, at: &[f64]) -> (usize, [f64; 3]) {
        let [nx, ny] = self.laminate.elements;
        let sizes = [self.laminate.length / nx as f64, self.laminate.width / ny as f64];
        let mut local: [f64; 3] = std::array::from_fn(|i| at.get(i).copied().unwrap_or(0.0));
        let mut index = [0; 2];
        for d in 0..E::SURFACE_DIMS {
            let n = self.laminate.elements[d];
            let x = local[d];
            index[d] = ((x / sizes[d]).floor().max(0.0) as usize).min(n - 1);
            local[d] = (x - index[d] as f64 * sizes[d]) / sizes[d];
            if !(0.0..=sizes[d] * n as f64).contains(&x) {
                local[d] = local[d].clamp(0.0, 1.0);
            }
        }
        (index[1] * nx + index[0], local)
    }

    fn field_shape(&self, f: usize) -> FieldShape<'_, E> {
        FieldShape { element: &self.element, map: self.fields.get(f).and_then(|f| f.map.as_ref()) }
    }

    /// Rows and evaluations of a field point through the element-agnostic machinery of [`laminate`].
    fn with_point<R>(&self, p: &FieldPoint, f: impl FnOnce(&ElementPoint<'_>) -> R) -> R {
        let shape = self.field_shape(p.0);
        f(&ElementPoint { shape: &shape, dofs: self.dofs_of(p.0, p.1), point: &p.2 })
    }

    /// Element-local point of `corner` (an element node) with local normal coordinate `normal`.
    fn corner_point(&self, corner: usize, normal: f64) -> [f64; 3] {
        let mut p = self.element.corners().get(corner).copied().unwrap_or_default();
        p[E::NORMAL_AXIS] = normal;
        p
    }

    /// The point of node `node` at local normal coordinate `normal` of field `field`, in the node's home cell.
    fn node_point(&self, field: usize, node: usize, normal: f64) -> FieldPoint {
        let (cell, corner) = self.mesh.home.get(node).copied().unwrap_or_default();
        (field, cell, self.corner_point(corner, normal))
    }

    /// Rows tying `derivatives` of the field points `a` and `b`, in that order.
    fn tie(&mut self, a: FieldPoint, b: FieldPoint, derivatives: &[Derivative], label: &str) {
        for &d in derivatives {
            let rows = self.with_point(&a, |pa| self.with_point(&b, |pb| laminate::tie(pa, pb, d, label)));
            self.model.constraints.rows.extend(rows);
        }
    }

    /// Rows d·r_β(p) = d·r_β,reference(p) for every direction d in `directions`.
    fn hold(&mut self, p: FieldPoint, d: Derivative, directions: &[[f64; 3]], label: &str) {
        let reference = &self.model.reference;
        let rows = self.with_point(&p, |point| {
            let value = laminate::evaluate(point, d, reference);
            laminate::hold_along(point, d, &value, directions, label)
        });
        self.model.constraints.rows.extend(rows);
    }

    /// Interface ties and (type 1) the joins of every cell to each node's home cell.
    fn add_layer_ties(&mut self) {
        let Layout::Layers { connection, continuity } = self.laminate.layout else { return };
        let derivatives = laminate::interface_derivatives(&self.element, continuity);
        let normal = self.element.normal();
        let interfaces = self.fields.len().saturating_sub(1);
        let half: Vec<f64> = self.fields.iter().map(|f| 0.5 * (f.top - f.bottom)).collect();
        let (top, bottom): (Vec<f64>, Vec<f64>) = half.iter().map(|&h| (h, -h)).unzip();
        let axis = COMPONENTS[E::NORMAL_AXIS];
        let corners = self.element.corners().len();
        match connection {
            Connection::Type1 => {
                for c in 0..self.cells() {
                    for k in 0..interfaces {
                        for corner in 0..corners {
                            let label = format!("tie layers {k}/{}, {}, corner {corner}", k + 1, self.mesh.labels[c]);
                            let a = (k, c, self.corner_point(corner, top[k]));
                            let b = (k + 1, c, self.corner_point(corner, bottom[k + 1]));
                            self.tie(a, b, &derivatives, &label);
                        }
                    }
                }
                let rho = self.reference_field;
                for c in 0..self.cells() {
                    for corner in 0..corners {
                        let n = self.mesh.cells[c][corner];
                        let (home, home_corner) = self.mesh.home[n];
                        if home == c {
                            continue;
                        }
                        let (lh, lc) = (self.mesh.labels[home].clone(), self.mesh.labels[c].clone());
                        let label = format!("join {lh}/{lc} at node {n}, reference layer {rho} at {axis} = 0");
                        let a = (rho, home, self.corner_point(home_corner, self.reference_local));
                        let b = (rho, c, self.corner_point(corner, self.reference_local));
                        self.tie(a, b, self.element.node_vectors(), &label);
                        if continuity == Continuity::C0 {
                            for k in (0..self.fields.len()).filter(|&k| k != rho) {
                                let label = format!("join {lh}/{lc} at node {n}, layer {k}");
                                let mid = self.fields[k].mid_local();
                                let a = (k, home, self.corner_point(home_corner, mid));
                                let b = (k, c, self.corner_point(corner, mid));
                                self.tie(a, b, &[normal], &label);
                            }
                        }
                    }
                }
            }
            Connection::Type2 => {
                for n in 0..self.mesh.home.len() {
                    for k in 0..interfaces {
                        let label = format!("tie layers {k}/{}, node {n}", k + 1);
                        let a = self.node_point(k, n, top[k]);
                        let b = self.node_point(k + 1, n, bottom[k + 1]);
                        self.tie(a, b, &derivatives, &label);
                    }
                }
            }
        }
    }

    /// The quantities a support of `kind` holds at a node, as (derivative, unit directions): clamped every
    /// nodal vector, pinned r, each along every axis.
    fn held(&self, kind: Support) -> Vec<(Derivative, Vec<[f64; 3]>)> {
        let axes: Vec<[f64; 3]> = (0..self.element.dim()).map(axis_unit::<3>).collect();
        let vectors = match kind {
            Support::Clamped => self.element.node_vectors(),
            Support::Pinned | Support::SimplySupported => &[Derivative::Value],
        };
        vectors.iter().map(|&d| (d, axes.clone())).collect()
    }

    /// Fix the cross-section at `node` to its reference state (clamped: r and every gradient; pinned: r);
    /// `place` starts each row label. Rows by [`SupportLayers`] when the layers have their own fields.
    pub fn support_node(&mut self, node: usize, kind: Support, place: &str) {
        let held = self.held(kind);
        self.support_along(node, &held, place);
    }

    /// Hold the quantities `held` — (derivative, unit directions) pairs — at `node` of the laminate reference
    /// surface to their reference values; `place` starts each row label. The multi-layer element holds its
    /// shared node; layers with their own fields follow [`SupportLayers`]:
    ///
    /// * `Reference`: the reference layer at (node, normal coordinate 0), plus, when the normal gradient is held
    ///   and the continuity is C0, every other layer's normal gradient.
    /// * `EveryLayer`: where the normal gradient is held (the whole cross-section), r and the normal gradient of
    ///   every layer at its own node, the other quantities on the reference layer; otherwise as `Reference`.
    /// * `EveryCoordinate`: every held quantity of every layer at its own node.
    pub fn support_along(&mut self, node: usize, held: &[(Derivative, Vec<[f64; 3]>)], place: &str) {
        let rho = self.reference_field;
        let at_reference = self.node_point(rho, node, self.reference_local);
        let Some(continuity) = self.laminate.continuity() else {
            let label = format!("{place}: node {node}");
            for (d, directions) in held {
                self.hold(at_reference, *d, directions, &label);
            }
            return;
        };
        let normal = self.element.normal();
        let axis = COMPONENTS[E::NORMAL_AXIS];
        let reference_label = format!("{place}: reference layer {rho} at {axis} = 0, node {node}");
        let layer_label = |k: usize| format!("{place}: layer {k}, node {node}");
        let whole_section = held.iter().any(|(d, _)| *d == normal);
        let support_layers = self.laminate.support_layers;
        let every_layer = |d: Derivative| match support_layers {
            SupportLayers::Reference => false,
            SupportLayers::EveryLayer => whole_section && (d == Derivative::Value || d == normal),
            SupportLayers::EveryCoordinate => true,
        };
        let own = |s: &Self, k: usize| s.node_point(k, node, s.fields[k].mid_local());
        let reference_rows = |s: &mut Self, d: Derivative, directions: &[[f64; 3]]| {
            s.hold(at_reference, d, directions, &reference_label);
            if d == normal && continuity == Continuity::C0 {
                for k in (0..s.fields.len()).filter(|&k| k != rho) {
                    s.hold(own(s, k), d, directions, &layer_label(k));
                }
            }
        };
        if E::LAYER_MAJOR_SUPPORTS {
            for k in 0..self.fields.len() {
                for (d, directions) in held.iter().filter(|(d, _)| every_layer(*d)) {
                    self.hold(own(self, k), *d, directions, &layer_label(k));
                }
            }
            for (d, directions) in held.iter().filter(|(d, _)| !every_layer(*d)) {
                reference_rows(self, *d, directions);
            }
            return;
        }
        for (d, directions) in held {
            if !every_layer(*d) {
                reference_rows(self, *d, directions);
                continue;
            }
            for k in 0..self.fields.len() {
                self.hold(own(self, k), *d, directions, &layer_label(k));
            }
        }
    }

    /// Hold every node of `edge` (beams: the end cross-section) by `kind`; `place` starts each row label. A
    /// simply supported edge holds, at each node, the displacement along the reference surface normal n and
    /// along the edge direction t, and n·(the edge tangent gradient) — on a flat plate n = ẑ and t the edge's
    /// axis, i.e. r.z, r.y, r_y.z on an edge along y; on a cylindrical panel n and t follow the arc.
    pub fn support(&mut self, edge: Edge, kind: Support, place: &str) {
        for n in self.edge_nodes(edge) {
            if kind != Support::SimplySupported {
                self.support_node(n, kind, place);
                continue;
            }
            let dim = self.element.dim();
            let block = &self.mesh.nodes[n];
            let normal: [f64; 3] = std::array::from_fn(|c| block[dim * E::NORMAL_AXIS + dim + c]);
            let (tangent, at) =
                if matches!(edge, Edge::XStart | Edge::XEnd) { (Derivative::Dy, 6) } else { (Derivative::Dx, 3) };
            let t = &block[at..at + 3];
            let length = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
            let along: [f64; 3] = std::array::from_fn(|c| t[c] / length);
            // Component order: the multi-layer element's rows hold the normal first, separate layers the edge
            // direction first.
            let value = if self.laminate.continuity().is_none() { vec![normal, along] } else { vec![along, normal] };
            self.support_along(n, &[(Derivative::Value, value), (tangent, vec![normal])], place);
        }
    }

    /// Prescribe r_β of layer `layer`'s field at `node` (on the layer's own reference surface) to its reference
    /// value plus `offset` — a support with a prescribed displacement, for hand-built models. For the
    /// multi-layer element `layer` is ignored (one element holds every layer).
    pub fn prescribe_layer(&mut self, layer: usize, node: usize, derivative: Derivative, offset: &[f64], label: &str) {
        let f = layer.min(self.fields.len() - 1);
        let node = node.min(self.mesh.home.len() - 1);
        let p = self.node_point(f, node, self.fields[f].mid_local());
        let reference = &self.model.reference;
        let rows = self.with_point(&p, |point| {
            let value = laminate::evaluate(point, derivative, reference);
            let target: Vec<f64> =
                value.iter().enumerate().map(|(c, v)| v + offset.get(c).copied().unwrap_or(0.0)).collect();
            laminate::hold(point, derivative, &target, &format!("{label}: layer {layer}, node {node}"))
        });
        self.model.constraints.rows.extend(rows);
    }

    /// Layer field containing the laminate normal coordinate `normal` (a point on an interface: the lower one).
    fn field_at(&self, normal: f64) -> usize {
        let tol = 1e-9 * self.laminate.thickness();
        self.fields.iter().position(|s| normal <= s.top + tol).unwrap_or(self.fields.len().saturating_sub(1))
    }

    /// The field point of the material point `at` (laminate coordinates, see [`locate`](Self::locate)).
    fn material_point(&self, at: &[f64]) -> FieldPoint {
        let (cell, mut local) = self.locate(at);
        let k = self.field_at(local[E::NORMAL_AXIS]);
        local[E::NORMAL_AXIS] -= self.fields[k].offset;
        (k, cell, local)
    }

    /// The raw coordinates field `field` reads in cell `cell` (none for a field or cell that does not exist).
    fn dofs_of(&self, field: usize, cell: usize) -> &[usize] {
        self.fields.get(field).and_then(|s| s.dofs.get(cell)).map(Vec::as_slice).unwrap_or_default()
    }

    /// Add the field-local generalized force `q` of field `field` in cell `cell`.
    fn add_field_force(&mut self, field: usize, cell: usize, q: &[f64]) {
        let dofs = self.fields.get(field).and_then(|s| s.dofs.get(cell)).map(Vec::as_slice).unwrap_or_default();
        for (&d, value) in dofs.iter().zip(q) {
            self.model.external_force[d] += value;
        }
    }

    /// The coordinates field `field` reads in cell `cell` from the raw vector `v` (missing: NaN).
    pub fn field_coords(&self, v: &[f64], field: usize, cell: usize) -> Vec<f64> {
        self.dofs_of(field, cell).iter().map(|&d| v.get(d).copied().unwrap_or(f64::NAN)).collect()
    }

    /// The element coordinates of field `field` in cell `cell` from the raw vector `v` (a C0 column's layer:
    /// through its map).
    fn element_coords(&self, v: &[f64], field: usize, cell: usize) -> Vec<f64> {
        let q = self.field_coords(v, field, cell);
        match &self.fields[field].map {
            Some(map) => map.element_coordinates(&q, self.element.dim()),
            None => q,
        }
    }

    /// A point force of fixed direction at the material point `at`: S(P)ᵀ f on the field containing it.
    pub fn point_load(&mut self, at: &[f64], force: &[f64]) {
        let p = self.material_point(at);
        let dim = self.element.dim();
        let s = self.field_shape(p.0).shape(&p.2, Derivative::Value);
        let q: Vec<f64> =
            s.iter().flat_map(|sk| (0..dim).map(move |c| sk * force.get(c).copied().unwrap_or(0.0))).collect();
        self.add_field_force(p.0, p.1, &q);
    }

    /// Hold the displacement components `components` (axis indices) of the material point `at` at their
    /// reference values, one row each: the row of r_c(P) = S(P) e is the generalized force of a unit force along
    /// c at P, so it holds for every layout the point load handles.
    pub fn hold_point(&mut self, at: &[f64], components: &[usize], label: &str) {
        let p = self.material_point(at);
        let reference = &self.model.reference;
        let rows = self.with_point(&p, |point| point.rows(Derivative::Value));
        for &c in components {
            let terms = crate::constraints::canonical_terms(rows.get(c).cloned().unwrap_or_default());
            let rhs = terms.iter().map(|&(i, v)| v * reference[i]).sum();
            self.model.constraints.push(ConstraintRow { terms, rhs, label: format!("{label}, u.{}", COMPONENTS[c]) });
        }
    }

    /// Add the self-weight under acceleration `g`: ∫ ρ Sᵀ g dV0 per element on the exact mass rule
    /// ([`Element::gravity_force`]; on a curved reference with its volume measure det J0), a C0 column's layer
    /// through its map (Q = T_kᵀ Q_k).
    pub fn gravity(&mut self, g: &[f64]) {
        let curved = self.laminate.line.is_curved();
        let dim = self.element.dim();
        let separate = matches!(self.laminate.layout, Layout::Layers { .. });
        for f in 0..self.fields.len() {
            let layers = self.mass_layers(&self.fields[f], separate);
            let prismatic = (!curved).then(|| self.element.gravity_force(&layers, g, None));
            for c in 0..self.cells() {
                let q = match &prismatic {
                    Some(q) => q.clone(),
                    None => {
                        let e0 = self.element_coords(&self.model.reference, f, c);
                        self.element.gravity_force(&layers, g, Some(&e0))
                    }
                };
                let q = match &self.fields[f].map {
                    Some(map) => map.transposed(&q, dim),
                    None => q,
                };
                self.add_field_force(f, c, &q);
            }
        }
    }

    /// The layers of `field` as (bottom, top, density) in its element's local normal coordinate; `own`: each as
    /// the layer laminated alone, (−h/2, h/2) (a separate layer element's own bounds).
    fn mass_layers(&self, field: &Field, own: bool) -> Vec<(f64, f64, f64)> {
        let bounds = &self.laminate.layer_bounds()[field.layers.clone()];
        let layers = bounds.iter().zip(&self.laminate.layers[field.layers.clone()]);
        layers
            .map(|(&(b, t), l)| match own {
                true => (-0.5 * l.thickness, 0.5 * l.thickness, l.density),
                false => (b - field.offset, t - field.offset, l.density),
            })
            .collect()
    }

    /// Add a moment (N·m, fixed in space) on the cross-section at x (elements that define one, BE24:
    /// [`Element::moment_force`]) on the reference layer's element; `false` if the element defines none.
    pub fn moment(&mut self, x: f64, moment: [f64; 3]) -> bool {
        let (cell, point) = self.locate(&[x]);
        let rho = self.reference_field;
        let reference = self.element_coords(&self.model.reference, rho, cell);
        let Some(q) = self.element.moment_force(&reference, point, moment) else { return false };
        self.add_field_force(rho, cell, &q);
        true
    }

    /// Total mass of the body ([`Laminate::mass`]).
    pub fn mass(&self) -> f64 {
        self.laminate.mass()
    }

    /// Constant mass matrix M = ∫ ρ SᵀS dV0 of every element, as (raw coordinate indices, row-major n × n):
    /// the consistent mass of each field on its cells (a C0 column's layer as T_kᵀ M_k T_k). Prismatic
    /// reference (a curved body's det J0 is not applied).
    pub fn mass_matrices(&self) -> Vec<(Vec<usize>, Vec<f64>)> {
        let dim = self.element.dim();
        let mut out = Vec::new();
        for field in &self.fields {
            let m = self.element.mass_matrix(&self.mass_layers(field, false));
            let n = (m.len() as f64).sqrt() as usize;
            let m = match &field.map {
                None => m,
                Some(map) => {
                    let nq = dim * map.vectors;
                    let columns: Vec<Vec<f64>> = (0..n).map(|r| map.transposed(&m[r * n..(r + 1) * n], dim)).collect();
                    let mut out = vec![0.0; nq * nq];
                    for j in 0..nq {
                        let column: Vec<f64> = columns.iter().map(|c| c[j]).collect();
                        for (i, v) in map.transposed(&column, dim).into_iter().enumerate().take(j + 1) {
                            out[i * nq + j] = v; // the upper triangle, mirrored: exactly symmetric
                            out[j * nq + i] = v;
                        }
                    }
                    out
                }
            };
            out.extend(field.dofs.iter().map(|d| (d.clone(), m.clone())));
        }
        out
    }

    /// Displacement of the material point `at` for raw coordinates `e`.
    pub fn displacement(&self, e: &[f64], at: &[f64]) -> Vec<f64> {
        let p = self.material_point(at);
        let reference = &self.model.reference;
        self.with_point(&p, |point| {
            let r = laminate::evaluate(point, Derivative::Value, e);
            let r0 = laminate::evaluate(point, Derivative::Value, reference);
            r.iter().zip(&r0).map(|(a, b)| a - b).collect()
        })
    }

    /// Gradient vectors [r_x, r_y(, r_z)] (each `dim` components) of the material point `at` for raw coordinates
    /// `e` (as for [`displacement`](Self::displacement); the reference's: `e` = the reference).
    pub fn gradients(&self, e: &[f64], at: &[f64]) -> Vec<Vec<f64>> {
        let p = self.material_point(at);
        let dim = self.element.dim();
        let derivatives = [Derivative::Dx, Derivative::Dy, Derivative::Dz];
        self.with_point(&p, |point| derivatives[..dim].iter().map(|&d| laminate::evaluate(point, d, e)).collect())
    }

    /// Small-rotation vector of the cross-section at x for raw coordinates `e` (elements that define one,
    /// BE24: [`Element::rotation`]), from the reference layer's element.
    pub fn rotation(&self, e: &[f64], x: f64) -> Option<[f64; 3]> {
        let (cell, point) = self.locate(&[x]);
        let rho = self.reference_field;
        let current = self.element_coords(e, rho, cell);
        let reference = self.element_coords(&self.model.reference, rho, cell);
        self.element.rotation(&current, &reference, point)
    }

    /// Infinitesimal rigid-body modes of the reference state as raw vectors: translations along each axis
    /// (positions move, gradients do not) and rotations (δv = ω × v for every nodal vector: positions and
    /// gradients; planar: about z only). Every layout stores nodes as contiguous blocks of vectors whose first
    /// is a position.
    pub fn rigid_body_modes(&self) -> Vec<(String, Vec<f64>)> {
        let reference = &self.model.reference;
        let (n, dim, b) = (self.model.n_coords, self.element.dim(), self.node_block);
        let mut modes = Vec::with_capacity(6);
        for (c, name) in COMPONENTS.iter().enumerate().take(dim) {
            let mut t = vec![0.0; n];
            for node in 0..n / b {
                t[b * node + c] = 1.0;
            }
            modes.push((format!("translation along {name}"), t));
        }
        let axes = match dim {
            1 => 0..0,
            2 => 2..3,
            _ => 0..3,
        };
        for c in axes {
            let w: [f64; 3] = axis_unit(c);
            let mut r = vec![0.0; n];
            for v in 0..n / dim {
                let x = |i: usize| if i < dim { reference[dim * v + i] } else { 0.0 };
                let rot = [w[1] * x(2) - w[2] * x(1), w[2] * x(0) - w[0] * x(2), w[0] * x(1) - w[1] * x(0)];
                r[dim * v..dim * v + dim].copy_from_slice(&rot[..dim]);
            }
            modes.push((format!("rotation about {}", COMPONENTS[c]), r));
        }
        modes
    }
}

/// The reference coordinates of the element of `cell` whose reference surface is the laminate's at normal
/// offset `offset`: flat, the nodes' blocks with the position moved along the normal; curved, the mid-surface
/// element's field and gradients at each corner, shifted (see the module documentation).
fn shifted_blocks<E: Element>(
    element: &E,
    laminate: &Laminate<E>,
    nodes: &[Vec<f64>],
    cell: &[usize],
    offset: f64,
) -> Vec<f64> {
    let mid: Vec<f64> = cell.iter().flat_map(|&n| nodes[n].iter().copied()).collect();
    if !laminate.line.is_curved() {
        let block = element.node_coords();
        let mut out = mid;
        for a in 0..cell.len() {
            out[block * a + E::NORMAL_AXIS] += offset;
        }
        return out;
    }
    element.offset_reference(&mid, offset)
}

impl<E: Element> Body<E> {
    /// Material kind of the kernel (for reports).
    pub fn material_kind(&self) -> MaterialKind {
        self.laminate.material_kind().unwrap_or(MaterialKind::SvkAnisotropic)
    }
}

impl Body<crate::element::Plate48> {
    /// A uniform line force `force` per unit length (N/m, fixed direction) along a whole plate edge at the
    /// mid-surface z = 0 (consistent: ∫ Sᵀ f ds on every element edge there, on the reference layer's
    /// elements).
    pub fn edge_load(&mut self, edge: Edge, force: [f64; 3]) {
        use crate::element::plate48::{self, Edge as ElementEdge};
        let [nx, ny] = self.laminate.elements;
        let (a, b) = (self.element.a, self.element.b);
        let cells: Vec<(usize, ElementEdge)> = match edge {
            Edge::XStart => (0..ny).map(|j| (j * nx, ElementEdge::XiStart)).collect(),
            Edge::XEnd => (0..ny).map(|j| (j * nx + nx - 1, ElementEdge::XiEnd)).collect(),
            Edge::YStart => (0..nx).map(|i| (i, ElementEdge::EtaStart)).collect(),
            Edge::YEnd => (0..nx).map(|i| ((ny - 1) * nx + i, ElementEdge::EtaEnd)).collect(),
        };
        let z = self.reference_local;
        for (cell, e) in cells {
            let q = plate48::edge_line_force(e, z, a, b, force);
            self.add_field_force(self.reference_field, cell, &q);
        }
    }

    /// Timoshenko's plate strip (cylindrical bending about y, plane strain in y): holds r.y, r_x.y, r_y (all
    /// three components) and r_z.y of every node block at their reference values, so E22 = E12 = E23 = 0 for
    /// loads uniform in y (a strip cut from an infinitely long plate). Not a scene support: a model-level
    /// constraint for validation and for users building plates in code. With separate layer elements every
    /// layer's nodes are held (the ties then repeat some of these rows: reported as redundant).
    pub fn plate_strip(&mut self) {
        const NAMES: [&str; 12] =
            ["r.x", "r.y", "r.z", "r_x.x", "r_x.y", "r_x.z", "r_y.x", "r_y.y", "r_y.z", "r_z.x", "r_z.y", "r_z.z"];
        for n in 0..self.model.n_coords / 12 {
            for c in [1, 4, 6, 7, 8, 10] {
                let index = 12 * n + c;
                self.model.constraints.push(ConstraintRow {
                    terms: vec![(index, 1.0)],
                    rhs: self.model.reference[index],
                    label: format!("plate strip: node {n} {}", NAMES[c]),
                });
            }
        }
    }
}

#[path = "deformation.rs"]
mod deformation;
pub(crate) use deformation::deformation_at;
pub use deformation::{Deformation, PointPlace};

#[cfg(test)]
#[path = "body_tests.rs"]
mod tests;
