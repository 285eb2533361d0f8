//! `rhino dump` and `rhino diff`: reading drive files back.

use std::path::Path;
use std::process::ExitCode;

use rhino_drive::{self as drive, DriveFile};

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum DumpFormat {
    Text,
    Json,
}

/// A drive file, fully verified, or the reason it is refused.
fn open(path: &Path) -> Result<DriveFile, ExitCode> {
    let bytes = super::read(path, "drive file")?;
    drive::read(&bytes).map_err(|e| {
        eprintln!("error: {} is refused: {e}", path.display());
        ExitCode::from(1)
    })
}

pub fn run(path: &Path, format: DumpFormat) -> Result<ExitCode, ExitCode> {
    let file = open(path)?;
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let written = match format {
        DumpFormat::Text => drive::dump::write_text(&mut out, &file),
        DumpFormat::Json => super::dump_json::write(&mut out, &file).map_err(std::io::Error::from),
    };
    // A reader that stops early (`| head`) is not a failure of the dump.
    match written.and_then(|()| std::io::Write::flush(&mut out)) {
        Ok(()) => Ok(ExitCode::SUCCESS),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(ExitCode::SUCCESS),
        Err(e) => {
            eprintln!("error: cannot write the dump: {e}");
            Err(super::io_failure())
        }
    }
}

pub fn diff(a: &Path, b: &Path) -> Result<ExitCode, ExitCode> {
    // A file that cannot be compared is not "different": it is an error.
    let fa = open(a).map_err(|_| super::io_failure())?;
    let fb = open(b).map_err(|_| super::io_failure())?;
    let names = (a.display().to_string(), b.display().to_string());
    match super::diff::diff(&fa, &fb, (&names.0, &names.1)) {
        None => {
            super::out(&format!(
                "{} and {} send the same motor commands: {}, {}\n",
                names.0,
                names.1,
                drive::counted(fa.segments.len() as u64, "segment"),
                drive::counted(fa.header.sample_count, "sample")
            ));
            Ok(ExitCode::SUCCESS)
        }
        Some(report) => {
            super::out(&report);
            Ok(ExitCode::from(1))
        }
    }
}
