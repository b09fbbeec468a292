//! `[output]`: files a run writes besides its report.

use std::path::PathBuf;

/// `[output]`: files written besides the report (default: none). The command line
/// ([`crate::run_scene`]) writes them; [`crate::run`] and the library's `solve` never write files (call the
/// writer yourself, e.g. the facade's `Solution::write_vtk`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Output {
    /// `vtk`: a directory to write the VTK files into (`.vtu` datasets and a `.pvd` collection, see
    /// [`crate::vtk`]); created if missing. A relative path in a scene read by [`crate::scene::load_file`] is
    /// relative to the scene file's directory (from [`crate::scene::load_str`]: to the working directory).
    pub vtk: Option<PathBuf>,
}
