//! The `rhino` command line: argument parsing and file I/O only; the work
//! is in the library.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
use rhino::check::{self, Emit, Options, WorldInput};
use rhino::render::{self, Format};

#[derive(Parser)]
#[command(name = "rhino", version, about = "Off-line programming for the RHINO XR-2 arm")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check a task program against its world file; report every problem.
    Check {
        /// The task program (.rpl).
        program: PathBuf,
        /// The world file; default: PROGRAM.world.toml beside the program.
        #[arg(long)]
        world: Option<PathBuf>,
        /// Print one stage's output and stop after that stage.
        #[arg(long, value_enum)]
        emit: Option<Emit>,
        /// How diagnostics are printed.
        #[arg(long, value_enum, default_value = "human")]
        message_format: MessageFormat,
        /// The most operations the unrolled program may have.
        #[arg(long, default_value_t = rhino::lower::DEFAULT_MAX_OPS)]
        max_ops: usize,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum MessageFormat {
    Human,
    Json,
}

/// `pins.rpl` → `pins.world.toml`, in the same folder.
fn default_world(program: &Path) -> PathBuf {
    let stem = program.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    program.with_file_name(format!("{stem}.world.toml"))
}

fn read(path: &Path, what: &str) -> Result<Vec<u8>, ExitCode> {
    std::fs::read(path).map_err(|e| {
        eprintln!("error: cannot read the {what} `{}`: {e}", path.display());
        ExitCode::from(2)
    })
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Check { program, world, emit, message_format, max_ops } => {
            run_check(&program, world, emit, message_format, max_ops).unwrap_or_else(|code| code)
        }
    }
}

fn run_check(
    program: &Path,
    world: Option<PathBuf>,
    emit: Option<Emit>,
    message_format: MessageFormat,
    max_ops: usize,
) -> Result<ExitCode, ExitCode> {
    let bytes = read(program, "program")?;
    let world = match world {
        Some(path) => WorldInput::File { name: path.display().to_string(), bytes: read(&path, "world file")? },
        None => {
            let path = default_world(program);
            match std::fs::read(&path) {
                Ok(bytes) => WorldInput::File { name: path.display().to_string(), bytes },
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                    WorldInput::Missing { looked: path.display().to_string() }
                }
                Err(e) => {
                    eprintln!("error: cannot read the world file `{}`: {e}", path.display());
                    return Err(ExitCode::from(2));
                }
            }
        }
    };
    let opts = Options { max_ops, emit };
    let outcome = check::check(&program.display().to_string(), bytes, world, &opts);
    let format = match message_format {
        MessageFormat::Json => Format::Json,
        MessageFormat::Human => {
            let tty = std::io::stderr().is_terminal();
            let color = tty && std::env::var_os("NO_COLOR").is_none();
            Format::Human { color, ascii: !tty }
        }
    };
    // Human diagnostics go to standard error, beside the summary on
    // standard output; JSON lines go to standard output, for tools to read,
    // and the summary moves to standard error.
    let (mut diag_out, mut text_out): (Box<dyn Write>, Box<dyn Write>) = match format {
        Format::Json if emit.is_none() => (Box::new(std::io::stdout().lock()), Box::new(std::io::stderr().lock())),
        _ => (Box::new(std::io::stderr().lock()), Box::new(std::io::stdout().lock())),
    };
    let _ = render::render(&mut diag_out, &outcome.map, &outcome.diags, format);
    let _ = diag_out.flush();
    drop(diag_out);
    let _ = text_out.write_all(outcome.stdout.as_bytes());
    let _ = text_out.flush();
    Ok(ExitCode::from(outcome.exit_code() as u8))
}
