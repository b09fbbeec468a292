//! `pareto.svg`: error against solve time (log–log) of every converged point with a positive error, each
//! labelled by its model, and the Pareto front — the points no other point beats in both time and error —
//! marked by a line and highlighted (ringed) points. Flagged and failed points are not drawn: their numbers
//! are not to be trusted; the reference point itself (error 0) has no place on a log axis.

use std::path::Path;

use plotters::prelude::*;

use super::layout::Layout;
use super::table::{Columns, Row, Status};
use crate::Error;

/// Colour of the plain points.
pub const POINT: RGBColor = RGBColor(0x1F, 0x77, 0xB4);
/// Colour of the front (line and rings).
pub const FRONT: RGBColor = RGBColor(0xD6, 0x27, 0x28);

/// Relative difference below which two errors are the same (round-off between equivalent kernels).
pub const SAME_ERROR: f64 = 1e-9;

/// The rows drawn: converged, with a positive finite error and time.
pub fn drawn(rows: &[Row]) -> Vec<&Row> {
    rows.iter()
        .filter(|r| r.status == Status::Converged)
        .filter(|r| r.error.is_some_and(|e| e > 0.0 && e.is_finite()) && r.time_s.is_some_and(|t| t > 0.0))
        .collect()
}

/// The Pareto front of `points` (time, error): sorted by time, each point whose error is below every faster
/// point's (ties in time: the smaller error). Errors within [`SAME_ERROR`] of each other count as equal, so a
/// slower point with the same answer up to round-off (the generic kernel next to the generated one) is not on
/// the front.
pub fn front(points: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| points[a].0.total_cmp(&points[b].0).then(points[a].1.total_cmp(&points[b].1)));
    let mut best = f64::INFINITY;
    let mut out = Vec::new();
    for i in order {
        if points[i].1 < best * (1.0 - SAME_ERROR) {
            best = points[i].1;
            out.push(i);
        }
    }
    out
}

/// Draws the chart of `rows` to `path`; `title` heads it.
pub fn draw(path: &Path, title: &str, columns: &Columns, rows: &[Row]) -> Result<(), Error> {
    let layout = Layout::new(columns, rows);
    let drawn = drawn(rows);
    let points: Vec<(f64, f64)> = drawn.iter().map(|r| (r.time_s.unwrap_or(1.0), r.error.unwrap_or(1.0))).collect();
    let front = front(&points);
    let io = |e: String| Error::Io { path: path.display().to_string(), source: std::io::Error::other(e) };
    let mut svg = String::new();
    {
        let whole = SVGBackend::with_string(&mut svg, (960, 660)).into_drawing_area();
        let e = |x: DrawingAreaErrorKind<_>| io(x.to_string());
        whole.fill(&WHITE).map_err(e)?;
        let (root, foot) = whole.split_vertically(630);
        let span = |v: &mut dyn Iterator<Item = f64>| {
            let (lo, hi) = v.fold((f64::INFINITY, 0.0f64), |(lo, hi), x| (lo.min(x), hi.max(x)));
            if lo.is_finite() { (lo / 1.6, hi * 1.6) } else { (1e-3, 1.0) }
        };
        let (t0, t1) = span(&mut points.iter().map(|p| p.0));
        let (e0, e1) = span(&mut points.iter().map(|p| p.1));
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(72)
            .build_cartesian_2d((t0..t1).log_scale(), (e0..e1).log_scale())
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("solve time, s (best of the repeats)")
            .y_desc("relative error of the reference probe")
            .x_label_formatter(&|x| format!("{x:.0e}"))
            .y_label_formatter(&|y| format!("{y:.0e}"))
            .draw()
            .map_err(e)?;
        if points.is_empty() {
            let note = "no converged point with an error to chart (no reference, or none converged)";
            root.draw(&Text::new(note, (120, 300), ("sans-serif", 14))).map_err(e)?;
        }
        let line: Vec<(f64, f64)> = front.iter().map(|&i| points[i]).collect();
        chart.draw_series(LineSeries::new(line, FRONT.stroke_width(2))).map_err(e)?;
        let font = ("sans-serif", 11).into_font();
        chart
            .draw_series(drawn.iter().zip(&points).map(|(row, &p)| {
                EmptyElement::at(p)
                    + Circle::new((0, 0), 4, POINT.filled())
                    + Text::new(layout.full(row), (7, -12), font.clone())
            }))
            .map_err(e)?;
        chart.draw_series(front.iter().map(|&i| Circle::new(points[i], 8, FRONT.stroke_width(2)))).map_err(e)?;
        foot.draw(&Text::new(
            "blue: converged points; red line and rings: the Pareto front (no other point is both faster and more accurate)",
            (90, 8),
            ("sans-serif", 12),
        ))
        .map_err(e)?;
        whole.present().map_err(e)?;
    }
    std::fs::write(path, svg).map_err(|source| Error::Io { path: path.display().to_string(), source })
}
