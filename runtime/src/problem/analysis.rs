//! `[analysis]`: what to compute and how.

/// `analysis.kind`: the analysis to run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum AnalysisKind {
    /// Nonlinear static equilibrium with load stepping.
    #[default]
    Static,
    /// Linear modal analysis K_r φ = ω² M_r φ at the reference state, or about the static equilibrium of the
    /// problem's loads (`prestress`).
    Modal,
    /// Nonlinear transient dynamics M_r q̈ + C q̇ + Q_r(q) = F_r(t) from an initial state ([`Dynamic`]).
    Dynamic,
}

impl AnalysisKind {
    /// The name used in scene files and reports (`"static"`, `"modal"`).
    pub fn name(self) -> &'static str {
        match self {
            AnalysisKind::Static => "static",
            AnalysisKind::Modal => "modal",
            AnalysisKind::Dynamic => "dynamic",
        }
    }
}

/// `[analysis]` options. Defaults ([`Analysis::default`]) are the scene file's: static, 10 load steps, 25 Newton
/// iterations per step, the solver's tolerance, the machine's threads; for modal analyses 6 modes, no prestress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Analysis {
    /// `kind`: the analysis (default static).
    pub kind: AnalysisKind,
    /// `load_steps`: equal load increments of the static solve (default 10, 1 ..= [`MAX_COUNT`](super::MAX_COUNT)).
    pub load_steps: usize,
    /// `max_iterations`: Newton iterations per load step before the step is cut (default 25, ≥ 1).
    pub max_iterations: usize,
    /// `tolerance`: relative Newton convergence tolerance, 0 < tol < 1; `None` uses the solver's default (1e-9).
    pub tolerance: Option<f64>,
    /// `reuse_tangent`: modified Newton (static solves), 0 ≤ ρ < 1; default 0 = full Newton, a fresh tangent in
    /// every iteration. With ρ > 0 the last factorised tangent is reused, with force-only assemblies, while each
    /// iteration shrinks the residual to ρ times the previous one or less; otherwise a fresh tangent is
    /// factorised. Same equilibrium to the tolerance, fewer factorisations, more iterations.
    pub reuse_tangent: f64,
    /// `threads`: threads the element assembly is split between (1 ..= 1024; `None`: the machine's available
    /// parallelism). Results are bit-identical for any value.
    pub threads: Option<usize>,
    /// `diagnostics`: zero-energy modes at the reference state and the tangent's condition estimate after a
    /// static solve (default true; a modal analysis counts its zero modes from its own spectrum either way).
    /// `false` skips both: on small models they cost about as much as the solve.
    pub diagnostics: bool,
    /// `modes`: modal analysis, the number of lowest modes wanted (default 6, 1 ..= [`MAX_MODES`]).
    pub modes: usize,
    /// `prestress`: modal analysis, first the static solve of the problem's loads, then the modes of the tangent
    /// at that equilibrium (default false: the reference state, loads ignored).
    pub prestress: bool,
    /// Dynamic analysis: the time integration (`end_time`, `time_step`, `integrator`, `rho_inf`, `output_every`,
    /// `rayleigh_alpha`, `rayleigh_beta`, `max_cuts`).
    pub dynamic: Dynamic,
}

/// Most modes a modal analysis may ask for (`analysis.modes`).
pub const MAX_MODES: usize = 1000;

impl Default for Analysis {
    fn default() -> Self {
        Analysis {
            kind: AnalysisKind::Static,
            load_steps: 10,
            max_iterations: 25,
            tolerance: None,
            reuse_tangent: 0.0,
            threads: None,
            diagnostics: true,
            modes: 6,
            prestress: false,
            dynamic: Dynamic::default(),
        }
    }
}

/// `analysis.integrator`: the time integrator of a dynamic analysis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Integrator {
    /// Implicit generalized-α (Chung & Hulbert 1993) with user spectral radius ρ∞, Newton per step.
    #[default]
    GeneralizedAlpha,
    /// Explicit central difference with the consistent reduced mass (conditionally stable: Δt ≤ 2/ω_max).
    CentralDifference,
}

impl Integrator {
    /// The name used in scene files and reports (`"generalized-alpha"`, `"central-difference"`).
    pub fn name(self) -> &'static str {
        match self {
            Integrator::GeneralizedAlpha => "generalized-alpha",
            Integrator::CentralDifference => "central-difference",
        }
    }
}

/// The time integration of a dynamic analysis (`[analysis]` keys of `kind = "dynamic"`). Defaults: 1 s in steps
/// of 1 ms, generalized-α with ρ∞ = 0.8, every step reported, no damping, 10 halvings of a step allowed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dynamic {
    /// `end_time`: simulated time, s (> 0; the run starts at t = 0).
    pub end_time: f64,
    /// `time_step`: the nominal step Δt, s (0 < Δt ≤ end_time). The last step is shortened to end at `end_time`.
    pub time_step: f64,
    /// `integrator`: generalized-α (default) or central difference.
    pub integrator: Integrator,
    /// `rho_inf`: generalized-α's spectral radius at infinite frequency, 0 ≤ ρ∞ ≤ 1 (1: no numerical
    /// dissipation, the trapezoidal rule; smaller values damp the high modes). Default 0.8.
    pub rho_inf: f64,
    /// `output_every`: probes, energies and states are recorded every this many steps (and at t = 0 and at the
    /// end). Default 1.
    pub output_every: usize,
    /// `rayleigh_alpha`: mass-proportional damping C = α M_r + β K_r(reference), 1/s (default 0).
    pub rayleigh_alpha: f64,
    /// `rayleigh_beta`: stiffness-proportional damping, s (default 0).
    pub rayleigh_beta: f64,
    /// `max_cuts`: generalized-α, halvings of a step whose Newton iteration fails before the run gives up
    /// (default 10, 0 ..= 30).
    pub max_cuts: usize,
}

impl Default for Dynamic {
    fn default() -> Self {
        Dynamic {
            end_time: 1.0,
            time_step: 1e-3,
            integrator: Integrator::GeneralizedAlpha,
            rho_inf: 0.8,
            output_every: 1,
            rayleigh_alpha: 0.0,
            rayleigh_beta: 0.0,
            max_cuts: 10,
        }
    }
}
