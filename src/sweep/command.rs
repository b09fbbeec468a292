//! The whole command: run a grid (or one shard of it) into a directory, and merge shards. Files in `DIR`:
//! `sweep.csv`, `stability.svg`, `pareto.svg` for a whole grid; `sweep.shard-I-of-N.csv` and its
//! `sweep.shard-I-of-N.json` (scene, grid size, reference) for shard I (0-based) of N, which
//! [`merge`] joins into the three whole-grid files.

use std::path::{Path, PathBuf};

use serde_json::{Value, json};

use super::grid::Grid;
use super::reference::{Reference, Target};
use super::run::{columns, run_point};
use super::table::{self, Columns, Row, Status};
use super::{pareto, stability};
use crate::Error;
use crate::scene::{clip, quoted};

/// `--shard I/N`: the grid points whose index ≡ I (mod N), 0 ≤ I < N.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// I, 0-based.
    pub index: usize,
    /// N ≥ 1.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("--shard {s:?}: expected I/N with 0 ≤ I < N (e.g. 0/4 … 3/4)");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// `sweep.shard-I-of-N.csv`.
    pub fn csv_name(self) -> String {
        format!("sweep.shard-{}-of-{}.csv", self.index, self.count)
    }

    fn meta_name(self) -> String {
        format!("sweep.shard-{}-of-{}.json", self.index, self.count)
    }
}

/// What a sweep (or a merge) produced.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Rows written.
    pub points: usize,
    /// Rows per status: converged, flagged, failed.
    pub converged: usize,
    /// Flagged rows.
    pub flagged: usize,
    /// Failed rows.
    pub failed: usize,
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// Runs the grid's points (those of `shard`, or all) `repeats` times each into `out` (created if missing),
/// calling `progress` after each point. A whole grid writes `sweep.csv` and the charts; a shard its CSV (with
/// `error` unless the reference is the grid's finest point, which only the merge knows) and its description.
pub fn run(
    grid: &Grid,
    out: &Path,
    repeats: usize,
    shard: Option<Shard>,
    progress: &mut dyn FnMut(&Row),
) -> Result<Summary, Error> {
    if out.exists() && !out.is_dir() {
        let source = std::io::Error::other("exists and is not a directory (--out names the directory of the results)");
        return Err(Error::Io { path: out.display().to_string(), source });
    }
    std::fs::create_dir_all(out).map_err(|source| Error::Io { path: out.display().to_string(), source })?;
    let columns = columns(grid);
    let mut rows = Vec::new();
    for index in (0..grid.len()).filter(|i| shard.is_none_or(|s| i % s.count == s.index)) {
        let row = run_point(grid, &columns, index, repeats.max(1));
        progress(&row);
        rows.push(row);
    }
    match shard {
        None => finish(out, grid.file(), &columns, rows, grid.reference()),
        Some(s) => {
            if let Some(r) = grid.reference() {
                r.apply(&columns, &mut rows, false);
            }
            let csv = out.join(s.csv_name());
            table::write(&csv, &columns, &rows)?;
            let meta = out.join(s.meta_name());
            let value = json!({
                "scene": grid.file(),
                "points": grid.len(),
                "shard": s.index,
                "shards": s.count,
                "reference": grid.reference().map(reference_json),
            });
            write_text(&meta, &(value.to_string() + "\n"))?;
            Ok(summary(&rows, vec![csv, meta]))
        }
    }
}

/// Joins the shard CSVs of `dir` (every `sweep.shard-I-of-N.csv` of one N, all N present, of the same grid)
/// into `sweep.csv` in grid order, fills `error`, and draws the charts.
pub fn merge(dir: &Path) -> Result<Summary, Error> {
    let bad = |message: String| Error::Io {
        path: dir.display().to_string(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidData, message),
    };
    let entries = std::fs::read_dir(dir).map_err(|source| Error::Io { path: dir.display().to_string(), source })?;
    let mut shards: Vec<Shard> = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|source| Error::Io { path: dir.display().to_string(), source })?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let parsed = name
            .strip_prefix("sweep.shard-")
            .and_then(|rest| rest.strip_suffix(".csv"))
            .and_then(|rest| rest.replacen("-of-", "/", 1).parse::<Shard>().ok());
        if let Some(s) = parsed {
            shards.push(s);
        }
    }
    let Some(count) = shards.first().map(|s| s.count) else {
        return Err(bad("no shard files sweep.shard-I-of-N.csv to merge".into()));
    };
    if let Some(other) = shards.iter().find(|s| s.count != count) {
        return Err(bad(format!("shards of different splits: {} and {}", shards[0].csv_name(), other.csv_name())));
    }
    let mut all_columns: Option<Columns> = None;
    let mut meta: Option<Value> = None;
    let mut rows = Vec::new();
    for index in 0..count {
        let s = Shard { index, count };
        if !shards.contains(&s) {
            return Err(bad(format!("shard {index} of {count} is missing ({})", s.csv_name())));
        }
        let meta_path = dir.join(s.meta_name());
        let text = crate::scene::read_file(&meta_path)?;
        let mut m: Value = serde_json::from_str(&text).map_err(|e| bad(format!("{}: {e}", s.meta_name())))?;
        if let Value::Object(map) = &mut m {
            map.remove("shard");
        }
        match &meta {
            Some(first) if *first != m => {
                return Err(bad(format!(
                    "{} describes another grid than {}",
                    s.meta_name(),
                    Shard { index: 0, count }.meta_name()
                )));
            }
            _ => meta = Some(m),
        }
        let (columns, shard_rows) = table::read(&dir.join(s.csv_name()))?;
        match &all_columns {
            Some(c) if *c != columns => return Err(bad(format!("{} has other columns than shard 0", s.csv_name()))),
            _ => all_columns = Some(columns),
        }
        rows.extend(shard_rows);
    }
    let (Some(columns), Some(meta)) = (all_columns, meta) else {
        return Err(bad("no shard to merge".into()));
    };
    rows.sort_by_key(|r| r.index);
    // `points` comes from a file: compared, never used to size an allocation.
    let Some(points) = meta["points"].as_u64() else {
        return Err(bad(format!("{}: points: expected a whole number", Shard { index: 0, count }.meta_name())));
    };
    if let Some((i, r)) = rows.iter().enumerate().find(|(i, r)| r.index != *i) {
        let what = if r.index < i { format!("row {} is repeated", r.index) } else { format!("row {i} is missing") };
        return Err(bad(format!("the shards do not hold the grid's {points} points once each: {what}")));
    }
    if rows.len() as u64 != points {
        return Err(bad(format!("the shards hold {} rows, not the grid's {points} points once each", rows.len())));
    }
    let reference = reference_from_json(&meta["reference"], &columns)
        .map_err(|m| bad(format!("{}: {m}", Shard { index: 0, count }.meta_name())))?;
    let scene = meta["scene"].as_str().unwrap_or("sweep").to_owned();
    finish(dir, &scene, &columns, rows, reference.as_ref())
}

/// Fills `error`, writes `sweep.csv` and draws both charts.
fn finish(
    out: &Path,
    scene: &str,
    columns: &Columns,
    mut rows: Vec<Row>,
    reference: Option<&Reference>,
) -> Result<Summary, Error> {
    if let Some(r) = reference {
        r.apply(columns, &mut rows, true);
    }
    let csv = out.join("sweep.csv");
    table::write(&csv, columns, &rows)?;
    let map = out.join("stability.svg");
    stability::draw(&map, &format!("Stability map: {scene}"), columns, &rows)?;
    let chart = out.join("pareto.svg");
    pareto::draw(&chart, &format!("Error against solve time: {scene}"), columns, &rows)?;
    Ok(summary(&rows, vec![csv, map, chart]))
}

fn summary(rows: &[Row], files: Vec<PathBuf>) -> Summary {
    let count = |s: Status| rows.iter().filter(|r| r.status == s).count();
    Summary {
        points: rows.len(),
        converged: count(Status::Converged),
        flagged: count(Status::Flagged),
        failed: count(Status::Failed),
        files,
    }
}

fn reference_json(r: &Reference) -> Value {
    match &r.target {
        Target::Displacement(d) => json!({ "probe": r.probe, "displacement": d }),
        Target::Finest => json!({ "probe": r.probe, "finest": true }),
    }
}

/// The reference of a shard's meta file, checked against the table it is applied to (the file may have been
/// edited): `null` is none; otherwise a probe with component columns in the table and either `finest = true` or
/// a displacement of one finite number per component, not all zero (the error is relative to it).
fn reference_from_json(v: &Value, columns: &Columns) -> Result<Option<Reference>, String> {
    if v.is_null() {
        return Ok(None);
    }
    let Some(probe) = v["probe"].as_str() else {
        return Err(format!("reference.probe: expected a probe name, got {}", clip(&v["probe"].to_string())));
    };
    let components = columns.probe_components(probe).len();
    if components == 0 {
        return Err(format!("reference.probe: the table has no columns of probe {}", quoted(probe)));
    }
    let target = match (&v["displacement"], v["finest"].as_bool()) {
        (Value::Null, Some(true)) => Target::Finest,
        (Value::Array(d), None) => {
            let d: Vec<f64> =
                d.iter().map(Value::as_f64).collect::<Option<_>>().ok_or("reference.displacement: expected numbers")?;
            if d.len() != components {
                return Err(format!(
                    "reference.displacement: {} components for probe {probe:?}'s {components}",
                    d.len()
                ));
            }
            if d.iter().any(|x| !x.is_finite()) || d.iter().all(|x| *x == 0.0) {
                return Err("reference.displacement: must be finite and not zero (the error is relative to it)".into());
            }
            Target::Displacement(d)
        }
        _ => return Err("reference: expected a displacement = [...] or finest = true".into()),
    };
    Ok(Some(Reference { probe: probe.to_owned(), target }))
}

fn write_text(path: &Path, text: &str) -> Result<(), Error> {
    std::fs::write(path, text).map_err(|source| Error::Io { path: path.display().to_string(), source })
}
