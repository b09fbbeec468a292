//! Instruction-cache partitioning: which functions a kernel consists of, and what each of them computes.
//!
//! Every ξ station runs the same code: the numbers that depend on ξ (shape-function polynomials, the ξ
//! weight) are a row of a table, passed by reference ([`STATION_NUMBERS`]) instead of being baked in, so one
//! station function serves all stations. Baked per-station functions were as many flops but 2–3× slower once
//! their code outgrew the instruction cache (measured: Beam2D12 L3, BE24, C0 columns at ~4 GFLOP/s). A station
//! function longer than [`STATION_FLOPS`] is split into parts that each run over all stations before the next,
//! so only one part's code is hot at a time: chunks of whole layers (a C0 column's layers are elements of their
//! own), or chunks of layers adding into the station's thickness moments ([`PART_FLOPS`] each) followed by
//! blocks of rows of the contraction ([`ROW_FLOPS`] each). Every function stays below [`MAX_LETS`] `let`s.

use super::column::{add_region, region_coordinates, regions};
use super::continuum::{LayerLaws, PointKernel, contract, layer_laws, packed_upper};
use super::moments::{MomentEntry, extended, moment_layout, station_moments, station_with_weight};
use crate::element::{Point, StationNumbers, points, station_geometry};
use crate::emit::{EmittedFunction, FunctionSpec, OutputArray, Store, StoreMode, emit_function};
use crate::expr::Graph;
use crate::spec::KernelSpec;
use std::ops::Range;

/// Flops above which one station function's code outgrows the instruction cache: measured here (64 KiB
/// L1i), station functions of ≤ 4.9k flops ran at 9–10 GFLOP/s and of 9–10k flops at ~2 GFLOP/s.
pub(super) const STATION_FLOPS: u64 = 5000;

/// Flops of each part of a station too long for one function ([`STATION_FLOPS`]): chunks of layers adding
/// into the station's moments, then blocks of rows of the contraction. Plate48 L1 force + Jacobian: 72 µs as
/// one station function, 22 µs in parts of ≤ 5000 flops, 17 µs of ≤ 2500 (single runs on a shared machine).
pub(super) const PART_FLOPS: u64 = 2500;

/// Flops of each block of rows of a split station's contraction: smaller than [`PART_FLOPS`] because what
/// bounds a block is not its code but the rows of K it loads and stores once per station and the products of
/// the moments it keeps live across them. Plate48 L1 force + Jacobian (kernel table, the builds before and
/// after alternating): 4 blocks of ≤ 2500 flops 37.5 µs scalar, 8.40 µs per element batched; 16 blocks (one
/// shape each) 28.2 µs, 7.57 µs; the curved BE24 split station in 4 blocks 2% faster than in one.
pub(super) const ROW_FLOPS: u64 = 500;

/// `let`s from which one function crashes rustc under full debuginfo (a stack overflow in LLVM, see
/// rust-lang/rust#93908): the flop budgets above keep every function well below it, and [`partition`]
/// checks that they do.
pub(super) const MAX_LETS: usize = 3000;

/// How the entry functions call a part.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Call {
    /// Once per element, every number baked in: `name(e, p, q)`.
    Once,
    /// Once per station with the station's numbers `row`: `name(e, p, row, q)` (force) or
    /// `name(e, p, row, q, &mut upper)` (force + Jacobian).
    Station,
    /// Once per station, adding into that station's moments: `name(e, p, row, &mut m[s])`.
    Moments,
    /// Once per station, contracting that station's moments: `name(&m[s], p, row, q, &mut upper)`.
    Rows,
}

/// One emitted function of a kernel.
pub(super) struct Part {
    /// Its name.
    pub(super) name: String,
    /// How it is called.
    pub(super) call: Call,
    /// The family of stations it runs over ([`families`]; 0 for a [`Call::Once`] part).
    pub(super) family: usize,
    /// The quadrature points it integrates: every point ([`Call::Once`]) or those of the first station (the
    /// same points at every station); empty for [`Call::Rows`]. Read by the tests (coverage).
    #[cfg_attr(not(test), allow(dead_code))]
    pub(super) points: Vec<Point>,
    /// The shapes whose rows of Q and K it forms ([`Call::Rows`]). Read by the tests (coverage).
    #[cfg_attr(not(test), allow(dead_code))]
    pub(super) rows: Option<Range<usize>>,
    /// The function.
    pub(super) function: EmittedFunction,
}

/// The functions of one kernel.
pub(super) struct Partition {
    /// The stations: points grouped by ξ and station weight ([`stations`]).
    pub(super) stations: Vec<Vec<Point>>,
    /// The families of stations that share code ([`families`]): indices into `stations`.
    pub(super) families: Vec<Vec<usize>>,
    /// Each family's station numbers, one row per station passed to its station functions (`STATIONS`, then
    /// `STATIONS_1`, …).
    pub(super) tables: Vec<Vec<Vec<f64>>>,
    /// The force's parts, in call order.
    pub(super) force: Vec<Part>,
    /// The force + Jacobian's parts, in call order.
    pub(super) jacobian: Vec<Part>,
    /// Per family: length of a station's moments array when its Jacobian is split into moments and rows.
    pub(super) moments: Vec<Option<usize>>,
}

/// `pts` grouped by station (equal ξ and station weight), in order of first appearance. Points of one
/// station share everything that does not depend on the thickness coordinate (r_y, the ξ-parts of r_x,
/// parameter products): one graph per station keeps that shared. The weight is part of the key because the
/// F-bar centre is a station of its own even where a Gauss station has the same ξ (Beam2D12, BE24: ξ = ½).
pub(super) fn stations(pts: &[Point]) -> Vec<Vec<Point>> {
    let mut out: Vec<Vec<Point>> = Vec::new();
    for &pt in pts {
        let same =
            |s: &&mut Vec<Point>| s[0].xi == pt.xi && s[0].station_weight.to_bits() == pt.station_weight.to_bits();
        match out.iter_mut().find(same) {
            Some(station) => station.push(pt),
            None => out.push(vec![pt]),
        }
    }
    out
}

/// What identifies a point within its station.
fn thickness_key(p: &Point) -> (usize, crate::element::LawPart, u64, u64, u64) {
    (p.layer, p.part, p.t.to_bits(), p.s.to_bits(), p.thickness_weight.to_bits())
}

/// The stations grouped into families with the same thickness points (layer, part, t, s, weight), in order of
/// first appearance: one station function serves a family. Every scheme has one family, except F-bar: the full
/// rule's stations (isochoric points) and the centre station (one volumetric point per layer).
pub(super) fn families(stations: &[Vec<Point>]) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = Vec::new();
    let keys: Vec<Vec<_>> = stations.iter().map(|s| s.iter().map(thickness_key).collect()).collect();
    for (i, key) in keys.iter().enumerate() {
        match out.iter_mut().find(|f| keys[f[0]] == *key) {
            Some(family) => family.push(i),
            None => out.push(vec![i]),
        }
    }
    out
}

/// How many units of `unit_flops` fit into `budget` (at least one).
pub(super) fn per_chunk(budget: u64, unit_flops: u64) -> usize {
    (budget / unit_flops.max(1)).max(1) as usize
}

/// `blocks` (at most) contiguous blocks of the shapes 0..`shapes` with about equal work: a shape's rows of
/// the upper triangle of K (n = `shapes`·`d` columns) plus its share `n_moments` of V.
pub(super) fn row_blocks(shapes: usize, d: usize, n_moments: usize, blocks: usize) -> Vec<Range<usize>> {
    let n = shapes * d;
    let work: Vec<usize> = (0..shapes).map(|a| (0..d).map(|c| n - (a * d + c)).sum::<usize>() + n_moments).collect();
    let total: usize = work.iter().sum();
    let mut bounds = vec![0];
    let mut acc = 0;
    for (a, w) in work.iter().enumerate() {
        acc += w;
        if bounds.len() < blocks && acc * blocks >= total * bounds.len() && a + 1 < shapes {
            bounds.push(a + 1);
        }
    }
    bounds.push(shapes);
    bounds.windows(2).map(|b| b[0]..b[1]).collect()
}

/// The functions of `spec`'s kernel.
pub(super) fn partition(spec: &KernelSpec) -> Partition {
    let pts = points(spec);
    let stations = stations(&pts);
    let families = families(&stations);
    let laws = layer_laws(spec);
    let tables: Vec<Vec<Vec<f64>>> =
        families.iter().map(|f| f.iter().map(|&s| station_numbers(spec, &stations[s])).collect()).collect();
    let slots = tables[0][0].len();
    assert!(tables.iter().flatten().all(|t| t.len() == slots), "{spec}: stations ask for different numbers");

    // The force alone: one function for the whole element with every number baked in, unless that gets long.
    let whole_force = (pts.len() <= 48)
        .then(|| emit_group(spec, &laws, &pts, "force_part_0", false, &mut StationNumbers::baked()))
        .filter(|f| f.ops.flops() <= STATION_FLOPS);
    let mut force = Vec::new();
    let mut jacobian = Vec::new();
    let mut moments = Vec::new();
    if let Some(function) = whole_force {
        force.push(Part {
            name: "force_part_0".into(),
            call: Call::Once,
            family: 0,
            points: pts.clone(),
            rows: None,
            function,
        });
    }
    for (family, members) in families.iter().enumerate() {
        let prefix = if family == 0 { String::new() } else { format!("group{family}_") };
        let first = &stations[members[0]];
        let table = &tables[family];
        if force.first().is_none_or(|p| p.call != Call::Once) {
            force.push(station_part(
                spec,
                &laws,
                family,
                &format!("{prefix}force_station"),
                first.clone(),
                false,
                table,
            ));
        }
        let (parts, m) = jacobian_parts(spec, &laws, family, &prefix, first, table);
        jacobian.extend(parts);
        moments.push(m);
    }
    for part in force.iter().chain(&jacobian) {
        let lets = part.function.lets;
        assert!(lets < MAX_LETS, "{spec}: {} has {lets} lets (rustc's limit under debuginfo: {MAX_LETS})", part.name);
    }
    Partition { stations, families, tables, force, jacobian, moments }
}

/// A part integrating `pts` at every station of `family`, its numbers checked against the family's table.
fn station_part(
    spec: &KernelSpec,
    laws: &LayerLaws,
    family: usize,
    name: &str,
    pts: Vec<Point>,
    jacobian: bool,
    table: &[Vec<f64>],
) -> Part {
    let mut numbers = StationNumbers::slots(spec.n_params());
    let function = emit_group(spec, laws, &pts, name, jacobian, &mut numbers);
    assert_eq!(numbers.values, table[0], "{spec}: {name} and the table disagree on the station numbers");
    Part { name: name.into(), call: Call::Station, family, points: pts, rows: None, function }
}

/// The force + Jacobian parts of one family of stations whose first station is `first`, and the length of
/// its moments array if the station is split into moments and rows.
fn jacobian_parts(
    spec: &KernelSpec,
    laws: &LayerLaws,
    family: usize,
    prefix: &str,
    first: &[Point],
    table: &[Vec<f64>],
) -> (Vec<Part>, Option<usize>) {
    let whole = station_part(spec, laws, family, &format!("{prefix}jacobian_station"), first.to_vec(), true, table);
    if whole.function.ops.flops() <= STATION_FLOPS {
        return (vec![whole], None);
    }
    if spec.column.is_some() {
        // A C0 column station too long for one function: each layer is its own element (moments, contraction
        // and T-transform), so chunks of whole layers are natural parts.
        let per_layer = whole.function.ops.flops() / spec.layers as u64;
        let layers: Vec<usize> = (0..spec.layers).collect();
        let parts = layers
            .chunks(per_chunk(STATION_FLOPS, per_layer))
            .enumerate()
            .map(|(c, chunk)| {
                let pts = first.iter().filter(|p| chunk.contains(&p.layer)).copied().collect();
                station_part(spec, laws, family, &format!("{prefix}jacobian_layers_{c}"), pts, true, table)
            })
            .collect();
        return (parts, None);
    }
    // The station's points in chunks of whole layers (or of points), each adding into the station's moments,
    // then the contraction in blocks of rows.
    let layout = moment_layout(spec, &first[0]);
    let by_layer: Vec<Vec<Point>> =
        (0..spec.layers).map(|layer| first.iter().filter(|p| p.layer == layer).copied().collect()).collect();
    let one_layer = emit_station_points(spec, laws, &by_layer[0], &format!("{prefix}station_points_0"), &layout);
    // A layer beyond the let bound (hyperelastic laws on a curved reference) is split into its points: the
    // moments are sums over points, so any grouping of them is exact (but each part repeats the station's
    // shared work, so whole layers stay the unit wherever they fit).
    let (units, unit_flops) = if one_layer.lets < MAX_LETS {
        (by_layer, one_layer.ops.flops())
    } else {
        let single: Vec<Vec<Point>> = first.iter().map(|&p| vec![p]).collect();
        let one = emit_station_points(spec, laws, &single[0], &format!("{prefix}station_points_0"), &layout);
        (single, one.ops.flops())
    };
    let mut parts: Vec<Part> = units
        .chunks(per_chunk(PART_FLOPS, unit_flops))
        .enumerate()
        .map(|(c, chunk)| {
            let name = format!("{prefix}station_points_{c}");
            let pts: Vec<Point> = chunk.iter().flatten().copied().collect();
            let function = emit_station_points(spec, laws, &pts, &name, &layout);
            Part { name, call: Call::Moments, family, points: pts, rows: None, function }
        })
        .collect();
    let shapes = crate::element::formulation(spec.element).shapes();
    let all_rows = emit_station_rows(spec, &first[0], &format!("{prefix}station_rows_0"), &layout, 0..shapes);
    let blocks = all_rows.ops.flops().div_ceil(ROW_FLOPS).max(1) as usize;
    for (b, range) in row_blocks(shapes, spec.dim(), layout.len(), blocks).into_iter().enumerate() {
        let name = format!("{prefix}station_rows_{b}");
        let function = emit_station_rows(spec, &first[0], &name, &layout, range.clone());
        parts.push(Part { name, call: Call::Rows, family, points: Vec::new(), rows: Some(range), function });
    }
    (parts, Some(layout.len()))
}

/// The numbers of one station, in slot order: what its station function reads after the parameters.
fn station_numbers(spec: &KernelSpec, station: &[Point]) -> Vec<f64> {
    let mut g = Graph::new();
    let mut numbers = StationNumbers::slots(spec.n_params());
    station_geometry(&mut g, spec, station[0].xi, &mut numbers);
    numbers.number(&mut g, station[0].station_weight);
    numbers.values
}

/// One emitted function: the sum of the contributions of `group`, stored into `q` (and `k`).
fn emit_group(
    spec: &KernelSpec,
    laws: &LayerLaws,
    group: &[Point],
    name: &str,
    jacobian: bool,
    numbers: &mut StationNumbers,
) -> EmittedFunction {
    let n = spec.n_coords();
    let n_element = spec.element_coords();
    let mut g = Graph::new();
    // Element coordinates of each region: the kernel inputs, or (C0 column) linear in them.
    let (layer_coords, layer_reference) = region_coordinates(&mut g, spec);
    let zero = g.zero();
    let mut force = vec![zero; n];
    let mut upper = vec![zero; n * (n + 1) / 2];
    for (region, pts) in regions(spec, group) {
        // Sum over the region's stations in its element coordinates first, then map once to the inputs;
        // running sums, so each contribution is consumed where it is computed.
        let mut q_e = vec![zero; n_element];
        let mut k_e = vec![vec![zero; n_element]; n_element];
        let mut add = |g: &mut Graph, c: PointKernel| {
            for (i, &v) in c.force.iter().enumerate() {
                q_e[i] = g.accumulate(q_e[i], v);
            }
            for &(i, j, v) in &c.upper {
                k_e[i][j] = g.accumulate(k_e[i][j], v);
            }
        };
        for station in stations(&pts) {
            let reference = layer_reference.as_ref().map(|r| r[region].as_slice());
            let m = station_moments(&mut g, spec, laws, &station, &layer_coords[region], reference, jacobian, numbers);
            let c = m.contract(&mut g, spec.dim(), jacobian);
            add(&mut g, c);
        }
        for i in 0..n_element {
            for j in 0..i {
                k_e[i][j] = k_e[j][i];
            }
        }
        add_region(&mut g, spec, &layer_coords[region], &q_e, &k_e, jacobian, &mut force, &mut upper);
    }
    let mut stores: Vec<Store> = force
        .iter()
        .enumerate()
        .map(|(i, &value)| Store { output: 0, index: i, value, mode: StoreMode::Accumulate })
        .collect();
    let mut outputs = vec![OutputArray { name: "q".into(), len: n }];
    if jacobian {
        for (index, &value) in upper.iter().enumerate() {
            stores.push(Store { output: 1, index, value, mode: StoreMode::Accumulate });
        }
        outputs.push(OutputArray { name: "k".into(), len: n * (n + 1) / 2 });
    }
    let slots = numbers.values.len();
    let (listed, doc) = if slots == 0 {
        (group.to_vec(), "")
    } else {
        let first: Vec<Point> = group.iter().filter(|p| p.xi == group[0].xi).copied().collect();
        (first, " Run once per station: `s` is the station's numbers.")
    };
    let layers: Vec<String> = listed
        .iter()
        .map(|p| {
            let xi = if slots == 0 { format!("ξ {:?}, ", p.xi) } else { String::new() };
            format!("({xi}layer {}, t {}, s {}, {:?})", p.layer, p.t, p.s, p.part)
        })
        .collect();
    let doc = format!("{} quadrature points: {}.{doc}", listed.len(), layers.join(", "));
    emit_part(&g, name, doc, ("e", n), (spec.n_params(), slots), outputs, stores)
}

/// The argument through which a station function reads its station's numbers (a row of the family's table,
/// passed by reference: `Param(n_params + j)` is `s[j]`).
pub(super) const STATION_NUMBERS: &str = "s";

/// One part of a kernel: a private `#[inline(never)]` function reading `inputs` (name, length), the parameters
/// `p` and, when `numbers` is not 0, that many station numbers [`STATION_NUMBERS`], writing `outputs`.
fn emit_part(
    g: &Graph,
    name: &str,
    doc: String,
    inputs: (&str, usize),
    (params, numbers): (usize, usize),
    outputs: Vec<OutputArray>,
    stores: Vec<Store>,
) -> EmittedFunction {
    emit_function(
        g,
        &FunctionSpec {
            name: name.into(),
            public: false,
            inline_never: true,
            doc: Some(doc),
            inputs: (inputs.0.into(), inputs.1),
            params: ("p".into(), params),
            numbers: (numbers > 0).then(|| (STATION_NUMBERS.into(), numbers)),
            outputs,
            stores,
        },
    )
}

/// A split station, first part: one function adding the moments of `pts` (some points of one station) into
/// `m` (layout [`moment_layout`]).
fn emit_station_points(
    spec: &KernelSpec,
    laws: &LayerLaws,
    pts: &[Point],
    name: &str,
    layout: &[MomentEntry],
) -> EmittedFunction {
    let n = spec.n_coords();
    let mut g = Graph::new();
    assert!(spec.column.is_none(), "{spec}: column stations split by layers, not into moments");
    let (coords, reference) = region_coordinates(&mut g, spec);
    let mut numbers = StationNumbers::slots(spec.n_params());
    let reference = reference.as_ref().map(|r| r[0].as_slice());
    let m = station_moments(&mut g, spec, laws, pts, &coords[0], reference, true, &mut numbers);
    let stores = layout
        .iter()
        .enumerate()
        .map(|(index, entry)| {
            let value = match *entry {
                MomentEntry::P(c, j) => m.p_hat[c][j],
                MomentEntry::A(i, j) => m.a_hat[i][j],
            };
            Store { output: 0, index, value, mode: StoreMode::Accumulate }
        })
        .collect();
    let listed: Vec<String> =
        pts.iter().map(|p| format!("(layer {}, t {}, s {}, {:?})", p.layer, p.t, p.s, p.part)).collect();
    let doc = format!(
        "Thickness moments of {} quadrature points of a station: {}. Run once per station: `s` is the station's \
         numbers.",
        pts.len(),
        listed.join(", ")
    );
    let outputs = vec![OutputArray { name: "m".into(), len: layout.len() }];
    emit_part(&g, name, doc, ("e", n), (spec.n_params(), numbers.values.len()), outputs, stores)
}

/// A split station, second part: one function contracting the moments `m` with the gradients for the rows
/// of the shapes `rows` of Q and of the upper triangle of K.
fn emit_station_rows(
    spec: &KernelSpec,
    pt: &Point,
    name: &str,
    layout: &[MomentEntry],
    rows: Range<usize>,
) -> EmittedFunction {
    let n = spec.n_coords();
    let d = spec.dim();
    let mut g = Graph::new();
    let mut numbers = StationNumbers::slots(spec.n_params());
    let (station, _) = station_with_weight(&mut g, spec, pt, &mut numbers);
    let (ext, _) = extended(&mut g, &station);
    let slots = ext[0].len();
    let zero = g.zero();
    let mut p_hat = vec![vec![zero; slots]; d];
    let mut a_hat = vec![vec![zero; slots * d]; slots * d];
    for (k, entry) in layout.iter().enumerate() {
        let v = g.input(k);
        match *entry {
            MomentEntry::P(c, j) => p_hat[c][j] = v,
            MomentEntry::A(i, j) => {
                a_hat[i][j] = v;
                a_hat[j][i] = v;
            }
        }
    }
    let first = rows.start * d;
    let pk = contract(&mut g, d, &ext, &p_hat, Some(&a_hat), rows.clone());
    let mut stores: Vec<Store> = pk
        .force
        .iter()
        .enumerate()
        .map(|(k, &value)| Store { output: 0, index: first + k, value, mode: StoreMode::Accumulate })
        .collect();
    stores.extend(pk.upper.iter().map(|&(i, j, value)| Store {
        output: 1,
        index: packed_upper(n, i, j),
        value,
        mode: StoreMode::Accumulate,
    }));
    let doc = format!(
        "Rows of shapes {}..{} of Q and K from a station's thickness moments `m`. Run once per station.",
        rows.start, rows.end
    );
    let outputs =
        vec![OutputArray { name: "q".into(), len: n }, OutputArray { name: "k".into(), len: n * (n + 1) / 2 }];
    emit_part(&g, name, doc, ("m", layout.len()), (spec.n_params(), numbers.values.len()), outputs, stores)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::{Element, Geometry, Integration, Material};

    fn spec(element: Element, material: Material, integration: Integration, layers: usize) -> KernelSpec {
        KernelSpec { element, material, integration, layers, geometry: Geometry::Prismatic, column: None }
    }

    /// What identifies a point within its station.
    fn key(p: &Point) -> (usize, crate::element::LawPart, u64, u64, u64) {
        thickness_key(p)
    }

    #[test]
    fn stations_group_every_point_once_by_xi() {
        for spec in [
            spec(Element::Beam2D12, Material::SvkIsotropic, Integration::Full, 3),
            spec(Element::Beam3D24, Material::SvkAnisotropic, Integration::PoissonSplit, 2),
            spec(Element::Plate48, Material::SvkAnisotropic, Integration::PoissonSplit, 1),
        ] {
            let pts = points(&spec);
            let groups = stations(&pts);
            assert_eq!(groups.iter().map(Vec::len).sum::<usize>(), pts.len(), "{spec}: every point once");
            for (s, group) in groups.iter().enumerate() {
                assert!(group.iter().all(|p| p.xi == group[0].xi), "{spec}: station {s} mixes ξ");
                assert!(groups[..s].iter().all(|other| other[0].xi != group[0].xi), "{spec}: ξ split over stations");
            }
        }
        // Order of first appearance, not of consecutive runs.
        let mut pts = points(&spec(Element::Beam2D12, Material::SvkIsotropic, Integration::Full, 1));
        pts.swap(0, 3);
        let groups = stations(&pts);
        assert_eq!(groups[0][0].xi, pts[0].xi);
        assert_eq!(groups.len(), 5);
    }

    #[test]
    fn row_blocks_cover_the_shapes_once() {
        for shapes in [1, 4, 6, 16] {
            for blocks in 1..=7 {
                let b = row_blocks(shapes, 3, 135, blocks);
                assert!(!b.is_empty() && b.len() <= blocks.min(shapes), "{shapes} shapes, {blocks} blocks: {b:?}");
                assert_eq!(b[0].start, 0);
                assert_eq!(b.last().unwrap().end, shapes);
                assert!(b.windows(2).all(|w| w[0].end == w[1].start), "{b:?} not contiguous");
                assert!(b.iter().all(|r| !r.is_empty()), "{b:?} has an empty block");
            }
        }
        // Earlier shapes have longer rows of the upper triangle: the first block is the shortest.
        let b = row_blocks(16, 3, 0, 4);
        assert_eq!(b.len(), 4);
        assert!(b[0].len() < b[3].len(), "{b:?} not balanced by work");
    }

    /// Every part stays below the let bound and the parts integrate each point of a station exactly once
    /// (and, split into rows, form each row once), whichever way the station is partitioned.
    #[test]
    fn partition_respects_the_let_bound_and_covers_every_station_once() {
        let column = |layers, r| KernelSpec {
            column: Some(r),
            ..spec(Element::Beam2D12, Material::SvkAnisotropic, Integration::Full, layers)
        };
        let cases = [
            // (spec, expected jacobian kinds)
            (spec(Element::Beam2D12, Material::SvkIsotropic, Integration::Full, 1), vec![Call::Station]),
            (column(4, 2), vec![Call::Station; 2]),
            (
                spec(Element::Beam3D24, Material::SvkAnisotropic, Integration::PoissonSplit, 3),
                vec![Call::Moments, Call::Moments, Call::Moments, Call::Rows, Call::Rows, Call::Rows],
            ),
            (spec(Element::Plate48, Material::SvkIsotropic, Integration::Full, 1), vec![]),
            // F-bar: the full rule's stations and the centre station are two families of their own.
            (spec(Element::Beam3D24, Material::NeoHookean, Integration::Fbar, 1), vec![]),
            (spec(Element::Beam2D12, Material::MooneyRivlin, Integration::Sri, 2), vec![]),
            (column(2, 1), vec![]),
            (
                KernelSpec { column: Some(1), ..spec(Element::Beam2D12, Material::NeoHookean, Integration::Fbar, 2) },
                vec![],
            ),
        ];
        for (spec, kinds) in cases {
            let p = partition(&spec);
            let all = points(&spec);
            assert_eq!(p.tables.len(), p.families.len(), "{spec}: one table per family");
            for (table, family) in p.tables.iter().zip(&p.families) {
                assert_eq!(table.len(), family.len(), "{spec}: one table row per station");
            }
            let mut listed: Vec<usize> = p.families.iter().flatten().copied().collect();
            listed.sort();
            assert_eq!(listed, (0..p.stations.len()).collect::<Vec<_>>(), "{spec}: every station in one family");
            for part in p.force.iter().chain(&p.jacobian) {
                assert!(part.function.lets < MAX_LETS, "{spec}: {} has {} lets", part.name, part.function.lets);
                assert!(part.function.source.contains(&format!("fn {}(", part.name)), "{spec}: {} misnamed", part.name);
            }
            if !kinds.is_empty() {
                assert_eq!(p.jacobian.iter().map(|q| q.call).collect::<Vec<_>>(), kinds, "{spec}");
            }
            for (what, parts) in [("force", &p.force), ("jacobian", &p.jacobian)] {
                if parts.iter().all(|q| q.call == Call::Once) {
                    let covered: usize = parts.iter().map(|q| q.points.len()).sum();
                    assert_eq!(covered, all.len(), "{spec}: {what} covers every point once");
                    continue;
                }
                assert!(parts.iter().all(|q| q.call != Call::Once), "{spec}: {what} mixes baked and station parts");
                for (f, family) in p.families.iter().enumerate() {
                    let mut expected: Vec<_> = p.stations[family[0]].iter().map(key).collect();
                    expected.sort();
                    let of_family: Vec<&Part> = parts.iter().filter(|q| q.family == f).collect();
                    let mut covered: Vec<_> = of_family.iter().flat_map(|q| q.points.iter().map(key)).collect();
                    covered.sort();
                    assert_eq!(covered, expected, "{spec}: {what} covers family {f}'s station points once");
                    let rows: Vec<_> = of_family.iter().filter_map(|q| q.rows.clone()).collect();
                    if !rows.is_empty() {
                        assert_eq!(rows[0].start, 0);
                        assert_eq!(
                            rows.last().unwrap().end,
                            crate::element::formulation(spec.element).shapes(),
                            "{spec}: rows cover the shapes"
                        );
                        assert!(rows.windows(2).all(|w| w[0].end == w[1].start), "{spec}: rows once each");
                        assert!(p.moments[f].is_some(), "{spec}: rows contract the moments");
                    }
                }
            }
        }
    }
}
