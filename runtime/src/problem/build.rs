//! Building a [`Problem`] in code: constructors for each element family and chainable setters that read like
//! a scene file.
//!
//! ```
//! use ancf_runtime::problem::{Boundary, Material, Problem};
//!
//! let steel = Material::svk("steel", 2.07e11, 0.0, 7800.0);
//! let problem = Problem::beam2d(2.0, 0.1, 16)
//!     .layer(0.1, steel)
//!     .clamp(Boundary::XStart)
//!     .point_load([2.0, 0.0], [0.0, -1000.0])
//!     .probe("tip", [2.0, 0.0]);
//! assert!(problem.validate().is_ok());
//! ```

use super::{
    Axis, Body, BodyKind, Boundary, Connection, Continuity, Elements, Integration, KernelChoice, Layer, LayerElements,
    Layup, Load, Material, Probe, Problem, Support, SupportKind, SupportLayers,
};

impl Problem {
    /// A straight planar beam (beam2d) of `length` × `width` (m) with `elements` elements along x and no layers
    /// yet (add them with [`Problem::layer`]).
    pub fn beam2d(length: f64, width: f64, elements: usize) -> Self {
        Problem::new(Body::new(BodyKind::Beam2d, length, width, Elements::Count(elements), Layup::default()))
    }

    /// [`beam2d`](Self::beam2d) meshed with the three-node quadratic element (`body.element = "beam2d3q"`).
    pub fn beam2d3q(length: f64, width: f64, elements: usize) -> Self {
        Problem::new(Body::new(BodyKind::Beam2d3q, length, width, Elements::Count(elements), Layup::default()))
    }

    /// [`beam3d`](Self::beam3d) meshed with the three-node quadratic element (`body.element = "beam3d3q"`).
    pub fn beam3d3q(length: f64, width: f64, elements: usize) -> Self {
        Problem::new(Body::new(BodyKind::Beam3d3q, length, width, Elements::Count(elements), Layup::default()))
    }

    /// A straight spatial beam (beam3d) of `length` × `width` (m, width along z) with `elements` elements.
    pub fn beam3d(length: f64, width: f64, elements: usize) -> Self {
        Problem::new(Body::new(BodyKind::Beam3d, length, width, Elements::Count(elements), Layup::default()))
    }

    /// A flat plate on [0, `length`] × [0, `width`] (m) with an `elements` = [nx, ny] grid.
    pub fn plate(length: f64, width: f64, elements: [usize; 2]) -> Self {
        Problem::new(Body::new(BodyKind::Plate, length, width, Elements::Grid(elements), Layup::default()))
    }

    /// Adds a layer of `thickness` (m) and `material` on top of the layers so far (fibre angle 0).
    pub fn layer(self, thickness: f64, material: Material) -> Self {
        self.ply(thickness, material, 0.0)
    }

    /// Adds a layer of `thickness` (m) and `material` with its fibre at `angle_deg` degrees about the stacking
    /// direction, on top of the layers so far.
    pub fn ply(mut self, thickness: f64, material: Material, angle_deg: f64) -> Self {
        self.body.layup.layers.push(Layer { thickness, material, angle_deg });
        self
    }

    /// Curves the body: its reference line becomes a circular arc of `radius` (m); see [`Body::radius`].
    pub fn curved(mut self, radius: f64) -> Self {
        self.body.radius = Some(radius);
        self
    }

    /// Sets `body.integration`.
    pub fn integration(mut self, integration: Integration) -> Self {
        self.body.integration = Some(integration);
        self
    }

    /// Sets `body.kernel`.
    pub fn kernel(mut self, kernel: KernelChoice) -> Self {
        self.body.kernel = kernel;
        self
    }

    /// Sets `body.connection`.
    pub fn connection(mut self, connection: Connection) -> Self {
        self.body.connection = connection;
        self
    }

    /// Sets `body.continuity`.
    pub fn continuity(mut self, continuity: Continuity) -> Self {
        self.body.continuity = continuity;
        self
    }

    /// Sets `body.layer_elements`.
    pub fn layer_elements(mut self, layer_elements: LayerElements) -> Self {
        self.body.layer_elements = layer_elements;
        self
    }

    /// Sets `body.layer_supports`.
    pub fn layer_supports(mut self, layer_supports: SupportLayers) -> Self {
        self.body.layer_supports = Some(layer_supports);
        self
    }

    /// Adds a support.
    pub fn support(mut self, support: Support) -> Self {
        self.supports.push(support);
        self
    }

    /// Clamps the cross-section (plates: the edge) on `at`.
    pub fn clamp(self, at: Boundary) -> Self {
        self.support(Support::boundary(at, SupportKind::Clamped))
    }

    /// Pins the cross-section (plates: the edge) on `at`.
    pub fn pin(self, at: Boundary) -> Self {
        self.support(Support::boundary(at, SupportKind::Pinned))
    }

    /// Simply supports the plate edge `at`.
    pub fn simply_support(self, at: Boundary) -> Self {
        self.support(Support::boundary(at, SupportKind::SimplySupported))
    }

    /// Holds the displacement components `components` (empty: all) of the material point `at`.
    pub fn pin_point(self, at: impl Into<Vec<f64>>, components: &[Axis]) -> Self {
        let components = if components.is_empty() { None } else { Some(components.to_vec()) };
        self.support(Support::point(at, components))
    }

    /// Adds a load.
    pub fn load(mut self, load: Load) -> Self {
        self.loads.push(load);
        self
    }

    /// Adds a force `force` (N, fixed direction) at the material point `at` (m).
    pub fn point_load(self, at: impl Into<Vec<f64>>, force: impl Into<Vec<f64>>) -> Self {
        self.load(Load::Point { at: at.into(), force: force.into() })
    }

    /// Adds gravity `acceleration` (m/s²) acting on every layer's density.
    pub fn gravity(self, acceleration: impl Into<Vec<f64>>) -> Self {
        self.load(Load::Gravity { acceleration: acceleration.into() })
    }

    /// Adds a moment [mx, my, mz] (N·m) on the beam3d end cross-section `at`.
    pub fn moment(self, at: Boundary, moment: [f64; 3]) -> Self {
        self.load(Load::Moment { at, moment: moment.to_vec() })
    }

    /// Adds a probe `name` at the material point `at` (m).
    pub fn probe(mut self, name: impl Into<String>, at: impl Into<Vec<f64>>) -> Self {
        self.probes.push(Probe::new(name, at));
        self
    }

    /// Adds a probe `name` at material point `at` that also reports `quantities` (strain, stress: see
    /// [`ProbeQuantity`](super::ProbeQuantity)).
    pub fn probe_with(
        mut self,
        name: impl Into<String>,
        at: impl Into<Vec<f64>>,
        quantities: impl Into<Vec<super::ProbeQuantity>>,
    ) -> Self {
        self.probes.push(Probe::new(name, at).with_quantities(quantities));
        self
    }

    /// Sets `analysis.load_steps`.
    pub fn load_steps(mut self, steps: usize) -> Self {
        self.analysis.load_steps = steps;
        self
    }

    /// Sets `analysis.max_iterations`.
    pub fn max_iterations(mut self, iterations: usize) -> Self {
        self.analysis.max_iterations = iterations;
        self
    }

    /// Sets `analysis.tolerance`.
    pub fn tolerance(mut self, tolerance: f64) -> Self {
        self.analysis.tolerance = Some(tolerance);
        self
    }

    /// Sets `analysis.diagnostics` (default true): `false` skips the post-solve zero-energy-mode count and
    /// condition estimate of a static solve.
    pub fn diagnostics(mut self, on: bool) -> Self {
        self.analysis.diagnostics = on;
        self
    }

    /// Sets `analysis.threads`.
    pub fn threads(mut self, threads: usize) -> Self {
        self.analysis.threads = Some(threads);
        self
    }

    /// A modal analysis (`analysis.kind = "modal"`) of the `modes` lowest modes at the reference state.
    pub fn modal(mut self, modes: usize) -> Self {
        self.analysis.kind = super::AnalysisKind::Modal;
        self.analysis.modes = modes;
        self
    }

    /// Sets `analysis.prestress`: modes about the static equilibrium of the problem's loads.
    pub fn prestress(mut self, prestress: bool) -> Self {
        self.analysis.prestress = prestress;
        self
    }

    /// A dynamic analysis (`analysis.kind = "dynamic"`) from t = 0 to `end_time` in steps of `time_step` (s), with
    /// the other [`Dynamic`](super::Dynamic) options at their defaults (generalized-α, ρ∞ = 0.8).
    pub fn dynamic(mut self, end_time: f64, time_step: f64) -> Self {
        self.analysis.kind = super::AnalysisKind::Dynamic;
        self.analysis.dynamic.end_time = end_time;
        self.analysis.dynamic.time_step = time_step;
        self
    }

    /// Sets the dynamic analysis's integrator and, for generalized-α, its ρ∞ (`analysis.integrator`,
    /// `analysis.rho_inf`).
    pub fn integrator(mut self, integrator: super::Integrator, rho_inf: f64) -> Self {
        self.analysis.dynamic.integrator = integrator;
        self.analysis.dynamic.rho_inf = rho_inf;
        self
    }

    /// Sets `analysis.output_every`.
    pub fn output_every(mut self, steps: usize) -> Self {
        self.analysis.dynamic.output_every = steps;
        self
    }

    /// Sets Rayleigh damping C = α M_r + β K_r(reference) (`analysis.rayleigh_alpha`, `analysis.rayleigh_beta`).
    pub fn rayleigh(mut self, alpha: f64, beta: f64) -> Self {
        self.analysis.dynamic.rayleigh_alpha = alpha;
        self.analysis.dynamic.rayleigh_beta = beta;
        self
    }

    /// Sets `[initial]`: a rigid rotation `angular_velocity` (rad/s; `[ωx, ωy, ωz]`, or `[ωz]` for beam2d) about the
    /// first point support and a uniform `velocity` (m/s).
    pub fn initial_velocity(mut self, angular_velocity: impl Into<Vec<f64>>, velocity: impl Into<Vec<f64>>) -> Self {
        self.initial = super::Initial { angular_velocity: angular_velocity.into(), velocity: velocity.into() };
        self
    }

    /// Sets the time function of the last load added (a point load; `loads[i].time_function`).
    pub fn time_function(mut self, function: super::TimeFunction) -> Self {
        if let Some(i) = self.loads.len().checked_sub(1) {
            self.time_functions.insert(i, function);
        }
        self
    }
}
