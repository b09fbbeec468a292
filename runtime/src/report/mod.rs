//! Results of a run: the [`Report`] with its JSON form ([`Report::to_json`]) and terminal summary
//! ([`Report::summary`]), and the JSON of a failed run ([`failure_json`]).

#[allow(clippy::module_inception)]
mod report;

pub use report::{
    ConstraintCounts, KernelUsed, ProbeResult, ReactionResult, Report, SupportAt, failure_json, total_reaction,
};
