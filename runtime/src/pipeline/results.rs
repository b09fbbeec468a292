//! What the pipeline computes from a converged state besides the probes' displacements: the support reactions
//! (with the total applied load, for the equilibrium check).

use crate::constraints::Reduction;
use crate::error::Result;
use crate::model::{Model, raw_internal_force};
use crate::report::{ReactionResult, SupportAt};
use crate::scene::{LoadAt, Support};
use crate::solver::{constraint_multipliers, resultant};

/// The label prefix of every constraint row support `i` adds (the builders label them
/// `supports[i] (KIND at AT)…`).
fn support_prefix(i: usize) -> String {
    format!("supports[{i}] (")
}

/// Reactions of `supports` at the converged raw state `e`, and the total applied load, both along the rigid
/// translations among `rigid_modes` (named `translation along …`, in axis order).
///
/// r = Q(e) − F_ext = Cᵀλ ([`constraint_multipliers`]); support i's force along t_c is Σ λ_k (C_k · t_c) over
/// its rows ([`resultant`]), the force it exerts on the body; the applied load is t_cᵀ F_ext. They sum to zero
/// at equilibrium (to the solver's tolerance; redundant rows carry λ = 0 and their support's share goes to the
/// rows they repeat — for `every_layer` supports of type 2 laminates, the reference layer's rows and the ties).
pub(crate) fn support_reactions(
    model: &Model,
    reduction: &Reduction,
    rigid_modes: &[(String, Vec<f64>)],
    supports: &[Support],
    e: &[f64],
) -> Result<(Vec<ReactionResult>, Vec<f64>)> {
    let translations: Vec<&[f64]> = rigid_modes
        .iter()
        .filter(|(name, _)| name.starts_with("translation"))
        .map(|(_, mode)| mode.as_slice())
        .collect();
    let applied: Vec<f64> =
        translations.iter().map(|t| t.iter().zip(&model.external_force).map(|(a, b)| a * b).sum()).collect();
    if supports.is_empty() {
        return Ok((Vec::new(), applied));
    }
    let mut r = raw_internal_force(model, e)?;
    r.iter_mut().zip(&model.external_force).for_each(|(ri, f)| *ri -= f);
    let lambda = constraint_multipliers(&model.constraints, reduction, &r)?;
    let rows = &model.constraints.rows;
    let reactions = supports
        .iter()
        .enumerate()
        .map(|(i, support)| {
            let prefix = support_prefix(i);
            let mine = (0..rows.len()).filter(|&k| rows[k].label.starts_with(&prefix));
            let at = match &support.at {
                LoadAt::Boundary(at) => SupportAt::Boundary(at.clone()),
                LoadAt::Point(at) => SupportAt::Point(at.clone()),
            };
            ReactionResult { at, force: resultant(&model.constraints, &lambda, mine, &translations) }
        })
        .collect();
    Ok((reactions, applied))
}
