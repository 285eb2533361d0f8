//! A run as the `rhino-play` command does it, for any caller: the binary
//! (`main.rs`, a thin shell over [`run`]) and the monitor's ROBOT, in
//! process. Opening the port ([`open_port`]), the probe, the typed
//! confirmation ([`confirmed`]) and the stop on Ctrl-C are here, so the
//! two cannot differ. Exit status: 0 completed, 1 refused or stopped by
//! a fault, 2 usage, 130 stopped by Ctrl-C.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use rhino_drive::{self as drive, Controller, Parity};

use crate::{Args, Host, Line, Log, Options, Outcome, Timing};

/// Who runs the player: whether a person can be asked, and how a stop
/// is asked for.
pub struct Console {
    /// A person at a terminal answers the typed confirmation; otherwise
    /// a run starts only with `--yes`.
    pub can_ask: bool,
    /// Set by the caller to stop where the sample under way is done;
    /// `None`: Ctrl-C is taken here to set it.
    pub stop: Option<Arc<AtomicBool>>,
}

impl Console {
    /// The `rhino-play` binary's: standard input asked if it is a
    /// terminal, Ctrl-C taken.
    pub fn terminal() -> Console {
        Console { can_ask: std::io::stdin().is_terminal(), stop: None }
    }
}

/// Prints, ignoring a closed pipe: a reader gone must not stop the arm.
fn say(to_stderr: bool, text: &str) {
    let _ = if to_stderr {
        writeln!(std::io::stderr().lock(), "{text}")
    } else {
        writeln!(std::io::stdout().lock(), "{text}")
    };
}

fn fail(code: u8, msg: impl std::fmt::Display) -> u8 {
    say(true, &format!("error: {msg}"));
    code
}

/// The whole `rhino-play` command, to its exit status: what it prints goes
/// to standard output and error, as the binary's.
pub fn run(args: &Args, console: Console) -> u8 {
    run_args(args, console).unwrap_or_else(|code| code)
}

fn run_args(args: &Args, console: Console) -> Result<u8, u8> {
    if let Some(shell) = args.completions {
        clap_complete::generate(shell, &mut crate::command(), "rhino-play", &mut std::io::stdout());
        return Ok(0);
    }
    if args.list_ports {
        let ports = serialport::available_ports().map_err(|e| fail(1, format!("cannot list serial ports: {e}")))?;
        for p in &ports {
            say(false, &p.port_name);
        }
        if ports.is_empty() {
            say(true, "no serial ports found");
        }
        return Ok(0);
    }
    let Some(path) = args.file.clone() else { return Err(fail(2, "no drive file given (see --help)")) };
    if args.dry_run {
        let (file, _) = crate::read_file(&path).map_err(|e| fail(1, e))?;
        // Streamed: a long file's dump is many times its size.
        let mut out = std::io::BufWriter::new(std::io::stdout().lock());
        let _ = drive::dump::write_text(&mut out, &file).and_then(|()| {
            writeln!(out, "# estimated time: {} a pass", drive::duration_text(drive::estimate_seconds(&file)))?;
            out.flush()
        });
        return Ok(0);
    }
    let Some(port_name) = args.port.clone() else { return Err(fail(2, "--port is needed to play (or --dry-run)")) };
    if args.despite_reply && !(args.assume_sent || args.assume_not_sent) {
        return Err(fail(2, "--despite-reply stands by --assume-sent or --assume-not-sent: give one of them"));
    }
    let journal = args.journal.clone().unwrap_or_else(|| PathBuf::from(format!("{}.journal", path.display())));
    let mut repeat = Vec::new();
    if let Some(j) = &args.journal {
        repeat.push(format!("--journal {}", j.display()));
    }
    if let Some(b) = args.baud {
        repeat.push(format!("--baud {b}"));
    }
    if args.reply_limit != 1000 {
        repeat.push(format!("--reply-limit {}", args.reply_limit));
    }
    let opts = Options {
        drive_path: path.clone(),
        port: port_name.clone(),
        baud: args.baud,
        journal,
        resume: args.resume,
        assume_sent: (args.assume_sent || args.assume_not_sent).then_some(args.assume_sent),
        despite_reply: args.despite_reply,
        arm_profile: args.arm_profile.clone(),
        cycles: args.cycles,
        go_to_start: args.go_to_start,
        home: args.home,
        reply_timeout: args.reply_timeout.map(Duration::from_millis),
        reply_limit: Duration::from_millis(args.reply_limit),
        repeat,
    };

    // 1. Everything that needs no port: file, speed, journal, position.
    let prepared = crate::prepare(&opts).map_err(|e| fail(1, e))?;
    // 2. Ctrl-C must finish the sample in flight: without the handler,
    // nothing is sent at all.
    let stop = match console.stop {
        Some(stop) => stop,
        None => stop_on_ctrl_c().map_err(|e| fail(1, e))?,
    };
    // 3. The port, with the file's serial settings, and the probe.
    let mut port =
        open_port(&port_name, &prepared.file.header.profile.controller, prepared.baud).map_err(|e| fail(1, e))?;
    let timing = Timing::new(&prepared.file.header.profile.controller, prepared.baud, opts.reply_timeout);
    let log = Log::new(Box::new(std::io::stderr()), args.verbose);
    let protocol = prepared.file.header.profile.controller.kind.protocol();
    let line = Line::new(&mut port, opts.reply_limit).framed(protocol.frame());
    let mut host = Host { line, protocol, timing, log };
    let (homing, resuming) = (prepared.is_homing(), prepared.resuming_at());
    let ready = prepared.probe(&mut host).map_err(|e| fail(1, e))?;

    // 4. Show what will run; ask.
    let file = ready.file();
    let h = &file.header;
    say(
        true,
        &format!(
            "{}: {}, {}, estimated {} a pass{}",
            h.program_name,
            drive::counted(h.segment_count, "segment"),
            drive::counted(h.sample_count, "sample"),
            drive::duration_text(drive::estimate_seconds(file)),
            match (homing, resuming) {
                (true, _) => "; homing first, then to the file's start".to_string(),
                (_, Some(g)) => format!("; resuming at sample {}", g + 1),
                _ => String::new(),
            }
        ),
    );
    let arm = ready.arm_text();
    say(true, &arm);
    for note in ready.notes() {
        say(true, note);
    }
    if !args.yes {
        if !console.can_ask {
            return Err(fail(2, "confirm with --yes (standard input is not a terminal to ask on)"));
        }
        let profile = arm.split("; ").next().unwrap_or(&arm);
        let ask = if homing {
            format!(
                "The arm will move ({profile}): first each motor to its limit switch. Set the gripper open and the wrist roll at its mark (they have no switch). Type `yes` to start: "
            )
        } else {
            format!("The arm will move ({profile}). Type `yes` to start: ")
        };
        if !confirmed(&ask) {
            say(true, "not started");
            return Ok(1);
        }
    }

    // 5. Play.
    let total = file.header.sample_count;
    let bar = if args.quiet || !std::io::stderr().is_terminal() {
        indicatif::ProgressBar::hidden()
    } else {
        let bar = indicatif::ProgressBar::new(total);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:30} {pos} samples, ETA {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    };
    let started = Instant::now();
    let mut progress = |g: u64| bar.set_position(g + 1);
    let report = ready.run(&mut host, stop, &mut progress).map_err(|e| fail(1, e))?;
    bar.finish_and_clear();
    let took = started.elapsed().as_secs_f64();
    let elapsed = drive::duration_text(took);
    let (code, first) = match &report.outcome {
        Ok(Outcome::Completed) => {
            let n = report.played - report.to_start;
            let plural = |n: u64| if n == 1 { "" } else { "s" };
            let before = match report.to_start {
                0 => String::new(),
                k => format!(", after {k} sample{} to reach the file's start", plural(k)),
            };
            let bound = drive::duration_text(report.lower_bound_seconds);
            // To three places: the figure playback's speed is judged by.
            let ratio = match report.lower_bound_seconds {
                b if b > 0.0 => format!("{:.3}× ", took / b),
                _ => String::new(),
            };
            (0, format!("completed: {n} sample{} in {elapsed} ({ratio}the lower bound {bound}){before}", plural(n)))
        }
        Ok(Outcome::Stopped { .. }) => (130, String::new()),
        Err(f) => (1, format!("error: {f}")),
    };
    let to_stderr = code == 1;
    if !first.is_empty() {
        say(to_stderr, &first);
    }
    for line in &report.lines {
        say(to_stderr, line);
    }
    Ok(code)
}

/// A stop flag that Ctrl-C sets: a run then ends where the sample in
/// flight is done. Without it, nothing is sent at all (a stop could not
/// be clean). One a process.
pub fn stop_on_ctrl_c() -> Result<Arc<AtomicBool>, String> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst))
        .map_err(|e| format!("cannot install the Ctrl-C handler, so a stop could not be clean: {e}"))?;
    Ok(stop)
}

/// Asks `question` on standard error and reads the answer from standard
/// input: only `yes`, typed in full, is yes.
pub fn confirmed(question: &str) -> bool {
    let _ = write!(std::io::stderr(), "{question}");
    let mut answer = String::new();
    let _ = std::io::stdin().read_line(&mut answer);
    answer.trim() == "yes"
}

/// The port with the controller's serial settings (`baud` in place of
/// its own rate).
pub fn open_port(name: &str, c: &Controller, baud: u32) -> Result<Box<dyn serialport::SerialPort>, String> {
    serialport::new(name, baud)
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
        .map_err(|e| format!("cannot open {name}: {e}"))
}
