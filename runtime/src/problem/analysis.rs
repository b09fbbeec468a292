//! `[analysis]`: what to compute and how.

/// `analysis.kind`: the analysis to run (a scene's announced `dynamic` is rejected when it is lowered).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum AnalysisKind {
    /// Nonlinear static equilibrium with load stepping.
    #[default]
    Static,
    /// Linear modal analysis K_r φ = ω² M_r φ at the reference state, or about the static equilibrium of the
    /// problem's loads (`prestress`).
    Modal,
}

impl AnalysisKind {
    /// The name used in scene files and reports (`"static"`, `"modal"`).
    pub fn name(self) -> &'static str {
        match self {
            AnalysisKind::Static => "static",
            AnalysisKind::Modal => "modal",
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
    /// `threads`: threads the element assembly is split between (1 ..= 1024; `None`: the machine's available
    /// parallelism). Results are bit-identical for any value.
    pub threads: Option<usize>,
    /// `modes`: modal analysis, the number of lowest modes wanted (default 6, 1 ..= [`MAX_MODES`]).
    pub modes: usize,
    /// `prestress`: modal analysis, first the static solve of the problem's loads, then the modes of the tangent
    /// at that equilibrium (default false: the reference state, loads ignored).
    pub prestress: bool,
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
            threads: None,
            modes: 6,
            prestress: false,
        }
    }
}
