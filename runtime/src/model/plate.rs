//! Rectangular laminated plates (Plate48): a `length` (x) × `width` (y) plate meshed into nx × ny cells, layers
//! bottom to top along z (z = 0 the laminate mid-surface), in the layouts of [`LayerLayout`]:
//!
//! * [`LayerLayout::MultiLayerElement`] — one multi-layer element per cell, each layer integrated inside the
//!   element with its own material (kinematically connection type 1 with C1 continuity), nodal coordinates
//!   shared between neighbouring cells. The fastest route.
//! * [`LayerLayout::Layers`] — separate single-layer Plate48 elements (kernel layer count 1, each layer's own
//!   material and parameters) tied by constraint rows, connection type 1 or 2 with C0 or C1 continuity: see
//!   [`super::LayeredMesh`] (ties at the 4 corners of each interface face: C0 r, r_x, r_y; C1 also r_z; type 1
//!   cells joined at z = 0 through the reference layer's r, r_x, r_y, r_z and, for C0, every other layer's r_z).
//!   DOF count before supports: C1 → 12(nx+1)(ny+1), C0 → (12 + 3(L−1))(nx+1)(ny+1). Supports hold the same
//!   quantities as below at the reference surface z = 0 of every edge node (by
//!   [`SupportLayers`]); loads and probes act on the layer element containing the
//!   material point, an edge load on the reference layer at z = 0.
//!
//! Multi-layer element: node (i, j) (i = 0..=nx along x, j = 0..=ny along y) sits at (i·a, j·b, 0) and has index n = j(nx + 1) + i;
//! its raw coordinates [r, r_x, r_y, r_z] ∈ R¹² are at 12n..12n + 12 (vector v, component c at 12n + 3v + c).
//! Cell (i, j) has nodes (i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1) (counter-clockwise, the element's
//! nodes 1–4).
//!
//! A curved plate ([`PlateMesh::with_reference_line`]) is a cylindrical panel: node (i, j) sits at arc length
//! i·a along the x-direction arc (x–z plane, bending towards +z) and at y = j·b, with r_z the unit surface
//! normal; the elements run on the general-geometry kernel.
//!
//! Supports hold coordinates of every node on an edge at their reference values:
//!
//! - `Clamped`: all 12 coordinates (r, r_x, r_y, r_z);
//! - `Pinned`: the position r (3 coordinates);
//! - `SimplySupported`: on an edge x = 0 or x = L (along y): r.z (transverse displacement), r.y (in-plane
//!   displacement along the edge) and r_y.z (transverse component of the along-edge tangent, so that w = 0
//!   along the whole edge, not only at the nodes); on y = 0 or y = W (along x): r.z, r.x and r_x.z. The
//!   rotation about the edge (r_x, r_z in the normal plane) and the in-plane motion normal to the edge stay
//!   free. Holding the along-edge displacement removes the in-plane rigid-body motions of a plate supported
//!   only by simply supported edges; it does not change the linear bending solution. On a cylindrical panel
//!   the transverse and along-edge directions are the reference surface's normal and the edge's tangent at
//!   each node (see [`PlateMesh::support`]).

use std::sync::Arc;

use crate::constraints::{ConstraintRow, LinearConstraints};
use crate::element::plate48::{self, Edge};
use crate::error::Error;
use crate::kernel::{ElementKernel, ElementKind, Geometry, Integration, KernelKey, MaterialKind};

use super::laminate::{Connection, Derivative, Plate48Shape};
use super::layered::{self, COORD_NAMES, LayerLayout, LayeredMesh, SurfaceMesh};
use super::reference_line::{self, ArcPlane, CURVED_TYPE2, ReferenceLine};
use super::{ElementInstance, Model, SupportLayers};

/// Stiffness of one plate layer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlateStiffness {
    /// Isotropic SVK, 3D Lamé constants.
    Isotropic {
        /// λ.
        lambda: f64,
        /// μ.
        mu: f64,
    },
    /// General 6×6 Voigt stiffness in element axes ([E11, E22, E33, 2E23, 2E13, 2E12]), e.g. a rotated ply.
    Anisotropic([[f64; 6]; 6]),
}

impl PlateStiffness {
    /// The 6×6 Voigt stiffness.
    pub fn voigt(&self) -> [[f64; 6]; 6] {
        match *self {
            PlateStiffness::Anisotropic(c) => c,
            PlateStiffness::Isotropic { lambda, mu } => {
                let mut c = [[0.0; 6]; 6];
                for i in 0..3 {
                    for j in 0..3 {
                        c[i][j] = lambda;
                    }
                    c[i][i] = lambda + 2.0 * mu;
                    c[i + 3][i + 3] = mu;
                }
                c
            }
        }
    }
}

/// One layer of a plate laminate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlateLayer {
    /// Thickness (m), along z.
    pub thickness: f64,
    /// Stiffness.
    pub stiffness: PlateStiffness,
    /// Density ρ.
    pub density: f64,
}

/// Through-thickness treatment of the plate's elements.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlateIntegration {
    /// 4 × 4 × 2 per layer with the full stiffness: Poisson/thickness locking when ν ≠ 0 (bending too stiff).
    Full,
    /// The plane-stress split ([`plate48::plane_stress_split`]): D0 on 4 × 4 × 2 per layer, Dv at 4 × 4 × 1
    /// (one point per layer at the mid-surface z = 0, weight h_k). The remedy: `integration = "poisson_split"` in a scene.
    PoissonSplit,
    /// Chrono's diagonal split ([`plate48::diagonal_split`]) on the same points; bending stiffness E t³/12
    /// instead of E t³/(12(1 − ν²)). For comparison only.
    PoissonSplitDiagonal,
}

/// Geometry, mesh and layup of a rectangular plate [0, length] × [0, width].
#[derive(Clone, Debug)]
pub struct PlateBody {
    /// Size along x.
    pub length: f64,
    /// Size along y.
    pub width: f64,
    /// Elements [nx, ny].
    pub elements: [usize; 2],
    /// Layers bottom to top.
    pub layers: Vec<PlateLayer>,
    /// Integration of the elements.
    pub integration: PlateIntegration,
}

impl PlateBody {
    /// The kernel combination this body's elements need: `SvkIsotropic`/`Full` when every layer is isotropic
    /// and the rule is full, `SvkAnisotropic`/`Full` with any anisotropic layer, `SvkAnisotropic`/`PoissonSplit`
    /// for both splits.
    pub fn kernel_key(&self) -> KernelKey {
        let all_iso = self.layers.iter().all(|l| matches!(l.stiffness, PlateStiffness::Isotropic { .. }));
        let (material, integration) = match self.integration {
            PlateIntegration::Full if all_iso => (MaterialKind::SvkIsotropic, Integration::Full),
            PlateIntegration::Full => (MaterialKind::SvkAnisotropic, Integration::Full),
            PlateIntegration::PoissonSplit | PlateIntegration::PoissonSplitDiagonal => {
                (MaterialKind::SvkAnisotropic, Integration::PoissonSplit)
            }
        };
        KernelKey {
            element: ElementKind::Plate48,
            material,
            integration,
            layers: self.layers.len(),
            geometry: Geometry::Prismatic,
            column: None,
        }
    }

    /// Key of the single-layer kernel every separate layer element uses: [`kernel_key`](Self::kernel_key) with
    /// one layer (its material is the body's, so one kernel serves every layer).
    pub fn layer_kernel_key(&self) -> KernelKey {
        KernelKey { layers: 1, ..self.kernel_key() }
    }

    /// Layer `k` as a one-layer plate of its own (its [`element_params`](Self::element_params) are the layer
    /// element's): an isotropic layer of an anisotropic body enters through its Voigt stiffness, so its key is
    /// [`layer_kernel_key`](Self::layer_kernel_key); with a Poisson split the layer is its own split, the Poisson
    /// part at the layer's own mid-surface.
    pub fn layer_body(&self, k: usize) -> Option<PlateBody> {
        let mut layer = *self.layers.get(k)?;
        if self.kernel_key().material == MaterialKind::SvkAnisotropic {
            layer.stiffness = PlateStiffness::Anisotropic(layer.stiffness.voigt());
        }
        Some(PlateBody { layers: vec![layer], ..self.clone() })
    }

    /// Total laminate thickness.
    pub fn thickness(&self) -> f64 {
        self.layers.iter().map(|l| l.thickness).sum()
    }

    /// Layer bounds (z_bot, z_top), bottom to top, z = 0 the mid-surface.
    pub fn layer_bounds(&self) -> Vec<(f64, f64)> {
        let mut z = -0.5 * self.thickness();
        self.layers
            .iter()
            .map(|l| {
                let bottom = z;
                z += l.thickness;
                (bottom, z)
            })
            .collect()
    }

    /// Element size (a, b).
    pub fn element_size(&self) -> (f64, f64) {
        (self.length / self.elements[0] as f64, self.width / self.elements[1] as f64)
    }

    /// Kernel parameters of every element for the layout of [`kernel_key`](Self::kernel_key).
    pub fn element_params(&self) -> Vec<f64> {
        let (a, b) = self.element_size();
        let bounds = self.layer_bounds();
        let key = self.kernel_key();
        match (key.material, self.integration) {
            (MaterialKind::SvkIsotropic, _) => {
                let layers: Vec<_> = bounds
                    .iter()
                    .zip(&self.layers)
                    .map(|(&(zb, zt), l)| match l.stiffness {
                        PlateStiffness::Isotropic { lambda, mu } => (zb, zt, lambda, mu),
                        PlateStiffness::Anisotropic(_) => (zb, zt, f64::NAN, f64::NAN), // excluded by kernel_key
                    })
                    .collect();
                plate48::isotropic_params(a, b, &layers)
            }
            (MaterialKind::SvkAnisotropic, PlateIntegration::Full) => {
                let layers: Vec<_> =
                    bounds.iter().zip(&self.layers).map(|(&(zb, zt), l)| (zb, zt, l.stiffness.voigt())).collect();
                plate48::anisotropic_params(a, b, &layers)
            }
            (MaterialKind::SvkAnisotropic, split) => {
                let layers: Vec<_> = bounds
                    .iter()
                    .zip(&self.layers)
                    .map(|(&(zb, zt), l)| {
                        let c = l.stiffness.voigt();
                        let (d0, dv) = if split == PlateIntegration::PoissonSplitDiagonal {
                            plate48::diagonal_split(&c)
                        } else {
                            plate48::plane_stress_split(&c)
                        };
                        (zb, zt, d0, dv)
                    })
                    .collect();
                plate48::split_params(a, b, &layers)
            }
        }
    }
}

/// An edge of the plate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlateEdge {
    /// x = 0.
    XStart,
    /// x = L.
    XEnd,
    /// y = 0.
    YStart,
    /// y = W.
    YEnd,
}

/// Support of a whole plate edge (see the module docs for the coordinates each holds).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlateSupport {
    /// All nodal coordinates.
    Clamped,
    /// Positions.
    Pinned,
    /// Transverse displacement, along-edge displacement and the along-edge tangent's transverse component.
    SimplySupported,
}

/// A meshed plate and the model being built from it.
pub struct PlateMesh {
    /// The body.
    pub body: PlateBody,
    /// The model (elements, reference, constraints, external force).
    pub model: Model,
    /// Separate layer elements (`None`: the multi-layer element).
    layered: Option<LayeredMesh<Plate48Shape>>,
    /// The reference line of the x-direction lines.
    line: ReferenceLine,
}

impl PlateMesh {
    /// Mesh `body` with `kernel` for every element. The kernel's key must be `body.kernel_key()` (its parameter
    /// layout is the one [`PlateBody::element_params`] writes); otherwise, or for an empty mesh or layup,
    /// [`Error::InvalidModel`].
    pub fn new(body: PlateBody, kernel: Arc<dyn ElementKernel>) -> Result<Self, Error> {
        Self::build(body, kernel, ReferenceLine::Straight)
    }

    /// [`with_layout`](Self::with_layout) on the reference line `line` of the x-direction lines: a curved line
    /// ([`ReferenceLine::Arc`]) makes the plate a cylindrical panel, every x-line an arc of radius R in the x–z
    /// plane bending towards +z (centre (·, ·, R)), straight along y, r_z the unit surface normal
    /// ([`ReferenceLine::spatial_node`]); `length` is the arc length. It needs a [`Geometry::General`] kernel
    /// (each element's parameters get its 48 reference coordinates appended). Every connection type 1 layout is
    /// available curved (separate layers' references are the mid-surface field shifted along the normal);
    /// type 2 with more than one layer is an error (as [`super::Beam3dMesh::with_reference_line`]). Material
    /// points are (s, y, z): arc length along x, y, offset along the normal.
    pub fn with_reference_line(
        body: PlateBody,
        layout: LayerLayout,
        support_layers: SupportLayers,
        kernel: Arc<dyn ElementKernel>,
        line: ReferenceLine,
    ) -> Result<Self, Error> {
        if !line.is_curved() {
            return Self::with_layout(body, layout, support_layers, kernel);
        }
        let invalid = |message: String| Error::InvalidModel { place: "plate body".into(), message };
        line.check(kernel.key().geometry).map_err(invalid)?;
        if matches!(layout, LayerLayout::Layers { connection: Connection::Type2, .. }) && body.layers.len() > 1 {
            return Err(invalid(CURVED_TYPE2.to_string()));
        }
        Self::layered(body, layout, support_layers, kernel, line)
    }

    fn build(body: PlateBody, kernel: Arc<dyn ElementKernel>, line: ReferenceLine) -> Result<Self, Error> {
        let invalid = |message: String| Error::InvalidModel { place: "plate body".into(), message };
        let [nx, ny] = body.elements;
        if nx == 0 || ny == 0 || body.layers.is_empty() {
            return Err(invalid(format!("needs nx, ny ≥ 1 and a layer (got [{nx}, {ny}], {})", body.layers.len())));
        }
        let geometry = if line.is_curved() { Geometry::General } else { Geometry::Prismatic };
        let key = KernelKey { geometry, ..body.kernel_key() };
        if kernel.key() != key {
            return Err(invalid(format!("kernel {} given, the body needs {key}", kernel.key())));
        }
        let (a, b) = body.element_size();
        let nodes = (nx + 1) * (ny + 1);
        let n_coords = plate48::NODE_COORDS * nodes;
        let mut reference = vec![0.0; n_coords];
        for j in 0..=ny {
            for i in 0..=nx {
                let n = j * (nx + 1) + i;
                let node = line.spatial_node(ArcPlane::XZ, i as f64 * a, j as f64 * b);
                reference[12 * n..12 * n + 12].copy_from_slice(&node);
            }
        }
        let params = body.element_params();
        let mut elements = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                let corner = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
                let dofs = corner.iter().flat_map(|&(ci, cj)| {
                    let n = cj * (nx + 1) + ci;
                    12 * n..12 * n + 12
                });
                let dofs: Vec<usize> = dofs.collect();
                // A general-geometry kernel reads the element's reference coordinates after its parameters.
                let mut params = params.clone();
                if geometry == Geometry::General {
                    params.extend(dofs.iter().map(|&d| reference.get(d).copied().unwrap_or(f64::NAN)));
                }
                elements.push(ElementInstance {
                    dofs,
                    params,
                    kernel: kernel.clone(),
                    label: format!("element ({i}, {j})"),
                });
            }
        }
        let model = Model {
            n_coords,
            reference,
            elements,
            constraints: LinearConstraints::default(),
            external_force: vec![0.0; n_coords],
        };
        Ok(PlateMesh { body, model, layered: None, line })
    }

    /// Mesh `body` in `layout`. The multi-layer element is [`new`](Self::new); separate layer elements need
    /// `kernel` with key [`PlateBody::layer_kernel_key`] for every element (each with its layer's parameters),
    /// add the layer ties and joins of [`LayeredMesh`], and hold supports by `support_layers`. Errors as
    /// [`new`](Self::new).
    pub fn with_layout(
        body: PlateBody,
        layout: LayerLayout,
        support_layers: SupportLayers,
        kernel: Arc<dyn ElementKernel>,
    ) -> Result<Self, Error> {
        Self::layered(body, layout, support_layers, kernel, ReferenceLine::Straight)
    }

    /// [`with_layout`](Self::with_layout) with the mid-surface nodes on `line` (separate layers: each layer's
    /// reference is the mid-surface field shifted along the normal, see [`LayeredMesh`]).
    fn layered(
        body: PlateBody,
        layout: LayerLayout,
        support_layers: SupportLayers,
        kernel: Arc<dyn ElementKernel>,
        line: ReferenceLine,
    ) -> Result<Self, Error> {
        let LayerLayout::Layers { connection, continuity } = layout else { return Self::build(body, kernel, line) };
        let invalid = |message: String| Error::InvalidModel { place: "plate body".into(), message };
        let [nx, ny] = body.elements;
        if nx == 0 || ny == 0 || body.layers.is_empty() {
            return Err(invalid(format!("needs nx, ny ≥ 1 and a layer (got [{nx}, {ny}], {})", body.layers.len())));
        }
        let geometry = if line.is_curved() { Geometry::General } else { Geometry::Prismatic };
        let key = KernelKey { geometry, ..body.layer_kernel_key() };
        if kernel.key() != key {
            return Err(invalid(format!("kernel {} given, the layer elements need {key}", kernel.key())));
        }
        let (a, b) = body.element_size();
        let node = |i: usize, j: usize| j * (nx + 1) + i;
        let cells: Vec<(usize, usize)> = (0..ny).flat_map(|j| (0..nx).map(move |i| (i, j))).collect();
        let surface = SurfaceMesh {
            nodes: (0..=ny).flat_map(|j| (0..=nx).map(move |i| [i as f64 * a, j as f64 * b, 0.0])).collect(),
            cells: cells
                .iter()
                .map(|&(i, j)| vec![node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)])
                .collect(),
            corners: plate48::NODE_CORNERS.iter().map(|&(xi, eta)| [xi, eta, 0.0]).collect(),
            labels: cells.iter().map(|(i, j)| format!("element ({i}, {j})")).collect(),
            reference: line.is_curved().then(|| {
                (0..=ny)
                    .flat_map(|j| {
                        (0..=nx).flat_map(move |i| line.spatial_node(ArcPlane::XZ, i as f64 * a, j as f64 * b))
                    })
                    .collect()
            }),
        };
        let params = (0..body.layers.len()).filter_map(|k| body.layer_body(k)).map(|l| l.element_params()).collect();
        let (mesh, model) = LayeredMesh::build(
            Plate48Shape { a, b },
            2,
            surface,
            &body.layer_bounds(),
            params,
            kernel,
            (connection, continuity),
            support_layers,
        );
        Ok(PlateMesh { body, model, layered: Some(mesh), line })
    }

    /// The layout of the mesh.
    pub fn layout(&self) -> LayerLayout {
        self.layered.as_ref().map_or(LayerLayout::MultiLayerElement, LayeredMesh::layout)
    }

    /// The separate layer elements, if the layers are separate.
    pub fn layers(&self) -> Option<&LayeredMesh<Plate48Shape>> {
        self.layered.as_ref()
    }

    /// Node index of node (i, j).
    pub fn node(&self, i: usize, j: usize) -> usize {
        j * (self.body.elements[0] + 1) + i
    }

    /// Nodes on an edge, in increasing i or j.
    pub fn edge_nodes(&self, edge: PlateEdge) -> Vec<usize> {
        let [nx, ny] = self.body.elements;
        match edge {
            PlateEdge::XStart => (0..=ny).map(|j| self.node(0, j)).collect(),
            PlateEdge::XEnd => (0..=ny).map(|j| self.node(nx, j)).collect(),
            PlateEdge::YStart => (0..=nx).map(|i| self.node(i, 0)).collect(),
            PlateEdge::YEnd => (0..=nx).map(|i| self.node(i, ny)).collect(),
        }
    }

    /// Local coordinate offsets (within a node's 12) that `kind` holds on `edge`.
    pub fn supported_coordinates(edge: PlateEdge, kind: PlateSupport) -> Vec<usize> {
        match kind {
            PlateSupport::Clamped => (0..12).collect(),
            PlateSupport::Pinned => vec![0, 1, 2],
            PlateSupport::SimplySupported => match edge {
                // along y: r.z, r.y, r_y.z
                PlateEdge::XStart | PlateEdge::XEnd => vec![2, 1, 8],
                // along x: r.z, r.x, r_x.z
                PlateEdge::YStart | PlateEdge::YEnd => vec![2, 0, 5],
            },
        }
    }

    /// Hold the coordinates of `kind` at every node of `edge` at their reference values; `place` starts each
    /// row label. A simply supported edge holds, at each node, the displacement along the reference surface
    /// normal n and along the edge direction t, and n·(the edge tangent gradient) — on a flat plate n = ẑ and t
    /// the edge's axis, i.e. exactly the coordinates of [`supported_coordinates`](Self::supported_coordinates);
    /// on a cylindrical panel n and t follow the arc (an arc edge y = 0 | W: n(s), t(s) in the x–z plane, so the
    /// edge is held in that plane like a diaphragm, free along y).
    pub fn support(&mut self, edge: PlateEdge, kind: PlateSupport, place: &str) {
        if kind == PlateSupport::SimplySupported {
            return self.simply_support(edge, place);
        }
        if let Some(layers) = &self.layered {
            let held: &[(Derivative, [bool; 3])] = match kind {
                PlateSupport::Clamped => &layered::CLAMPED,
                _ => &layered::PINNED,
            };
            for n in self.edge_nodes(edge) {
                layers.support(&mut self.model, n, held, place);
            }
            return;
        }
        let coords = Self::supported_coordinates(edge, kind);
        for n in self.edge_nodes(edge) {
            for &c in &coords {
                let index = 12 * n + c;
                self.model.constraints.push(ConstraintRow {
                    terms: vec![(index, 1.0)],
                    rhs: self.model.reference[index],
                    label: format!("{place}: node {n} {}", COORD_NAMES[c]),
                });
            }
        }
    }

    /// See [`support`](Self::support): per node, n·r, t·r and n·r_t (r_t = r_y on an edge along y, r_x on an
    /// edge along x), with n = r_z and t = r_t / |r_t| of the reference surface at the node.
    fn simply_support(&mut self, edge: PlateEdge, place: &str) {
        let along_y = matches!(edge, PlateEdge::XStart | PlateEdge::XEnd);
        let (a, b) = self.body.element_size();
        let nx = self.body.elements[0];
        for n in self.edge_nodes(edge) {
            let (i, j) = (n % (nx + 1), n / (nx + 1));
            let block = self.line.spatial_node(ArcPlane::XZ, i as f64 * a, j as f64 * b);
            let normal = [block[9], block[10], block[11]];
            let (tangent, tangent_block) = if along_y { (Derivative::Dy, 6) } else { (Derivative::Dx, 3) };
            let t = &block[tangent_block..tangent_block + 3];
            let length = (t[0] * t[0] + t[1] * t[1] + t[2] * t[2]).sqrt();
            let along: [f64; 3] = std::array::from_fn(|c| t[c] / length);
            if let Some(layers) = &self.layered {
                // Component order of the flat plate's rows: the edge direction before the normal.
                let held = [(Derivative::Value, vec![along, normal]), (tangent, vec![normal])];
                layers.support_along(&mut self.model, n, &held, place);
                continue;
            }
            for (base, direction) in [(0, normal), (0, along), (tangent_block, normal)] {
                self.model.constraints.push(self.projected_row(n, base, direction, place));
            }
        }
    }

    /// The row d·(block at `base` of node n) = its reference value; an axis direction is the single
    /// coordinate's row, labelled by the coordinate.
    fn projected_row(&self, n: usize, base: usize, d: [f64; 3], place: &str) -> ConstraintRow {
        let index = |c: usize| 12 * n + base + c;
        if let Some(c) = super::laminate::axis_of(&d) {
            return ConstraintRow {
                terms: vec![(index(c), 1.0)],
                rhs: self.model.reference[index(c)],
                label: format!("{place}: node {n} {}", COORD_NAMES[base + c]),
            };
        }
        let block = COORD_NAMES[base].split('.').next().unwrap_or("r");
        ConstraintRow {
            terms: (0..3).filter(|&c| d[c] != 0.0).map(|c| (index(c), d[c])).collect(),
            rhs: (0..3).map(|c| d[c] * self.model.reference[index(c)]).sum(),
            label: format!("{place}: node {n} [{:.6}, {:.6}, {:.6}]·{block}", d[0], d[1], d[2]),
        }
    }

    /// Timoshenko's plate strip (cylindrical bending about y, plane strain in y): holds r.y, r_x.y, r_y (all
    /// three components) and r_z.y of every node at their reference values, so E22 = E12 = E23 = 0 for loads
    /// uniform in y (a strip cut from an infinitely long plate). Not a scene support: a model-level constraint
    /// for validation and for users building plates in code. With separate layer elements every layer's nodes
    /// are held (the ties then repeat some of these rows: reported as redundant).
    pub fn plate_strip(&mut self) {
        for n in 0..self.model.n_coords / 12 {
            for c in [1, 4, 6, 7, 8, 10] {
                let index = 12 * n + c;
                self.model.constraints.push(ConstraintRow {
                    terms: vec![(index, 1.0)],
                    rhs: self.model.reference[index],
                    label: format!("plate strip: node {n} {}", COORD_NAMES[c]),
                });
            }
        }
    }

    /// Element (cell index j·nx + i) and (ξ, η) of the in-plane point (x, y); points on the far edges lie in the
    /// last cells, points outside are clamped to the nearest cell.
    pub fn locate(&self, x: f64, y: f64) -> (usize, f64, f64) {
        let [nx, ny] = self.body.elements;
        let (a, b) = self.body.element_size();
        let i = ((x / a).floor().max(0.0) as usize).min(nx - 1);
        let j = ((y / b).floor().max(0.0) as usize).min(ny - 1);
        (j * nx + i, (x - i as f64 * a) / a, (y - j as f64 * b) / b)
    }

    /// Adds an element-local generalised force to the external force (separate layers: to the reference layer's
    /// element, the one holding z = 0).
    fn add_element_force(&mut self, element: usize, q: &[f64; 48]) {
        if let Some(layers) = &self.layered {
            layers.add_element_force(&mut self.model, layers.reference_layer(), element, q);
            return;
        }
        for (local, value) in q.iter().enumerate() {
            let d = self.model.elements[element].dofs[local];
            self.model.external_force[d] += value;
        }
    }

    /// A point force of fixed direction at the material point (x, y, z).
    pub fn point_load(&mut self, x: f64, y: f64, z: f64, force: [f64; 3]) {
        let (el, xi, eta) = self.locate(x, y);
        if let Some(layers) = &self.layered {
            layers.point_load(&mut self.model, el, [xi, eta, z], force);
            return;
        }
        let (a, b) = self.body.element_size();
        let q = plate48::point_force(xi, eta, z, a, b, force);
        self.add_element_force(el, &q);
    }

    /// Self-weight under acceleration `g` (∫ ρ Sᵀ g dV0 per element, exact).
    pub fn gravity(&mut self, g: [f64; 3]) {
        let (a, b) = self.body.element_size();
        if self.line.is_curved() {
            return self.gravity_on_reference(g);
        }
        if let Some(layers) = &self.layered {
            for (k, layer) in self.body.layers.iter().enumerate() {
                let half = 0.5 * layer.thickness;
                let q = plate48::gravity_force(a, b, &[(-half, half, layer.density)], g);
                layers.add_to_every_cell(&mut self.model, k, &q);
            }
            return;
        }
        let layers = self.density_bounds();
        let q = plate48::gravity_force(a, b, &layers, g);
        for el in 0..self.model.elements.len() {
            self.add_element_force(el, &q);
        }
    }

    /// [`gravity`](Self::gravity) with the reference's volume measure det J0 (a cylindrical panel: the fibres
    /// towards the centre are shorter), at every point of the exact mass rule.
    /// Separate layers: every layer element over its own slab (local z ∈ [−h_k/2, h_k/2]).
    fn gravity_on_reference(&mut self, g: [f64; 3]) {
        let (a, b) = self.body.element_size();
        let [nx, ny] = self.body.elements;
        for (k, layers) in reference_line::gravity_slabs(self.layered.is_some(), self.density_bounds()) {
            for el in 0..nx * ny {
                let e0: Vec<f64> = match &self.layered {
                    Some(mesh) => mesh.element_coords(&self.model.reference, k, el),
                    None => self.model.elements[el].dofs.iter().map(|&d| self.model.reference[d]).collect(),
                };
                let mut q = [0.0; 48];
                plate48::for_mass_points(a, b, &layers, |xi, eta, z, w| {
                    let ds = [
                        plate48::shape_dx(xi, eta, z, a, b),
                        plate48::shape_dy(xi, eta, z, a, b),
                        plate48::shape_dz(xi, eta),
                    ];
                    let s = plate48::shape(xi, eta, z, a, b);
                    reference_line::add_reference_gravity(&mut q, &e0, &s, [&ds[0], &ds[1], &ds[2]], w, g);
                });
                match &self.layered {
                    Some(mesh) => mesh.add_element_force(&mut self.model, k, el, &q),
                    None => self.add_element_force(el, &q),
                }
            }
        }
    }

    /// A uniform line force `force` per unit length (N/m, fixed direction) along a whole edge at the
    /// mid-surface z = 0 (consistent: ∫ Sᵀ f ds on every element edge there).
    pub fn edge_load(&mut self, edge: PlateEdge, force: [f64; 3]) {
        let [nx, ny] = self.body.elements;
        let (a, b) = self.body.element_size();
        let cells: Vec<(usize, Edge)> = match edge {
            PlateEdge::XStart => (0..ny).map(|j| (j * nx, Edge::XiStart)).collect(),
            PlateEdge::XEnd => (0..ny).map(|j| (j * nx + nx - 1, Edge::XiEnd)).collect(),
            PlateEdge::YStart => (0..nx).map(|i| (i, Edge::EtaStart)).collect(),
            PlateEdge::YEnd => (0..nx).map(|i| ((ny - 1) * nx + i, Edge::EtaEnd)).collect(),
        };
        // z = 0 in the element holding it: the reference layer's, at its local height of the mid-surface
        let z = self.layered.as_ref().map_or(0.0, |l| l.reference_local());
        for (el, e) in cells {
            let q = plate48::edge_line_force(e, z, a, b, force);
            self.add_element_force(el, &q);
        }
    }

    /// Layer bounds with densities (z_bot, z_top, ρ).
    fn density_bounds(&self) -> Vec<(f64, f64, f64)> {
        self.body.layer_bounds().iter().zip(&self.body.layers).map(|(&(b, t), l)| (b, t, l.density)).collect()
    }

    /// Total mass of the body (of the true cylindrical panel when curved: [`ReferenceLine::slab_volume_factor`]).
    pub fn mass(&self) -> f64 {
        let bounds = self.body.layer_bounds();
        let slabs = bounds.iter().zip(&self.body.layers);
        slabs.map(|(&(b, t), l)| l.density * self.line.slab_volume_factor(b, t)).sum::<f64>()
            * self.body.length
            * self.body.width
    }

    /// Displacement of the material point (x, y, z) for raw coordinates `e`.
    pub fn displacement(&self, e: &[f64], x: f64, y: f64, z: f64) -> [f64; 3] {
        let (el, xi, eta) = self.locate(x, y);
        if let Some(layers) = &self.layered {
            return layers.displacement(&self.model.reference, e, el, [xi, eta, z]);
        }
        let (a, b) = self.body.element_size();
        let dofs = &self.model.elements[el].dofs;
        let current: Vec<f64> = dofs.iter().map(|&d| e.get(d).copied().unwrap_or(f64::NAN)).collect();
        let reference: Vec<f64> = dofs.iter().map(|&d| self.model.reference[d]).collect();
        let r = plate48::position(&current, xi, eta, z, a, b);
        let r0 = plate48::position(&reference, xi, eta, z, a, b);
        [r[0] - r0[0], r[1] - r0[1], r[2] - r0[2]]
    }

    /// Gradient vectors [r_x, r_y, r_z] of the material point (x, y, z) for raw coordinates `e` (as for
    /// [`displacement`](Self::displacement); the reference's: `e` = the reference).
    pub fn gradients(&self, e: &[f64], x: f64, y: f64, z: f64) -> [[f64; 3]; 3] {
        let (el, xi, eta) = self.locate(x, y);
        if let Some(layers) = &self.layered {
            return layers.gradients(e, el, [xi, eta, z]);
        }
        let (a, b) = self.body.element_size();
        let dofs = &self.model.elements[el].dofs;
        let current: Vec<f64> = dofs.iter().map(|&d| e.get(d).copied().unwrap_or(f64::NAN)).collect();
        plate48::gradients(&current, xi, eta, z, a, b)
    }

    /// Infinitesimal rigid-body modes of the reference state as raw vectors: translations along x, y, z
    /// (positions move, gradients do not) and rotations about x, y, z (δv = ω × v for every nodal vector). Every
    /// layout stores nodes as [r, r_x, r_y, r_z] blocks of 12.
    pub fn rigid_body_modes(&self) -> Vec<(String, Vec<f64>)> {
        layered::rigid_body_modes(&self.model.reference)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constraints::{DEFAULT_TOLERANCE, check_supported, eliminate};
    use crate::kernel::generic::GenericPlate48Svk;
    use crate::model::ReducedModel;

    fn body(integration: PlateIntegration) -> PlateBody {
        PlateBody {
            length: 1.0,
            width: 0.5,
            elements: [3, 2],
            layers: vec![
                PlateLayer {
                    thickness: 0.01,
                    stiffness: PlateStiffness::Isotropic { lambda: 1e9, mu: 1e9 },
                    density: 1000.0,
                },
                PlateLayer {
                    thickness: 0.02,
                    stiffness: PlateStiffness::Isotropic { lambda: 2e9, mu: 1e9 },
                    density: 3000.0,
                },
            ],
            integration,
        }
    }

    fn mesh(integration: PlateIntegration) -> PlateMesh {
        let b = body(integration);
        let key = b.kernel_key();
        let kernel = Arc::new(GenericPlate48Svk::new(key.layers, key.material, key.integration).unwrap());
        PlateMesh::new(b, kernel).unwrap()
    }

    #[test]
    fn layout_and_kernel_keys() {
        let m = mesh(PlateIntegration::Full);
        assert_eq!(m.model.n_coords, 12 * 12);
        assert_eq!(m.model.elements.len(), 6);
        assert_eq!(m.model.elements[4].dofs[0], 12 * m.node(1, 1));
        assert_eq!(m.model.elements[4].dofs[12], 12 * m.node(2, 1));
        assert_eq!(m.model.elements[4].dofs[24], 12 * m.node(2, 2));
        assert_eq!(m.model.elements[4].dofs[36], 12 * m.node(1, 2));
        assert_eq!(m.body.kernel_key().to_string(), "plate48-svk-full-L2-prismatic");
        let s = mesh(PlateIntegration::PoissonSplit);
        assert_eq!(s.body.kernel_key().to_string(), "plate48-svk_aniso-poisson_split-L2-prismatic");
        assert_eq!(s.model.elements[0].params.len(), 2 + 2 * 44);
        // wrong kernel
        let k = Arc::new(GenericPlate48Svk::isotropic(1));
        assert!(PlateMesh::new(body(PlateIntegration::Full), k).is_err());
    }

    #[test]
    fn loads_sum_to_their_resultants() {
        let mut m = mesh(PlateIntegration::Full);
        m.gravity([0.0, 0.0, -9.81]);
        let fz: f64 = (0..m.model.n_coords / 12).map(|n| m.model.external_force[12 * n + 2]).sum();
        assert!((fz + 9.81 * m.mass()).abs() < 1e-10 * m.mass());
        let mut m = mesh(PlateIntegration::Full);
        m.edge_load(PlateEdge::XEnd, [0.0, 0.0, 2.0]);
        m.point_load(0.4, 0.3, 0.0, [1.0, 0.0, 0.0]);
        let f: Vec<f64> =
            (0..3).map(|c| (0..m.model.n_coords / 12).map(|n| m.model.external_force[12 * n + c]).sum()).collect();
        assert!((f[2] - 1.0).abs() < 1e-12 && (f[0] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn supports_remove_rigid_body_modes() {
        let mut m = mesh(PlateIntegration::Full);
        let modes = m.rigid_body_modes();
        assert_eq!(modes.len(), 6);
        // every mode is an exact rigid motion: zero elastic force to first order
        let red0 = eliminate(m.model.n_coords, &m.model.constraints, DEFAULT_TOLERANCE).unwrap();
        let rm = ReducedModel::new(&m.model, &red0);
        for (name, v) in &modes {
            let q: Vec<f64> = rm.reference_q().iter().zip(v).map(|(x, d)| x + 1e-6 * d).collect();
            let (f, _) = rm.evaluate(&q, false).unwrap();
            let fmax = f.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            assert!(fmax < 1e-3, "{name}: {fmax}");
        }
        assert!(check_supported(m.model.n_coords, &m.model.constraints, &modes).is_err());
        for edge in [PlateEdge::XStart, PlateEdge::XEnd, PlateEdge::YStart, PlateEdge::YEnd] {
            m.support(edge, PlateSupport::SimplySupported, "ss");
        }
        check_supported(m.model.n_coords, &m.model.constraints, &modes).unwrap();
        let red = eliminate(m.model.n_coords, &m.model.constraints, DEFAULT_TOLERANCE).unwrap();
        assert_eq!(red.redundant(), 4); // r.z of each corner is held by both of its edges
        let mut c = mesh(PlateIntegration::Full);
        c.support(PlateEdge::XStart, PlateSupport::Clamped, "clamp");
        check_supported(c.model.n_coords, &c.model.constraints, &c.rigid_body_modes()).unwrap();
    }
}
