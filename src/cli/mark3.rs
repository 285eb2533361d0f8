//! `rhino virtual-mark3`: a stand-in Mark III on a pseudo-terminal.

use std::io::{Read, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use rhino::mark3::{self, Config, DEFAULT_SWITCHES, Faults, LETTERS, MOTORS, PtyPort};
use serialport::SerialPort;

#[derive(clap::Args)]
pub struct Mark3Args {
    /// Motor speed, counts a second (the XR-2 profile assumes 150).
    #[arg(long, default_value_t = 150.0)]
    speed: f64,
    /// Enforce this line rate in baud (11 bits a character, 7E2).
    #[arg(long)]
    line_rate: Option<u32>,
    /// Counts at power-on, e.g. `A30,F-107` (others 0).
    #[arg(long)]
    start: Option<String>,
    /// Write every executed move command (and protocol errors) here.
    #[arg(long)]
    log: Option<PathBuf>,
    /// Fault: drop the Nth received byte (1-based; may repeat).
    #[arg(long)]
    drop_byte: Vec<u64>,
    /// Fault: motor X stalls at count N, as `X:N` (may repeat).
    #[arg(long)]
    stall: Vec<String>,
    /// Fault: every Nth reply is a garbage byte.
    #[arg(long)]
    garbage_every: Option<u64>,
    /// Fault: hang up after N received bytes, at the next answered query.
    #[arg(long)]
    hangup_after: Option<u64>,
}

fn letter(s: &str) -> Result<usize, String> {
    let c = s.trim().chars().next().ok_or("empty motor letter")?.to_ascii_uppercase();
    LETTERS.iter().position(|l| *l == c).ok_or_else(|| format!("`{s}` is not a motor letter A..H"))
}

fn counts(spec: &str) -> Result<(usize, i64), String> {
    let spec = spec.trim();
    let (l, n) = spec.split_at(spec.char_indices().nth(1).map_or(spec.len(), |(i, _)| i));
    let n = n.trim_start_matches(':');
    Ok((letter(l)?, n.parse().map_err(|_| format!("`{spec}`: expected a motor letter and a count, like F-107"))?))
}

pub fn run(args: &Mark3Args) -> Result<ExitCode, ExitCode> {
    let bad = |e: String| {
        eprintln!("error: {e}");
        ExitCode::from(2)
    };
    let mut start = [0i64; MOTORS];
    for spec in args.start.iter().flat_map(|s| s.split(',')).filter(|s| !s.trim().is_empty()) {
        let (m, n) = counts(spec).map_err(bad)?;
        start[m] = n;
    }
    let stall = args.stall.iter().map(|s| counts(s)).collect::<Result<Vec<_>, _>>().map_err(bad)?;
    let config = Config {
        speed: args.speed,
        line_rate: args.line_rate,
        start,
        switches: DEFAULT_SWITCHES,
        faults: Faults {
            drop_bytes: args.drop_byte.clone(),
            stall,
            garbage_every: args.garbage_every,
            late: None,
            hangup_after: args.hangup_after,
        },
    };
    let (master, slave) =
        serialport::TTYPort::pair().map_err(|e| bad(format!("cannot open a pseudo-terminal: {e}")))?;
    let name = slave.name().unwrap_or_default();
    let _ = writeln!(std::io::stdout(), "{name}");
    let _ = std::io::stdout().flush();
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::SeqCst));
    }
    {
        // End of standard input ends the controller, as a signal does.
        let stop = stop.clone();
        std::thread::spawn(move || {
            let mut sink = Vec::new();
            let _ = std::io::stdin().read_to_end(&mut sink);
            stop.store(true, Ordering::SeqCst);
        });
    }
    let mut log: Box<dyn Write> = match &args.log {
        Some(p) => Box::new(std::fs::File::create(p).map_err(|e| bad(format!("cannot write `{}`: {e}", p.display())))?),
        None => Box::new(std::io::sink()),
    };
    let report = mark3::run(&config, Box::new(PtyPort { master: Some(master), slave: Some(slave) }), stop, &mut log);
    let _ = log.flush();
    // The reader may be gone; the counts were still the last word.
    let _ = writeln!(std::io::stdout(), "{}", mark3::counts_line(&report.final_counts));
    Ok(ExitCode::SUCCESS)
}
