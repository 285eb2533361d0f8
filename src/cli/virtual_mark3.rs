//! `rhino virtual-mark3` and `rhino virtual-mark4`: a stand-in Mark III
//! or Mark IV on a pseudo-terminal, with the same faults.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::Ordering;
use std::time::Duration;

use rhino_drive::{Motor, PORTS};
use rhino_play::sim::{self as mark3, Config, DEFAULT_SWITCHES, Faults, Late};

#[derive(clap::Args)]
pub struct Mark3Args {
    /// Motor speed, counts a second (the XR-2 profile assumes 150).
    #[arg(long, value_name = "COUNTS", default_value_t = 150.0, value_parser = speed, allow_negative_numbers = true)]
    speed: f64,
    /// Enforce this line rate in baud (11 bits a character, 7E2).
    #[arg(long, value_name = "BAUD", value_parser = at_least_one::<u32>, allow_negative_numbers = true)]
    line_rate: Option<u32>,
    /// Counts at power-on, e.g. `A30,F-107` (others 0).
    #[arg(long, value_name = "COUNTS", value_parser = start)]
    start: Option<Start>,
    /// Motor X's limit switch at count S (nonzero; X in C..H), as `X:S`:
    /// closed from S on, away from the reference. May repeat; replaces the
    /// default switches, C, D, E and F at -50.
    #[arg(long = "switch", value_name = "X:S", value_parser = switch, conflicts_with = "no_switches")]
    switches: Vec<(Motor, i64)>,
    /// No limit switches at all (every `I` bit stays set).
    #[arg(long)]
    no_switches: bool,
    /// End when standard input ends (without it, standard input is not read
    /// and only SIGINT or SIGTERM ends the controller).
    #[arg(long)]
    exit_on_eof: bool,
    /// Write every executed move command (and faults and protocol errors) here.
    #[arg(long, value_name = "FILE")]
    log: Option<PathBuf>,
    /// With --log: each move's line also gives when its motor started (its
    /// carriage return arrived) and when it stops (its count done), seconds
    /// from the controller's start: `F-12 start=0.004583 stop=0.084583`
    /// (`stop=never` for a stall).
    #[arg(long, requires = "log")]
    log_times: bool,
    /// Fault: drop the Nth received byte (1-based; may repeat).
    #[arg(long, value_name = "N", value_parser = at_least_one::<u64>, allow_negative_numbers = true)]
    drop_byte: Vec<u64>,
    /// Fault: motor X stalls at count N, as `X:N` (may repeat).
    #[arg(long, value_name = "X:N", value_parser = motor_count)]
    stall: Vec<(Motor, i64)>,
    /// Fault: every Nth reply (`X?` and `I` answers counted alike) is the
    /// garbage byte 0x15 instead.
    #[arg(long, value_name = "N", value_parser = at_least_one::<u64>, allow_negative_numbers = true)]
    garbage_every: Option<u64>,
    /// Fault: every Nth reply is held back (with --late-ms); replies after
    /// it wait behind it.
    #[arg(long, value_name = "N", value_parser = at_least_one::<u64>, allow_negative_numbers = true)]
    late_every: Option<u64>,
    /// How long a late reply is held back, in milliseconds.
    #[arg(long, value_name = "MS", value_parser = at_least_one::<u64>, allow_negative_numbers = true)]
    late_ms: Option<u64>,
    /// Fault: hang up after N received bytes, once the next `X?` is answered.
    #[arg(long, value_name = "N", value_parser = whole, allow_negative_numbers = true)]
    hangup_after: Option<u64>,
    /// A move whose carriage return is lost takes every byte after it as
    /// its own until a carriage return comes, answering nothing
    /// meanwhile (a real Mark III's behaviour here is not documented;
    /// without this, the byte that breaks a move starts afresh).
    #[arg(long)]
    hold_partial: bool,
}

/// Counts a second: a finite number above 0.
fn speed(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err("expected counts a second, a finite number above 0".into()),
    }
}

fn at_least_one<T: std::str::FromStr + PartialOrd + From<u8>>(s: &str) -> Result<T, String> {
    match s.trim().parse::<T>() {
        Ok(v) if v >= T::from(1) => Ok(v),
        _ => Err("expected a whole number, at least 1".into()),
    }
}

fn whole(s: &str) -> Result<u64, String> {
    s.trim().parse().map_err(|_| "expected a whole number".to_string())
}

fn letter(s: &str) -> Result<Motor, String> {
    let c = s.trim().chars().next().ok_or("expected a motor letter")?;
    Motor::from_letter(c).ok_or_else(|| format!("`{s}` is not a motor letter A..H"))
}

/// `F-107` or `F:-107`: a motor and a count.
fn motor_count(spec: &str) -> Result<(Motor, i64), String> {
    let spec = spec.trim();
    let (l, n) = spec.split_at(spec.char_indices().nth(1).map_or(spec.len(), |(i, _)| i));
    let n = n.strip_prefix(':').unwrap_or(n);
    let m = letter(l)?;
    Ok((m, n.parse().map_err(|_| "expected a motor letter and a count, like F:-107".to_string())?))
}

fn switch(spec: &str) -> Result<(Motor, i64), String> {
    let (m, s) = motor_count(spec)?;
    if rhino_drive::ControllerKind::Mark3.protocol().switch_bit(m).is_none() {
        return Err("only motors C..H have a switch bit".into());
    }
    if s == 0 {
        return Err("a switch sits at a nonzero count, off the reference".into());
    }
    Ok((m, s))
}

/// The counts at power-on, each motor at most once.
#[derive(Clone, Debug)]
struct Start([i64; PORTS]);

fn start(list: &str) -> Result<Start, String> {
    let mut counts = [None; PORTS];
    for spec in list.split(',').filter(|s| !s.trim().is_empty()) {
        let (m, n) = motor_count(spec)?;
        if counts[m.index()].replace(n).is_some() {
            return Err(format!("motor {m} given twice"));
        }
    }
    Ok(Start(counts.map(|c| c.unwrap_or(0))))
}

/// One entry a motor, from flags that may repeat.
fn per_motor(flag: &str, specs: &[(Motor, i64)]) -> Result<[Option<i64>; PORTS], String> {
    let mut out = [None; PORTS];
    for &(m, n) in specs {
        if out[m.index()].replace(n).is_some() {
            return Err(format!("{flag} for motor {m} given twice"));
        }
    }
    Ok(out)
}

fn config(args: &Mark3Args) -> Result<Config, String> {
    let switches = if args.no_switches {
        [None; PORTS]
    } else if args.switches.is_empty() {
        DEFAULT_SWITCHES
    } else {
        per_motor("--switch", &args.switches)?
    };
    per_motor("--stall", &args.stall)?;
    let late = match (args.late_every, args.late_ms) {
        (Some(every), Some(ms)) => Some(Late { every, hold: Duration::from_millis(ms) }),
        (None, None) => None,
        _ => return Err("--late-every and --late-ms go together".into()),
    };
    Ok(Config {
        speed: args.speed,
        line_rate: args.line_rate,
        start: args.start.as_ref().map_or([0; PORTS], |s| s.0),
        switches,
        faults: Faults {
            drop_bytes: args.drop_byte.clone(),
            stall: args.stall.clone(),
            garbage_every: args.garbage_every,
            late,
            hangup_after: args.hangup_after,
            hold_partial: args.hold_partial,
        },
        log_times: args.log_times,
    })
}

pub fn run(args: &Mark3Args, kind: rhino_drive::ControllerKind) -> Result<ExitCode, ExitCode> {
    let bad = |e: String| {
        eprintln!("error: {e}");
        ExitCode::from(2)
    };
    if kind == rhino_drive::ControllerKind::Mark4
        && (!args.switches.is_empty() || args.no_switches || args.hold_partial)
    {
        return Err(bad(
            "--switch, --no-switches and --hold-partial are the Mark III's: a Mark IV's switches are at each motor's 0, and it drops a malformed command at its carriage return".into(),
        ));
    }
    let config = config(args).map_err(bad)?;
    let mut log: Box<dyn Write> = match &args.log {
        Some(p) => Box::new(std::fs::File::create(p).map_err(|e| bad(format!("cannot write `{}`: {e}", p.display())))?),
        None => Box::new(std::io::sink()),
    };
    let stop = mark3::stop_on_signal().map_err(|e| bad(format!("cannot catch SIGINT and SIGTERM: {e}")))?;
    let (port, name) = mark3::pty().map_err(|e| bad(format!("cannot open a pseudo-terminal: {e}")))?;
    let _ = writeln!(std::io::stdout(), "{name}");
    let _ = std::io::stdout().flush();
    if args.exit_on_eof {
        // End of standard input ends the controller, as a signal does.
        let stop = stop.clone();
        std::thread::spawn(move || {
            let _ = std::io::copy(&mut std::io::stdin().lock(), &mut std::io::sink());
            stop.store(true, Ordering::SeqCst);
        });
    }
    let report = match kind {
        rhino_drive::ControllerKind::Mark3 => mark3::run(&config, Box::new(port), stop, &mut log),
        rhino_drive::ControllerKind::Mark4 => mark3::mark4::run(&config, Box::new(port), stop, &mut log),
    };
    let _ = log.flush();
    // The reader may be gone; the counts were still the last word.
    let _ = writeln!(std::io::stdout(), "{}", mark3::counts_line(&report.final_counts));
    let _ = std::io::stdout().flush();
    Ok(ExitCode::SUCCESS)
}
