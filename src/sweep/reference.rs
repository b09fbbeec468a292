//! `[sweep.reference]` and the `error` column: the probe's relative displacement error
//! |u − u_ref| / |u_ref| (Euclidean norms over the probe's components) against a given displacement, or against
//! the grid's finest converged point.

use ancf_runtime::problem::Problem;
use ancf_runtime::scene::SweepReference;

use super::table::{Columns, Row, Status};
use crate::Error;

/// What the `error` column measures against.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// `displacement = [...]`: a given displacement, m.
    Displacement(Vec<f64>),
    /// `finest = true`: the converged point with the most DOFs (ties: the first in grid order).
    Finest,
}

/// A checked `[sweep.reference]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    /// `probe`: a probe of the scene.
    pub probe: String,
    /// The displacement to compare with.
    pub target: Target,
}

impl Reference {
    /// Checks `r` against the scene's problem: the probe exists, exactly one of `displacement` and
    /// `finest = true` is given, a displacement has the body's dimension and is not zero.
    pub fn from_scene(r: &SweepReference, base: &Problem, file: &str) -> Result<Reference, Error> {
        let bad = |key: &str, message: String| Error::SceneValue {
            file: file.to_owned(),
            key: format!("sweep.reference.{key}"),
            message,
        };
        if !base.probes.iter().any(|p| p.name == r.probe) {
            let names: Vec<String> = base.probes.iter().map(|p| format!("{:?}", p.name)).collect();
            return Err(bad("probe", format!("no probe {:?} in [[probes]] (defined: {})", r.probe, names.join(", "))));
        }
        let target = match (&r.displacement, r.finest) {
            (Some(_), Some(true)) => {
                return Err(bad("finest", "give either displacement = [...] or finest = true, not both".into()));
            }
            (Some(d), _) => {
                let dim = base.body.dimension();
                if d.len() != dim {
                    return Err(bad("displacement", format!("needs {dim} components (the body's), got {}", d.len())));
                }
                if !d.iter().all(|x| x.is_finite()) || norm(d) == 0.0 {
                    return Err(bad(
                        "displacement",
                        "must be finite and not zero (the error is relative to it)".into(),
                    ));
                }
                Target::Displacement(d.clone())
            }
            (None, Some(true)) => Target::Finest,
            (None, _) => return Err(bad("displacement", "missing: displacement = [...] or finest = true".into())),
        };
        Ok(Reference { probe: r.probe.clone(), target })
    }

    /// Fills every row's `error` from its probe values. For [`Target::Finest`] the reference is the converged
    /// row with the most DOFs (the first in row order on ties), whose own error is 0; `finest` is `false` for a
    /// shard, which cannot know the whole grid: its rows keep no error. Returns the reference row's index.
    pub fn apply(&self, columns: &Columns, rows: &mut [Row], finest: bool) -> Option<usize> {
        let cols = columns.probe_components(&self.probe);
        let value = |row: &Row| -> Option<Vec<f64>> { cols.iter().map(|&c| row.probes[c]).collect() };
        let (reference, index) = match &self.target {
            Target::Displacement(d) => (d.clone(), None),
            Target::Finest if !finest => return None,
            Target::Finest => {
                let mut best: Option<&Row> = None;
                for row in rows.iter().filter(|r| r.status == Status::Converged && value(r).is_some()) {
                    if best.is_none_or(|b| row.dofs > b.dofs) {
                        best = Some(row);
                    }
                }
                let best = best?;
                (value(best)?, Some(best.index))
            }
        };
        let scale = norm(&reference);
        for row in rows.iter_mut() {
            row.error = value(row).map(|u| {
                let diff: Vec<f64> = u.iter().zip(&reference).map(|(a, b)| a - b).collect();
                norm(&diff) / scale
            });
        }
        index
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}
