//! `[analysis]`: what to compute and how.

/// `analysis.kind`: the analysis to run. Only static equilibrium is available (a scene's announced `modal` and
/// `dynamic` are rejected when it is lowered).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum AnalysisKind {
    /// Nonlinear static equilibrium with load stepping.
    #[default]
    Static,
}

impl AnalysisKind {
    /// The name used in scene files and reports (`"static"`).
    pub fn name(self) -> &'static str {
        match self {
            AnalysisKind::Static => "static",
        }
    }
}

/// `[analysis]` options. Defaults ([`Analysis::default`]) are the scene file's: static, 10 load steps, 25 Newton
/// iterations per step, the solver's tolerance, the machine's threads.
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
}

impl Default for Analysis {
    fn default() -> Self {
        Analysis { kind: AnalysisKind::Static, load_steps: 10, max_iterations: 25, tolerance: None, threads: None }
    }
}
