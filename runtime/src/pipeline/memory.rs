//! The memory a problem's model will need, estimated from its counts before anything is allocated, and the
//! refusal of a model that cannot fit in the machine's memory — an error naming `body.elements` or
//! `body.layers`, instead of an allocation failure that aborts the process (and loses the failure JSON).
//!
//! The estimate adds, in bytes (all counts as `f64`, so no product can overflow):
//!
//! * **coordinates**: 80 per raw coordinate (e, e0, the external force, the elimination's row of T, q vectors);
//! * **elements**: per element instance of n coordinates and m reduced dofs, its dofs and parameters (8 each),
//!   a label (100), the assembly's (row, column) pairs and tangent positions (24 m²) and its local map (24 n);
//! * **constraint rows** (separate layer elements): 200 per tie or join row (label, coefficients);
//! * **tangent pattern**: 32 per entry of K_r (index and value, the matrix and the solver's copy), with
//!   b reduced dofs per node coupled to the nodes of the cells around it (beams 3 nodes, plates 9): b² · 3 or
//!   b² · 9 entries per node;
//! * **sparse factor**: 16 per entry of the Cholesky factor L. The fill is estimated **conservatively** as the
//!   smaller of two upper bounds: the band bound (the nodes numbered across the narrower direction, band
//!   b · (nodes across + 1): exact for a beam's chain, where the fill is the band) and twice the
//!   nested-dissection count of a 2D grid of N nodes with blocks of b dofs, 2 · (31/8) · N log₂ N · b²
//!   (George 1973), the factor 2 covering the approximate minimum-degree ordering actually used;
//! * **layup**: 200 per layer (thickness, angle, the material with its name);
//! * **kernel scratch**: the dense element Jacobians of one assembly batch (16 elements, 8 n² each) and two
//!   more n × n temporaries of a generic kernel — what a C0 column of thousands of layers is dominated by;
//! * **eigensolver block**: the shift-invert subspace iteration (the stability diagnostics of every analysis,
//!   and a modal analysis's modes) holds about four dense blocks of dofs × p (8 each), p = max(2w, w + 8) for w
//!   wanted modes (the diagnostics' w = 8, a modal analysis's `analysis.modes` + 6 free rigid modes at most),
//!   and a modal analysis keeps its w shapes in raw and reduced coordinates (16 per coordinate and mode) —
//!   what `modes = 1000` on a long beam is dominated by.
//!
//! The LU fallback of an indefinite tangent may need more than the Cholesky factor; the estimate does not
//! cover it. A model whose estimate exceeds the machine's memory ([`machine_memory`]) is refused.

use crate::error::Result;
use crate::model::{Connection, Continuity};
use crate::problem::{AnalysisKind, Elements, LayerElements, Problem};

use super::value_error;

/// Bytes per layer of the layup itself (thickness, angle, the material with its name).
const LAYER_BYTES: f64 = 200.0;

/// Modes the stability diagnostics ask the eigensolver for: the free rigid-body modes (≤ 6) and two more.
const DIAGNOSTIC_MODES: f64 = 8.0;

/// Memory assumed when the machine's cannot be read (no `/proc/meminfo`), bytes: 16 GiB.
pub const FALLBACK_MEMORY: f64 = 16.0 * GIB;

const GIB: f64 = 1024.0 * 1024.0 * 1024.0;

/// The machine's memory in bytes and where the figure comes from: `MemTotal` of `/proc/meminfo` (Linux),
/// lowered to a cgroup v2 limit (`/sys/fs/cgroup/memory.max`) or the process's address-space limit (`ulimit -v`,
/// `Max address space` of `/proc/self/limits`) where one is set; else [`FALLBACK_MEMORY`].
pub fn machine_memory() -> (f64, &'static str) {
    let (memory, source) = physical_memory();
    match address_space_limit() {
        Some(limit) if limit < memory => (limit, "the process's address-space limit, ulimit -v"),
        _ => (memory, source),
    }
}

/// `Max address space` of `/proc/self/limits` (the soft limit) in bytes, if one is set.
fn address_space_limit() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/self/limits").ok()?;
    let line = text.lines().find(|l| l.starts_with("Max address space"))?;
    line.trim_start_matches("Max address space").split_whitespace().next()?.parse::<f64>().ok()
}

/// `MemTotal`, lowered to a cgroup v2 limit (see [`machine_memory`]).
fn physical_memory() -> (f64, &'static str) {
    let total = std::fs::read_to_string("/proc/meminfo").ok().and_then(|text| {
        let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
        let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(kib * 1024.0)
    });
    let limit = std::fs::read_to_string("/sys/fs/cgroup/memory.max").ok().and_then(|t| t.trim().parse::<f64>().ok());
    match (total, limit) {
        (Some(t), Some(l)) if l < t => (l, "its cgroup memory limit"),
        (Some(t), _) => (t, "MemTotal in /proc/meminfo"),
        (None, Some(l)) => (l, "its cgroup memory limit"),
        (None, None) => (FALLBACK_MEMORY, "assumed: /proc/meminfo is not readable"),
    }
}

/// The counts a model of the problem will have, from the body alone (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelSize {
    /// Raw nodal coordinates.
    pub raw_coordinates: f64,
    /// Reduced dofs before supports.
    pub dofs: f64,
    /// Estimated bytes.
    pub bytes: f64,
}

/// The size of a model of `problem`'s body, with `layers` layers (the body's own count, or 1 to ask whether the
/// layers are what makes it too big).
pub fn estimate(problem: &Problem, layers: usize) -> ModelSize {
    let body = &problem.body;
    let l = layers.max(1) as f64;
    let (nx, ny) = match body.elements {
        Elements::Count(n) => (n as f64, 1.0),
        Elements::Grid([nx, ny]) => (nx as f64, ny as f64),
    };
    let facts = body.kind.facts();
    let plate = facts.surface_dims == 2;
    // dim, nodes per element (the cell's corners), nodes coupled to a node. Every node is counted with r and one
    // gradient per axis at the cell corners: a beam with nodes inside its elements is counted as a two-node
    // beam (Beam2D3Q has 2N + 1 nodes of 2 vectors, 8N + 4 coordinates against 6(N + 1): up to 4/3 of the
    // estimate, not yet counted exactly).
    let s = facts.surface_dims as i32;
    let (dim, corners, neighbours) = (facts.dim as f64, 2f64.powi(s), 3f64.powi(s));
    let block = dim * (dim + 1.0); // r and one gradient per axis
    let (cells, gx, gy) = if plate { (nx * ny, nx + 1.0, ny + 1.0) } else { (nx, nx + 1.0, 1.0) };
    let nodes = gx * gy;
    let single = layers <= 1;
    let c0 = body.continuity == Continuity::C0 && !single;
    let type1 = body.connection == Connection::Type1;
    let separate = !type1 || body.layer_elements == LayerElements::Separate || (c0 && !facts.c0_columns);
    let per_node = if c0 { block + dim * (l - 1.0) } else { block };
    let per_element = block * corners;
    // instances, coordinates per instance, layers per kernel, raw coordinates
    let (instances, n_e, kernel_layers, raw) = if separate && !single {
        let raw = if type1 { per_element * l * cells } else { block * nodes * l };
        (cells * l, per_element, 1.0, raw)
    } else {
        (cells, per_node * corners, l, per_node * nodes)
    };
    let dofs = per_node * nodes;
    let m = per_node * corners;
    let params = 2.0 + 50.0 * kernel_layers + n_e;
    let elements = instances * (8.0 * (n_e + params) + 100.0 + 24.0 * m * m + 24.0 * n_e);
    let rows = if separate && !single { (raw - dofs).max(0.0) * 200.0 } else { 0.0 };
    let pattern = 32.0 * nodes * per_node * per_node * neighbours;
    let band = dofs * per_node * (gx.min(gy) + 1.0);
    let dissection = 2.0 * (31.0 / 8.0) * nodes * nodes.max(2.0).log2() * per_node * per_node;
    let factor = 16.0 * band.min(dissection).max(dofs * per_node);
    let scratch = (16.0 + 2.0) * 8.0 * n_e * n_e;
    let bytes = 80.0 * raw + elements + rows + pattern + factor + scratch + LAYER_BYTES * l;
    let wanted = if problem.analysis.kind == AnalysisKind::Modal { problem.analysis.modes as f64 + 6.0 } else { 0.0 };
    let eigen = eigen_bytes(dofs, raw, wanted.max(DIAGNOSTIC_MODES), wanted > 0.0);
    ModelSize { raw_coordinates: raw, dofs, bytes: bytes + eigen }
}

/// The eigensolver's dense blocks for `wanted` modes of a model of `dofs` reduced dofs and `raw` coordinates,
/// with the shapes kept (`shapes`: a modal analysis) or not (the diagnostics); see the module documentation.
fn eigen_bytes(dofs: f64, raw: f64, wanted: f64, shapes: bool) -> f64 {
    let block = (2.0 * wanted).max(wanted + 8.0).min(dofs);
    let kept = if shapes { 16.0 * wanted.min(dofs) * (raw + dofs) } else { 0.0 };
    4.0 * 8.0 * dofs * block + kept
}

/// Refuses a problem whose model would not fit in the machine's memory: an error naming `body.layers` when one
/// layer would fit and `body.elements` otherwise, with the estimate and the machine's memory. Nothing is
/// allocated, so it answers at once even for `elements = [1000000, 1000000]`.
pub(crate) fn check(problem: &Problem, file: &str) -> Result<()> {
    check_layers(problem, problem.body.layup.len(), file)
}

/// [`check`] for `problem`'s body with `layers` layers instead of its own: a caller about to split the layers
/// (a sweep's `sublayers`) asks before it allocates them.
pub fn check_layers(problem: &Problem, layers: usize, file: &str) -> Result<()> {
    let (memory, source) = machine_memory();
    let size = estimate(problem, layers);
    if size.bytes <= memory {
        return Ok(());
    }
    let one_layer = layers > 1 && estimate(problem, 1).bytes <= memory;
    let few_modes = problem.analysis.kind == AnalysisKind::Modal && {
        let mut fewer = problem.clone();
        fewer.analysis.modes = 1;
        estimate(&fewer, layers).bytes <= memory
    };
    let (key, advice) = if few_modes {
        ("analysis.modes", "ask for fewer modes (each needs about two dense vectors of the model's size)")
    } else if one_layer {
        ("body.layers", "use fewer layers (or continuity \"C1\", whose laminate has one layer's dofs)")
    } else {
        ("body.elements", "use fewer elements")
    };
    Err(value_error(
        file,
        key,
        format!(
            "the model would need about {} of memory ({:.2e} raw coordinates, {:.2e} dofs: coordinates, \
             elements, tangent pattern, sparse factor and eigensolver block), more than this machine's {} ({source}); {advice}",
            bytes(size.bytes),
            size.raw_coordinates,
            size.dofs,
            bytes(memory),
        ),
    ))
}

/// `b` bytes in binary units with three significant digits: `512 B`, `23.5 GiB`, `8.73e3 TiB`.
pub fn bytes(b: f64) -> String {
    let units = ["B", "KiB", "MiB", "GiB", "TiB"];
    let mut v = b;
    let mut unit = 0;
    while v >= 1024.0 && unit + 1 < units.len() {
        v /= 1024.0;
        unit += 1;
    }
    if v >= 1e4 { format!("{v:.2e} {}", units[unit]) } else { format!("{:.3} {}", v, units[unit]) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::BodyKind;
    use crate::problem::{Body, Layer, Layup, Material};

    fn problem(kind: BodyKind, elements: Elements, layers: usize, continuity: Continuity) -> Problem {
        let steel = Material::svk("steel", 2.07e11, 0.3, 7800.0);
        let layup = Layup::new((0..layers).map(|_| Layer::new(0.01, steel.clone())).collect());
        let mut body = Body::new(kind, 1.0, 0.1, elements, layup);
        body.continuity = continuity;
        Problem::new(body)
    }

    #[test]
    fn sizes_grow_with_the_mesh_and_never_overflow() {
        let small = estimate(&problem(BodyKind::Plate, Elements::Grid([10, 10]), 1, Continuity::C1), 1);
        let huge = estimate(&problem(BodyKind::Plate, Elements::Grid([1_000_000, 1_000_000]), 1, Continuity::C1), 1);
        assert_eq!(small.dofs, 12.0 * 121.0);
        assert!(small.bytes > 0.0 && small.bytes < 1e8, "{small:?}");
        assert!(huge.bytes.is_finite() && huge.bytes > 1e17, "{huge:?}");
        // a beam's factor is its band: linear in the element count
        let b1 = estimate(&problem(BodyKind::Beam2d, Elements::Count(10_000), 1, Continuity::C1), 1);
        let b2 = estimate(&problem(BodyKind::Beam2d, Elements::Count(20_000), 1, Continuity::C1), 1);
        assert!((b2.bytes / b1.bytes - 2.0).abs() < 0.01, "{} / {}", b2.bytes, b1.bytes);
    }

    #[test]
    fn c0_layers_are_blamed_when_one_layer_fits() {
        let p = problem(BodyKind::Beam2d, Elements::Count(10), 10_000, Continuity::C0);
        let e = check(&p, "s.toml").unwrap_err().to_string();
        assert!(e.contains("`body.layers`") && e.contains("more than this machine's"), "{e}");
        let p = problem(BodyKind::Plate, Elements::Grid([1_000_000, 1_000_000]), 1, Continuity::C1);
        let e = check(&p, "s.toml").unwrap_err().to_string();
        assert!(e.contains("`body.elements`") && e.contains("TiB"), "{e}");
    }

    #[test]
    fn byte_counts_read_well() {
        assert_eq!(bytes(512.0), "512.000 B");
        assert_eq!(bytes(1.5 * GIB), "1.500 GiB");
        assert!(bytes(1e20).ends_with("TiB"), "{}", bytes(1e20));
    }
}
