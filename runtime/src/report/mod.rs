//! Results of a run: the [`Report`] with its JSON form ([`Report::to_json`]) and terminal summary
//! ([`Report::summary`]), its modal part ([`ModalResult`]) and stability [`Diagnostics`], and the JSON of a
//! failed run ([`failure_json`]).

mod diagnostics;
mod dynamic;
mod modal;
#[allow(clippy::module_inception)]
mod report;

pub use diagnostics::{CONDITION_LIMIT, Diagnostics};
pub use dynamic::{DynamicResult, ProbeHistory};
pub use modal::{ModalResult, ModeResult};

pub use report::{
    ConstraintCounts, KernelUsed, ProbeResult, ReactionResult, Report, SupportAt, failure_json, total_reaction,
};
