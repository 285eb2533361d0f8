//! The `rhino` command line: arguments and files only; the work is in the
//! library. Each subcommand is a module of `cli`.

#![forbid(unsafe_code)]

mod cli;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{CommandFactory, Parser, Subcommand};
use rhino::pipeline::Stage;

use cli::MessageFormat;

#[derive(Parser)]
#[command(
    name = "rhino",
    version,
    propagate_version = true,
    about = "Off-line programming for the RHINO XR-2 arm and its Mark III controller"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The inputs of `check` and `compile`.
#[derive(clap::Args)]
pub struct Inputs {
    /// The task program (.rpl), or `-` to read it from standard input
    /// (then named `<stdin>`, with no world file beside it).
    pub program: PathBuf,
    /// The world file; default: PROGRAM.world.toml beside the program.
    #[arg(long)]
    pub world: Option<PathBuf>,
    /// A robot profile file, or a built-in profile's name (`xr2`); default:
    /// the world's `robot`, else the XR-2.
    #[arg(long)]
    pub robot: Option<PathBuf>,
    /// How diagnostics are printed.
    #[arg(long, value_enum, default_value = "human")]
    pub message_format: MessageFormat,
    /// The most operations the unrolled program may have.
    #[arg(long, default_value_t = rhino::lower::DEFAULT_MAX_OPS)]
    pub max_ops: usize,
    /// Let the world file's `robot` name a profile outside its folder (an absolute path, or through `..`).
    #[arg(long)]
    pub allow_robot_path: bool,
}

impl Inputs {
    /// `-`: the program is read from standard input.
    pub fn is_stdin(&self) -> bool {
        self.program.as_os_str() == "-"
    }

    /// The program's name in diagnostics and summaries.
    pub fn program_name(&self) -> PathBuf {
        if self.is_stdin() { PathBuf::from("<stdin>") } else { self.program.clone() }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Check a task program against its world and robot; report every problem.
    Check {
        #[command(flatten)]
        inputs: Inputs,
        /// Print one stage's output and stop after it.
        #[arg(long, value_parser = stage())]
        emit: Option<Stage>,
    },
    /// Check a program and write its controller-drive file (.rhd).
    Compile {
        #[command(flatten)]
        inputs: Inputs,
        /// The drive file to write; default: PROGRAM.rhd beside the program.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Print a drive file: the Mark III commands it sends, or all of it as JSON.
    Dump {
        /// The drive file (.rhd), from `rhino compile`.
        file: PathBuf,
        /// `text`: the command stream, a line a sample; `json`: the whole file.
        #[arg(long, value_enum, default_value = "text")]
        format: cli::dump::DumpFormat,
    },
    /// Compare the motor commands of two drive files (exit 1 if they differ).
    Diff {
        /// The drive file compared against (the old one).
        a: PathBuf,
        /// The drive file compared (the new one).
        b: PathBuf,
    },
    /// Every sample of a program's motion (or a drive file's), as JSON or CSV.
    Trace {
        #[command(flatten)]
        inputs: Inputs,
        /// JSON (one document), CSV (a row a sample), or a ROS
        /// trajectory_msgs/JointTrajectory as JSON (the joints of `rhino robot urdf`).
        #[arg(long, value_enum, default_value = "json")]
        format: cli::trace::TraceFormat,
        /// Also the executed path between samples, every MS milliseconds and
        /// at every motor's start and stop: the JSON's `executed` points;
        /// the CSV's and the trajectory's rows become those points.
        #[arg(long, value_name = "MS")]
        executed: Option<f64>,
        /// Where to write it; default: standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// The graphic simulator: full-screen on the terminal, or (--html) a
    /// self-contained web page.
    Sim {
        #[command(flatten)]
        inputs: Inputs,
        /// Write the page here (one file, no network needed to open it)
        /// instead of showing the motion on the terminal. A page holds at
        /// most 1,000,000 samples (its file stays within some tens of MB,
        /// and a browser opens it in seconds): a longer motion is refused,
        /// and --from and --to make the page of a part of it. `-o` (and
        /// `--output`) as for `rhino compile`.
        #[arg(long, short = 'o', visible_alias = "output")]
        html: Option<PathBuf>,
        /// The page's first sample, by its number in the whole motion as
        /// `rhino trace` numbers them (0 is the start); default 0.
        #[arg(long, value_name = "SAMPLE", requires = "html")]
        from: Option<usize>,
        /// The page's last sample, by its number (past the end: the last);
        /// default the last.
        #[arg(long, value_name = "SAMPLE", requires = "html")]
        to: Option<usize>,
    },
    /// A static picture of a program's motion (or a drive file's), for a
    /// report: the link angles over time, a panel a joint with its limit band
    /// and each statement's line number; or, with --view, the tip's path and
    /// the arm at each MOVE's end.
    /// Errors in the program are drawn in red (the file is still written:
    /// exit 1).
    Plot {
        #[command(flatten)]
        inputs: Inputs,
        /// The picture to write: its format follows the extension, .svg or .png.
        #[arg(short, long)]
        output: PathBuf,
        /// Plot the motors' counts over time instead of the link angles (the
        /// gripper's motor too).
        #[arg(long, conflicts_with = "view")]
        counts: bool,
        /// Draw the tip's path and the arm at each MOVE's end, seen from this
        /// side, instead of values over time.
        #[arg(long, value_enum)]
        view: Option<cli::plot::ViewArg>,
        /// The picture's width in pixels (400 to 8000).
        #[arg(long, default_value_t = 1200, value_parser = side())]
        width: u32,
        /// The picture's height in pixels (400 to 8000).
        #[arg(long, default_value_t = 900, value_parser = side())]
        height: u32,
    },
    /// Run a virtual Mark III controller on a pseudo-terminal (prints its path).
    #[command(name = "virtual-mark3")]
    VirtualMark3(cli::virtual_mark3::Mark3Args),
    /// Run a virtual Mark IV controller on a pseudo-terminal (prints its path).
    #[command(name = "virtual-mark4")]
    VirtualMark4(cli::virtual_mark3::Mark3Args),
    /// The monitor (the paper's ROS): world, edit and run modes at a prompt,
    /// on the program and world held in memory; or a script of its commands.
    Ros(cli::ros::RosArgs),
    /// Robot profiles.
    Robot {
        #[command(subcommand)]
        command: RobotCommand,
    },
    /// Print a shell's completion script for `rhino` (for `rhino-play`:
    /// `rhino-play --completions SHELL`).
    Completions {
        /// The shell to complete in.
        shell: clap_complete::Shell,
    },
    /// Write the man pages of `rhino`, of each of its subcommands and of
    /// `rhino-play` (rhino.1, rhino-check.1, ..., rhino-play.1).
    Man {
        /// The folder to write them in (made if missing); default: the current folder.
        #[arg(short, long, value_name = "DIR")]
        output: Option<PathBuf>,
    },
    /// Print a diagnostic code's documentation: what it means, a failing
    /// example and the fix; without a code, every code with its meaning.
    #[command(after_long_help = codes_help())]
    Explain {
        /// The code, as a diagnostic shows it (`E0605`).
        #[arg(value_parser = cli::explain::CodeName, hide_possible_values = true)]
        code: Option<String>,
    },
    /// A language server for .rpl programs and world files, on standard
    /// input and output (for editors).
    Lsp,
}

#[derive(Subcommand)]
enum RobotCommand {
    /// Print the effective robot profile in its canonical form.
    Show {
        /// A robot profile file, or a built-in profile's name (default: the built-in XR-2).
        #[arg(long)]
        robot: Option<PathBuf>,
    },
    /// Print the profile as a URDF (metres, radians) for ROS: the five
    /// revolute joints, a fixed `tool0` at the gripper tip, the fingers.
    Urdf {
        /// A robot profile file, or a built-in profile's name (default: the built-in XR-2).
        #[arg(long)]
        robot: Option<PathBuf>,
        /// Where to write it; default: standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
}

/// `--emit`'s values: the stages' names.
fn stage() -> impl TypedValueParser<Value = Stage> {
    PossibleValuesParser::new(Stage::ALL.map(Stage::name))
        .map(|name| Stage::from_name(&name).expect("one of the stages' names"))
}

/// The codes, for `rhino explain --help` and its man page.
fn codes_help() -> String {
    format!("Codes:\n{}", rhino::diag::codes::listing())
}

/// `--width` and `--height`: what a plot may be.
fn side() -> clap::builder::RangedI64ValueParser<u32> {
    clap::value_parser!(u32).range(i64::from(*rhino::plot::SIDE.start())..=i64::from(*rhino::plot::SIDE.end()))
}

fn main() -> ExitCode {
    let result = match Cli::parse().command {
        Command::Check { inputs, emit } => cli::check::run(&inputs, emit),
        Command::Compile { inputs, output } => cli::compile::run(&inputs, output),
        Command::Dump { file, format } => cli::dump::run(&file, format),
        Command::Diff { a, b } => cli::dump::diff(&a, &b),
        Command::Robot { command: RobotCommand::Show { robot } } => cli::robot::show(robot),
        Command::Robot { command: RobotCommand::Urdf { robot, output } } => cli::robot::urdf(robot, output),
        Command::Completions { shell } => cli::completions::run(shell, &mut Cli::command()),
        Command::Man { output } => cli::man::run(Cli::command(), output),
        Command::Explain { code } => cli::explain::run(code.as_deref()),
        Command::Lsp => cli::lsp::run(),
        Command::VirtualMark3(args) => cli::virtual_mark3::run(&args, rhino_drive::ControllerKind::Mark3),
        Command::VirtualMark4(args) => cli::virtual_mark3::run(&args, rhino_drive::ControllerKind::Mark4),
        Command::Ros(args) => cli::ros::run(&args),
        Command::Trace { inputs, format, executed, output } => cli::trace::run(&inputs, format, executed, output),
        Command::Sim { inputs, html, from, to } => cli::sim::run(&inputs, html, from, to),
        Command::Plot { inputs, output, counts, view, width, height } => {
            cli::plot::run(&inputs, &cli::plot::PlotArgs { output, counts, view, width, height })
        }
    };
    result.unwrap_or_else(|code| code)
}
