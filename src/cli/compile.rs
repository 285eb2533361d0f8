//! `rhino compile`: every check, then the drive file, written atomically.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use rhino::pipeline::beside;
use rhino_drive as drive;

use crate::Inputs;

pub fn run(inputs: &Inputs, output: Option<PathBuf>) -> Result<ExitCode, ExitCode> {
    let outcome = super::run(inputs, None, true)?;
    let format = super::format(inputs.message_format);
    let Some(file) = &outcome.drive else {
        super::emit(&outcome, format, "", true);
        // Whatever stopped the drive file, it is not a success.
        return Ok(ExitCode::from(super::exit_code(&outcome).max(1)));
    };
    let out = output.unwrap_or_else(|| beside(&inputs.program, "rhd"));
    if let Err(e) = write_atomically(&out, &drive::encode(file)) {
        super::emit(&outcome, format, "", true);
        eprintln!("error: cannot write the drive file `{}`: {e}", out.display());
        return Err(super::io_failure());
    }
    let h = &file.header;
    let summary = format!(
        "compiled {} -> {}: {} segments, {} samples, estimated run time {}{}\n",
        inputs.program.display(),
        out.display(),
        h.segment_count,
        h.sample_count,
        drive::duration_text(drive::estimate_seconds(file)),
        h.cycle_start.map_or(String::new(), |k| format!(" a pass, cycling from segment {k}")),
    );
    super::emit(&outcome, format, &summary, true);
    Ok(ExitCode::SUCCESS)
}

/// Writes a temporary file beside `path`, flushes it to disk, renames it
/// over `path`, then flushes the directory, so that the rename itself
/// survives a crash: a reader sees the old file or the new one, never part.
/// The temporary file is removed if anything fails before the rename.
fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let mut tmp = tempfile::NamedTempFile::new_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    std::fs::File::open(dir)?.sync_all()
}
