//! Planar laminated beam bodies (Beam2D12): nodes along x, one multi-layer element per column, supports,
//! loads and probes expressed on the laminate's reference (mid) surface y = 0.
//!
//! Node i sits at x = i·l_e, y = 0 with raw coordinates [r, r_x, r_y] ∈ R⁶ at 6i..6i+6. Element j joins nodes j
//! and j+1; its layers (bottom to top, y = 0 the laminate mid-surface) are integrated inside it with their own
//! materials — kinematically connection type 1 with C1 continuity.

use std::sync::Arc;

use crate::constraints::{ConstraintRow, LinearConstraints};
use crate::element::beam2d12;
use crate::kernel::ElementKernel;

use super::{ElementInstance, Model};

/// One layer of a planar laminate.
#[derive(Clone, Copy, Debug)]
pub struct Beam2dLayer {
    /// Thickness (m), along y.
    pub thickness: f64,
    /// Planar Lamé λ (plane stress: λ* = 2λμ/(λ+2μ)).
    pub lambda: f64,
    /// Shear modulus μ.
    pub mu: f64,
    /// Density ρ.
    pub density: f64,
}

/// Geometry and layup of a straight planar laminated beam along x from 0 to `length`.
#[derive(Clone, Debug)]
pub struct Beam2dBody {
    /// Length along x.
    pub length: f64,
    /// Out-of-plane width (z).
    pub width: f64,
    /// Elements along x.
    pub elements: usize,
    /// Layers bottom to top.
    pub layers: Vec<Beam2dLayer>,
}

/// Support of a whole cross-section.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Beam2dSupport {
    /// Position and both gradients fixed.
    Clamped,
    /// Position fixed.
    Pinned,
}

/// A meshed planar beam body and the model being built from it.
pub struct Beam2dMesh {
    /// The body.
    pub body: Beam2dBody,
    /// The model (elements, reference, constraints, external force).
    pub model: Model,
}

const COORD_NAMES: [&str; 6] = ["r.x", "r.y", "r_x.x", "r_x.y", "r_y.x", "r_y.y"];

impl Beam2dMesh {
    /// Mesh `body` with `kernel` for every element (its key must match the layer count).
    pub fn new(body: Beam2dBody, kernel: Arc<dyn ElementKernel>) -> Self {
        let le = body.length / body.elements as f64;
        let nodes = body.elements + 1;
        let n_coords = beam2d12::NODE_COORDS * nodes;
        let mut reference = vec![0.0; n_coords];
        for i in 0..nodes {
            let node = beam2d12::straight_reference([i as f64 * le, 0.0], [1.0, 0.0], 0.0);
            reference[6 * i..6 * i + 6].copy_from_slice(&node[..6]);
        }
        let total: f64 = body.layers.iter().map(|l| l.thickness).sum();
        let mut y = -0.5 * total;
        let layer_params: Vec<(f64, f64, f64, f64)> = body
            .layers
            .iter()
            .map(|layer| {
                let bottom = y;
                y += layer.thickness;
                (bottom, y, layer.lambda, layer.mu)
            })
            .collect();
        let params = beam2d12::param_vector(le, body.width, &layer_params);
        let elements = (0..body.elements)
            .map(|j| ElementInstance {
                dofs: (6 * j..6 * j + 12).collect(),
                params: params.clone(),
                kernel: kernel.clone(),
                label: format!("element {j}"),
            })
            .collect();
        let model = Model {
            n_coords,
            reference,
            elements,
            constraints: LinearConstraints::default(),
            external_force: vec![0.0; n_coords],
        };
        Beam2dMesh { body, model }
    }

    /// Element length.
    pub fn element_length(&self) -> f64 {
        self.body.length / self.body.elements as f64
    }

    /// Total laminate thickness.
    pub fn thickness(&self) -> f64 {
        self.body.layers.iter().map(|l| l.thickness).sum()
    }

    /// Layer bounds (y_bot, y_top, ρ), bottom to top.
    fn layer_bounds(&self) -> Vec<(f64, f64, f64)> {
        let mut y = -0.5 * self.thickness();
        self.body
            .layers
            .iter()
            .map(|layer| {
                let bottom = y;
                y += layer.thickness;
                (bottom, y, layer.density)
            })
            .collect()
    }

    /// Node index at x = 0 or x = L (the only cross-sections a support can hold).
    pub fn end_node(&self, at_end: bool) -> usize {
        if at_end { self.body.elements } else { 0 }
    }

    /// Fix the cross-section of `node` to its reference state; `place` starts each row label.
    pub fn support(&mut self, node: usize, kind: Beam2dSupport, place: &str) {
        let count = match kind {
            Beam2dSupport::Clamped => 6,
            Beam2dSupport::Pinned => 2,
        };
        for c in 0..count {
            let index = 6 * node + c;
            self.model.constraints.push(ConstraintRow {
                terms: vec![(index, 1.0)],
                rhs: self.model.reference[index],
                label: format!("{place}: node {node} {}", COORD_NAMES[c]),
            });
        }
    }

    /// Element and ξ of the material point at x (x = L lies in the last element).
    pub fn locate(&self, x: f64) -> (usize, f64) {
        let le = self.element_length();
        let j = ((x / le).floor().max(0.0) as usize).min(self.body.elements - 1);
        (j, (x - j as f64 * le) / le)
    }

    /// Add a point force of fixed direction at the material point (x, y) to the external force.
    pub fn point_load(&mut self, x: f64, y: f64, force: [f64; 2]) {
        let (j, xi) = self.locate(x);
        let q = beam2d12::point_force(xi, y, self.element_length(), force);
        for (local, value) in q.iter().enumerate() {
            self.model.external_force[6 * j + local] += value;
        }
    }

    /// Add the self-weight under acceleration `g` (∫ ρ Sᵀ g dV0 per element).
    pub fn gravity(&mut self, g: [f64; 2]) {
        let layers = self.layer_bounds();
        let q = beam2d12::gravity_force(self.element_length(), self.body.width, &layers, g);
        for j in 0..self.body.elements {
            for (local, value) in q.iter().enumerate() {
                self.model.external_force[6 * j + local] += value;
            }
        }
    }

    /// Total mass of the body.
    pub fn mass(&self) -> f64 {
        self.layer_bounds().iter().map(|(b, t, rho)| rho * (t - b)).sum::<f64>() * self.body.width * self.body.length
    }

    /// Displacement of the material point (x, y) for raw coordinates `e`.
    pub fn displacement(&self, e: &[f64], x: f64, y: f64) -> [f64; 2] {
        let (j, xi) = self.locate(x);
        let le = self.element_length();
        let mut current = [0.0; 12];
        let mut reference = [0.0; 12];
        current.copy_from_slice(&e[6 * j..6 * j + 12]);
        reference.copy_from_slice(&self.model.reference[6 * j..6 * j + 12]);
        let r = beam2d12::position(&current, xi, y, le);
        let r0 = beam2d12::position(&reference, xi, y, le);
        [r[0] - r0[0], r[1] - r0[1]]
    }

    /// Infinitesimal rigid-body modes of the reference state as raw vectors: translations along x and y
    /// (positions move, gradients do not) and the rotation about z (δv = ẑ × v for every nodal vector).
    pub fn rigid_body_modes(&self) -> Vec<(String, Vec<f64>)> {
        let n = self.model.n_coords;
        let mut tx = vec![0.0; n];
        let mut ty = vec![0.0; n];
        let mut rz = vec![0.0; n];
        for node in 0..n / 6 {
            tx[6 * node] = 1.0;
            ty[6 * node + 1] = 1.0;
            for v in 0..3 {
                let (x, y) = (self.model.reference[6 * node + 2 * v], self.model.reference[6 * node + 2 * v + 1]);
                rz[6 * node + 2 * v] = -y;
                rz[6 * node + 2 * v + 1] = x;
            }
        }
        vec![("translation along x".into(), tx), ("translation along y".into(), ty), ("rotation about z".into(), rz)]
    }
}
