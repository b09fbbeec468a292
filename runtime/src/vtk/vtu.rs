//! One state as a VTK XML UnstructuredGrid (`.vtu`, ASCII): the mesh's cells at the state's current
//! positions, with
//!
//! - point data `displacement` (u = r − r0, 3 components) and `material_coordinates` (the problem's material
//!   point of each point, padded to 3: find a probe's point by it);
//! - cell data `layer` and `element` (Int32), `green_lagrange_strain` and `green_lagrange_strain_local`
//!   (6-component symmetric tensors XX, YY, ZZ, XY, YZ, XZ — ParaView's order), `max_abs_principal_strain` and
//!   `det_F` (see `super::sample`);
//! - field data: `TIME` (ParaView's name for a dataset's time) and any extra values (a mode's frequency).
//!
//! Numbers are written in Rust's shortest round-trip exponent form (`1.5e-3`), so a reader gets the f64 back
//! exactly; the text depends only on the data (deterministic).

use std::fmt::Write;

use super::mesh::Mesh;
use super::sample::Sample;

/// `<DataArray>` of f64 values with `components` components per tuple.
fn float_array(out: &mut String, name: &str, components: usize, values: impl Iterator<Item = f64>) {
    let _ = write!(
        out,
        "        <DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"{components}\" format=\"ascii\">"
    );
    for (i, v) in values.enumerate() {
        out.push(if i % (3 * components.max(1)) == 0 { '\n' } else { ' ' });
        let _ = write!(out, "{v:e}");
    }
    out.push_str("\n        </DataArray>\n");
}

/// `<DataArray>` of integers of VTK type `ty` (one component).
fn integer_array(out: &mut String, ty: &str, name: &str, values: impl Iterator<Item = i64>) {
    let _ = write!(out, "        <DataArray type=\"{ty}\" Name=\"{name}\" format=\"ascii\">");
    for (i, v) in values.enumerate() {
        out.push(if i % 16 == 0 { '\n' } else { ' ' });
        let _ = write!(out, "{v}");
    }
    out.push_str("\n        </DataArray>\n");
}

/// The `.vtu` text of `sample` on `mesh` at `time`, with extra field data `extra` (name, value).
pub fn render(mesh: &Mesh, sample: &Sample, time: f64, extra: &[(&str, f64)]) -> String {
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\"?>\n");
    out.push_str("<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
    out.push_str("  <UnstructuredGrid>\n    <FieldData>\n");
    for (name, value) in std::iter::once(("TIME", time)).chain(extra.iter().copied()) {
        let _ = writeln!(
            out,
            "      <DataArray type=\"Float64\" Name=\"{name}\" NumberOfTuples=\"1\" format=\"ascii\">{value:e}</DataArray>"
        );
    }
    out.push_str("    </FieldData>\n");
    let _ =
        writeln!(out, "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">", mesh.points.len(), mesh.cells.len());
    out.push_str("      <PointData Vectors=\"displacement\">\n");
    float_array(&mut out, "displacement", 3, sample.displacements.iter().flatten().copied());
    let material = mesh.points.iter().flat_map(|p| (0..3).map(|i| p.get(i).copied().unwrap_or(0.0)));
    float_array(&mut out, "material_coordinates", 3, material);
    out.push_str("      </PointData>\n");
    out.push_str("      <CellData Scalars=\"layer\" Tensors=\"green_lagrange_strain\">\n");
    integer_array(&mut out, "Int32", "layer", mesh.cells.iter().map(|c| c.layer as i64));
    integer_array(&mut out, "Int32", "element", mesh.cells.iter().map(|c| c.element as i64));
    float_array(&mut out, "green_lagrange_strain", 6, sample.strain.iter().flatten().copied());
    float_array(&mut out, "green_lagrange_strain_local", 6, sample.strain_local.iter().flatten().copied());
    float_array(&mut out, "max_abs_principal_strain", 1, sample.max_principal.iter().copied());
    float_array(&mut out, "det_F", 1, sample.det_f.iter().copied());
    out.push_str("      </CellData>\n      <Points>\n");
    float_array(&mut out, "position", 3, sample.positions.iter().flatten().copied());
    out.push_str("      </Points>\n      <Cells>\n");
    integer_array(
        &mut out,
        "Int64",
        "connectivity",
        mesh.cells.iter().flat_map(|c| c.corners.iter().map(|&i| i as i64)),
    );
    let mut end = 0i64;
    integer_array(
        &mut out,
        "Int64",
        "offsets",
        mesh.cells.iter().map(|c| {
            end += c.corners.len() as i64;
            end
        }),
    );
    integer_array(&mut out, "UInt8", "types", mesh.cells.iter().map(|_| i64::from(mesh.cell_type)));
    out.push_str("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
    out
}
