//! `sweep.csv`: one row per grid point, in grid order. Columns (docs/sweep.md):
//!
//! `index`, the choices (`elements`, `sublayers`, `integration`, `continuity`, `connection`, `kernel`, then
//! `materials.NAME.KEY` per material axis), `layers`, `status`, `zero_energy_modes`, `tangent_condition`, the
//! probe components (`PROBE.ux`, `PROBE.uy`(, `PROBE.uz`) per probe), `error`, `dofs`, `newton_iterations`,
//! `time_s`, `threads`, `kernel_used`, `message`. An unknown value is an empty cell; numbers are written so they
//! read back exactly (`{:e}`), and the csv crate quotes cells with commas, quotes or line breaks.

use std::path::Path;

use crate::Error;

/// What became of a grid point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Converged, and the diagnostics raise nothing.
    Converged,
    /// Converged, but the result is marked unreliable (zero-energy modes, an UNRELIABLE notice).
    Flagged,
    /// The problem was refused or the solve failed (the error text is in `message`).
    Failed,
}

impl Status {
    /// `"converged"`, `"flagged"`, `"failed"`.
    pub fn name(self) -> &'static str {
        match self {
            Status::Converged => "converged",
            Status::Flagged => "flagged",
            Status::Failed => "failed",
        }
    }

    fn from_name(name: &str) -> Option<Status> {
        [Status::Converged, Status::Flagged, Status::Failed].into_iter().find(|s| s.name() == name)
    }
}

/// The variable columns of a sweep table: the choice columns and the probes.
#[derive(Clone, Debug, PartialEq)]
pub struct Columns {
    /// Choice column names, in order.
    pub choices: Vec<String>,
    /// Probe component column names (`tip.ux`, …), in order.
    pub probes: Vec<String>,
}

impl Columns {
    /// The whole header.
    pub fn header(&self) -> Vec<String> {
        let mut h = vec!["index".to_owned()];
        h.extend(self.choices.iter().cloned());
        h.extend(["layers", "status", "zero_energy_modes", "tangent_condition"].map(String::from));
        h.extend(self.probes.iter().cloned());
        h.extend(
            ["error", "dofs", "newton_iterations", "time_s", "threads", "kernel_used", "message"].map(String::from),
        );
        h
    }

    /// Positions in [`Columns::probes`] of the components of probe `name`.
    pub fn probe_components(&self, name: &str) -> Vec<usize> {
        let prefix = format!("{name}.");
        (0..self.probes.len())
            .filter(|&i| self.probes[i].strip_prefix(&prefix).is_some_and(|c| COMPONENTS.contains(&c)))
            .collect()
    }

    /// Probe component column names for probes `names` in a body of `dim` components.
    pub fn probe_names<'a>(names: impl IntoIterator<Item = &'a str>, dim: usize) -> Vec<String> {
        names.into_iter().flat_map(|n| COMPONENTS[..dim].iter().map(move |c| format!("{n}.{c}"))).collect()
    }
}

const COMPONENTS: [&str; 3] = ["ux", "uy", "uz"];

/// One grid point's row.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The point's index in grid order (0-based).
    pub index: usize,
    /// The choice cells, in [`Columns::choices`] order.
    pub choices: Vec<String>,
    /// Layers of the point's body (after the sublayer split).
    pub layers: Option<usize>,
    /// Converged, flagged or failed.
    pub status: Status,
    /// Zero-energy modes at the reference state beyond the free rigid-body modes.
    pub zero_energy_modes: Option<usize>,
    /// Condition estimate of the reduced tangent at the last converged state.
    pub tangent_condition: Option<f64>,
    /// Probe displacement components, in [`Columns::probes`] order.
    pub probes: Vec<Option<f64>>,
    /// The reference probe's relative displacement error.
    pub error: Option<f64>,
    /// Independent coordinates after constraint elimination.
    pub dofs: Option<usize>,
    /// Newton iterations over all load steps.
    pub newton_iterations: Option<usize>,
    /// Best wall time of the static solve over the repeats (`timing.total_s`), s.
    pub time_s: Option<f64>,
    /// Threads the element assembly used.
    pub threads: Option<usize>,
    /// `generated` or `generic`.
    pub kernel_used: String,
    /// Failed: the error; flagged: the notices that flag it.
    pub message: String,
}

impl Row {
    fn cells(&self) -> Vec<String> {
        let n = |v: Option<usize>| v.map(|x| x.to_string()).unwrap_or_default();
        let f = |v: Option<f64>| v.map(|x| format!("{x:e}")).unwrap_or_default();
        let mut c = vec![self.index.to_string()];
        c.extend(self.choices.iter().cloned());
        c.extend([n(self.layers), self.status.name().to_owned(), n(self.zero_energy_modes), f(self.tangent_condition)]);
        c.extend(self.probes.iter().map(|&p| f(p)));
        c.extend([
            f(self.error),
            n(self.dofs),
            n(self.newton_iterations),
            f(self.time_s),
            n(self.threads),
            self.kernel_used.clone(),
            self.message.clone(),
        ]);
        c
    }
}

/// The CSV text of `rows` under `columns`.
pub fn to_csv(columns: &Columns, rows: &[Row]) -> Result<String, Error> {
    let io = |e: csv::Error| Error::Io { path: "sweep.csv".into(), source: std::io::Error::other(e.to_string()) };
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(columns.header()).map_err(io)?;
    for row in rows {
        w.write_record(row.cells()).map_err(io)?;
    }
    let bytes = w.into_inner().map_err(|e| io(e.into_error().into()))?;
    String::from_utf8(bytes).map_err(|e| Error::Io { path: "sweep.csv".into(), source: std::io::Error::other(e) })
}

/// Writes `rows` to `path`.
pub fn write(path: &Path, columns: &Columns, rows: &[Row]) -> Result<(), Error> {
    let text = to_csv(columns, rows)?;
    std::fs::write(path, text).map_err(|source| Error::Io { path: path.display().to_string(), source })
}

/// Reads a sweep CSV written by [`write()`]: its columns and rows. A missing column or a cell that does not
/// parse is an error naming the file, the record and the column.
pub fn read(path: &Path) -> Result<(Columns, Vec<Row>), Error> {
    let file = path.display().to_string();
    let bad = |message: String| Error::Io {
        path: file.clone(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidData, message),
    };
    let mut r = csv::Reader::from_path(path).map_err(|e| bad(e.to_string()))?;
    let header: Vec<String> = r.headers().map_err(|e| bad(e.to_string()))?.iter().map(String::from).collect();
    let at = |name: &str| header.iter().position(|h| h == name).ok_or_else(|| bad(format!("no column {name:?}")));
    let (layers, tangent, error) = (at("layers")?, at("tangent_condition")?, at("error")?);
    if header.first().map(String::as_str) != Some("index") || !(layers < tangent && tangent < error) {
        return Err(bad("not a sweep table (the columns are out of order)".into()));
    }
    let columns = Columns { choices: header[1..layers].to_vec(), probes: header[tangent + 1..error].to_vec() };
    if columns.header() != header {
        return Err(bad("not a sweep table (unexpected columns)".into()));
    }
    let mut rows = Vec::new();
    for (k, record) in r.records().enumerate() {
        let record = record.map_err(|e| bad(e.to_string()))?;
        let cell = |i: usize| record.get(i).unwrap_or("");
        let parse_err = |i: usize| bad(format!("record {}: column {:?}: cannot read {:?}", k + 1, header[i], cell(i)));
        let n = |i: usize| -> Result<Option<usize>, Error> {
            if cell(i).is_empty() { Ok(None) } else { cell(i).parse().map(Some).map_err(|_| parse_err(i)) }
        };
        let f = |i: usize| -> Result<Option<f64>, Error> {
            if cell(i).is_empty() { Ok(None) } else { cell(i).parse().map(Some).map_err(|_| parse_err(i)) }
        };
        // A probe value, an error or a time a sweep wrote is finite (a failed point leaves the cell empty).
        let finite = |i: usize| -> Result<Option<f64>, Error> {
            match f(i)? {
                Some(v) if !v.is_finite() => Err(parse_err(i)),
                v => Ok(v),
            }
        };
        let probes = (tangent + 1..error).map(finite).collect::<Result<Vec<_>, _>>()?;
        rows.push(Row {
            index: n(0)?.ok_or_else(|| parse_err(0))?,
            choices: (1..layers).map(|i| cell(i).to_owned()).collect(),
            layers: n(layers)?,
            status: Status::from_name(cell(layers + 1)).ok_or_else(|| parse_err(layers + 1))?,
            zero_energy_modes: n(layers + 2)?,
            tangent_condition: f(tangent)?,
            probes,
            error: finite(error)?,
            dofs: n(error + 1)?,
            newton_iterations: n(error + 2)?,
            time_s: finite(error + 3)?,
            threads: n(error + 4)?,
            kernel_used: cell(error + 5).to_owned(),
            message: cell(error + 6).to_owned(),
        });
    }
    Ok((columns, rows))
}
