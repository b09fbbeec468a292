//! Scene files: the TOML schema ([`Scene`] and its tables), reading ([`parse_str`], [`load_str`],
//! [`load_file`]) and the one lowering step ([`lower`]) into the typed, validated [`Problem`].
//!
//! Key names are a contract: they are only ever extended. Announced but unavailable features (modal and dynamic
//! analysis, moments outside beam3d) parse, and are then rejected with a "not available yet" error naming the
//! key.

mod boundary;
mod load;
mod lower;
mod schema;
mod sweep;
mod values;

pub use boundary::{BOUNDARY_TOLERANCE, parse_boundary};
pub use load::{MAX_SCENE_BYTES, load_file, load_str, parse_str, read_file};
pub use lower::lower;
pub use schema::{
    Analysis, AnalysisKind, Body, Connection, Continuity, IntegrationKind, KernelChoice, Layer, LayerElements,
    LayerSupports, Load, LoadKind, Material, MaterialModel, Output, Plane, Probe, Scene, Support, SupportKind,
};
pub use sweep::{Sweep, SweepReference};
pub use values::{Constants, Elements, LoadAt};

pub use crate::problem::checks::{clip, quoted};
pub use crate::problem::{Boundary, INSIDE_TOLERANCE, MAX_COUNT, Problem};

#[cfg(test)]
mod tests;
