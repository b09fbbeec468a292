//! The one error type of the runtime. Every variant names the place it comes from (file, key, element, layer,
//! constraint, load factor) so that a user can act on it.

use thiserror::Error;

/// Everything that can go wrong between reading a scene and writing its results.
#[derive(Debug, Error)]
pub enum Error {
    /// The scene file is not valid TOML or does not match the schema (message carries line and column).
    #[error("{file}: {message}")]
    SceneSyntax {
        /// Scene file name (or `<embedded>`).
        file: String,
        /// Parser message, with line/column.
        message: String,
    },
    /// A value in the scene is out of range or inconsistent; `key` is the dotted path (`body.layers[1].thickness`).
    #[error("{file}: `{key}`: {message}")]
    SceneValue {
        /// Scene file name (or `<embedded>`).
        file: String,
        /// Dotted path of the offending key.
        key: String,
        /// What is wrong and what is expected.
        message: String,
    },
    /// Linear constraints contradict each other: the named rows cannot hold together.
    #[error(
        "conflicting constraints: {row} cannot be satisfied together with the rows before it (residual {residual:.3e})"
    )]
    ConflictingConstraints {
        /// Label of the first row found to conflict (names layer, element, node and coordinate).
        row: String,
        /// Residual of the row after substituting the rows before it.
        residual: f64,
    },
    /// The model can move as a rigid body: the supports do not remove every rigid-body mode.
    #[error("the model is not supported: {modes} is free (add or change [[supports]])")]
    RigidBodyMotion {
        /// Which rigid-body motion is left free.
        modes: String,
    },
    /// The static solver stopped without equilibrium.
    #[error("static solve failed at load factor {load_factor:.6}: {reason}")]
    NoConvergence {
        /// Load factor (0..1) of the step that failed.
        load_factor: f64,
        /// Why: diverged, singular tangent, non-finite values, step too small.
        reason: String,
    },
    /// A dynamic analysis stopped: a step's Newton iteration failed even after halving the step, or the
    /// explicit integration became unstable.
    #[error("dynamic solve failed at t = {time:.6e} s (time step {step}, Δt = {time_step:.3e} s): {reason}")]
    DynamicFailure {
        /// Time of the last accepted state, s.
        time: f64,
        /// Nominal time step (1, 2, …) being taken.
        step: usize,
        /// The step length of the failed attempt, s.
        time_step: f64,
        /// Why.
        reason: String,
    },
    /// An accepted state has an element turned inside out (det F ≤ 0 at one of its points): a load that
    /// compresses or shears the material through zero volume (St. Venant–Kirchhoff allows it; an hourglass mode
    /// of a `reduced` element can fold any law).
    #[error(
        "element turned inside out at load factor {load_factor:.6}: det F = {det:.3e} ≤ 0 in {place}; the load \
         compresses the material through zero volume (the St. Venant–Kirchhoff law allows it; an \
         under-integrated element's hourglass mode can fold any law), so the result would be meaningless (reduce \
         the load, check its magnitude and units, use more load steps to find where it happens, or `full` \
         integration instead of `reduced`)"
    )]
    Inverted {
        /// Load factor (0..1) of the accepted state.
        load_factor: f64,
        /// Layer, element and point, e.g. `layer 0, element 3 at (ξ, y) = (0.5, 0.01)`.
        place: String,
        /// The smallest det F found.
        det: f64,
    },
    /// A linear solve or factorisation failed.
    #[error("linear algebra failure in {context}: {message}")]
    LinearAlgebra {
        /// Where (e.g. "tangent factorisation").
        context: String,
        /// What the solver reported.
        message: String,
    },
    /// A computed quantity (element force, Jacobian, solution) is NaN or infinite; `place` says what and where,
    /// e.g. `elastic force in layer 0, element 7`.
    #[error("non-finite {place}")]
    NonFinite {
        /// What was non-finite and where.
        place: String,
    },
    /// The model's data is inconsistent (a coordinate index out of range, a slice of the wrong length, a
    /// non-finite constraint coefficient): a bug in the scene-to-model step or an invalid hand-built model.
    #[error("invalid model: {place}: {message}")]
    InvalidModel {
        /// Where (constraint label, element label, …).
        place: String,
        /// What is wrong.
        message: String,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// File path.
        path: String,
        /// Underlying error.
        #[source]
        source: std::io::Error,
    },
}

/// Result with the runtime's [`Error`](enum@Error).
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// An [`Error::SceneValue`] for `key` in `file` (a scene file, or [`crate::problem::CODE_SOURCE`]): the one
/// constructor of value errors, used by the problem's validation, the scene lowering and the pipeline.
pub(crate) fn value_error(file: &str, key: &str, message: impl Into<String>) -> Error {
    Error::SceneValue { file: file.to_owned(), key: key.to_owned(), message: message.into() }
}
