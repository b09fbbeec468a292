//! Spatial laminated beams (Beam3D24) along x, layers stacked along y (y = 0 the laminate mid-surface, z = 0 the
//! width centre), in the layouts of [`LayerLayout`]:
//!
//! * [`LayerLayout::MultiLayerElement`] — one multi-layer element per column integrating every layer with its own
//!   material (kinematically connection type 1 with C1 continuity, the "multi-layer material model" route of the
//!   planar beams). Node i sits at x = i·l_e with raw coordinates [r, r_x, r_y, r_z] ∈ R¹² at 12i..12i+12, shared
//!   between neighbouring columns; element j joins nodes j and j+1. The fastest route.
//! * [`LayerLayout::Layers`] — separate single-layer elements (kernel layer count 1, each layer's own material and
//!   parameters) tied by constraint rows, connection type 1 or 2 with C0 or C1 continuity: see
//!   [`super::LayeredMesh`] (ties at the ends A, B of each interface line: C0 r, r_x, r_z; C1 also r_y; type 1
//!   columns joined at y = 0 through the reference layer's r, r_x, r_y, r_z and, for C0, every other layer's
//!   r_y). DOF count before supports, N columns: C1 → 12(N+1), C0 → (12 + 3(L−1))(N+1).
//!
//! The reference line is straight along x or the circular arc of curved beam2d bodies in the x–y plane
//! ([`Beam3dMesh::with_reference_line`], [`ReferenceLine::spatial_node`]): material points are then (s, y, z) with
//! s the arc length, and the elements run on the general-geometry kernel (parameters followed by each element's
//! e0; the material frame is the Gram–Schmidt frame of J0, first axis the local tangent).
//!
//! Supports act on the end cross-sections at the reference surface (separate layers: by
//! [`SupportLayers`]); loads, gravity and displacement probes act on the layer element
//! containing the material point; a moment and the rotation probe use the reference layer's cross-section
//! vectors (with C1 every layer's r_y, r_z are the same vectors).
//!
//! Integration ([`Integration`]): `Full` is the plain continuum on Chrono's 3 × 2 × 2 rule — it shows Poisson
//! locking for ν ≠ 0 (the cross-section vectors r_y, r_z cannot vary over the section, so the transverse
//! contraction that accompanies bending is suppressed and bending is too stiff by up to
//! (1 − ν)/((1 + ν)(1 − 2ν)), 35% at ν = 0.3). `PoissonSplit` is the remedy of Chrono's ChMaterialBeamANCF:
//! C = diag(D0) + Dv with D0 = diag(1/S_ii) (S = C⁻¹, the ν = 0 part) integrated fully and the Poisson coupling
//! Dv at one point per layer and ξ station, and — as Chrono does — the transverse shear moduli in D0
//! (Voigt 2E13, 2E12) multiplied by a shear correction factor κ ([`Beam3dLayer::shear_correction`]).
//!
//! Where the Poisson coupling is sampled ([`PoissonSampling`]): the kernel samples each kernel layer's Dv at that
//! layer's centre line. For one layer that is the neutral axis, where bending strains vanish — the point of the
//! remedy. For several layers the centres lie off the neutral axis and the coupling locks again (measured: one
//! steel section split into 2 equal layers is 20.7% too stiff, 4 layers 24.6%, against 25.8% fully locked). The
//! default [`PoissonSampling::NeutralAxis`] therefore passes the kernel L + 1 integration regions: the L layers
//! with their D0 and Dv = 0, plus one region centred on the section's neutral axis y_n (E_x-weighted centroid)
//! with D0 = 0 and the thickness-weighted Poisson coupling Σ h_k Dv_k / (2d) (2d its height), whose single
//! reduced point per ξ station sits at y_n. A uniform strain state still sees exactly Σ h_k C_k, and bending
//! about either axis sees only D0.

use std::sync::Arc;

use crate::constraints::{ConstraintRow, LinearConstraints};
use crate::element::beam3d24::{self, upper21};
use crate::kernel::{ElementKernel, ElementKind, Geometry, Integration, KernelKey, MaterialKind};
use crate::material::poisson_split;

use super::laminate::{Beam3d24Shape, Connection, Derivative};
use super::layered::{self, COORD_NAMES, LayerLayout, LayeredMesh, SurfaceMesh};
use super::reference_line::{self, ArcPlane, CURVED_TYPE2, ReferenceLine};
use super::{ElementInstance, Model, SupportLayers};

/// Stiffness of a layer in element axes (x along the beam, y the stacking direction, z across the width).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Beam3dStiffness {
    /// Isotropic SVK with the 3D Lamé constants.
    Isotropic {
        /// λ.
        lambda: f64,
        /// Shear modulus μ.
        mu: f64,
    },
    /// General Voigt stiffness on [E11, E22, E33, 2E23, 2E13, 2E12] (e.g. a rotated orthotropic ply).
    Voigt([[f64; 6]; 6]),
}

impl Beam3dStiffness {
    /// The 6×6 Voigt stiffness.
    pub fn voigt(&self) -> [[f64; 6]; 6] {
        match *self {
            Beam3dStiffness::Isotropic { lambda, mu } => {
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
            Beam3dStiffness::Voigt(c) => c,
        }
    }
}

/// One layer of a spatial laminate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Beam3dLayer {
    /// Thickness (m), along y.
    pub thickness: f64,
    /// Stiffness in element axes.
    pub stiffness: Beam3dStiffness,
    /// Density ρ.
    pub density: f64,
    /// Shear correction factor κ applied to the transverse shear entries of D0 (Voigt 2E13 and 2E12) with
    /// `PoissonSplit` (ignored by `Full`, the plain continuum). 1 = none. [`Beam3dLayer::cowper`] gives the
    /// rectangle value for an isotropic material.
    pub shear_correction: f64,
}

impl Beam3dLayer {
    /// Cowper's (1966) shear correction of a rectangular section, κ = 10(1 + ν)/(12 + 11ν) (5/6 at ν = 0), the
    /// value Chrono's BE24 tests pass to ChMaterialBeamANCF as k1 = k2.
    pub fn cowper(nu: f64) -> f64 {
        10.0 * (1.0 + nu) / (12.0 + 11.0 * nu)
    }
}

/// Support of a whole cross-section.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Beam3dSupport {
    /// Position and all three gradients fixed.
    Clamped,
    /// Position fixed.
    Pinned,
}

/// Where a `PoissonSplit` body samples the Poisson coupling Dv (see the module documentation).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PoissonSampling {
    /// One point per ξ station on the section's neutral axis (one extra kernel region when L > 1). Default.
    #[default]
    NeutralAxis,
    /// One point per ξ station at every layer's centre line (the kernel's own layers; locks again for L > 1).
    LayerCentres,
}

/// Geometry, layup and integration of a straight spatial laminated beam along x from 0 to `length`.
#[derive(Clone, Debug)]
pub struct Beam3dBody {
    /// Length along x.
    pub length: f64,
    /// Width along z (the section spans z ∈ [−width/2, width/2]).
    pub width: f64,
    /// Elements along x.
    pub elements: usize,
    /// Layers bottom to top (along y; y = 0 is the laminate mid-surface).
    pub layers: Vec<Beam3dLayer>,
    /// `Full` or `PoissonSplit`.
    pub integration: Integration,
    /// Where `PoissonSplit` samples the Poisson coupling (ignored by `Full`).
    pub poisson_sampling: PoissonSampling,
}

impl Beam3dBody {
    /// Whether the kernel gets the extra neutral-axis region (PoissonSplit, NeutralAxis, more than one layer).
    fn neutral_axis_region(&self) -> bool {
        self.integration == Integration::PoissonSplit
            && self.poisson_sampling == PoissonSampling::NeutralAxis
            && self.layers.len() > 1
    }

    /// Number of layers (integration regions) the kernel integrates: L, or L + 1 with the neutral-axis region.
    pub fn kernel_layers(&self) -> usize {
        self.layers.len() + usize::from(self.neutral_axis_region())
    }

    /// The kernel combination this body needs: `Full` with isotropic layers only → (SvkIsotropic, Full);
    /// `Full` with any anisotropic layer → (SvkAnisotropic, Full); `PoissonSplit` → (SvkAnisotropic,
    /// PoissonSplit) whatever the layers (the split always carries a D0/Dv block per region), with
    /// [`kernel_layers`](Self::kernel_layers) regions.
    pub fn kernel_key(&self) -> KernelKey {
        let all_isotropic = self.layers.iter().all(|l| matches!(l.stiffness, Beam3dStiffness::Isotropic { .. }));
        let material = match self.integration {
            Integration::Full if all_isotropic => MaterialKind::SvkIsotropic,
            _ => MaterialKind::SvkAnisotropic,
        };
        KernelKey {
            element: ElementKind::Beam3D24,
            material,
            integration: self.integration,
            layers: self.kernel_layers(),
            geometry: Geometry::Prismatic,
            column: None,
        }
    }

    /// Key of the single-layer kernel every separate layer element uses: [`kernel_key`](Self::kernel_key) with
    /// one layer (its material is the body's, so one kernel serves every layer).
    pub fn layer_kernel_key(&self) -> KernelKey {
        KernelKey { layers: 1, ..self.kernel_key() }
    }

    /// Layer `k` as a one-layer body of its own (its element's parameters are this body's
    /// [`params`](Self::params)): an isotropic layer of an anisotropic body enters through its Voigt stiffness, so
    /// its key is [`layer_kernel_key`](Self::layer_kernel_key); with `PoissonSplit` the layer is its own split
    /// (its centre line is its own neutral axis).
    pub fn layer_body(&self, k: usize) -> Option<Beam3dBody> {
        let mut layer = *self.layers.get(k)?;
        if self.kernel_key().material == MaterialKind::SvkAnisotropic {
            layer.stiffness = Beam3dStiffness::Voigt(layer.stiffness.voigt());
        }
        Some(Beam3dBody { layers: vec![layer], poisson_sampling: PoissonSampling::LayerCentres, ..self.clone() })
    }

    /// Total laminate thickness.
    pub fn thickness(&self) -> f64 {
        self.layers.iter().map(|l| l.thickness).sum()
    }

    /// Layer bounds (y_bot, y_top), bottom to top, about the mid-surface.
    pub fn layer_bounds(&self) -> Vec<(f64, f64)> {
        let mut y = -0.5 * self.thickness();
        self.layers
            .iter()
            .map(|layer| {
                let bottom = y;
                y += layer.thickness;
                (bottom, y)
            })
            .collect()
    }

    /// Kernel parameters for element length `le`, in the layout of [`kernel_key`](Self::kernel_key).
    pub fn params(&self, le: f64) -> Vec<f64> {
        let bounds = self.layer_bounds();
        let key = self.kernel_key();
        let zipped = bounds.iter().zip(&self.layers);
        match (key.material, key.integration) {
            (MaterialKind::SvkIsotropic, _) => {
                let layers: Vec<_> = zipped
                    .map(|(&(b, t), l)| match l.stiffness {
                        Beam3dStiffness::Isotropic { lambda, mu } => (b, t, lambda, mu),
                        Beam3dStiffness::Voigt(_) => (b, t, f64::NAN, f64::NAN), // excluded by kernel_key
                    })
                    .collect();
                beam3d24::param_vector(le, self.width, &layers)
            }
            (MaterialKind::SvkAnisotropic, Integration::Full) => {
                let layers: Vec<_> = zipped.map(|(&(b, t), l)| (b, t, upper21(&l.stiffness.voigt()))).collect();
                beam3d24::param_vector_anisotropic(le, self.width, &layers)
            }
            (MaterialKind::SvkAnisotropic, Integration::PoissonSplit) => {
                let splits: Vec<_> = self
                    .layers
                    .iter()
                    .map(|l| {
                        let (mut d0, dv) = poisson_split(&l.stiffness.voigt());
                        d0[4] *= l.shear_correction;
                        d0[5] *= l.shear_correction;
                        (d0, dv)
                    })
                    .collect();
                if !self.neutral_axis_region() {
                    let layers: Vec<_> =
                        bounds.iter().zip(&splits).map(|(&(b, t), (d0, dv))| (b, t, *d0, upper21(dv))).collect();
                    return beam3d24::param_vector_poisson_split(le, self.width, &layers);
                }
                // L layers with Dv = 0, then the neutral-axis region with D0 = 0 and the summed coupling.
                let mut layers: Vec<_> =
                    bounds.iter().zip(&splits).map(|(&(b, t), (d0, _))| (b, t, *d0, [0.0; 21])).collect();
                let (mut ea, mut eay) = (0.0, 0.0);
                for (&(b, t), (d0, _)) in bounds.iter().zip(&splits) {
                    ea += d0[0] * (t - b);
                    eay += d0[0] * (t - b) * 0.5 * (b + t);
                }
                let half = 0.5 * self.thickness();
                let yn = if ea > 0.0 { (eay / ea).clamp(-half, half) } else { 0.0 };
                let d = (half - yn.abs()).max(1e-6 * half);
                let mut dv_sum = [[0.0; 6]; 6];
                for (&(b, t), (_, dv)) in bounds.iter().zip(&splits) {
                    for i in 0..6 {
                        for j in 0..6 {
                            dv_sum[i][j] += (t - b) * dv[i][j] / (2.0 * d);
                        }
                    }
                }
                layers.push((yn - d, yn + d, [0.0; 6], upper21(&dv_sum)));
                beam3d24::param_vector_poisson_split(le, self.width, &layers)
            }
        }
    }
}

/// A meshed spatial beam body and the model being built from it.
pub struct Beam3dMesh {
    /// The body.
    pub body: Beam3dBody,
    /// The model (elements, reference, constraints, external force).
    pub model: Model,
    /// Separate layer elements (`None`: the multi-layer element).
    layered: Option<LayeredMesh<Beam3d24Shape>>,
    /// The reference line the nodes were placed on.
    line: ReferenceLine,
}

/// An element's 24 coordinates from a slice (missing entries NaN: never a panic).
fn coords24(v: &[f64]) -> [f64; 24] {
    std::array::from_fn(|i| v.get(i).copied().unwrap_or(f64::NAN))
}

impl Beam3dMesh {
    /// Mesh `body` with `kernel` for every element (its key should be [`Beam3dBody::kernel_key`]; a mismatch
    /// is reported by the assembly as an inconsistent model).
    pub fn new(body: Beam3dBody, kernel: Arc<dyn ElementKernel>) -> Self {
        Self::build(body, kernel, ReferenceLine::Straight)
    }

    /// [`with_layout`](Self::with_layout) on the reference line `line`. A curved line ([`ReferenceLine::Arc`],
    /// in the x–y plane, r_y its normal, r_z = ẑ the width: [`ReferenceLine::spatial_node`]) needs a
    /// [`Geometry::General`] kernel (each element's parameters get its 24 reference coordinates appended).
    /// Every connection type 1 layout is available curved: separate layers' references are the mid-surface
    /// field shifted along the normal ([`LayeredMesh`]), so ties and joins hold exactly in the reference.
    /// Connection type 2 with more than one layer is an error: its layers share nodes along offset lines, whose
    /// gradients cannot match the neighbouring elements' shifted fields on an interpolated arc (as for beam2d).
    /// Material points are (s, y, z): arc length, normal offset, width offset.
    pub fn with_reference_line(
        body: Beam3dBody,
        layout: LayerLayout,
        support_layers: SupportLayers,
        kernel: Arc<dyn ElementKernel>,
        line: ReferenceLine,
    ) -> Result<Self, String> {
        if !line.is_curved() {
            return Ok(Self::with_layout(body, layout, support_layers, kernel));
        }
        line.check(kernel.key().geometry)?;
        if matches!(layout, LayerLayout::Layers { connection: Connection::Type2, .. }) && body.layers.len() > 1 {
            return Err(CURVED_TYPE2.to_string());
        }
        Ok(Self::layered(body, layout, support_layers, kernel, line))
    }

    fn build(body: Beam3dBody, kernel: Arc<dyn ElementKernel>, line: ReferenceLine) -> Self {
        let elements = body.elements.max(1);
        let le = body.length / elements as f64;
        let nodes = elements + 1;
        let n_coords = beam3d24::NODE_COORDS * nodes;
        let mut reference = vec![0.0; n_coords];
        for i in 0..nodes {
            let node = line.spatial_node(ArcPlane::XY, i as f64 * le, 0.0);
            reference[12 * i..12 * i + 12].copy_from_slice(&node);
        }
        let params = body.params(le);
        let general = kernel.key().geometry == Geometry::General;
        let elements = (0..elements)
            .map(|j| {
                let dofs: Vec<usize> = (12 * j..12 * j + 24).collect();
                // A general-geometry kernel reads the element's reference coordinates after its parameters.
                let mut params = params.clone();
                if general {
                    params.extend(dofs.iter().map(|&i| reference.get(i).copied().unwrap_or(f64::NAN)));
                }
                ElementInstance { dofs, params, kernel: kernel.clone(), label: format!("element {j}") }
            })
            .collect();
        let model = Model {
            n_coords,
            reference,
            elements,
            constraints: LinearConstraints::default(),
            external_force: vec![0.0; n_coords],
        };
        Beam3dMesh { body, model, layered: None, line }
    }

    /// Mesh `body` in `layout`. The multi-layer element is [`new`](Self::new); separate layer elements take
    /// `kernel` with key [`Beam3dBody::layer_kernel_key`] for every element (each with its layer's parameters),
    /// add the layer ties and joins of [`LayeredMesh`], and hold supports by `support_layers`.
    pub fn with_layout(
        body: Beam3dBody,
        layout: LayerLayout,
        support_layers: SupportLayers,
        kernel: Arc<dyn ElementKernel>,
    ) -> Self {
        Self::layered(body, layout, support_layers, kernel, ReferenceLine::Straight)
    }

    /// [`with_layout`](Self::with_layout) with the mid-surface nodes on `line` (separate layers: each layer's
    /// reference is the mid-surface field shifted along the normal, see [`LayeredMesh`]).
    fn layered(
        body: Beam3dBody,
        layout: LayerLayout,
        support_layers: SupportLayers,
        kernel: Arc<dyn ElementKernel>,
        line: ReferenceLine,
    ) -> Self {
        let LayerLayout::Layers { connection, continuity } = layout else { return Self::build(body, kernel, line) };
        let n = body.elements.max(1);
        let le = body.length / n as f64;
        let curved =
            line.is_curved().then(|| (0..=n).flat_map(|i| line.spatial_node(ArcPlane::XY, i as f64 * le, 0.0)));
        let surface = SurfaceMesh {
            nodes: (0..=n).map(|i| [i as f64 * le, 0.0, 0.0]).collect(),
            cells: (0..n).map(|j| vec![j, j + 1]).collect(),
            corners: vec![[0.0; 3], [1.0, 0.0, 0.0]],
            labels: (0..n).map(|j| format!("element {j}")).collect(),
            reference: curved.map(Iterator::collect),
        };
        let params = (0..body.layers.len()).filter_map(|k| body.layer_body(k)).map(|b| b.params(le)).collect();
        let shape = Beam3d24Shape { length: le };
        let (mesh, model) = LayeredMesh::build(
            shape,
            1,
            surface,
            &body.layer_bounds(),
            params,
            kernel,
            (connection, continuity),
            support_layers,
        );
        Beam3dMesh { body, model, layered: Some(mesh), line }
    }

    /// The layout of the mesh.
    pub fn layout(&self) -> LayerLayout {
        self.layered.as_ref().map_or(LayerLayout::MultiLayerElement, LayeredMesh::layout)
    }

    /// The separate layer elements, if the layers are separate.
    pub fn layers(&self) -> Option<&LayeredMesh<Beam3d24Shape>> {
        self.layered.as_ref()
    }

    /// Number of element columns.
    pub fn columns(&self) -> usize {
        self.body.elements.max(1)
    }

    /// Element length.
    pub fn element_length(&self) -> f64 {
        self.body.length / self.columns() as f64
    }

    /// Layer bounds with densities (y_bot, y_top, ρ).
    fn mass_layers(&self) -> Vec<(f64, f64, f64)> {
        self.body.layer_bounds().iter().zip(&self.body.layers).map(|(&(b, t), l)| (b, t, l.density)).collect()
    }

    /// Node index at x = 0 or x = L (the only cross-sections a support can hold).
    pub fn end_node(&self, at_end: bool) -> usize {
        if at_end { self.columns() } else { 0 }
    }

    /// Fix the cross-section of `node` to its reference state (clamped: r, r_x, r_y, r_z; pinned: r); `place`
    /// starts each row label.
    pub fn support(&mut self, node: usize, kind: Beam3dSupport, place: &str) {
        if let Some(layers) = &self.layered {
            let held: &[(Derivative, [bool; 3])] = match kind {
                Beam3dSupport::Clamped => &layered::CLAMPED,
                Beam3dSupport::Pinned => &layered::PINNED,
            };
            layers.support(&mut self.model, node, held, place);
            return;
        }
        let count = match kind {
            Beam3dSupport::Clamped => 12,
            Beam3dSupport::Pinned => 3,
        };
        for (c, name) in COORD_NAMES.iter().enumerate().take(count) {
            let index = 12 * node + c;
            self.model.constraints.push(ConstraintRow {
                terms: vec![(index, 1.0)],
                rhs: self.model.reference[index],
                label: format!("{place}: node {node} {name}"),
            });
        }
    }

    /// Element and ξ of the cross-section at x (x = L lies in the last element; x is clamped to [0, L]).
    pub fn locate(&self, x: f64) -> (usize, f64) {
        let le = self.element_length();
        let n = self.columns();
        let j = ((x / le).floor().max(0.0) as usize).min(n - 1);
        (j, ((x - j as f64 * le) / le).clamp(0.0, 1.0))
    }

    fn element_coords(v: &[f64], j: usize) -> [f64; 24] {
        let mut out = [0.0; 24];
        for (dst, src) in out.iter_mut().zip(v.iter().skip(12 * j)) {
            *dst = *src;
        }
        out
    }

    fn add_element_force(&mut self, j: usize, q: &[f64; 24]) {
        for (local, value) in q.iter().enumerate() {
            self.model.external_force[12 * j + local] += value;
        }
    }

    /// Add a point force of fixed direction at the material point (x, y, z).
    pub fn point_load(&mut self, x: f64, y: f64, z: f64, force: [f64; 3]) {
        let (j, xi) = self.locate(x);
        if let Some(layers) = &self.layered {
            layers.point_load(&mut self.model, j, [xi, y, z], force);
            return;
        }
        let q = beam3d24::point_force(xi, y, z, self.element_length(), force);
        self.add_element_force(j, &q);
    }

    /// Add the self-weight under acceleration `g` (∫ ρ Sᵀ g dV0 per element).
    pub fn gravity(&mut self, g: [f64; 3]) {
        if self.line.is_curved() {
            return self.gravity_on_reference(g);
        }
        if let Some(layers) = &self.layered {
            for (k, layer) in self.body.layers.iter().enumerate() {
                let half = 0.5 * layer.thickness;
                let q =
                    beam3d24::gravity_force(self.element_length(), self.body.width, &[(-half, half, layer.density)], g);
                layers.add_to_every_cell(&mut self.model, k, &q);
            }
            return;
        }
        let q = beam3d24::gravity_force(self.element_length(), self.body.width, &self.mass_layers(), g);
        for j in 0..self.columns() {
            self.add_element_force(j, &q);
        }
    }

    /// [`gravity`](Self::gravity) with the reference's volume measure det J0 (a curved line: the fibres towards
    /// the centre are shorter), at every point of the exact mass rule.
    /// Separate layers: every layer element over its own slab (local y ∈ [−h_k/2, h_k/2]).
    fn gravity_on_reference(&mut self, g: [f64; 3]) {
        let le = self.element_length();
        for (k, layers) in reference_line::gravity_slabs(self.layered.is_some(), self.mass_layers()) {
            for j in 0..self.columns() {
                let e0 = match &self.layered {
                    Some(mesh) => mesh.element_coords(&self.model.reference, k, j),
                    None => Self::element_coords(&self.model.reference, j).to_vec(),
                };
                let mut q = [0.0; 24];
                beam3d24::for_mass_points(le, self.body.width, &layers, |xi, y, z, w| {
                    let ds = [beam3d24::shape_dx(xi, y, z, le), beam3d24::shape_dy(xi), beam3d24::shape_dz(xi)];
                    let s = beam3d24::shape(xi, y, z, le);
                    reference_line::add_reference_gravity(&mut q, &e0, &s, [&ds[0], &ds[1], &ds[2]], w, g);
                });
                match &self.layered {
                    Some(mesh) => mesh.add_element_force(&mut self.model, k, j, &q),
                    None => self.add_element_force(j, &q),
                }
            }
        }
    }

    /// Add a moment (N·m, fixed in space) on the cross-section at x, as the constant generalized force conjugate
    /// to the small-rotation measure ([`beam3d24::moment_force`]; valid for small rotations of that section).
    pub fn moment(&mut self, x: f64, moment: [f64; 3]) {
        let (j, xi) = self.locate(x);
        if let Some(layers) = &self.layered {
            let rho = layers.reference_layer();
            let reference = coords24(&layers.element_coords(&self.model.reference, rho, j));
            let q = beam3d24::moment_force(&reference, xi, self.element_length(), moment);
            layers.add_element_force(&mut self.model, rho, j, &q);
            return;
        }
        let reference = Self::element_coords(&self.model.reference, j);
        let q = beam3d24::moment_force(&reference, xi, self.element_length(), moment);
        self.add_element_force(j, &q);
    }

    /// Total mass of the body (of the true arc when curved: [`ReferenceLine::slab_volume_factor`]).
    pub fn mass(&self) -> f64 {
        let layers = self.mass_layers();
        layers.iter().map(|&(b, t, rho)| rho * self.line.slab_volume_factor(b, t)).sum::<f64>()
            * self.body.width
            * self.body.length
    }

    /// Displacement of the material point (x, y, z) for raw coordinates `e`.
    pub fn displacement(&self, e: &[f64], x: f64, y: f64, z: f64) -> [f64; 3] {
        let (j, xi) = self.locate(x);
        if let Some(layers) = &self.layered {
            return layers.displacement(&self.model.reference, e, j, [xi, y, z]);
        }
        let le = self.element_length();
        let r = beam3d24::position(&Self::element_coords(e, j), xi, y, z, le);
        let r0 = beam3d24::position(&Self::element_coords(&self.model.reference, j), xi, y, z, le);
        [r[0] - r0[0], r[1] - r0[1], r[2] - r0[2]]
    }

    /// Gradient vectors [r_x, r_y, r_z] of the material point (x, y, z) for raw coordinates `e` (as for
    /// [`displacement`](Self::displacement); the reference's: `e` = the reference).
    pub fn gradients(&self, e: &[f64], x: f64, y: f64, z: f64) -> [[f64; 3]; 3] {
        let (j, xi) = self.locate(x);
        if let Some(layers) = &self.layered {
            return layers.gradients(e, j, [xi, y, z]);
        }
        beam3d24::gradients(&Self::element_coords(e, j), xi, y, z, self.element_length())
    }

    /// Small-rotation vector (about x, y, z, radians) of the cross-section at x ([`beam3d24::rotation`]).
    pub fn rotation(&self, e: &[f64], x: f64) -> [f64; 3] {
        let (j, xi) = self.locate(x);
        if let Some(layers) = &self.layered {
            let rho = layers.reference_layer();
            let current = coords24(&layers.element_coords(e, rho, j));
            let reference = coords24(&layers.element_coords(&self.model.reference, rho, j));
            return beam3d24::rotation(&current, &reference, xi, self.element_length());
        }
        let reference = Self::element_coords(&self.model.reference, j);
        beam3d24::rotation(&Self::element_coords(e, j), &reference, xi, self.element_length())
    }

    /// Infinitesimal rigid-body modes of the reference state as raw vectors: translations along x, y, z
    /// (positions move, gradients do not) and rotations about x, y, z (δv = ω × v for every nodal vector:
    /// positions and gradients). Every layout stores nodes as [r, r_x, r_y, r_z] blocks of 12.
    pub fn rigid_body_modes(&self) -> Vec<(String, Vec<f64>)> {
        layered::rigid_body_modes(&self.model.reference)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::generic;

    fn body(integration: Integration) -> Beam3dBody {
        let iso = Beam3dLayer {
            thickness: 0.01,
            stiffness: Beam3dStiffness::Isotropic { lambda: 1.0e9, mu: 0.8e9 },
            density: 1000.0,
            shear_correction: Beam3dLayer::cowper(0.3),
        };
        Beam3dBody {
            length: 2.0,
            width: 0.03,
            elements: 4,
            layers: vec![iso, iso],
            integration,
            poisson_sampling: PoissonSampling::LayerCentres,
        }
    }

    #[test]
    fn keys_params_and_mesh() {
        let b = body(Integration::Full);
        assert_eq!(b.kernel_key().to_string(), "beam3d24-svk-full-L2-prismatic");
        assert_eq!(b.params(0.5), vec![0.5, 0.03, -0.01, 0.0, 1.0e9, 0.8e9, 0.0, 0.01, 1.0e9, 0.8e9]);
        let s = body(Integration::PoissonSplit);
        assert_eq!(s.kernel_key().to_string(), "beam3d24-svk_aniso-poisson_split-L2-prismatic");
        let p = s.params(0.5);
        assert_eq!(p.len(), beam3d24::n_params_poisson_split(2));
        // D0 shear entries carry κ, the normal ones are E = μ(3λ + 2μ)/(λ + μ)
        let e = 0.8e9 * (3.0e9 + 1.6e9) / 1.8e9;
        assert!((p[4] - e).abs() < 1e-6 * e && (p[7] - 0.8e9).abs() < 1.0);
        assert!((p[8] - 0.8e9 * Beam3dLayer::cowper(0.3)).abs() < 1.0);
        // the neutral-axis region: one more kernel layer, spanning the section about y_n = 0, D0 = 0
        let na = Beam3dBody { poisson_sampling: PoissonSampling::NeutralAxis, ..body(Integration::PoissonSplit) };
        assert_eq!(na.kernel_key().to_string(), "beam3d24-svk_aniso-poisson_split-L3-prismatic");
        let q = na.params(0.5);
        assert_eq!(q.len(), beam3d24::n_params_poisson_split(3));
        assert_eq!(&q[2 + 58..2 + 58 + 8], &[-0.01, 0.01, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!(q[2 + 8..2 + 29].iter().all(|&v| v == 0.0)); // layer 0: Dv = 0
        assert!((q[2 + 58 + 8] - p[10]).abs() < 1e-6 * p[10].abs()); // Dv11: same height-weighted value
        let key = s.kernel_key();
        let mut mesh = Beam3dMesh::new(s, generic(key).unwrap());
        assert_eq!(mesh.model.n_coords, 60);
        assert_eq!(mesh.model.elements[3].dofs, (36..60).collect::<Vec<_>>());
        assert_eq!(&mesh.model.reference[12..24], &[0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
        mesh.support(0, Beam3dSupport::Clamped, "x=0");
        mesh.support(4, Beam3dSupport::Pinned, "x=L");
        assert_eq!(mesh.model.constraints.len(), 15);
        assert!((mesh.mass() - 1000.0 * 0.02 * 0.03 * 2.0).abs() < 1e-12);
        assert_eq!(mesh.locate(2.0), (3, 1.0));
        assert_eq!(mesh.locate(0.75), (1, 0.5));
        // rigid modes: each is a zero-energy direction of every element
        for (name, mode) in mesh.rigid_body_modes() {
            for el in &mesh.model.elements {
                let e0: Vec<f64> = el.dofs.iter().map(|&d| mesh.model.reference[d]).collect();
                let v: Vec<f64> = el.dofs.iter().map(|&d| mode[d]).collect();
                let (mut q, mut k) = (vec![0.0; 24], vec![0.0; 576]);
                el.kernel.force_jacobian(&e0, &el.params, &mut q, &mut k);
                let kv: f64 = (0..24).map(|r| (0..24).map(|c| k[r * 24 + c] * v[c]).sum::<f64>().abs()).sum();
                assert!(kv < 1e-3, "{name}: |K v| = {kv}");
            }
        }
        // gravity sums to m g
        mesh.gravity([0.0, 0.0, -9.81]);
        let fz: f64 = (0..5).map(|n| mesh.model.external_force[12 * n + 2]).sum();
        assert!((fz + 9.81 * mesh.mass()).abs() < 1e-9);
    }
}
