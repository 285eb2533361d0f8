//! What the subcommands share: reading files, rendering diagnostics.

pub mod check;
pub mod compile;
pub mod dump;
pub mod dump_json;
pub mod robot;
pub mod virtual_mark3;

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use rhino::check::{Options, Outcome, WorldInput};
use rhino::render::{self, Format};

use crate::Inputs;

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum MessageFormat {
    Human,
    Json,
}

/// Writes to standard output, ignoring a closed pipe (`rhino dump | head`).
pub fn out(text: &str) {
    let mut stdout = std::io::stdout().lock();
    let _ = stdout.write_all(text.as_bytes());
    let _ = stdout.flush();
}

/// Exit status for usage and I/O problems.
pub fn io_failure() -> ExitCode {
    ExitCode::from(2)
}

pub fn read(path: &Path, what: &str) -> Result<Vec<u8>, ExitCode> {
    std::fs::read(path).map_err(|e| {
        eprintln!("error: cannot read the {what} `{}`: {e}", path.display());
        io_failure()
    })
}

/// `dir/pins.rpl` → `dir/pins.EXT`.
pub fn beside(program: &Path, ext: &str) -> PathBuf {
    let stem = program.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    program.with_file_name(format!("{stem}.{ext}"))
}

/// Reads the program, its world (given, or found beside it) and profile.
pub fn load(inputs: &Inputs) -> Result<(Vec<u8>, WorldInput, Options), ExitCode> {
    let bytes = read(&inputs.program, "program")?;
    let robot = match &inputs.robot {
        Some(path) => Some((path.display().to_string(), read(path, "robot profile")?)),
        None => None,
    };
    let world = match &inputs.world {
        Some(path) => WorldInput::File { name: path.display().to_string(), bytes: read(path, "world file")? },
        None => {
            let path = beside(&inputs.program, "world.toml");
            match std::fs::read(&path) {
                Ok(bytes) => WorldInput::File { name: path.display().to_string(), bytes },
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                    WorldInput::Missing { looked: path.display().to_string() }
                }
                Err(e) => {
                    eprintln!("error: cannot read the world file `{}`: {e}", path.display());
                    return Err(io_failure());
                }
            }
        }
    };
    Ok((bytes, world, Options { max_ops: inputs.max_ops, robot, ..Options::default() }))
}

pub fn format(message_format: MessageFormat) -> Format {
    match message_format {
        MessageFormat::Json => Format::Json,
        MessageFormat::Human => {
            let tty = std::io::stderr().is_terminal();
            Format::Human { color: tty && std::env::var_os("NO_COLOR").is_none(), ascii: !tty }
        }
    }
}

/// Prints the diagnostics and `stdout`. Human diagnostics go to standard
/// error, beside the output on standard output; JSON lines go to standard
/// output for tools to read, and the summary moves to standard error.
pub fn emit(outcome: &Outcome, format: Format, stdout: &str, summary_only: bool) {
    let (mut diag_out, mut text_out): (Box<dyn Write>, Box<dyn Write>) = match format {
        Format::Json if summary_only => (Box::new(std::io::stdout().lock()), Box::new(std::io::stderr().lock())),
        _ => (Box::new(std::io::stderr().lock()), Box::new(std::io::stdout().lock())),
    };
    let _ = render::render(&mut diag_out, &outcome.map, &outcome.diags, format);
    let _ = diag_out.flush();
    drop(diag_out);
    let _ = text_out.write_all(stdout.as_bytes());
    let _ = text_out.flush();
}
