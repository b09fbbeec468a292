//! Reading a scene: TOML text → [`Scene`] (schema errors with line and column) → validation.

use std::path::Path;

use super::schema::Scene;
use super::validate::validate;
use crate::error::Error;

/// Parses and validates a scene from TOML text. `file` names the source in error messages.
///
/// Syntax and schema errors (bad TOML, unknown keys, wrong types, missing keys) are [`Error::SceneSyntax`] with
/// line and column; out-of-range or inconsistent values are [`Error::SceneValue`] with the dotted key path.
pub fn load_str(text: &str, file: &str) -> Result<Scene, Error> {
    let scene: Scene = toml::from_str(text)
        .map_err(|e| Error::SceneSyntax { file: file.to_owned(), message: syntax_message(text, &e) })?;
    validate(&scene, file)?;
    Ok(scene)
}

/// Reads, parses and validates a scene file (see [`load_str`]); the path as given names it in errors.
pub fn load_file(path: &Path) -> Result<Scene, Error> {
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
