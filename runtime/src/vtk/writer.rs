//! Writing states of a solved body into a directory: one `.vtu` per state and a `.pvd` collection listing them
//! (ParaView opens the collection as a time series).
//!
//! File names are deterministic: `STEM_NNNN.vtu` (the index zero-padded to at least 4 digits) and `STEM.pvd`,
//! STEM = `static` (two datasets: the reference state at timestep 0 and the solved state at timestep 1, the
//! full load), `modal` (mode k at timestep k, k = 1, 2, …) or the caller's (a dynamic run: one dataset per
//! output time). Each file is written to a temporary file in the directory and renamed into place, the
//! collection last: a `.pvd` exists only when every dataset it lists is complete, and a failure removes its
//! temporary file and is an error naming `output.vtk` and the path — never a silently truncated file.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::mesh::Mesh;
use super::sample::Sampler;
use super::{pvd, vtu};
use crate::error::{Result, value_error};
use crate::pipeline::DisplacementField;
use crate::problem::{AnalysisKind, Body, BodyKind};

/// The scene key errors of the VTK output name.
pub const KEY: &str = "output.vtk";

/// A mode shape is drawn with its largest point displacement equal to this fraction of the body's largest
/// in-plane size (beams: the length; plates: the larger of length and width).
pub const MODE_AMPLITUDE: f64 = 0.1;

/// The files one write produced.
#[derive(Clone, Debug, PartialEq)]
pub struct VtkFiles {
    /// The `.pvd` collection.
    pub collection: PathBuf,
    /// The `.vtu` datasets, in the collection's order.
    pub datasets: Vec<PathBuf>,
}

/// One dataset to write: its timestep, raw coordinates and extra field data.
struct Entry<'a> {
    time: f64,
    coordinates: std::borrow::Cow<'a, [f64]>,
    extra: Vec<(&'static str, f64)>,
}

/// The VTK writer of one body: its [`Mesh`], displacement field and the scene (`source`) its errors name.
pub struct VtkWriter {
    sampler: Sampler,
    source: String,
    amplitude: f64,
}

impl std::fmt::Debug for VtkWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("VtkWriter").field("source", &self.source).finish_non_exhaustive()
    }
}

/// Checks that `dir` can take the VTK files before a run starts: creates it (and its parents) if missing,
/// refuses a path that is a file, and tries a write. Errors name [`KEY`] and the path; `source` is the scene.
pub fn prepare_directory(dir: &Path, source: &str) -> Result<()> {
    let fail = |what: String| value_error(source, KEY, format!("{}: {what}", dir.display()));
    if dir.exists() && !dir.is_dir() {
        return Err(fail("is a file, not a directory: name a directory to write the VTK files into".into()));
    }
    fs::create_dir_all(dir).map_err(|e| fail(format!("cannot create the directory: {e}")))?;
    let probe = dir.join(format!(".ancf-vtk-check.{}", std::process::id()));
    let written = fs::File::options().write(true).create_new(true).open(&probe).and_then(|mut f| f.write_all(b"ok"));
    let _ = fs::remove_file(&probe);
    written.map_err(|e| fail(format!("the directory is not writable: {e}")))
}

impl VtkWriter {
    /// The writer of `body` with displacement field `field` over raw coordinate vectors of length `n_coords`;
    /// `source` (a scene file name) is named in errors.
    pub fn new(body: &Body, field: DisplacementField, n_coords: usize, source: &str) -> Self {
        let size = match body.kind {
            BodyKind::Plate => body.length.max(body.width),
            BodyKind::Beam2d | BodyKind::Beam2d3q | BodyKind::Beam3d | BodyKind::Beam3d3q => body.length,
        };
        VtkWriter {
            sampler: Sampler::new(Mesh::new(body), field, n_coords),
            source: source.to_owned(),
            amplitude: MODE_AMPLITUDE * size,
        }
    }

    /// The mesh the files show.
    pub fn mesh(&self) -> &Mesh {
        &self.sampler.mesh
    }

    /// A static run: the reference state `reference` (timestep 0) and the solved state `solved` (timestep 1).
    pub fn write_static(&self, dir: &Path, reference: &[f64], solved: &[f64]) -> Result<VtkFiles> {
        let entries = vec![
            Entry { time: 0.0, coordinates: reference.into(), extra: Vec::new() },
            Entry { time: 1.0, coordinates: solved.into(), extra: Vec::new() },
        ];
        self.write(dir, "static", 0, entries)
    }

    /// A modal run: mode k (1-based, timestep k) drawn as the state `base + a φ_k` (`base` the reference, or the
    /// static equilibrium of a pre-stressed analysis; φ_k the raw mode shape), a scaled so that the largest
    /// point displacement of the mode is [`MODE_AMPLITUDE`] × the body's size. Field data: `mode`,
    /// `frequency_hz`, `amplitude` (that largest displacement, m).
    pub fn write_modes(
        &self,
        dir: &Path,
        base: &[f64],
        shapes: &[Vec<f64>],
        frequencies_hz: &[f64],
    ) -> Result<VtkFiles> {
        let at_base = self.sampler.displacements(base);
        let mut entries = Vec::with_capacity(shapes.len());
        for (k, shape) in shapes.iter().enumerate() {
            // the field is linear in e: the mode's own displacement is u(base + φ) − u(base)
            let shifted: Vec<f64> = base.iter().zip(shape).map(|(a, b)| a + b).collect();
            let largest = self
                .sampler
                .displacements(&shifted)
                .iter()
                .zip(&at_base)
                .map(|(u, u0)| ((u[0] - u0[0]).powi(2) + (u[1] - u0[1]).powi(2) + (u[2] - u0[2]).powi(2)).sqrt())
                .fold(0.0f64, f64::max);
            let scale = if largest > 0.0 { self.amplitude / largest } else { 0.0 };
            let displayed: Vec<f64> = base.iter().zip(shape).map(|(a, b)| a + scale * b).collect();
            let frequency = frequencies_hz.get(k).copied().unwrap_or(f64::NAN);
            entries.push(Entry {
                time: (k + 1) as f64,
                coordinates: displayed.into(),
                extra: vec![("mode", (k + 1) as f64), ("frequency_hz", frequency), ("amplitude", self.amplitude)],
            });
        }
        self.write(dir, "modal", 1, entries)
    }

    /// A time series (a dynamic run): one dataset per `(time, raw coordinates)` state, in order, files
    /// `STEM_0000.vtu`, … and `STEM.pvd`. `stem` is letters, digits, `_` and `-` only.
    pub fn write_series(&self, dir: &Path, stem: &str, states: &[(f64, &[f64])]) -> Result<VtkFiles> {
        let entries =
            states.iter().map(|&(time, e)| Entry { time, coordinates: e.into(), extra: Vec::new() }).collect();
        self.write(dir, stem, 0, entries)
    }

    /// The files of a solved run of analysis `kind`: static → [`VtkWriter::write_static`] (`reference`,
    /// `coordinates`), modal → [`VtkWriter::write_modes`] about `coordinates` (the reference, or the pre-stressed
    /// equilibrium), dynamic → [`VtkWriter::write_series`] of `time_states` (time, raw coordinates at every
    /// output step) as `dynamic.pvd`.
    pub fn write_run(
        &self,
        dir: &Path,
        kind: AnalysisKind,
        reference: &[f64],
        coordinates: &[f64],
        mode_shapes: &[Vec<f64>],
        frequencies_hz: &[f64],
        time_states: &[(f64, Vec<f64>)],
    ) -> Result<VtkFiles> {
        match kind {
            AnalysisKind::Static => self.write_static(dir, reference, coordinates),
            AnalysisKind::Modal => self.write_modes(dir, coordinates, mode_shapes, frequencies_hz),
            AnalysisKind::Dynamic => {
                let states: Vec<(f64, &[f64])> = time_states.iter().map(|(t, e)| (*t, &e[..])).collect();
                self.write_series(dir, "dynamic", &states)
            }
        }
    }

    fn write(&self, dir: &Path, stem: &str, first: usize, entries: Vec<Entry<'_>>) -> Result<VtkFiles> {
        let fail = |path: &Path, what: String| value_error(&self.source, KEY, format!("{}: {what}", path.display()));
        if stem.is_empty() || !stem.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
            return Err(fail(dir, format!("the file stem {stem:?} must be letters, digits, '_' or '-'")));
        }
        prepare_directory(dir, &self.source)?;
        let last = first + entries.len().saturating_sub(1);
        let width = last.to_string().len().max(4);
        let mut listed = Vec::with_capacity(entries.len());
        let mut datasets = Vec::with_capacity(entries.len());
        for (i, entry) in entries.iter().enumerate() {
            let name = format!("{stem}_{:0width$}.vtu", first + i);
            let sample = self.sampler.sample(&entry.coordinates);
            let text = vtu::render(&self.sampler.mesh, &sample, entry.time, &entry.extra);
            let path = dir.join(&name);
            write_atomic(&path, text.as_bytes()).map_err(|e| fail(&path, format!("cannot write: {e}")))?;
            listed.push((entry.time, name));
            datasets.push(path);
        }
        let collection = dir.join(format!("{stem}.pvd"));
        write_atomic(&collection, pvd::render(&listed).as_bytes())
            .map_err(|e| fail(&collection, format!("cannot write: {e}")))?;
        Ok(VtkFiles { collection, datasets })
    }
}

/// Writes `bytes` to `path` through a temporary file in the same directory renamed into place (removed again
/// on failure): `path` holds the old file or the whole new one, never a part.
fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let temp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let written = (|| {
        let mut file = fs::File::create(&temp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        drop(file);
        fs::rename(&temp, path)
    })();
    if written.is_err() {
        let _ = fs::remove_file(&temp);
    }
    written
}
