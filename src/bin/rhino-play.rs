//! `rhino-play`: streams a drive file to a Mark III controller. It uses
//! the drive-file reader and the player only: no parser, no kinematics.
//! Exit status: 0 completed, 1 refused file or controller error, 2 usage,
//! 130 stopped by Ctrl-C.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use clap::Parser;
use rhino::drive::{self, DriveFile, Parity};
use rhino::play::journal::{self, Journal};
use rhino::play::{Failure, Outcome, Player, Schedule, Settings, position_after};

#[derive(Parser)]
#[command(name = "rhino-play", version, about = "Play a compiled drive file (.rhd) on a RHINO Mark III controller")]
struct Args {
    /// The drive file, from `rhino compile`.
    file: Option<PathBuf>,
    /// The serial port of the controller (e.g. /dev/ttyUSB0).
    #[arg(long)]
    port: Option<String>,
    /// Override the file's baud rate.
    #[arg(long)]
    baud: Option<u32>,
    /// Start without asking.
    #[arg(long)]
    yes: bool,
    /// The journal (default: FILE.journal).
    #[arg(long)]
    journal: Option<PathBuf>,
    /// Continue an interrupted run from its journal.
    #[arg(long)]
    resume: bool,
    /// On resume: the command the journal marks uncertain did reach the arm.
    #[arg(long, conflicts_with = "assume_not_sent")]
    assume_sent: bool,
    /// On resume: the command the journal marks uncertain did not reach the arm.
    #[arg(long)]
    assume_not_sent: bool,
    /// For a cycling program: passes through the cycle (default: until Ctrl-C).
    #[arg(long)]
    cycles: Option<u64>,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
    /// Log every command and reply.
    #[arg(long, short)]
    verbose: bool,
    /// Open no port: print the command stream and the estimated time.
    #[arg(long)]
    dry_run: bool,
    /// List serial ports and exit.
    #[arg(long)]
    list_ports: bool,
}

fn refuse(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {msg}");
    ExitCode::from(1)
}

fn usage(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {msg}");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let args = Args::parse();
    run(args).unwrap_or_else(|code| code)
}

fn settings_text(file: &DriveFile, baud: u32) -> String {
    let c = &file.header.profile.controller;
    let p = match c.parity {
        Parity::None => 'N',
        Parity::Even => 'E',
        Parity::Odd => 'O',
    };
    format!("{baud} {}{p}{}", c.data_bits, c.stop_bits)
}

fn run(args: Args) -> Result<ExitCode, ExitCode> {
    if args.list_ports {
        let ports = serialport::available_ports().map_err(|e| refuse(format!("cannot list serial ports: {e}")))?;
        for p in &ports {
            println!("{}", p.port_name);
        }
        if ports.is_empty() {
            eprintln!("no serial ports found");
        }
        return Ok(ExitCode::SUCCESS);
    }
    let Some(path) = args.file.clone() else { return Err(usage("no drive file given (see --help)")) };
    // 1. Verify the whole file before anything else.
    let bytes = std::fs::read(&path).map_err(|e| refuse(format!("cannot read `{}`: {e}", path.display())))?;
    let file = drive::read(&bytes).map_err(|e| refuse(format!("{} is refused: {e}", path.display())))?;
    match file.header.profile.controller.kind {
        drive::ControllerKind::Mark3 => {}
    }
    let schedule = Schedule::new(&file);
    let total = schedule.total(args.cycles);
    if args.dry_run {
        let text =
            format!("{}# estimated time: {:.1} s a pass\n", drive::dump::text(&file), drive::estimate_seconds(&file));
        let _ = std::io::stdout().lock().write_all(text.as_bytes());
        return Ok(ExitCode::SUCCESS);
    }
    let Some(port_name) = args.port.clone() else { return Err(usage("--port is needed to play (or --dry-run)")) };
    let sha = drive::hex(&drive::sha256(&bytes));
    let journal_path = args.journal.clone().unwrap_or_else(|| PathBuf::from(format!("{}.journal", path.display())));

    // 2. Where to start: the journal says, on --resume.
    let (from, confirmed, uncertain) = resume_point(&args, &journal_path, &sha)?;

    // 3. The port, with the file's serial settings, and a probe.
    let c = &file.header.profile.controller;
    let baud = args.baud.unwrap_or(c.baud);
    let mut port = open_port(&port_name, &file, baud)?;

    // 4. Show what will run; ask.
    let estimate = drive::estimate_seconds(&file);
    eprintln!(
        "{}: {} segments, {} samples, estimated {:.1} s a pass{}",
        file.header.program_name,
        file.header.segment_count,
        file.header.sample_count,
        estimate,
        if from > 0 { format!("; resuming at sample {from}") } else { String::new() }
    );
    if !args.yes {
        if !std::io::stdin().is_terminal() {
            return Err(usage("confirm with --yes (standard input is not a terminal to ask on)"));
        }
        eprint!("The arm will move. Type `yes` to start: ");
        let mut answer = String::new();
        let _ = std::io::stdin().read_line(&mut answer);
        if answer.trim() != "yes" {
            eprintln!("not started");
            return Ok(ExitCode::from(1));
        }
    }

    let mut journal = if args.resume { Journal::append(&journal_path) } else { Journal::create(&journal_path, &sha) }
        .map_err(|e| refuse(format!("cannot write the journal `{}`: {e}", journal_path.display())))?;
    let mut confirmed = confirmed;
    if let Some((l, s)) = uncertain {
        let arrived = args.assume_sent;
        journal.resolve(from, l, s, arrived).map_err(|e| refuse(format!("cannot write the journal: {e}")))?;
        if arrived {
            confirmed.push(l);
        }
    }
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::SeqCst));
    }
    let bar = if args.quiet || !std::io::stderr().is_terminal() {
        indicatif::ProgressBar::hidden()
    } else {
        let bar = total.map_or_else(indicatif::ProgressBar::no_length, indicatif::ProgressBar::new);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} samples, {msg}, ETA {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    };
    bar.set_position(from);
    let char_time = Duration::from_secs_f64(
        (1.0 + f64::from(c.data_bits) + if c.parity == Parity::None { 0.0 } else { 1.0 } + f64::from(c.stop_bits))
            / f64::from(baud),
    );
    let started = Instant::now();
    let mut progress = |g: u64| {
        let (s, _) = schedule.at(g);
        bar.set_message(format!("line {}: {}", file.segments[s].line, file.segments[s].text));
        bar.set_position(g + 1);
    };
    let mut player = Player {
        file: &file,
        link: &mut port,
        journal: &mut journal,
        settings: Settings { char_time, verbose: args.verbose },
        stop,
        progress: &mut progress,
    };
    let result = player.play(&schedule, from, total, &confirmed);
    bar.finish_and_clear();
    let elapsed = started.elapsed().as_secs_f64();
    let resume = format!("rhino-play {} --port {port_name} --resume", path.display());
    let where_ = |g: u64| {
        let (s, k) = schedule.at(g);
        let seg = &file.segments[s];
        format!("sample {g} (segment {s}, sample {k} of {}), line {}: {}", seg.steps.len(), seg.line, seg.text)
    };
    let counts = |g: u64| drive::dump::counts_text(&position_after(&file, &schedule, g).map(|c| c as i32));
    match result {
        Ok(Outcome::Completed) => {
            let _ = std::fs::remove_file(&journal_path);
            let done = total.unwrap_or(0);
            println!(
                "completed: {} samples in {elapsed:.1} s (lower bound {:.1} s); the arm is at {}",
                done - from,
                estimate,
                counts(done)
            );
            Ok(ExitCode::SUCCESS)
        }
        Ok(Outcome::Stopped { next }) => {
            let last =
                if next == 0 { "before the first sample".to_string() } else { format!("after {}", where_(next - 1)) };
            println!("stopped {last}{}", total.map_or(String::new(), |t| format!(", {next} of {t} samples done")));
            println!("the arm is at {}", counts(next));
            println!("to resume: {resume}");
            let _ = std::io::stdout().flush();
            Ok(ExitCode::from(130))
        }
        Err(f) => {
            let msg = match &f {
                Failure::Stall { motor, sample, remaining } => {
                    format!(
                        "motor {motor} stalled with {remaining} counts to go, in {}: nothing more was sent",
                        where_(*sample)
                    )
                }
                Failure::NoReply { motor, sample, what } => {
                    format!("motor {motor} gave no valid reply ({what}), in {}", where_(*sample))
                }
                Failure::LinkLost { sample, error } => {
                    format!("the line to the controller failed ({error}), in {}", where_(*sample))
                }
                Failure::NotStarted { motor, sample, step } => format!(
                    "motor {motor} did not start `{}`: the controller did not receive it, so it was not executed; in {}",
                    drive::command(*motor, *step),
                    where_(*sample)
                ),
                Failure::Inconsistent { motor, sample, what } => {
                    format!("motor {motor}: {what}, in {}", where_(*sample))
                }
                Failure::Limit { motor, sample, counts } => {
                    format!("sample {sample} would take motor {motor} to {counts} counts, outside its limits: not sent")
                }
                Failure::Journal { error } => {
                    format!("cannot write the journal `{}`: {error}; stopped", journal_path.display())
                }
            };
            eprintln!("error: {msg}");
            eprintln!("the journal `{}` records every sample finished; to continue: {resume}", journal_path.display());
            Ok(ExitCode::from(1))
        }
    }
}

type Start = (u64, Vec<char>, Option<(char, i8)>);

/// The first sample to play, the motors of it already confirmed, and a
/// command of it whose fate the operator must decide.
fn resume_point(args: &Args, journal_path: &std::path::Path, sha: &str) -> Result<Start, ExitCode> {
    if !args.resume {
        if journal_path.exists() {
            return Err(refuse(format!(
                "a journal of an unfinished run exists at `{}`: the arm may not be at the start. \
                 Resume with --resume, or delete the journal once the arm is back at the reference position",
                journal_path.display()
            )));
        }
        return Ok((0, Vec::new(), None));
    }
    let state = journal::load(journal_path).map_err(refuse)?;
    if state.file_sha256 != sha {
        return Err(refuse(format!("the journal `{}` belongs to another drive file", journal_path.display())));
    }
    if let Some((l, s)) = state.uncertain
        && !args.assume_sent
        && !args.assume_not_sent
    {
        return Err(refuse(format!(
            "`{}` of sample {} may not have reached the arm as sent: whether motor {l} moved, and by how much, is not known. \
             Look at the arm: if it moved as commanded, resume with --assume-sent; if it did not move, with --assume-not-sent; \
             otherwise bring it back to the reference position and start over",
            drive::command(l, s),
            state.next
        )));
    }
    Ok((state.next, state.sent, state.uncertain))
}

/// The port with the file's serial settings, probed: a controller answers.
fn open_port(name: &str, file: &DriveFile, baud: u32) -> Result<Box<dyn serialport::SerialPort>, ExitCode> {
    let c = &file.header.profile.controller;
    let mut port = serialport::new(name, baud)
        .data_bits(if c.data_bits == 8 { serialport::DataBits::Eight } else { serialport::DataBits::Seven })
        .parity(match c.parity {
            Parity::None => serialport::Parity::None,
            Parity::Even => serialport::Parity::Even,
            Parity::Odd => serialport::Parity::Odd,
        })
        .stop_bits(if c.stop_bits == 1 { serialport::StopBits::One } else { serialport::StopBits::Two })
        .flow_control(serialport::FlowControl::None)
        .timeout(Duration::from_millis(500))
        .open()
        .map_err(|e| refuse(format!("cannot open {name}: {e}")))?;
    let settings = settings_text(file, baud);
    probe(&mut port)
        .map_err(|()| refuse(format!("no reply on {name} at {settings}: is the controller on and in host mode?")))?;
    Ok(port)
}

/// `I` must answer with one byte of limit-switch bits (32..=95).
fn probe(port: &mut Box<dyn serialport::SerialPort>) -> Result<(), ()> {
    use rhino::play::link::Link;
    port.discard_input();
    port.send(b"I").map_err(|_| ())?;
    match port.recv(Duration::from_millis(500)) {
        Ok(Some(b)) if (32..=95).contains(&b) => Ok(()),
        _ => Err(()),
    }
}
