//! Reading a scene: TOML text → [`Scene`] (schema errors with line and column) → [`lower`] → [`Problem`].

use std::path::Path;

use super::lower::lower;
use super::schema::Scene;
use crate::error::Error;
use crate::problem::Problem;

/// Parses a scene from TOML text without lowering it: syntax and schema errors (bad TOML, unknown keys, wrong
/// types, missing keys) are [`Error::SceneSyntax`] with line and column. `file` names the source in errors.
pub fn parse_str(text: &str, file: &str) -> Result<Scene, Error> {
    toml::from_str(text).map_err(|e| Error::SceneSyntax { file: file.to_owned(), message: syntax_message(text, &e) })
}

/// Parses a scene from TOML text and lowers it into a validated [`Problem`]. `file` names the source in error
/// messages.
///
/// Syntax and schema errors are [`Error::SceneSyntax`] with line and column ([`parse_str`]); out-of-range or
/// inconsistent values are [`Error::SceneValue`] with the dotted key path ([`lower`]).
pub fn load_str(text: &str, file: &str) -> Result<Problem, Error> {
    lower(&parse_str(text, file)?, file)
}

/// Reads, parses and lowers a scene file (see [`load_str`]); the path as given names it in errors.
pub fn load_file(path: &Path) -> Result<Problem, Error> {
    let text =
        std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.display().to_string(), source })?;
    load_str(&text, &path.display().to_string())
}

/// "line L, column C: message" followed by the offending line with a caret under the span.
fn syntax_message(text: &str, e: &toml::de::Error) -> String {
    let message = e.message().trim_end();
    let Some(span) = e.span() else {
        return message.to_owned();
    };
    let start = floor_char_boundary(text, span.start.min(text.len()));
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    let line_no = text[..start].matches('\n').count() + 1;
    let column = text[line_start..start].chars().count() + 1;
    let line = text[line_start..line_end].trim_end_matches('\r');
    let width = text[start..floor_char_boundary(text, span.end.min(line_end).max(start))].chars().count().max(1);
    let gutter = line_no.to_string().len();
    format!(
        "line {line_no}, column {column}: {message}\n{:gutter$} |\n{line_no} | {line}\n{:gutter$} | {}{}",
        "",
        "",
        " ".repeat(column - 1),
        "^".repeat(width)
    )
}

fn floor_char_boundary(text: &str, mut i: usize) -> usize {
    while i > 0 && !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}
