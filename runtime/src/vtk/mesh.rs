//! The visualisation mesh of a laminated body: every layer its own block of cells over a grid of material
//! points, each element subdivided along its axis (plates: along both in-plane axes) so that the cubic
//! deformed shape shows.
//!
//! Material coordinates are the problem's ([x, y] for beam2d, [x, y, z] otherwise; curved bodies: the arc
//! length first). Per layer the points form a structured grid over the axes (a, b, c):
//!
//! | body   | a                      | b                      | c                        | cell               |
//! |--------|------------------------|------------------------|--------------------------|--------------------|
//! | beam2d | x: N·s + 1 points      | y: the layer's bounds  | —                        | quad (VTK 9)       |
//! | beam3d | x: N·s + 1 points      | y: the layer's bounds  | z: ±width/2              | hexahedron (VTK 12)|
//! | plate  | x: nx·s + 1 points     | y: ny·s + 1 points     | z: the layer's bounds    | hexahedron (VTK 12)|
//!
//! s = [`Mesh::subdivisions`]. The field of every element is linear through a layer's thickness (and a beam's
//! width), so one cell through the thickness is exact; along the element axis it is cubic, and s sub-cells
//! show it. Points on an element boundary are shared by the neighbouring elements of a layer (the field is
//! continuous there); points on a layer interface are repeated in each layer (its cells stay its own). Cells
//! are ordered layer by layer, then c, b, a; points likewise.

use crate::problem::{Body, BodyKind, Elements};

/// Sub-cells per element edge along the element axes (plates: per in-plane axis).
pub const SUBDIVISIONS: usize = 4;

/// Plates with more elements than this get 2 sub-cells per edge (and above 4× this, 1), to keep files small.
pub const PLATE_FINE_LIMIT: usize = 1024;

/// VTK cell type of a quadrilateral.
pub const VTK_QUAD: u8 = 9;

/// VTK cell type of a hexahedron.
pub const VTK_HEXAHEDRON: u8 = 12;

/// One cell of the mesh: its corner points, its element and layer, the material point at its centre and, per
/// material axis, the interval on which the field is one polynomial (the element span along x, plates also
/// y; the layer along the stacking axis; beam3d's width along z).
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// Corner point indices in VTK order (quad: 4 counter-clockwise; hexahedron: the c = bottom face, then the
    /// top face).
    pub corners: Vec<usize>,
    /// Element index as the body numbers its cells (beams: along x; plates: i + nx·j).
    pub element: usize,
    /// Layer index (bottom 0).
    pub layer: usize,
    /// Material coordinates of the cell centre.
    pub centre: Vec<f64>,
    /// Per material axis, the interval containing `centre` on which the field is one polynomial.
    pub spans: Vec<(f64, f64)>,
}

/// The visualisation mesh (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    /// Material coordinates of every point (2 or 3 entries, as the problem's points).
    pub points: Vec<Vec<f64>>,
    /// Every cell, layer by layer.
    pub cells: Vec<Cell>,
    /// VTK cell type of every cell ([`VTK_QUAD`] or [`VTK_HEXAHEDRON`]).
    pub cell_type: u8,
    /// Sub-cells per element edge.
    pub subdivisions: usize,
}

/// `n` equal intervals of [a, b]: `n + 1` values, the ends exact.
fn divide(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|i| if i == n { b } else { a + (b - a) * i as f64 / n as f64 }).collect()
}

impl Mesh {
    /// The mesh of `body` (module documentation).
    pub fn new(body: &Body) -> Self {
        let (nx, ny) = match body.elements {
            Elements::Count(n) => (n.max(1), 1),
            Elements::Grid([nx, ny]) => (nx.max(1), ny.max(1)),
        };
        let s = match body.kind {
            BodyKind::Plate if nx * ny > 4 * PLATE_FINE_LIMIT => 1,
            BodyKind::Plate if nx * ny > PLATE_FINE_LIMIT => 2,
            _ => SUBDIVISIONS,
        };
        let interfaces = body.layup.interfaces();
        let (lx, ly) = (body.length / nx as f64, body.width / ny as f64);
        let xs = divide(0.0, body.length, nx * s);
        let ys = divide(0.0, body.width, ny * s);
        let half_width = 0.5 * body.width;
        let mut mesh = Mesh {
            points: Vec::new(),
            cells: Vec::new(),
            cell_type: if body.kind.dimension() == 2 { VTK_QUAD } else { VTK_HEXAHEDRON },
            subdivisions: s,
        };
        // element index and span of sub-cell i along an in-plane axis of element size `size`, n elements
        let element_of = |i: usize, n: usize, size: f64| {
            let e = (i / s).min(n - 1);
            (e, (e as f64 * size, (e + 1) as f64 * size))
        };
        for (layer, bounds) in interfaces.windows(2).enumerate() {
            let thickness = (bounds[0], bounds[1]);
            let stack = vec![bounds[0], bounds[1]];
            // the grid's axes (a, b, c) in material coordinates, and how an (a, b, c) triple orders them
            let (a, b, c): (&[f64], Vec<f64>, Vec<f64>) = match body.kind {
                BodyKind::Beam2d | BodyKind::Beam2d3q => (&xs, stack, vec![0.0]),
                BodyKind::Beam3d | BodyKind::Beam3d3q => (&xs, stack, vec![-half_width, half_width]),
                BodyKind::Plate => (&xs, ys.clone(), stack),
            };
            let offset = mesh.points.len();
            for &vc in &c {
                for &vb in &b {
                    for &va in a {
                        mesh.points.push(match body.kind {
                            BodyKind::Beam2d | BodyKind::Beam2d3q => vec![va, vb],
                            _ => vec![va, vb, vc],
                        });
                    }
                }
            }
            let (na, nb) = (a.len(), b.len());
            let index = |i: usize, j: usize, k: usize| offset + i + na * (j + nb * k);
            let cells_c = c.len().saturating_sub(1).max(1);
            for k in 0..cells_c {
                for j in 0..nb - 1 {
                    for i in 0..na - 1 {
                        let corners = match body.kind {
                            BodyKind::Beam2d | BodyKind::Beam2d3q => {
                                vec![index(i, j, 0), index(i + 1, j, 0), index(i + 1, j + 1, 0), index(i, j + 1, 0)]
                            }
                            _ => vec![
                                index(i, j, k),
                                index(i + 1, j, k),
                                index(i + 1, j + 1, k),
                                index(i, j + 1, k),
                                index(i, j, k + 1),
                                index(i + 1, j, k + 1),
                                index(i + 1, j + 1, k + 1),
                                index(i, j + 1, k + 1),
                            ],
                        };
                        let centre_of = |v: &[f64], m: usize| 0.5 * (v[m] + v[m + 1]);
                        let (ex, span_x) = element_of(i, nx, lx);
                        let (element, centre, spans) = match body.kind {
                            BodyKind::Beam2d | BodyKind::Beam2d3q => {
                                (ex, vec![centre_of(a, i), centre_of(&b, j)], vec![span_x, thickness])
                            }
                            BodyKind::Beam3d | BodyKind::Beam3d3q => (
                                ex,
                                vec![centre_of(a, i), centre_of(&b, j), centre_of(&c, k)],
                                vec![span_x, thickness, (-half_width, half_width)],
                            ),
                            BodyKind::Plate => {
                                let (ey, span_y) = element_of(j, ny, ly);
                                (
                                    ex + nx * ey,
                                    vec![centre_of(a, i), centre_of(&b, j), centre_of(&c, k)],
                                    vec![span_x, span_y, thickness],
                                )
                            }
                        };
                        mesh.cells.push(Cell { corners, element, layer, centre, spans });
                    }
                }
            }
        }
        mesh
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::{Layer, Layup, Material};

    fn layup(layers: usize) -> Layup {
        let steel = Material::svk("steel", 2.0e11, 0.3, 7800.0);
        Layup { layers: (0..layers).map(|_| Layer::new(0.01, steel.clone())).collect() }
    }

    #[test]
    fn counts_and_corners() {
        // beam2d, 3 elements, 2 layers: per layer (3·4 + 1) × 2 points and 12 quads
        let body = Body::new(BodyKind::Beam2d, 1.0, 0.1, Elements::Count(3), layup(2));
        let mesh = Mesh::new(&body);
        assert_eq!((mesh.points.len(), mesh.cells.len(), mesh.cell_type), (2 * 13 * 2, 2 * 12, VTK_QUAD));
        assert_eq!(mesh.cells[0].corners, vec![0, 1, 14, 13]);
        assert_eq!((mesh.cells[12].layer, mesh.cells[12].element), (1, 0));
        assert_eq!(mesh.cells[11].element, 2);
        // the top layer spans y ∈ [0, 0.01]
        assert_eq!(mesh.cells[12].spans[1], (0.0, 0.01));
        // plate 2 × 3 elements, 1 layer: (8 + 1)(12 + 1) × 2 points, 8 · 12 hexahedra; the element ids run i + 2 j
        let body = Body::new(BodyKind::Plate, 2.0, 3.0, Elements::Grid([2, 3]), layup(1));
        let mesh = Mesh::new(&body);
        assert_eq!((mesh.points.len(), mesh.cells.len()), (9 * 13 * 2, 96));
        let last = mesh.cells.last().expect("cells");
        assert_eq!((last.element, last.spans[0], last.spans[1]), (5, (1.0, 2.0), (2.0, 3.0)));
        // every hexahedron is right-handed in material coordinates: (p1 − p0) × (p3 − p0) · (p4 − p0) > 0
        for body in [
            Body::new(BodyKind::Plate, 2.0, 3.0, Elements::Grid([2, 3]), layup(3)),
            Body::new(BodyKind::Beam3d, 2.0, 0.1, Elements::Count(2), layup(3)),
        ] {
            let mesh = Mesh::new(&body);
            for cell in &mesh.cells {
                let p = |i: usize| &mesh.points[cell.corners[i]];
                let d = |i: usize| [p(i)[0] - p(0)[0], p(i)[1] - p(0)[1], p(i)[2] - p(0)[2]];
                let (u, v, w) = (d(1), d(3), d(4));
                let triple = (u[1] * v[2] - u[2] * v[1]) * w[0]
                    + (u[2] * v[0] - u[0] * v[2]) * w[1]
                    + (u[0] * v[1] - u[1] * v[0]) * w[2];
                assert!(triple > 0.0, "{cell:?}");
            }
        }
    }
}
