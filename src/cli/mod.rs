//! What the subcommands share: reading files, rendering diagnostics.

pub mod check;
pub mod compile;
pub mod completions;
pub mod diff;
pub mod dump;
pub mod dump_json;
pub mod explain;
pub mod files;
pub mod lsp;
pub mod man;
pub mod plot;
pub mod robot;
pub mod ros;
pub mod ros_complete;
pub mod ros_jog;
mod ros_script;
pub mod ros_signals;
pub mod sim;
pub mod sim_terminal;
pub mod trace;
pub mod virtual_mark3;

use std::io::{IsTerminal, Write};
use std::path::Path;
use std::process::ExitCode;

use rhino::pipeline::{self, Options, Outcome, Source, Stage, Status};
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

/// Reads an input of the command (a drive file may be as large as a
/// drive file can be; the sources, [`files::MAX_SOURCE_BYTES`]).
pub fn read(path: &Path, what: &'static str) -> Result<Vec<u8>, ExitCode> {
    let max = if what == "drive file" { rhino_drive::MAX_FILE_BYTES } else { files::MAX_SOURCE_BYTES };
    files::read(path, what, max).map_err(|e| {
        eprintln!("error: cannot read the {what} `{}`: {e}", path.display());
        io_failure()
    })
}

/// The program from standard input (`-`), bounded as a file is; a file
/// redirected there (`< p.rpl`) is an input like any other.
fn read_stdin() -> Result<Vec<u8>, ExitCode> {
    use std::io::Read;
    files::remember_input(Path::new("/dev/stdin"), "program");
    let mut bytes = Vec::new();
    let read = std::io::stdin().lock().take(files::MAX_SOURCE_BYTES + 1).read_to_end(&mut bytes);
    match read {
        Ok(n) if n as u64 > files::MAX_SOURCE_BYTES => {
            eprintln!("error: the program on standard input is larger than {} bytes", files::MAX_SOURCE_BYTES);
            Err(io_failure())
        }
        Ok(_) => Ok(bytes),
        Err(e) => {
            eprintln!("error: cannot read the program from standard input: {e}");
            Err(io_failure())
        }
    }
}

/// Runs the pipeline on the program and the files `inputs` name, read
/// from the disk. A file that cannot be read is reported here (exit 2).
pub fn run(inputs: &Inputs, emit: Option<Stage>, drive: bool) -> Result<Outcome, ExitCode> {
    run_with(inputs, Options { emit, drive, ..Options::default() })
}

/// [`run`] with more of the pipeline's options (the trace's).
pub fn run_with(inputs: &Inputs, opts: Options) -> Result<Outcome, ExitCode> {
    let bytes = if inputs.is_stdin() { read_stdin()? } else { read(&inputs.program, "program")? };
    let program = inputs.program_name();
    let opts = Options {
        max_ops: inputs.max_ops,
        world: inputs.world.clone(),
        robot: inputs.robot.clone(),
        allow_robot_path: inputs.allow_robot_path,
        ..opts
    };
    // The pipeline reads the world file and the robot profile through this.
    let world = inputs.world.clone().unwrap_or_else(|| pipeline::beside(&program, "world.toml"));
    // A profile the world file names must stay in its folder: the
    // pipeline checks the key's text, this the file it leads to (a link).
    let world_dir = world.parent().map(Path::to_path_buf).unwrap_or_default();
    let named_by_world = inputs.robot.is_none() && !inputs.allow_robot_path;
    let mut disk = |path: &Path| {
        let what = if path == world { "world file" } else { "robot profile" };
        if what == "robot profile" && named_by_world {
            files::within(path, &world_dir)?;
        }
        files::read(path, what, files::MAX_SOURCE_BYTES)
    };
    pipeline::run(Source { path: program, bytes }, &mut disk, &opts).map_err(|e| {
        eprintln!("error: {e}");
        io_failure()
    })
}

/// 0 clean, 1 errors in the user's files, 2 a file that is missing.
pub fn exit_code(outcome: &Outcome) -> u8 {
    match outcome.status {
        Status::Clean => 0,
        Status::Errors => 1,
        Status::NoWorld => 2,
    }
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
    let (shown, more) = render::cap(&outcome.diags);
    let _ = render::render(&mut diag_out, &outcome.map, shown, format);
    let _ = diag_out.flush();
    drop(diag_out);
    if let Some(more) = more {
        let _ = writeln!(std::io::stderr().lock(), "{more}");
    }
    let _ = text_out.write_all(stdout.as_bytes());
    let _ = text_out.flush();
}
