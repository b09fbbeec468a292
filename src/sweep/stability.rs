//! `stability.svg`: the grid as a map of cells, one column per model (integration × continuity × connection ×
//! kernel, as far as they vary), one row per refinement (elements × sublayers × material values), coloured by
//! status and labelled with the error.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::layout::{Layout, distinct, error_label};
use super::table::{Columns, Row, Status};
use crate::Error;

/// Cell fill of a status (also the legend's swatch colour).
pub fn colour(status: Status) -> RGBColor {
    match status {
        Status::Converged => RGBColor(0xA5, 0xD6, 0xA7),
        Status::Flagged => RGBColor(0xFF, 0xE0, 0x82),
        Status::Failed => RGBColor(0xEF, 0x9A, 0x9A),
    }
}

const CELL_H: u32 = 26;
const TOP: u32 = 64;
const LEGEND: u32 = 72;
const CHAR_W: u32 = 7;

/// Draws the map of `rows` to `path`; `title` heads it.
pub fn draw(path: &Path, title: &str, columns: &Columns, rows: &[Row]) -> Result<(), Error> {
    let layout = Layout::new(columns, rows);
    let models = distinct(rows, |r| layout.model(r));
    let refinements = distinct(rows, |r| layout.refinement(r));
    let chars = |v: &[String]| v.iter().map(|s| s.chars().count()).max().unwrap_or(0) as u32;
    let left = 24 + CHAR_W * chars(&refinements).max(8);
    let cell_w = (CHAR_W * chars(&models) + 16).max(96);
    let width = (left + cell_w * models.len() as u32 + 24).max(420);
    let height = TOP + CELL_H * refinements.len() as u32 + LEGEND;
    let io = |e: String| Error::Io { path: path.display().to_string(), source: std::io::Error::other(e) };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        let e = |x: DrawingAreaErrorKind<_>| io(x.to_string());
        root.fill(&WHITE).map_err(e)?;
        let font =
            |size: u32, h: HPos| ("sans-serif", size).into_font().into_text_style(&root).pos(Pos::new(h, VPos::Center));
        root.draw(&Text::new(title.to_owned(), (12, 16), font(16, HPos::Left))).map_err(e)?;
        for (j, m) in models.iter().enumerate() {
            let x = (left + cell_w * j as u32 + cell_w / 2) as i32;
            root.draw(&Text::new(m.clone(), (x, (TOP - 14) as i32), font(13, HPos::Center))).map_err(e)?;
        }
        for (i, r) in refinements.iter().enumerate() {
            let y = (TOP + CELL_H * i as u32 + CELL_H / 2) as i32;
            root.draw(&Text::new(r.clone(), ((left - 10) as i32, y), font(13, HPos::Right))).map_err(e)?;
        }
        for row in rows {
            let (Some(j), Some(i)) = (
                models.iter().position(|m| *m == layout.model(row)),
                refinements.iter().position(|r| *r == layout.refinement(row)),
            ) else {
                continue;
            };
            let x0 = (left + cell_w * j as u32) as i32;
            let y0 = (TOP + CELL_H * i as u32) as i32;
            let corners = [(x0, y0), (x0 + cell_w as i32, y0 + CELL_H as i32)];
            root.draw(&Rectangle::new(corners, colour(row.status).filled())).map_err(e)?;
            root.draw(&Rectangle::new(corners, WHITE.stroke_width(2))).map_err(e)?;
            let label = match (row.status, row.error) {
                (Status::Failed, _) => "failed".to_owned(),
                (Status::Flagged, Some(err)) => format!("{} !", error_label(err)),
                (_, Some(err)) => error_label(err),
                (s, None) => s.name().to_owned(),
            };
            let centre = (x0 + cell_w as i32 / 2, y0 + CELL_H as i32 / 2);
            root.draw(&Text::new(label, centre, font(12, HPos::Center))).map_err(e)?;
        }
        let mut y = (TOP + CELL_H * refinements.len() as u32 + 18) as i32;
        let x = 16;
        for (status, text) in [
            (Status::Converged, "converged (label: error vs reference)"),
            (Status::Flagged, "flagged: converged but UNRELIABLE (!)"),
            (Status::Failed, "failed (refused or no convergence)"),
        ] {
            root.draw(&Circle::new((x + 6, y), 6, colour(status).filled())).map_err(e)?;
            root.draw(&Text::new(text, (x + 18, y), font(12, HPos::Left))).map_err(e)?;
            y += 18;
        }
        root.present().map_err(e)?;
    }
    std::fs::write(path, svg).map_err(|source| Error::Io { path: path.display().to_string(), source })
}
