//! Which kernel combinations a problem needs and whether this build generated them (`ancf kernels`): the body
//! is built as for a run (layout, options and reference line decide the key), with the generic kernel so that
//! nothing is selected or refused, and the key looked up in the generated catalogue.

use super::{beam2d, beam3d, plate};
use crate::element::{Beam2d3q, Beam2d12, Beam3d3q, Beam3d24};
use crate::error::Result;
use crate::kernel::{KernelChoice, KernelKey, generated};
use crate::problem::{BodyKind, Problem};

/// A kernel combination a problem needs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct KernelNeed {
    /// The combination (a C0 column's names its reference layer).
    pub key: KernelKey,
    /// Whether this build's catalogue generated it (else the run takes the generic kernel, or with
    /// `kernel = "generated"` fails).
    pub generated: bool,
    /// The catalogue entry that generates it ([`generated::catalogue_entry`]).
    pub catalogue_entry: String,
}

/// The kernel combinations `problem` needs, after validating it (`source` names it in errors): one today, as
/// every element of the one body runs the same kernel.
pub fn kernels_needed(problem: &Problem, source: &str) -> Result<Vec<KernelNeed>> {
    problem.validate_in(source)?;
    let mut generic = problem.clone();
    generic.body.kernel = KernelChoice::Generic;
    let built = match problem.body.kind {
        BodyKind::Beam2d => beam2d::build::<Beam2d12>(&generic, source)?,
        BodyKind::Beam2d3q => beam2d::build::<Beam2d3q>(&generic, source)?,
        BodyKind::Beam3d => beam3d::build::<Beam3d24>(&generic, source)?,
        BodyKind::Beam3d3q => beam3d::build::<Beam3d3q>(&generic, source)?,
        BodyKind::Plate => plate::build(&generic, source)?,
    };
    let key = built.key;
    Ok(vec![KernelNeed {
        key,
        generated: generated::find(&key).is_some(),
        catalogue_entry: generated::catalogue_entry(&key),
    }])
}
