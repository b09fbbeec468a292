//! VTK output: the `.vtu`/`.pvd` files parse as XML (quick-xml) with consistent counts, connectivity and
//! attributes; their values agree with the solution (probe displacement, strain at a cell centre) and with a
//! closed-form reference (a bar in tension); curved references, mode shapes, time series and output-directory
//! errors. Opening the files in a real VTK reader (meshio) is tests/vtk/check_vtk.py, run by .ci/run.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use laminate_ancf::vtk::{Mesh, VTK_HEXAHEDRON, VTK_QUAD, VtkWriter};
use laminate_ancf::{AnalysisKind, Boundary, Connection, Continuity, Material, Problem, Solution, solve};
use quick_xml::Reader;
use quick_xml::events::Event;

fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ancf-vtk-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// A parsed `.vtu`: the piece's counts and every DataArray as (section, name) → (components, values).
#[derive(Debug)]
struct Vtu {
    points: usize,
    cells: usize,
    arrays: BTreeMap<(String, String), (usize, Vec<f64>)>,
}

impl Vtu {
    fn array(&self, section: &str, name: &str) -> &(usize, Vec<f64>) {
        self.arrays.get(&(section.to_owned(), name.to_owned())).unwrap_or_else(|| panic!("{section}/{name}"))
    }

    /// Tuple `i` of the array.
    fn tuple(&self, section: &str, name: &str, i: usize) -> &[f64] {
        let (n, values) = self.array(section, name);
        &values[i * n..(i + 1) * n]
    }
}

/// The attributes of an element as strings.
fn attributes(e: &quick_xml::events::BytesStart<'_>) -> BTreeMap<String, String> {
    e.attributes()
        .map(|a| {
            let a = a.expect("well-formed attribute");
            let value = a.unescape_value().expect("attribute text").into_owned();
            (String::from_utf8_lossy(a.key.as_ref()).into_owned(), value)
        })
        .collect()
}

/// Parses a whole XML file into (element name, attributes, text) in document order, checking that every
/// start tag is closed by its own end tag.
fn elements(path: &Path) -> Vec<(String, BTreeMap<String, String>, String)> {
    let text = std::fs::read_to_string(path).expect("file written");
    let mut reader = Reader::from_str(&text);
    let mut open: Vec<String> = Vec::new();
    let mut out: Vec<(String, BTreeMap<String, String>, String)> = Vec::new();
    let mut current: Option<usize> = None;
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Start(e) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                out.push((name.clone(), attributes(&e), String::new()));
                current = Some(out.len() - 1);
                open.push(name);
            }
            Event::Empty(e) => {
                out.push((String::from_utf8_lossy(e.name().as_ref()).into_owned(), attributes(&e), String::new()));
            }
            Event::Text(t) => {
                if let Some(i) = current {
                    out[i].2.push_str(&t.decode().expect("text"));
                }
            }
            Event::End(e) => {
                let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                assert_eq!(open.pop().as_deref(), Some(name.as_str()), "{}: mismatched end tag", path.display());
                current = None;
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert!(open.is_empty(), "{}: unclosed {open:?}", path.display());
    out
}

fn parse_vtu(path: &Path) -> Vtu {
    let all = elements(path);
    assert_eq!(all[0].0, "VTKFile");
    assert_eq!(all[0].1["type"], "UnstructuredGrid");
    let piece = all.iter().find(|e| e.0 == "Piece").expect("Piece");
    let count = |key: &str| piece.1[key].parse::<usize>().expect("count attribute");
    let mut vtu = Vtu { points: count("NumberOfPoints"), cells: count("NumberOfCells"), arrays: BTreeMap::new() };
    let mut section = String::new();
    for (name, attrs, text) in &all {
        if name == "DataArray" {
            let components = attrs.get("NumberOfComponents").map_or(1, |c| c.parse().expect("components"));
            let values: Vec<f64> = text.split_whitespace().map(|v| v.parse().expect("a number")).collect();
            let key = attrs.get("Name").cloned().unwrap_or_default();
            assert!(vtu.arrays.insert((section.clone(), key), (components, values)).is_none(), "duplicate array");
        } else {
            section = name.clone();
        }
    }
    vtu
}

/// The (timestep, file) entries of a `.pvd`.
fn parse_pvd(path: &Path) -> Vec<(f64, PathBuf)> {
    let all = elements(path);
    assert_eq!(all[0].1["type"], "Collection");
    all.iter()
        .filter(|e| e.0 == "DataSet")
        .map(|e| (e.1["timestep"].parse().expect("timestep"), path.parent().expect("dir").join(&e.1["file"])))
        .collect()
}

/// Counts, ranges and attributes that any consistent file of `layers` layers and `cell_type` has.
fn check_structure(vtu: &Vtu, layers: usize, elements: usize, cell_type: u8) {
    let corners = if cell_type == VTK_QUAD { 4 } else { 8 };
    let (np, nc) = (vtu.points, vtu.cells);
    for (section, name, components, count) in [
        ("Points", "position", 3, np),
        ("PointData", "displacement", 3, np),
        ("PointData", "material_coordinates", 3, np),
        ("CellData", "layer", 1, nc),
        ("CellData", "element", 1, nc),
        ("CellData", "green_lagrange_strain", 6, nc),
        ("CellData", "green_lagrange_strain_local", 6, nc),
        ("CellData", "max_abs_principal_strain", 1, nc),
        ("CellData", "det_F", 1, nc),
        ("Cells", "connectivity", 1, corners * nc),
        ("Cells", "offsets", 1, nc),
        ("Cells", "types", 1, nc),
    ] {
        let (n, values) = vtu.array(section, name);
        assert_eq!((*n, values.len()), (components, components * count), "{section}/{name}");
        assert!(values.iter().all(|v| v.is_finite()), "{section}/{name} finite");
    }
    let connectivity = &vtu.array("Cells", "connectivity").1;
    assert!(connectivity.iter().all(|&i| i >= 0.0 && (i as usize) < np && i.fract() == 0.0));
    let offsets = &vtu.array("Cells", "offsets").1;
    assert!(offsets.iter().enumerate().all(|(i, &o)| o as usize == corners * (i + 1)), "offsets");
    assert!(vtu.array("Cells", "types").1.iter().all(|&t| t == f64::from(cell_type)));
    // every layer owns the same number of cells, every element id appears
    let layer = &vtu.array("CellData", "layer").1;
    for k in 0..layers {
        assert_eq!(layer.iter().filter(|&&l| l == k as f64).count(), nc / layers, "cells of layer {k}");
    }
    let element = &vtu.array("CellData", "element").1;
    for e in 0..elements {
        assert!(element.contains(&(e as f64)), "element {e}");
    }
    assert!(element.iter().all(|&e| (e as usize) < elements));
}

/// Index of the point at material coordinates `at`.
fn point_at(vtu: &Vtu, at: &[f64]) -> usize {
    (0..vtu.points)
        .find(|&i| {
            let m = vtu.tuple("PointData", "material_coordinates", i);
            (0..3).all(|c| (m[c] - at.get(c).copied().unwrap_or(0.0)).abs() < 1e-12)
        })
        .unwrap_or_else(|| panic!("no point at {at:?}"))
}

fn sandwich() -> Problem {
    let carbon =
        Material::orthotropic("carbon", [181e9, 10.3e9, 10.3e9], [0.28, 0.28, 0.4], [7.17e9, 7.17e9, 3.68e9], 1600.0);
    let foam = Material::svk("foam", 0.2e9, 0.3, 100.0);
    let mut problem = Problem::beam2d(0.5, 0.02, 8)
        .layer(0.002, carbon.clone())
        .layer(0.01, foam)
        .layer(0.002, carbon)
        .clamp(Boundary::XStart)
        .point_load([0.5, 0.0], [0.0, -20.0]);
    problem.body.connection = Connection::Type2;
    problem.body.continuity = Continuity::C0;
    problem
}

#[test]
fn static_files_parse_with_consistent_counts_and_values() {
    let problem = sandwich();
    let solution = solve(&problem).expect("solves");
    let dir = temp_dir("static");
    let files = solution.write_vtk(&dir).expect("written");
    let datasets = parse_pvd(&files.collection);
    assert_eq!(datasets.iter().map(|d| d.0).collect::<Vec<_>>(), [0.0, 1.0]);
    assert_eq!(datasets.iter().map(|d| d.1.clone()).collect::<Vec<_>>(), files.datasets);
    let (reference, solved) = (parse_vtu(&datasets[0].1), parse_vtu(&datasets[1].1));
    // 3 layers × (8·4 + 1) × 2 points, 3 × 32 quads
    assert_eq!((solved.points, solved.cells), (3 * 33 * 2, 3 * 32));
    check_structure(&reference, 3, 8, VTK_QUAD);
    check_structure(&solved, 3, 8, VTK_QUAD);
    assert!(reference.array("PointData", "displacement").1.iter().all(|&u| u == 0.0));
    assert!(reference.array("CellData", "green_lagrange_strain").1.iter().all(|e| e.abs() < 1e-13));
    // the probe's displacement, and points = reference + displacement (straight: reference = material point)
    for at in [[0.5, 0.007], [0.25, -0.005], [0.0, 0.005]] {
        let i = point_at(&solved, &at);
        let expected = solution.displacement_at(&at).expect("point");
        let u = solved.tuple("PointData", "displacement", i);
        assert!(
            (0..2).all(|c| (u[c] - expected[c]).abs() <= 1e-12 * expected[1].abs().max(1e-12)),
            "{u:?} {expected:?}"
        );
        let p = solved.tuple("Points", "position", i);
        assert!((0..2).all(|c| (p[c] - at[c] - u[c]).abs() < 1e-15), "{p:?}");
        assert_eq!((u[2], p[2]), (0.0, 0.0));
    }
    // the strain at every cell centre is the solution's Green–Lagrange strain there (an independent evaluation)
    let mesh = Mesh::new(&problem.body);
    assert_eq!(mesh.cells.len(), solved.cells);
    let scale = solved.array("CellData", "max_abs_principal_strain").1.iter().fold(0.0f64, |m, v| m.max(*v));
    assert!(scale > 1e-5, "the loaded state strains: {scale}");
    for (i, cell) in mesh.cells.iter().enumerate() {
        let e = solution.green_lagrange_strain_at(&cell.centre).expect("point");
        let vtk = solved.tuple("CellData", "green_lagrange_strain", i);
        for (a, b) in [(vtk[0], e[0][0]), (vtk[1], e[1][1]), (vtk[3], e[0][1]), (vtk[2], 0.0)] {
            assert!((a - b).abs() <= 1e-9 * scale, "cell {i}: {vtk:?} vs {e:?}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `e` with the homogeneous map `f` (dim × dim, row-major) applied to every nodal vector: the body's field is
/// linear in its nodal vectors, so the state is exactly r = F X (positions and gradients alike transform by F).
fn mapped(e0: &[f64], f: &[Vec<f64>]) -> Vec<f64> {
    let dim = f.len();
    e0.chunks(dim).flat_map(|v| (0..dim).map(move |i| (0..dim).map(|j| f[i][j] * v[j]).sum::<f64>())).collect()
}

/// E = ½(FᵀF − I) and det F of a 3 × 3 (planar: padded) map.
fn closed_form(f: &[Vec<f64>]) -> ([[f64; 3]; 3], f64) {
    let g = |i: usize, j: usize| f.get(i).and_then(|r| r.get(j)).copied().unwrap_or(if i == j { 1.0 } else { 0.0 });
    let e = std::array::from_fn(|a| {
        std::array::from_fn(|b| 0.5 * ((0..3).map(|k| g(k, a) * g(k, b)).sum::<f64>() - if a == b { 1.0 } else { 0.0 }))
    });
    let det = g(0, 0) * (g(1, 1) * g(2, 2) - g(1, 2) * g(2, 1)) - g(0, 1) * (g(1, 0) * g(2, 2) - g(1, 2) * g(2, 0))
        + g(0, 2) * (g(1, 0) * g(2, 1) - g(1, 1) * g(2, 0));
    (e, det)
}

/// A homogeneous deformation r = F X of a straight two-layer beam3d (closed form): every cell's
/// Green–Lagrange strain is ½(FᵀF − I), det F its determinant, the local-frame strain the same (straight:
/// the frame is the global one), and every point sits at F X.
#[test]
fn homogeneous_deformation_has_the_closed_form_strain() {
    let steel = Material::svk("steel", 2.1e11, 0.3, 7800.0);
    let problem = Problem::beam3d(1.0, 0.02, 3).layer(0.01, steel.clone()).layer(0.01, steel).clamp(Boundary::XStart);
    let (_, state) = laminate_ancf::runtime::run_with_state(&problem, "<homogeneous>").expect("state");
    let f = vec![vec![1.05, 0.02, -0.01], vec![0.01, 0.97, 0.03], vec![-0.02, 0.015, 1.02]];
    let e = mapped(&state.reference, &f);
    let writer = VtkWriter::new(&problem.body, state.field.clone(), e.len(), "<homogeneous>");
    let dir = temp_dir("homogeneous");
    let files = writer.write_series(&dir, "dynamic", &[(0.0, &state.reference), (1.0, &e)]).expect("written");
    let vtu = parse_vtu(&files.datasets[1]);
    check_structure(&vtu, 2, 3, VTK_HEXAHEDRON);
    let (expected, det) = closed_form(&f);
    let voigt = [expected[0][0], expected[1][1], expected[2][2], expected[0][1], expected[1][2], expected[0][2]];
    for i in 0..vtu.cells {
        for name in ["green_lagrange_strain", "green_lagrange_strain_local"] {
            let strain = vtu.tuple("CellData", name, i);
            assert!(
                strain.iter().zip(&voigt).all(|(a, b)| (a - b).abs() < 1e-13),
                "cell {i} {name}: {strain:?} vs {voigt:?}"
            );
        }
        assert!((vtu.tuple("CellData", "det_F", i)[0] - det).abs() < 1e-13);
    }
    for i in 0..vtu.points {
        let (x, p) = (vtu.tuple("PointData", "material_coordinates", i), vtu.tuple("Points", "position", i));
        for (c, row) in f.iter().enumerate() {
            let fx: f64 = (0..3).map(|j| row[j] * x[j]).sum();
            assert!((p[c] - fx).abs() < 1e-14, "point {i}: {p:?}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A curved beam stretched homogeneously along global x by λ (closed form): the global strain is
/// diag((λ² − 1)/2, 0) everywhere, the local-frame strain along the reference tangent at angle θ(s) = s/R is
/// cos²θ (λ² − 1)/2 (E_loc = R0ᵀ E R0): the local frame follows the arc.
#[test]
fn curved_local_strain_follows_the_tangent() {
    let radius = 0.5;
    let length = 0.5 * std::f64::consts::PI * radius;
    let steel = Material::svk("steel", 2.07e11, 0.0, 7800.0);
    let mut problem =
        Problem::beam2d(length, 0.01, 8).layer(0.005, steel.clone()).layer(0.005, steel).clamp(Boundary::XStart);
    problem.body.radius = Some(radius);
    let (_, state) = laminate_ancf::runtime::run_with_state(&problem, "<curved>").expect("state");
    let lambda = 1.1;
    let e = mapped(&state.reference, &[vec![lambda, 0.0], vec![0.0, 1.0]]);
    let writer = VtkWriter::new(&problem.body, state.field.clone(), e.len(), "<curved>");
    let dir = temp_dir("curved-local");
    let files = writer.write_series(&dir, "dynamic", &[(1.0, &e)]).expect("written");
    let vtu = parse_vtu(&files.datasets[0]);
    let e11 = 0.5 * (lambda * lambda - 1.0);
    let mesh = Mesh::new(&problem.body);
    for (i, cell) in mesh.cells.iter().enumerate() {
        let global = vtu.tuple("CellData", "green_lagrange_strain", i);
        assert!((global[0] - e11).abs() < 1e-12 && global[1..].iter().all(|v| v.abs() < 1e-12), "{global:?}");
        // the interpolated reference's tangent at the centre is the arc's s/R up to the cubic Hermite error of an
        // arc of θ_e = 0.2 rad per element (≈ 5e-4 rad here): 1e-3 relative
        let theta = cell.centre[0] / radius;
        let local = vtu.tuple("CellData", "green_lagrange_strain_local", i);
        assert!((local[0] - theta.cos().powi(2) * e11).abs() < 1e-3 * e11, "cell {i}: {local:?} at θ = {theta}");
        assert!((local[0] + local[1] - e11).abs() < 1e-12, "the trace is invariant: {local:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A curved two-layer beam: the reference points lie on their arcs (centre (0, R), radius R − y, up to the
/// element's section thinning |y| θ_e²/8 between the nodes, ARCHITECTURE.md §6), the reference
/// state has no strain (the reference gradients are the arc's, not the identity), and the solved tip
/// displacement is the solution's.
#[test]
fn curved_reference_points_lie_on_the_arc() {
    let radius = 0.5;
    let length = 0.5 * std::f64::consts::PI * radius;
    let steel = Material::svk("steel", 2.07e11, 0.0, 7800.0);
    let mut problem = Problem::beam2d(length, 0.01, 16)
        .layer(0.005, steel.clone())
        .layer(0.005, steel)
        .clamp(Boundary::XStart)
        .point_load([length, 0.0], [500.0, 0.0]);
    problem.body.radius = Some(radius);
    let solution = solve(&problem).expect("solves");
    let dir = temp_dir("curved");
    let files = solution.write_vtk(&dir).expect("written");
    let (reference, solved) = (parse_vtu(&files.datasets[0]), parse_vtu(&files.datasets[1]));
    check_structure(&solved, 2, 16, VTK_QUAD);
    for i in 0..reference.points {
        let p = reference.tuple("Points", "position", i);
        let y = reference.tuple("PointData", "material_coordinates", i)[1];
        let r = p[0].hypot(p[1] - radius);
        let theta = length / radius / 16.0;
        let bound = y.abs() * theta * theta / 8.0 + 1e-6 * radius;
        assert!((r - (radius - y)).abs() < bound, "point {i}: r = {r}, y = {y}");
        if (i % 65) % 4 == 0 && y.abs() < 1e-15 {
            // a node on the reference line: exactly on the arc
            assert!((r - radius).abs() < 1e-12, "node {i}: r = {r}");
        }
    }
    let strain0 = reference.array("CellData", "green_lagrange_strain").1.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(strain0 < 1e-12, "reference strain {strain0}");
    let tip = solution.displacement_at(&[length, 0.0]).expect("tip");
    let u = solved.tuple("PointData", "displacement", point_at(&solved, &[length, 0.0]));
    assert!((u[0] - tip[0]).abs() < 1e-12 && (u[1] - tip[1]).abs() < 1e-12, "{u:?} vs {tip:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn modes_are_datasets_scaled_to_the_stated_amplitude() {
    let steel = Material::svk("steel", 2.1e11, 0.3, 7800.0);
    let mut problem =
        Problem::plate(0.4, 0.2, [4, 2]).layer(0.002, steel.clone()).layer(0.002, steel).clamp(Boundary::XStart);
    problem.analysis.kind = AnalysisKind::Modal;
    problem.analysis.modes = 3;
    let solution: Solution = solve(&problem).expect("solves");
    let dir = temp_dir("modal");
    let files = solution.write_vtk(&dir).expect("written");
    assert_eq!(files.collection, dir.join("modal.pvd"));
    let datasets = parse_pvd(&files.collection);
    assert_eq!(datasets.iter().map(|d| d.0).collect::<Vec<_>>(), [1.0, 2.0, 3.0]);
    for (k, (_, path)) in datasets.iter().enumerate() {
        assert_eq!(path, &dir.join(format!("modal_{:04}.vtu", k + 1)));
        let vtu = parse_vtu(path);
        // 2 layers × (4·4 + 1)(2·4 + 1) × 2 points, 2 × 8 · 16 hexahedra
        assert_eq!((vtu.points, vtu.cells), (2 * 17 * 9 * 2, 2 * 8 * 16));
        check_structure(&vtu, 2, 8, VTK_HEXAHEDRON);
        assert_eq!(vtu.array("FieldData", "mode").1, [(k + 1) as f64]);
        assert_eq!(vtu.array("FieldData", "frequency_hz").1, [solution.frequencies_hz()[k]]);
        let largest = (0..vtu.points)
            .map(|i| vtu.tuple("PointData", "displacement", i).iter().map(|u| u * u).sum::<f64>().sqrt())
            .fold(0.0f64, f64::max);
        assert!((largest - 0.04).abs() < 1e-12, "mode {}: largest displacement {largest} = 0.1 × 0.4 m", k + 1);
        // the drawn displacement is the mode shape's, scaled
        let corner = [0.4, 0.2, 0.0];
        let shape = solution.mode_displacement_at(k, &corner).expect("point").expect("mode");
        let u = vtu.tuple("PointData", "displacement", point_at(&vtu, &corner));
        let scale = u[2] / shape[2];
        assert!((0..3).all(|c| (u[c] - scale * shape[c]).abs() < 1e-9 * largest), "{u:?} vs {shape:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The entry point of a time series (a dynamic run hands its (time, raw coordinates) states).
#[test]
fn a_series_of_states_is_one_collection() {
    let problem = sandwich();
    let solution = solve(&problem).expect("solves");
    let (e0, e1) = (solution.reference_coordinates(), solution.coordinates());
    let states: Vec<(f64, Vec<f64>)> = (0..=10)
        .map(|i| {
            let t = 0.01 * i as f64;
            (t, e0.iter().zip(e1).map(|(a, b)| a + (b - a) * (i as f64 / 10.0)).collect())
        })
        .collect();
    let field = laminate_ancf::runtime::run_with_state(&problem, "<series>").expect("state").1.field;
    let writer = VtkWriter::new(&problem.body, field, e0.len(), "<series>");
    let dir = temp_dir("series");
    let refs: Vec<(f64, &[f64])> = states.iter().map(|(t, e)| (*t, e.as_slice())).collect();
    let files = writer.write_series(&dir, "dynamic", &refs).expect("written");
    let datasets = parse_pvd(&files.collection);
    assert_eq!(datasets.len(), 11);
    assert_eq!(datasets[10], (0.1, dir.join("dynamic_0010.vtu")));
    // the last state is the solved one
    let last = parse_vtu(&datasets[10].1);
    let tip = solution.displacement_at(&[0.5, 0.007]).expect("tip");
    let u = last.tuple("PointData", "displacement", point_at(&last, &[0.5, 0.007]));
    assert!((u[1] - tip[1]).abs() < 1e-12 * tip[1].abs(), "{u:?} vs {tip:?}");
    assert_eq!(last.array("FieldData", "TIME").1, [0.1]);
    // a bad stem is refused, naming the key
    let err = writer.write_series(&dir, "../escape", &refs).expect_err("refused").to_string();
    assert!(err.contains("output.vtk"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `output.vtk` naming a file, or a directory under a file: a clear error naming the key and the path, before
/// the solve; a relative directory in a scene file is relative to the scene's directory.
#[test]
fn output_directory_errors_and_scene_relative_paths() {
    let dir = temp_dir("errors");
    std::fs::create_dir_all(&dir).expect("dir");
    let file = dir.join("a_file");
    std::fs::write(&file, "x").expect("file");
    for target in [file.clone(), file.join("below")] {
        let mut problem = sandwich();
        problem.output.vtk = Some(target.clone());
        let err = laminate_ancf::run_scene(&problem, "s.toml").expect_err("refused").to_string();
        assert!(err.contains("`output.vtk`") && err.contains(&target.display().to_string()), "{err}");
    }
    assert_eq!(std::fs::read_to_string(&file).expect("file"), "x", "the file in the way is untouched");
    // a scene file with vtk = "out": written next to the scene, listed in the notices
    let scene = dir.join("scene.toml");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cantilever.toml")).expect("scene");
    std::fs::write(&scene, format!("{text}\n[output]\nvtk = \"out\"\n")).expect("write scene");
    let problem = laminate_ancf::scene::load_file(&scene).expect("loads");
    assert_eq!(problem.output.vtk, Some(dir.join("out")));
    let report = laminate_ancf::run_scene(&problem, "scene.toml").expect("runs");
    assert!(dir.join("out/static.pvd").is_file() && dir.join("out/static_0001.vtu").is_file());
    assert!(report.notices.iter().any(|n| n.contains("static.pvd")), "{:?}", report.notices);
    // an empty path and an unknown key in [output] are scene errors naming the key
    let err = laminate_ancf::scene::load_str(&format!("{text}\n[output]\nvtk = \"\"\n"), "s.toml").expect_err("empty");
    assert!(err.to_string().contains("output.vtk"), "{err}");
    let err = laminate_ancf::scene::load_str(&format!("{text}\n[output]\nvtu = \"x\"\n"), "s.toml").expect_err("key");
    assert!(err.to_string().contains("vtu"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Same input, same bytes.
#[test]
fn files_are_deterministic() {
    let solution = solve(&sandwich()).expect("solves");
    let (a, b) = (temp_dir("det-a"), temp_dir("det-b"));
    let (fa, fb) = (solution.write_vtk(&a).expect("a"), solution.write_vtk(&b).expect("b"));
    for (x, y) in fa.datasets.iter().zip(&fb.datasets).chain([(&fa.collection, &fb.collection)]) {
        assert_eq!(std::fs::read(x).expect("x"), std::fs::read(y).expect("y"), "{}", x.display());
    }
    let _ = (std::fs::remove_dir_all(&a), std::fs::remove_dir_all(&b));
}

/// A dynamic run writes one dataset per output time into `dynamic.pvd` (timestep = the output time), and the
/// displacement in each dataset at the tip is the run's probe history there (the same state, sampled by the
/// writer). Reference: the solution's own time history, to 1e-12 of the largest tip displacement.
#[test]
fn a_dynamic_run_writes_its_output_times_as_one_collection() {
    let problem = Problem::beam2d(1.0, 0.02, 4)
        .layer(0.01, Material::svk("steel", 2.1e11, 0.0, 7800.0))
        .clamp(Boundary::XStart)
        .point_load([1.0, 0.0], [0.0, -1.0])
        .probe("tip", [1.0, 0.0])
        .dynamic(2e-3, 1e-4)
        .output_every(5);
    let solution = solve(&problem).expect("solves");
    let dir = temp_dir("dynamic");
    let files = solution.write_vtk(&dir).expect("written");
    assert_eq!(files.collection, dir.join("dynamic.pvd"));
    let datasets = parse_pvd(&files.collection);
    let times = solution.times();
    assert!(times.len() >= 3, "{times:?}");
    assert_eq!(datasets.iter().map(|d| d.0).collect::<Vec<_>>(), times);
    // the top fibre at the tip (the writer's points lie on the layer faces)
    let history = solution.displacement_history_at(&[1.0, 0.005]).expect("tip");
    let scale = history.iter().fold(0.0f64, |m, u| m.max(u[1].abs()));
    assert!(scale > 0.0, "the load moves the tip");
    for ((_, path), u) in datasets.iter().zip(&history) {
        let vtu = parse_vtu(path);
        check_structure(&vtu, 1, 4, VTK_QUAD);
        let v = vtu.tuple("PointData", "displacement", point_at(&vtu, &[1.0, 0.005]));
        assert!((0..2).all(|c| (v[c] - u[c]).abs() <= 1e-12 * scale), "{v:?} vs {u:?}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
