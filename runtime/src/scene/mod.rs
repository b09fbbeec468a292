//! Scene files: the TOML schema ([`Scene`] and its tables), reading ([`load_str`], [`load_file`]) and validation.
//!
//! Key names are a contract: they are only ever extended. Announced but unavailable features (beam3d, plate,
//! non-full integration, modal/dynamic analysis, moments, simply supported edges) parse, and are then rejected
//! with a "not available yet" error naming the key. Laminates (connection type 1/2, C0/C1, orthotropic plies,
//! `layer_elements`, `layer_supports`) are available for beam2d.

mod boundary;
mod checks;
mod load;
mod schema;
mod validate;
mod values;

pub use boundary::{BOUNDARY_TOLERANCE, parse_boundary};
pub use load::{load_file, load_str};
pub use schema::{
    Analysis, AnalysisKind, Body, Boundary, Connection, Continuity, ElementType, IntegrationKind, KernelChoice, Layer,
    LayerElements, LayerSupports, Load, LoadKind, LoadSpec, Material, MaterialModel, PROBE_QUANTITIES, Plane, Probe,
    Scene, Support, SupportKind,
};
pub use validate::{INSIDE_TOLERANCE, MAX_COUNT, validate};
pub use values::{Constants, Elements, LoadAt};

#[cfg(test)]
mod tests;
