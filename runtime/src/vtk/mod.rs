//! VTK output: deformed states and mode shapes as VTK XML UnstructuredGrid files (`.vtu`) with a ParaView
//! collection (`.pvd`) for series, every layer its own cells with its layer and element id and the
//! Green–Lagrange strain as cell data — so ParaView shows the laminate.
//!
//! One concept per file: the visualisation [`Mesh`] of a body (layers × elements × sub-cells along the element
//! axes), the [`Sample`] of one state on it (positions, displacements, cell strains from the displacement
//! field), the `.vtu` text ([`vtu`]), the `.pvd` text ([`pvd`]) and the [`VtkWriter`] that writes a static run
//! (reference and solved state), a modal run (one dataset per mode) or any time series
//! ([`VtkWriter::write_series`], the entry point of a dynamic run) into a directory. The scene asks for it with
//! `[output] vtk = "DIR"`; see docs/output.md for the fields and how to open the files in ParaView.

mod mesh;
pub mod pvd;
mod sample;
pub mod vtu;
mod writer;

pub use mesh::{Cell, Mesh, PLATE_FINE_LIMIT, SUBDIVISIONS, VTK_HEXAHEDRON, VTK_QUAD};
pub use sample::{Sample, Sampler, Symmetric};
pub use writer::{KEY, MODE_AMPLITUDE, VtkFiles, VtkWriter, prepare_directory};
