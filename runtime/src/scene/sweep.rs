//! `[sweep]`: the grid of model choices `ancf sweep` runs a scene over. `ancf run` (and [`lower`](super::lower))
//! accept the table and ignore it; its values are checked by the sweep command, which names the offending entry
//! (`sweep.integration[2]`). The key names are the contract of `docs/sweep.md`; each key is optional.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::values::{Constants, Elements};

/// `[sweep]`: arrays of values the body takes; the grid is their Cartesian product.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    /// `elements`: element counts (beams) or `[nx, ny]` grids (plates).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elements: Option<Vec<Elements>>,
    /// `sublayers`: every scene layer split into n equal layers of the same material and fibre angle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sublayers: Option<Vec<usize>>,
    /// `integration`: names as `body.integration` takes them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub integration: Option<Vec<String>>,
    /// `continuity`: `"C0"`, `"C1"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub continuity: Option<Vec<String>>,
    /// `connection`: `"type1"`, `"type2"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub connection: Option<Vec<String>>,
    /// `kernel`: `"auto"`, `"generated"`, `"generic"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kernel: Option<Vec<String>>,
    /// `[sweep.materials.NAME]`: per scene material, numeric keys of `[materials.NAME]` (e.g. `bulk_modulus`)
    /// and the values they take (a number, or an array for an orthotropic constant).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub materials: BTreeMap<String, BTreeMap<String, Vec<Constants>>>,
    /// `[sweep.reference]`: what the `error` column measures against.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<SweepReference>,
}

/// `[sweep.reference]`: a probe and its reference displacement, given or taken from the grid's finest point.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SweepReference {
    /// `probe`: the name of one of the scene's `[[probes]]`.
    pub probe: String,
    /// `displacement`: the reference displacement of the probe, m (2 components for beam2d, 3 otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub displacement: Option<Vec<f64>>,
    /// `finest = true`: the displacement of the grid's most refined converged point.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub finest: Option<bool>,
}
