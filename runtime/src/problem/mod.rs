//! The typed problem description: what a scene file says, as Rust values built in code or lowered from a
//! scene ([`crate::scene::load_str`]). Every scene key maps to one field here (see each type for its key, units
//! and default); a [`Problem`] holds no strings except names (probe and material names, used in reports and
//! messages).
//!
//! One concept per file: the [`Body`] (element family, size, mesh, element choices), its [`Layup`] of
//! [`Layer`]s with their [`Material`]s, [`Support`]s, [`Load`]s, [`Probe`]s and the [`Analysis`] options.
//! [`Problem::validate`] checks everything the types cannot express (ranges, points inside the body, keys that
//! apply to one element family only); its errors name the scene key (`body.layers[1].thickness`).

mod analysis;
mod body;
mod build;
pub(crate) mod checks;
pub(crate) mod initial;
mod layup;
mod load;
mod output;
mod probe;
pub(crate) mod sanity;
mod support;
mod validate;

pub use analysis::{Analysis, AnalysisKind, Dynamic, Integrator, MAX_MODES};
pub use body::{Body, BodyKind, Elements, LayerElements};
pub use initial::{Initial, TimeFunction};
pub use layup::{Layer, Layup, Material, MaterialLaw};
pub use load::Load;
pub use output::Output;
pub use probe::{Probe, ProbeQuantity};
pub use support::{Axis, Boundary, Support, SupportAt, SupportKind};
pub(crate) use validate::material as validate_material;
pub use validate::{INSIDE_TOLERANCE, MAX_COUNT, MAX_TOLERANCE, NEAR_SINGULAR_RATIO};

pub use crate::kernel::{Integration, KernelChoice};
pub use crate::material::Plane;
pub use crate::model::{Connection, Continuity, SupportLayers};

/// The name a problem built in code goes by in error messages and reports (a scene goes by its file name).
pub const CODE_SOURCE: &str = "<problem>";

/// A whole problem: one laminated body, its supports and loads, the material points to report, and what to
/// compute. The typed form of a scene file (`[body]`, `[[supports]]`, `[[loads]]`, `[[probes]]`, `[analysis]`, `[output]`;
/// the scene's `[materials.NAME]` tables are inlined into the layers that name them).
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// `[body]`: geometry, mesh, layup and element choices.
    pub body: Body,
    /// `[[supports]]`: boundary conditions (default: none).
    pub supports: Vec<Support>,
    /// `[[loads]]`: external loads (default: none).
    pub loads: Vec<Load>,
    /// `[[probes]]`: material points whose displacement is reported (default: none).
    pub probes: Vec<Probe>,
    /// `[analysis]`: what to compute and how (default: [`Analysis::default`]).
    pub analysis: Analysis,
    /// `[output]`: files to write besides the report (default: none).
    pub output: Output,
    /// `[initial]`: the initial velocity of a dynamic analysis (default: at rest).
    pub initial: Initial,
    /// `loads[i].time_function` of a dynamic analysis, keyed by the point load's index i in `loads` (a load not
    /// in the map is constant).
    pub time_functions: std::collections::BTreeMap<usize, TimeFunction>,
}

impl Problem {
    /// A problem on `body` with no supports, loads or probes and the default analysis (static, 10 load steps).
    pub fn new(body: Body) -> Self {
        Problem {
            body,
            supports: Vec::new(),
            loads: Vec::new(),
            probes: Vec::new(),
            analysis: Analysis::default(),
            output: Output::default(),
            initial: Initial::default(),
            time_functions: Default::default(),
        }
    }

    /// Checks the problem (see the module documentation); errors are [`crate::Error::SceneValue`] naming the scene
    /// key, with [`CODE_SOURCE`] as the file.
    pub fn validate(&self) -> Result<(), crate::Error> {
        self.validate_in(CODE_SOURCE)
    }

    /// [`Problem::validate`] with `source` (a scene file name) naming the problem in errors.
    pub fn validate_in(&self, source: &str) -> Result<(), crate::Error> {
        validate::problem(self, source)
    }

    /// Notices about a valid problem that are not errors, one line each: isotropic SVK layers whose Poisson ratio
    /// is so close to −1 or 0.5 that their stiffness is near-singular (ratio of stiffest to softest mode above
    /// [`NEAR_SINGULAR_RATIO`]), naming the layers and `materials.NAME.poisson_ratio` and what to use instead.
    /// Also the sanity notices of a newcomer's slips: implausible moduli and densities (a unit typed wrong), a
    /// fibre `angle` on an isotropic layer (ignored), elements far shorter than thick, a curved body that
    /// overlaps itself, a nearly incompressible laminate on a model that locks in bending (C1, one layer, `full`,
    /// `sri`). The command line adds them to the report's `notices`.
    pub fn notices(&self) -> Vec<String> {
        let mut out = validate::notices(self);
        out.extend(sanity::notices(self));
        out
    }
}
