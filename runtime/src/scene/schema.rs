//! The scene file's schema: one Rust type per TOML table, field names exactly as in the file.
//!
//! Every table rejects unknown keys. Tables whose keys depend on a `model = …` or `kind = …` selector (materials,
//! loads) are flat structs holding every announced key as an `Option`, so that a misspelt key is reported by the
//! parser with its line and column; which keys a selector accepts is checked when the scene is lowered
//! ([`lower`](super::lower)) into the typed [`Problem`](crate::problem::Problem), the only form the pipeline
//! reads. A `Scene` is the file as written: nothing here is validated.

use std::collections::BTreeMap;

use serde::de::{self, Deserializer, Visitor};
use serde::{Deserialize, Serialize};

use super::values::{Constants, Elements, LoadAt};
use crate::element::BodyKind;
use crate::material::Plane as MaterialPlane;

/// `Deserialize` for a scene name (`kind = "static"`): the name (or an alias) as written, else an error listing
/// the names, so that `kind = 3` reads "invalid type: integer `3`, expected one of "static", "modal",
/// "dynamic"" rather than the parser's "wanted string or table". (`Serialize` is derived with the same names.)
macro_rules! scene_names {
    ($ty:ident { $($name:literal $(| $alias:literal)* => $variant:ident),+ $(,)? }) => {
        impl<'de> Deserialize<'de> for $ty {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                const NAMES: &[&str] = &[$($name),+];
                struct V;
                impl<'de> Visitor<'de> for V {
                    type Value = $ty;
                    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                        let names: Vec<String> = NAMES.iter().map(|n| format!("{n:?}")).collect();
                        write!(f, "one of {}", names.join(", "))
                    }
                    fn visit_str<E: de::Error>(self, v: &str) -> Result<$ty, E> {
                        match v {
                            $($name $(| $alias)* => Ok($ty::$variant),)+
                            _ => Err(E::unknown_variant(v, NAMES)),
                        }
                    }
                }
                d.deserialize_str(V)
            }
        }
    };
}

/// `body.element` reads the element registry's names ([`BodyKind::from_name`]), the way `scene_names!` reads
/// a fixed list.
impl<'de> Deserialize<'de> for BodyKind {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = BodyKind;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                let names: Vec<String> = BodyKind::NAMES.iter().map(|n| format!("{n:?}")).collect();
                write!(f, "one of {}", names.join(", "))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<BodyKind, E> {
                BodyKind::from_name(v).ok_or_else(|| E::unknown_variant(v, BodyKind::NAMES))
            }
        }
        d.deserialize_str(V)
    }
}

impl Serialize for BodyKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// A whole scene file.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// `[analysis]`: what to compute.
    pub analysis: Analysis,
    /// `[body]`: geometry, mesh, layers and element choices.
    pub body: Body,
    /// `[materials.NAME]`: materials referenced by `body.layers[i].material`.
    #[serde(default)]
    pub materials: BTreeMap<String, Material>,
    /// `[[supports]]`: boundary conditions (default: none).
    #[serde(default)]
    pub supports: Vec<Support>,
    /// `[[loads]]`: external loads (default: none).
    #[serde(default)]
    pub loads: Vec<Load>,
    /// `[[probes]]`: material points whose displacement is reported (default: none).
    #[serde(default)]
    pub probes: Vec<Probe>,
    /// `[sweep]`: the grid of model choices of `ancf sweep` (read there; [`lower`](super::lower) ignores it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<super::sweep::Sweep>,
    /// `[output]`: files to write besides the report (default: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output: Option<Output>,
    /// `[initial]`: the initial velocity of a dynamic analysis (default: at rest).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<Initial>,
}

/// `[output]`.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// `vtk`: a directory to write `.vtu` datasets and a `.pvd` collection into (relative to the scene file's
    /// directory).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vtk: Option<String>,
}

/// `[initial]` (dynamic analyses).
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    /// `angular_velocity`: [wx, wy, wz], rad/s, a rigid rotation about the first point support.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angular_velocity: Option<Vec<f64>>,
    /// `velocity`: a uniform translation, m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<Vec<f64>>,
}

/// `[analysis]`.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Analysis {
    /// `kind`: static | modal | dynamic.
    pub kind: AnalysisKind,
    /// `load_steps`: equal load increments of the static solve (default 10, ≥ 1).
    #[serde(default = "default_load_steps")]
    pub load_steps: usize,
    /// `max_iterations`: Newton iterations allowed per load step before the step is cut (default 25, ≥ 1).
    #[serde(default = "default_max_iterations")]
    pub max_iterations: usize,
    /// `tolerance`: relative Newton convergence tolerance (0 < tol < 1); `None` uses the solver's default.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// `reuse_tangent`: modified Newton, 0 ≤ ρ < 1 (default 0, full Newton); the last factorised tangent is
    /// reused while each iteration shrinks the residual to ρ times the previous one or less.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reuse_tangent: Option<f64>,
    /// `threads`: threads the element assembly is split between (≥ 1; default: the machine's available
    /// parallelism). Results are bit-identical for any value.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threads: Option<usize>,
    /// `diagnostics`: the post-solve diagnostics of a static solve, zero-energy modes at the reference state and
    /// the tangent's condition estimate (default true). `false` skips them (their two tangent assemblies, a
    /// factorisation and, below 200 dofs, a dense eigen-decomposition: on a small model as long as the solve
    /// itself); the report then gives both as `null`, with the reason.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diagnostics: Option<bool>,
    /// `modes`: modal analysis, the number of lowest modes (default 6).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub modes: Option<usize>,
    /// `prestress`: modal analysis, modes about the static equilibrium of the scene's loads (default false).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prestress: Option<bool>,
    /// `end_time`: dynamic analysis, simulated time, s (required).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_time: Option<f64>,
    /// `time_step`: dynamic analysis, the time step, s (required).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_step: Option<f64>,
    /// `integrator`: dynamic analysis, generalized-alpha (default) | central-difference.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub integrator: Option<IntegratorKind>,
    /// `rho_inf`: generalized-α spectral radius at infinite frequency, 0 ..= 1 (default 0.8).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rho_inf: Option<f64>,
    /// `output_every`: dynamic analysis, record every this many steps (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub output_every: Option<usize>,
    /// `rayleigh_alpha`: mass-proportional damping, 1/s (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rayleigh_alpha: Option<f64>,
    /// `rayleigh_beta`: stiffness-proportional damping, s (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rayleigh_beta: Option<f64>,
    /// `max_cuts`: halvings of a failing generalized-α step before giving up (default 10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_cuts: Option<usize>,
}

/// `analysis.integrator`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorKind {
    /// Implicit generalized-α.
    GeneralizedAlpha,
    /// Explicit central difference.
    CentralDifference,
}

fn default_load_steps() -> usize {
    10
}

fn default_max_iterations() -> usize {
    25
}

/// `analysis.kind`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AnalysisKind {
    /// Nonlinear static equilibrium with load stepping.
    Static,
    /// Eigenfrequencies and mode shapes.
    Modal,
    /// Nonlinear transient dynamics (time integration).
    Dynamic,
}

impl AnalysisKind {
    /// The name used in scene files and reports (`"static"`, …).
    pub fn name(self) -> &'static str {
        match self {
            AnalysisKind::Static => "static",
            AnalysisKind::Modal => "modal",
            AnalysisKind::Dynamic => "dynamic",
        }
    }
}

/// `[body]`: one laminated body meshed along x (and y for plates).
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// `element`: one of [`BodyKind::NAMES`] (beam2d | beam2d3q | beam3d | plate), the element registry's
    /// names.
    pub element: BodyKind,
    /// `length`: size along x, m (> 0); for a curved beam (`radius`) the arc length of its reference line.
    pub length: f64,
    /// `radius`: m (> 0, larger than half the laminate thickness); absent = straight. beam2d and beam3d: the
    /// reference line (laminate mid-surface) is then a circular arc of this radius in the x–y plane, starting at
    /// the origin along +x and bending towards +y (centre (0, R)); material points (loads' and probes' `at`) are
    /// [s, y] (beam3d [s, y, z]) with s the arc length from the start and y the offset along the normal towards
    /// the centre, and supports `x=0` / `x=L` hold the arc's start and end. plate: a cylindrical panel, every
    /// x-line an arc in the x–z plane bending towards +z, straight along y. Every element: connection type1 (any
    /// continuity and layer elements), or a single layer.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// `width`: m (> 0). Beams: out-of-plane size (z); plates: size along y.
    pub width: f64,
    /// `elements`: element count along x (beams), or `[nx, ny]` (plates).
    pub elements: Elements,
    /// `integration`: full | reduced | sri | fbar | poisson_split. `full` and `reduced` serve every law;
    /// `poisson_split` SVK layers of every element (with separate layer elements every layer element is its own
    /// one-layer split); `sri` and `fbar` hyperelastic layers. When absent, the default (SVK: poisson_split;
    /// hyperelastic: full for beam2d, sri otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub integration: Option<IntegrationKind>,
    /// `kernel`: auto | generated | generic (default auto: generated if the combination was generated).
    #[serde(default)]
    pub kernel: KernelChoice,
    /// `connection`: type1 | type2 (default type1).
    #[serde(default)]
    pub connection: Connection,
    /// `continuity`: C0 | C1 between layers (default C1).
    #[serde(default)]
    pub continuity: Continuity,
    /// `layer_elements`: auto | combined | separate (default auto). `combined`: one element per column
    /// integrating every layer's slab with its own material (type 1 + C1 only, the fast route); `separate`: every
    /// layer its own elements tied by constraint rows; `auto`: combined for type 1 + C1, separate otherwise.
    #[serde(default)]
    pub layer_elements: LayerElements,
    /// `layer_supports`: every_layer | reference — which layers a support holds when layers are separate
    /// elements (default: every_layer for type2, reference for type1). `every_layer` holds each layer's node
    /// (position, and for clamped its normal gradient: r_y for beams, r_z for plates) plus the reference layer's
    /// tangent gradients: the rows the ties already imply are reported as redundant. `reference` holds only the
    /// reference layer at the laminate reference surface (y = 0, plates z = 0) and lets the ties carry the rest.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layer_supports: Option<LayerSupports>,
    /// `[[body.layers]]`, bottom (lowest y) to top; y = 0 is the laminate's mid-surface. At least one.
    #[serde(default)]
    pub layers: Vec<Layer>,
}

/// `body.integration`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum IntegrationKind {
    /// The plain continuum on the element's Gauss rule (exact for the Beam2D12 SVK element; the 3D elements'
    /// rules are Chrono's and lock in bending when ν ≠ 0).
    Full,
    /// One Gauss order less in every direction, any law (hourglass modes).
    Reduced,
    /// Selective reduced integration of the hyperelastic laws (volumetric energy on one cross-section point).
    Sri,
    /// F-bar for the hyperelastic laws (J̄ at each layer element's centre).
    Fbar,
    /// Poisson/thickness-locking remedy of the linear-through-thickness elements (beam3d, plate): the stiffness
    /// split into a part integrated with the full rule and a Poisson part at reduced points (beam3d: the
    /// section's neutral axis; plate: the mid-surface).
    PoissonSplit,
}

impl IntegrationKind {
    /// The name used in scene files (`"full"`, …).
    pub fn name(self) -> &'static str {
        match self {
            IntegrationKind::Full => "full",
            IntegrationKind::Reduced => "reduced",
            IntegrationKind::Sri => "sri",
            IntegrationKind::Fbar => "fbar",
            IntegrationKind::PoissonSplit => "poisson_split",
        }
    }
}

/// `body.kernel`: which element kernel evaluates forces and Jacobians.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum KernelChoice {
    /// Generated if the combination is in the catalogue (runtime/kernels.toml), generic otherwise.
    #[default]
    Auto,
    /// The build-time generated kernel; an error if the combination was not generated.
    Generated,
    /// The generic (reference) kernel.
    Generic,
}

/// `body.connection`: how multi-layer elements form the body (paper's Fig. 2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Connection {
    /// Multi-layer element columns joined at the reference surface.
    #[default]
    Type1,
    /// Each layer an ordinary mesh, tied at every interface node.
    Type2,
}

/// `body.layer_elements`: how layers become elements.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LayerElements {
    /// `combined` for connection type 1, `separate` for type 2.
    #[default]
    Auto,
    /// One element per column: for C1 the multi-layer element integrating every layer, for C0 (beam2d) the C0
    /// column kernel on the column's own coordinates. Connection type 1 only.
    Combined,
    /// Every layer its own single-layer elements (Beam2D12, Beam3D24 or Plate48), tied by constraint rows.
    Separate,
}

/// `body.layer_supports`: which layers a support holds when the layers are separate elements.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LayerSupports {
    /// Every layer's node (redundant rows against the ties are dropped and counted).
    EveryLayer,
    /// Only the reference layer at y = 0 (plates: z = 0), plus, clamped C0, every layer's normal gradient.
    Reference,
}

/// `body.continuity` between neighbouring layers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub enum Continuity {
    /// Equal positions and interface-tangent gradients; each layer keeps its own normal gradient.
    #[serde(rename = "C0")]
    C0,
    /// C0 plus equal normal gradients: the laminate has the coordinates of one layer.
    #[default]
    #[serde(rename = "C1")]
    C1,
}

/// `[[body.layers]]`.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Layer {
    /// `thickness`, m (> 0).
    pub thickness: f64,
    /// `material`: name of a `[materials.NAME]` table.
    pub material: String,
    /// `angle`: fibre angle in degrees about the stacking direction (default 0; only orthotropic plies use it).
    #[serde(default)]
    pub angle: f64,
}

/// `[materials.NAME]`. Which keys apply depends on `model`:
/// - `svk`: `youngs_modulus` (Pa), `poisson_ratio`, `density` (kg/m³), `plane` (beam2d only, default stress);
/// - `orthotropic`: `youngs_modulus = [E1, E2, E3]`, `poisson_ratio = [ν12, ν13, ν23]`,
///   `shear_modulus = [G12, G13, G23]`, `density`;
/// - `neo-hookean`: `shear_modulus` + `bulk_modulus` (Pa), or `youngs_modulus` + `poisson_ratio`; `density`;
///   beam2d in plane strain (`plane = "stress"` is an error);
/// - `mooney-rivlin`: `c10`, `c01`, `bulk_modulus` (Pa), `density`; beam2d in plane strain.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// `model`: svk | orthotropic | neo-hookean | mooney-rivlin.
    pub model: MaterialModel,
    /// `youngs_modulus`: E (Pa), or [E1, E2, E3] for orthotropic.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub youngs_modulus: Option<Constants>,
    /// `poisson_ratio`: ν, or [ν12, ν13, ν23] for orthotropic.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poisson_ratio: Option<Constants>,
    /// `shear_modulus`: [G12, G13, G23] (Pa) for orthotropic, μ (Pa) for neo-hookean.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shear_modulus: Option<Constants>,
    /// `bulk_modulus`: κ (Pa), neo-hookean and mooney-rivlin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bulk_modulus: Option<f64>,
    /// `c10` (Pa), mooney-rivlin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c10: Option<f64>,
    /// `c01` (Pa), mooney-rivlin.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c01: Option<f64>,
    /// `density`: ρ, kg/m³ (≥ 0).
    pub density: f64,
    /// `plane`: stress | strain, beam2d only (default stress; the hyperelastic laws are plane strain).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plane: Option<Plane>,
}

/// `materials.NAME.model`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MaterialModel {
    /// Isotropic St. Venant–Kirchhoff.
    Svk,
    /// Orthotropic St. Venant–Kirchhoff ply, rotated by the layer's `angle`.
    Orthotropic,
    /// Compressible Neo-Hookean (decoupled).
    #[serde(rename = "neo-hookean")]
    NeoHookean,
    /// Compressible Mooney–Rivlin (decoupled).
    #[serde(rename = "mooney-rivlin")]
    MooneyRivlin,
}

impl MaterialModel {
    /// The name used in scene files (`"svk"`, …).
    pub fn name(self) -> &'static str {
        match self {
            MaterialModel::Svk => "svk",
            MaterialModel::Orthotropic => "orthotropic",
            MaterialModel::NeoHookean => "neo-hookean",
            MaterialModel::MooneyRivlin => "mooney-rivlin",
        }
    }
}

/// `materials.NAME.plane`: planar assumption of a beam2d layer.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Plane {
    /// Plane stress (σ33 = 0): thin in z.
    #[default]
    Stress,
    /// Plane strain (ε33 = 0): long in z.
    Strain,
}

impl From<Plane> for MaterialPlane {
    fn from(p: Plane) -> Self {
        match p {
            Plane::Stress => MaterialPlane::Stress,
            Plane::Strain => MaterialPlane::Strain,
        }
    }
}

/// `[[supports]]`.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Support {
    /// `at`: "x=0" | "x=L" | `"x=<number>"` (0 or the length) — the whole cross-section there; "y=0" | "y=W" for
    /// plates (parsed by [`parse_boundary`](super::parse_boundary)); or, with `kind = "pinned"`, a material point `[x, y]` /
    /// `[x, y, z]` whose displacement is held.
    pub at: LoadAt,
    /// `kind`: clamped | pinned | simply_supported.
    pub kind: SupportKind,
    /// `components`: a point support's held global displacement components, e.g. `["y"]` (default: all).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub components: Option<Vec<String>>,
}

/// `supports[i].kind`: the problem's own type, read by its scene names.
pub use crate::problem::SupportKind;

/// `[[loads]]`. Which keys apply depends on `kind`:
/// - `point`: `at = [x, y]` (material point, reference configuration, m), `force = [fx, fy]` (N, fixed direction);
/// - `gravity`: `acceleration = [gx, gy]` (m/s², applied to every layer's density);
/// - `moment` (beam3d): `at = "x=L"`, `moment = [mx, my, mz]` (N·m).
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Load {
    /// `kind`: point | gravity | moment.
    pub kind: LoadKind,
    /// `at`: a point `[x, y]` (point loads) or a boundary `"x=L"` (moments).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<LoadAt>,
    /// `force`: N (point loads).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force: Option<Vec<f64>>,
    /// `acceleration`: m/s² (gravity).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub acceleration: Option<Vec<f64>>,
    /// `moment`: N·m (moments).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moment: Option<Vec<f64>>,
    /// `time_function`: point loads in a dynamic analysis, constant (default) | ramp | sine.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_function: Option<TimeFunctionKind>,
    /// `ramp_time`: s, the ramp's rise time (`time_function = "ramp"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp_time: Option<f64>,
    /// `frequency`: Hz (`time_function = "sine"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency: Option<f64>,
    /// `phase`: rad (`time_function = "sine"`, default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phase: Option<f64>,
}

/// `loads[i].time_function`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeFunctionKind {
    /// f = 1.
    Constant,
    /// f = min(t / ramp_time, 1).
    Ramp,
    /// f = sin(2π frequency t + phase).
    Sine,
}

/// `loads[i].kind`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LoadKind {
    /// A force at a material point.
    Point,
    /// Body force ρ g over every layer.
    Gravity,
    /// A moment on a boundary (beam3d).
    Moment,
}

impl LoadKind {
    /// The name used in scene files (`"point"`, …).
    pub fn name(self) -> &'static str {
        match self {
            LoadKind::Point => "point",
            LoadKind::Gravity => "gravity",
            LoadKind::Moment => "moment",
        }
    }
}

/// `[[probes]]`: a material point whose displacement is reported.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Probe {
    /// `name`: unique, non-empty; the key in the report's `probes` object.
    pub name: String,
    /// `at`: material point in the reference configuration, m (2 components for beam2d).
    pub at: Vec<f64>,
    /// `quantities`: what to report at the point: `displacement`, `rotation` (beam3d), `strain`, `stress`
    /// ([`crate::problem::ProbeQuantity`]; default `["displacement"]`; displacement — and for beam3d rotation — is
    /// always reported).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quantities: Option<Vec<String>>,
}

scene_names!(AnalysisKind { "static" => Static, "modal" => Modal, "dynamic" => Dynamic });
scene_names!(IntegrationKind { "full" => Full, "reduced" => Reduced, "sri" => Sri, "fbar" => Fbar, "poisson_split" => PoissonSplit });
scene_names!(KernelChoice { "auto" => Auto, "generated" => Generated, "generic" => Generic });
scene_names!(Connection { "type1" => Type1, "type2" => Type2 });
scene_names!(LayerElements { "auto" => Auto, "combined" => Combined, "separate" => Separate });
scene_names!(LayerSupports { "every_layer" => EveryLayer, "reference" => Reference });
scene_names!(Continuity { "C0" | "c0" => C0, "C1" | "c1" => C1 });
scene_names!(MaterialModel { "svk" => Svk, "orthotropic" => Orthotropic, "neo-hookean" => NeoHookean, "mooney-rivlin" => MooneyRivlin });
scene_names!(Plane { "stress" => Stress, "strain" => Strain });
scene_names!(SupportKind { "clamped" => Clamped, "pinned" => Pinned, "simply_supported" => SimplySupported });
scene_names!(IntegratorKind { "generalized-alpha" => GeneralizedAlpha, "central-difference" => CentralDifference });
scene_names!(TimeFunctionKind { "constant" => Constant, "ramp" => Ramp, "sine" => Sine });
scene_names!(LoadKind { "point" => Point, "gravity" => Gravity, "moment" => Moment });
