//! Reading a scene: TOML text → [`Scene`] (schema errors with line and column) → [`lower`] → [`Problem`].

use std::path::Path;

use super::lower::lower;
use super::schema::Scene;
use crate::error::Error;
use crate::problem::Problem;
use crate::problem::checks::clip;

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

/// Reads, parses and lowers a scene file (see [`load_str`]); the path as given names it in errors. A relative
/// `output.vtk` is taken relative to the scene file's directory.
pub fn load_file(path: &Path) -> Result<Problem, Error> {
    let text = read_file(path)?;
    let mut problem = load_str(&text, &path.display().to_string())?;
    if let (Some(dir), Some(scene_dir)) = (&problem.output.vtk, path.parent())
        && dir.is_relative()
    {
        problem.output.vtk = Some(scene_dir.join(dir));
    }
    Ok(problem)
}

/// The largest scene (or sweep meta) file read, bytes: 64 MiB, thousands of times any real scene, so that a
/// path to `/dev/zero` or a runaway generated file is an error instead of exhausting the memory.
pub const MAX_SCENE_BYTES: u64 = 64 * 1024 * 1024;

/// Reads a text file of at most [`MAX_SCENE_BYTES`]: an error naming the path if it cannot be read, is not
/// UTF-8 or is larger.
pub fn read_file(path: &Path) -> Result<String, Error> {
    use std::io::Read;
    let io = |source| Error::Io { path: path.display().to_string(), source };
    let mut text = String::new();
    std::fs::File::open(path).and_then(|f| f.take(MAX_SCENE_BYTES + 1).read_to_string(&mut text)).map_err(io)?;
    if text.len() as u64 > MAX_SCENE_BYTES {
        return Err(io(std::io::Error::other(format!(
            "larger than {} MiB: not a scene file",
            MAX_SCENE_BYTES / (1024 * 1024)
        ))));
    }
    Ok(text)
}

/// Widest part of the offending line echoed under a syntax error, in characters (a longer line is shown as a
/// window around the error with `…` at the cut ends).
const LINE_WINDOW: usize = 100;

/// Characters of the line shown before the error's column when the line is cut.
const LINE_LEAD: usize = 30;

/// "line L, column C: message" followed by the offending line with a caret under the span. The parser's message
/// is put in the scene's terms ([`in_scene_terms`]) and every echoed piece is bounded: a huge single-line scene
/// gives a message of a few hundred characters, not one of its own size.
fn syntax_message(text: &str, e: &toml::de::Error) -> String {
    let raw = e.message().trim_end();
    let Some(span) = e.span() else {
        return in_scene_terms(raw, "", "");
    };
    let start = floor_char_boundary(text, span.start.min(text.len()));
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    let line_no = text[..start].matches('\n').count() + 1;
    let column = text[line_start..start].chars().count() + 1;
    let line = text[line_start..line_end].trim_end_matches('\r');
    let span_end = floor_char_boundary(text, span.end.min(line_end).max(start));
    let message = in_scene_terms(raw, line, &text[start..span_end]);
    let width = text[start..span_end].chars().count().max(1);
    // The shown part of the line: all of it, or a window starting LINE_LEAD characters before the column.
    let total = line.chars().count();
    let (first, shown, caret_at) = if total <= LINE_WINDOW {
        (0, line.to_owned(), column - 1)
    } else {
        let first = (column - 1).saturating_sub(LINE_LEAD).min(total - LINE_WINDOW);
        let body: String = line.chars().skip(first).take(LINE_WINDOW).collect();
        let lead = if first > 0 { "…" } else { "" };
        let tail = if first + LINE_WINDOW < total { "…" } else { "" };
        (first, format!("{lead}{body}{tail}"), column - 1 - first + lead.chars().count())
    };
    let width = width.min(LINE_WINDOW - (column - 1 - first).min(LINE_WINDOW)).max(1);
    let gutter = line_no.to_string().len();
    format!(
        "line {line_no}, column {column}: {message}\n{:gutter$} |\n{line_no} | {shown}\n{:gutter$} | {}{}",
        "",
        "",
        " ".repeat(caret_at),
        "^".repeat(width)
    )
}

/// Longest parser message kept (after its quoted pieces are cut), in characters.
const MAX_MESSAGE: usize = 600;

/// The parser's `message` about the value `found` (its source text) on `line`, in the scene's terms: what was
/// found and what is expected as TOML words (a table, an array, a number, a date-time) instead of Rust's
/// (map, sequence, f64, usize), a repeated `[[table]]` header explained, every quoted piece cut to
/// [`MAX_ECHO`](crate::problem::checks::MAX_ECHO) characters.
fn in_scene_terms(message: &str, line: &str, found: &str) -> String {
    let header = line.trim_start();
    // `[[analysis]]` for `[analysis]`: the parser reads the array as the table's fields in order, and complains
    // about the first one (or about "exactly 1 element").
    let array_header = header.starts_with("[[") && found.trim_start().starts_with("[[");
    if array_header && (message.starts_with("wanted exactly 1 element") || message.starts_with("invalid type: ")) {
        let name = header.trim_start_matches('[').split(']').next().unwrap_or("").trim();
        let name = clip(name);
        return format!(
            "[{name}] is one table, not an array of tables: write the header [{name}] (single brackets), once"
        );
    }
    let is_datetime = {
        let f = found.trim();
        f.starts_with(|c: char| c.is_ascii_digit()) && f.contains([':', '-']) && !f.contains(['"', '\'', '[', '{'])
    };
    let found_map = if is_datetime { format!("date-time {}", clip(found.trim())) } else { "table".to_owned() };
    let mut m = message.replace("invalid type: map", &format!("invalid type: {found_map}"));
    if header.starts_with('[') && !header.starts_with("[[") && m.contains("expected a sequence") {
        let name = clip(header.trim_start_matches('[').split(']').next().unwrap_or("").trim());
        return format!("[[{name}]] is an array of tables: write each entry's header as [[{name}]] (double brackets)");
    }
    for (rust, toml) in [
        ("invalid type: sequence", "invalid type: array"),
        ("expected f64", "expected a number"),
        ("expected usize", "expected a whole number ≥ 0"),
        ("expected a sequence", "expected an array"),
        ("expected a boolean", "expected true or false"),
    ] {
        m = m.replace(rust, toml);
    }
    if let Some(i) = m.find("expected struct ") {
        m.replace_range(i.., "expected a table");
    }
    let m = clip_quoted(&clip_quoted(&m, '`'), '"');
    match m.char_indices().nth(MAX_MESSAGE) {
        None => m,
        Some((end, _)) => format!("{}… (message of {} characters cut)", &m[..end], m.chars().count()),
    }
}

/// `text` with every piece between two `delimiter`s cut by [`clip`].
fn clip_quoted(text: &str, delimiter: char) -> String {
    let parts: Vec<&str> = text.split(delimiter).collect();
    if parts.len() < 3 {
        return text.to_owned();
    }
    let mut out = String::new();
    for (i, part) in parts.iter().enumerate() {
        if i > 0 {
            out.push(delimiter);
        }
        // odd pieces are inside a delimiter pair (the last one only if it is closed)
        if i % 2 == 1 && i + 1 < parts.len() { out += &clip(part) } else { out += part }
    }
    out
}

fn floor_char_boundary(text: &str, mut i: usize) -> usize {
    while i > 0 && !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}
