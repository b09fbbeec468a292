//! The command line's output files and streams: atomic file writes, the refusal to overwrite the input, and
//! writes to stdout/stderr that never panic.

use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` atomically: into a new temporary file in the same folder (`.NAME.PID.N.tmp`),
/// flushed to disk, then renamed over `path`. A kill or a full disk during the write leaves the old file (or
/// none) or the whole new one, never a part, and no temporary file is left behind on an error. A symbolic link
/// at `path` is followed: its target is replaced, the link kept.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let target = resolve(path);
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = target.file_name().ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "not a file name"))?;
    let (temp, mut file) = create_temp(&dir, &name.to_string_lossy())?;
    let written = (|| {
        if let Ok(meta) = fs::metadata(&target) {
            // keep the permissions of the file being replaced
            file.set_permissions(meta.permissions())?;
        }
        file.write_all(bytes)?;
        file.sync_all()?;
        drop(file);
        fs::rename(&temp, &target)
    })();
    if written.is_err() {
        let _ = fs::remove_file(&temp);
    }
    written?;
    // Make the rename itself durable (best effort: not every platform can open a folder).
    if let Ok(d) = File::open(&dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// `path` with a symbolic link at its end followed (its canonical target), else `path` itself.
fn resolve(path: &Path) -> PathBuf {
    match fs::symlink_metadata(path) {
        Ok(meta) if meta.file_type().is_symlink() => fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf()),
        _ => path.to_path_buf(),
    }
}

/// A new temporary file in `dir` for the file `name` (created exclusively: never an existing file).
fn create_temp(dir: &Path, name: &str) -> io::Result<(PathBuf, File)> {
    let pid = std::process::id();
    for n in 0..1000 {
        let temp = dir.join(format!(".{name}.{pid}.{n}.tmp"));
        match File::options().write(true).create_new(true).open(&temp) {
            Ok(file) => return Ok((temp, file)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
    Err(io::Error::new(io::ErrorKind::AlreadyExists, "no free temporary file name"))
}

/// Whether `a` and `b` are the same existing file: the same path after resolving symbolic links and `..`, or
/// (Unix) the same device and inode, which also catches hard links. `false` when either does not exist.
pub fn same_file(a: &Path, b: &Path) -> bool {
    let (Ok(ma), Ok(mb)) = (fs::metadata(a), fs::metadata(b)) else {
        return false;
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if ma.dev() == mb.dev() && ma.ino() == mb.ino() {
            return true;
        }
    }
    let _ = (ma, mb);
    matches!((fs::canonicalize(a), fs::canonicalize(b)), (Ok(x), Ok(y)) if x == y)
}

/// What writing to stdout came to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Printed {
    /// Everything was written.
    All,
    /// The reader closed the pipe (`ancf … | head`): the end of the summary, not an error.
    Closed,
}

/// Writes `text` to stdout and flushes it. A closed pipe is [`Printed::Closed`]; other failures (a full disk:
/// `> /dev/full`) are errors. Never panics (unlike `print!`).
pub fn print_stdout(text: &str) -> io::Result<Printed> {
    let mut out = io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(Printed::All),
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(Printed::Closed),
        Err(e) => Err(e),
    }
}

/// Writes `line` and a newline to stderr, ignoring failures (a closed or full stderr leaves only the exit code
/// to tell). Never panics (unlike `eprintln!`).
pub fn print_stderr(line: &str) {
    let mut err = io::stderr().lock();
    let _ = writeln!(err, "{line}").and_then(|()| err.flush());
}

/// Longest line of an error message printed or copied into the failure JSON, in characters.
pub const MAX_LINE: usize = 1000;

/// `message` with every line longer than [`MAX_LINE`] characters cut, with an ellipsis and its length: a last
/// guard for messages that echo scene text (the scene's own messages already cut names and snippets to 80).
pub fn bounded(message: &str) -> String {
    let lines: Vec<String> = message
        .split('\n')
        .map(|line| match line.char_indices().nth(MAX_LINE) {
            None => line.to_owned(),
            Some((end, _)) => format!("{}… (line of {} characters cut)", &line[..end], line.chars().count()),
        })
        .collect();
    lines.join("\n")
}
