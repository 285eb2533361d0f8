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
        /// A robot profile file (default: the world's `robot`, else the XR-2).
        #[arg(long)]
        robot: Option<PathBuf>,
    },
    /// Robot profiles.
    Robot {
        #[command(subcommand)]
        command: RobotCommand,
    },
}

#[derive(Subcommand)]
enum RobotCommand {
    /// Print the effective robot profile in its canonical form.
    Show {
        /// A robot profile file (default: the built-in XR-2).
        #[arg(long)]
        robot: Option<PathBuf>,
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
        Command::Check { program, world, emit, message_format, max_ops, robot } => {
            run_check(&program, world, emit, message_format, max_ops, robot).unwrap_or_else(|code| code)
        }
        Command::Robot { command: RobotCommand::Show { robot } } => robot_show(robot).unwrap_or_else(|code| code),
    }
}

fn run_check(
    program: &Path,
    world: Option<PathBuf>,
    emit: Option<Emit>,
    message_format: MessageFormat,
    max_ops: usize,
    robot: Option<PathBuf>,
) -> Result<ExitCode, ExitCode> {
    let bytes = read(program, "program")?;
    let robot = match robot {
        Some(path) => Some((path.display().to_string(), read(&path, "robot profile")?)),
        None => None,
    };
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
    let opts = Options { max_ops, emit, robot };
    let outcome = check::check(&program.display().to_string(), bytes, world, &opts);
    let format = human_or_json(message_format);
    emit_outcome(&outcome, format, emit.is_none())
}

fn human_or_json(message_format: MessageFormat) -> Format {
    match message_format {
        MessageFormat::Json => Format::Json,
        MessageFormat::Human => {
            let tty = std::io::stderr().is_terminal();
            let color = tty && std::env::var_os("NO_COLOR").is_none();
            Format::Human { color, ascii: !tty }
        }
    }
}

fn emit_outcome(outcome: &check::Outcome, format: Format, summary_only: bool) -> Result<ExitCode, ExitCode> {
    // Human diagnostics go to standard error, beside the summary on
    // standard output; JSON lines go to standard output, for tools to read,
    // and the summary moves to standard error.
    let (mut diag_out, mut text_out): (Box<dyn Write>, Box<dyn Write>) = match format {
        Format::Json if summary_only => (Box::new(std::io::stdout().lock()), Box::new(std::io::stderr().lock())),
        _ => (Box::new(std::io::stderr().lock()), Box::new(std::io::stdout().lock())),
    };
    let _ = render::render(&mut diag_out, &outcome.map, &outcome.diags, format);
    let _ = diag_out.flush();
    drop(diag_out);
    let _ = text_out.write_all(outcome.stdout.as_bytes());
    let _ = text_out.flush();
    Ok(ExitCode::from(outcome.exit_code() as u8))
}

fn robot_show(robot: Option<PathBuf>) -> Result<ExitCode, ExitCode> {
    let (name, bytes) = match robot {
        Some(path) => (path.display().to_string(), read(&path, "robot profile")?),
        None => ("<built-in xr2>".to_string(), rhino::robot::builtin("xr2").expect("built in").as_bytes().to_vec()),
    };
    let mut map = rhino::source::SourceMap::new();
    let (file, bad) = map.add(name.clone(), bytes);
    let (profile, diags) = match bad {
        Some(d) => (None, vec![d]),
        None => {
            let (p, d) = rhino::robot::load(&map, file);
            (p, d.0)
        }
    };
    let _ = render::render(&mut std::io::stderr().lock(), &map, &diags, human_or_json(MessageFormat::Human));
    match profile {
        Some(p) => {
            print!("# the effective robot profile, from {name}\n{}", p.canonical);
            Ok(ExitCode::SUCCESS)
        }
        None => Ok(ExitCode::from(1)),
    }
}
