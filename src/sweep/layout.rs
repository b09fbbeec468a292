//! How the charts name grid points: the choice columns split into the model (integration, continuity,
//! connection, kernel) and the refinement (elements, sublayers, material values), each labelled by the
//! columns that vary over the table.

use super::table::{Columns, Row};

/// Choice columns that select the model rather than refine it.
const MODEL_COLUMNS: [&str; 4] = ["integration", "continuity", "connection", "kernel"];

/// The varying columns of a table, split into model and refinement columns (positions in the choices).
pub struct Layout {
    model: Vec<usize>,
    refinement: Vec<usize>,
    names: Vec<String>,
}

impl Layout {
    /// The layout of `rows` under `columns`: a column varies if two rows differ in it.
    pub fn new(columns: &Columns, rows: &[Row]) -> Layout {
        let varies = |i: usize| rows.iter().any(|r| r.choices[i] != rows[0].choices[i]);
        let (mut model, mut refinement) = (Vec::new(), Vec::new());
        for (i, name) in columns.choices.iter().enumerate() {
            if rows.is_empty() || !varies(i) {
                continue;
            }
            if MODEL_COLUMNS.contains(&name.as_str()) { model.push(i) } else { refinement.push(i) }
        }
        Layout { model, refinement, names: columns.choices.clone() }
    }

    /// The row's model label (its varying model choices; all model choices if none varies).
    pub fn model(&self, row: &Row) -> String {
        if self.model.is_empty() {
            let all: Vec<usize> =
                (0..self.names.len()).filter(|&i| MODEL_COLUMNS.contains(&self.names[i].as_str())).collect();
            return self.label(row, &all);
        }
        self.label(row, &self.model)
    }

    /// The row's refinement label (its varying refinement choices; `"scene"` if none varies).
    pub fn refinement(&self, row: &Row) -> String {
        if self.refinement.is_empty() { "scene".to_owned() } else { self.label(row, &self.refinement) }
    }

    /// Model and refinement label together (the Pareto chart's point label).
    pub fn full(&self, row: &Row) -> String {
        let mut parts = vec![self.model(row)];
        if !self.refinement.is_empty() {
            parts.push(self.refinement(row));
        }
        parts.join(", ")
    }

    fn label(&self, row: &Row, which: &[usize]) -> String {
        let parts: Vec<String> = which
            .iter()
            .map(|&i| {
                let v = &row.choices[i];
                match self.names[i].as_str() {
                    "elements" => format!("{v} el"),
                    "sublayers" => format!("{v} sub"),
                    "integration" | "continuity" | "connection" | "kernel" => v.clone(),
                    name => format!("{}={v}", name.rsplit('.').next().unwrap_or(name)),
                }
            })
            .collect();
        parts.join(" ")
    }
}

/// The distinct values of `key` over `rows`, in order of first appearance.
pub fn distinct(rows: &[Row], key: impl Fn(&Row) -> String) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for r in rows {
        let k = key(r);
        if !out.contains(&k) {
            out.push(k);
        }
    }
    out
}

/// An error as a short label: a percentage from 1% up, else the number (`3.2e-4`).
pub fn error_label(e: f64) -> String {
    if e >= 0.01 { format!("{:.1}%", 100.0 * e) } else { format!("{e:.1e}") }
}
