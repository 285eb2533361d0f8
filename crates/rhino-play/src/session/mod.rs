//! One run of a drive file on a port, in the order its checks must go:
//! [`prepare`] verifies the file, the journal and where the arm is, with no
//! port open; [`Prepared::probe`] asks the controller (queries only, no
//! motion); [`Ready::run`] moves the arm and says where it left it.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

mod checks;

use super::home::{self, HomeError};
use super::host::{Host, SPEED_MARGIN};
use super::journal::{self, Journal, JournalError, Loaded, Pending, Record, Standing};
use super::plan::{Counts, Plan, PlanError};
use super::report::{self, Report};
use super::schedule::floor_seconds;
use super::state::{ArmState, StateError, Store, counts_text};
use super::verdict::lost_digit_max;
use super::{Outcome, Player};
pub use checks::read_file;
use checks::{check_speed, check_switches};
use rhino_drive::{self as drive, DriveFile, Motor, ReadError, command};

pub struct Options {
    pub drive_path: PathBuf,
    /// The port as the operator names it.
    pub port: String,
    pub baud: Option<u32>,
    pub journal: PathBuf,
    pub resume: bool,
    /// The operator's word on a command the journal leaves unsettled.
    pub assume_sent: Option<bool>,
    pub cycles: Option<u64>,
    pub go_to_start: bool,
    pub home: bool,
    pub reply_timeout: Option<Duration>,
    pub reply_limit: Duration,
    /// Arguments every later command must repeat (`--journal`, `--baud`).
    pub repeat: Vec<String>,
}

#[derive(Debug, thiserror::Error)]
pub enum Refused {
    #[error("cannot read `{path}`: {error}")]
    Read { path: PathBuf, error: String },
    #[error("{path} is refused: {error}")]
    File { path: PathBuf, error: ReadError },
    #[error(
        "{path} is refused: at up to {fastest:.0} counts/s ({SPEED_MARGIN}× the profile's {speed} counts/s), a motor can finish a command of {step} counts before its confirming reply can come ({wire_ms:.2} ms on the line at {baud} baud), and the player could not tell it from a command lost on the line. This file can be played soundly with motors of up to {covered:.0} counts/s, or at a higher baud rate"
    )]
    Speed { path: PathBuf, speed: f64, fastest: f64, step: u8, wire_ms: f64, baud: u32, covered: f64 },
    #[error(transparent)]
    Plan(#[from] PlanError),
    #[error(transparent)]
    Journal(#[from] JournalError),
    #[error("cannot write the journal `{path}`: {error}")]
    JournalWrite { path: PathBuf, error: std::io::Error },
    #[error(transparent)]
    State(#[from] StateError),
    #[error("{0}")]
    Position(String),
    #[error("no reply on {port} at {settings}: is the controller on and in host mode?")]
    NoController { port: String, settings: String },
    #[error("{0}")]
    Unsettled(String),
    #[error("{0}; where the arm is, is not known: home it again with --home")]
    Home(#[from] HomeError),
}

/// How the run starts.
enum Start {
    /// From counts known exactly.
    Known(Counts),
    /// From wherever homing finds the arm.
    Home,
    /// Continuing a journal.
    Resume { loaded: Loaded, standing: Standing },
}

pub struct Prepared {
    pub file: DriveFile,
    pub baud: u32,
    sha: String,
    store: Store,
    start: Start,
    drive_path: PathBuf,
    port: String,
    journal: PathBuf,
    cycles: Option<u64>,
    assume_sent: Option<bool>,
    repeat: Vec<String>,
}

fn canonical(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf())
}

/// Every check that needs no port: the file, the speed it asks for, the
/// journal, and where the arm is.
pub fn prepare(opts: &Options) -> Result<Prepared, Refused> {
    let (file, bytes) = read_file(&opts.drive_path)?;
    let baud = opts.baud.unwrap_or(file.header.profile.controller.baud);
    check_speed(&opts.drive_path, &file, baud)?;
    let sha = drive::hex(&drive::sha256(&bytes));
    let store = Store::for_port(&opts.port)?;
    let state = store.load()?;
    let points_here = state.journal.as_ref().is_some_and(|j| canonical(j) == canonical(&opts.journal));
    let (name, port) = (opts.drive_path.display(), &opts.port);
    let start = if opts.resume {
        let loaded = journal::load(&opts.journal)?;
        if loaded.header.file_sha256 != sha {
            return Err(JournalError::OtherFile { path: opts.journal.clone() }.into());
        }
        if !points_here {
            let why = match &state.journal {
                Some(j) => format!("a later run's journal, `{}`, does", j.display()),
                None => "the arm has been moved or homed since".to_string(),
            };
            return Err(Refused::Position(format!(
                "the journal `{}` no longer says where the arm on {port} is: {why}. Start the file again (see --go-to-start and --home)",
                opts.journal.display()
            )));
        }
        if opts.cycles.is_some() && opts.cycles != loaded.header.cycles {
            let was = loaded.header.cycles.map_or("until stopped".to_string(), |n| n.to_string());
            return Err(Refused::Position(format!(
                "the run being resumed has --cycles {was}: resume without --cycles"
            )));
        }
        let plan = Plan::new(&file, loaded.header.base, loaded.header.cycles)?;
        let standing = journal::standing(&opts.journal, &loaded, &plan)?;
        Start::Resume { loaded, standing }
    } else if opts.home {
        Plan::new(&file, [0; drive::MOTORS], opts.cycles)?;
        Start::Home
    } else {
        let counts = match (state.counts, &state.journal) {
            (Some(c), _) => c,
            (None, Some(j)) => {
                return Err(Refused::Position(format!(
                    "a run on {port} did not finish, and only its journal `{}` says where the arm is: resume that run (with --resume), or home the arm with --home",
                    j.display()
                )));
            }
            (None, None) => {
                return Err(Refused::Position(format!(
                    "where the arm on {port} is, is not known: no run on this port has been recorded (in `{}`). Home it: rhino-play {name} --port {port} --home",
                    store.path().display()
                )));
            }
        };
        if points_here && !opts.go_to_start {
            return Err(Refused::Position(format!(
                "a run of {name} stopped before its end (journal `{}`): continue it with --resume, or start it again with --go-to-start",
                opts.journal.display()
            )));
        }
        let start = file.header.start_counts.map(i64::from);
        if counts != start && !opts.go_to_start {
            return Err(Refused::Position(format!(
                "the arm on {port} is at {}, not at the file's start {}: add --go-to-start to move it there first (a joint move within the limits), or --home",
                counts_text(&counts),
                counts_text(&start)
            )));
        }
        Plan::new(&file, counts, opts.cycles)?;
        Start::Known(counts)
    };
    let cycles = match &start {
        Start::Resume { loaded, .. } => loaded.header.cycles,
        _ => opts.cycles,
    };
    Ok(Prepared {
        file,
        baud,
        sha,
        store,
        start,
        drive_path: opts.drive_path.clone(),
        port: opts.port.clone(),
        journal: opts.journal.clone(),
        cycles,
        assume_sent: opts.assume_sent,
        repeat: opts.repeat.clone(),
    })
}

/// The line settings, as `9600 7E2`.
pub fn settings_text(file: &DriveFile, baud: u32) -> String {
    let c = &file.header.profile.controller;
    format!("{baud} {}{}{}", c.data_bits, c.parity.letter(), c.stop_bits)
}

pub struct Ready {
    prepared: Prepared,
    /// The first sample, the motors of it already sent (and of the sample
    /// after it, ahead), and the settlement of a command a killed run left
    /// pending, to record first.
    from: u64,
    sent: Vec<Motor>,
    ahead: Vec<Motor>,
    settle: Option<Record>,
}

impl Prepared {
    pub fn is_homing(&self) -> bool {
        matches!(self.start, Start::Home)
    }

    /// The sample the run resumes at, if it resumes.
    pub fn resuming_at(&self) -> Option<u64> {
        match &self.start {
            Start::Resume { standing, .. } => Some(standing.next),
            _ => None,
        }
    }

    /// `rhino-play FILE --port PORT` and the arguments to repeat.
    pub fn command_line(&self) -> String {
        let mut s = format!("rhino-play {} --port {}", self.drive_path.display(), self.port);
        for a in &self.repeat {
            s.push(' ');
            s.push_str(a);
        }
        s
    }

    /// Asks the controller what it can tell before anything moves: that it
    /// answers, that its switches agree with where the arm is said to be,
    /// and what became of a command a killed run left pending.
    pub fn probe(self, host: &mut Host) -> Result<Ready, Refused> {
        let settings = settings_text(&self.file, self.baud);
        let bits = host.switches().map_err(|_| Refused::NoController { port: self.port.clone(), settings })?;
        let (from, sent, ahead, settle) = match &self.start {
            Start::Known(counts) => {
                check_switches(&self.file, counts, bits, &[])?;
                (0, Vec::new(), Vec::new(), None)
            }
            Start::Home => (0, Vec::new(), Vec::new(), None),
            Start::Resume { standing, loaded } => {
                let plan = Plan::new(&self.file, loaded.header.base, loaded.header.cycles)?;
                let mut st = standing.clone();
                let settle = match standing.pending {
                    Some(p) => Some(self.settle_pending(host, &plan, standing, p)?),
                    None => None,
                };
                if let Some(Record::Sent { sample, motor, .. }) = settle {
                    st.add_sent(sample, motor);
                }
                st.pending = None;
                if !standing.ended {
                    check_switches(&self.file, &st.counts(&plan), bits, &st.moving())?;
                }
                (st.next, st.sent, st.ahead, settle)
            }
        };
        Ok(Ready { prepared: self, from, sent, ahead, settle })
    }

    /// A command announced and never settled: a motor still moving proves
    /// it arrived; otherwise the operator's word decides.
    fn settle_pending(&self, host: &mut Host, plan: &Plan, st: &Standing, p: Pending) -> Result<Record, Refused> {
        let Pending { sample: g, motor: m, step } = p;
        let n = step.unsigned_abs();
        let cmd = command(m, step);
        let r = host.remaining(m, false).map_err(|e| Refused::Unsettled(format!("cannot ask motor {m}: {e}")))?.value;
        // The motor was idle when the command was announced: counts to go
        // now that no lost digit leaves prove the whole command arrived.
        if r > lost_digit_max(n) && r <= n {
            host.log.info(format_args!("motor {m} is still moving ({r} to go): `{cmd}` arrived as sent"));
            return Ok(Record::Sent { sample: g, motor: m, step });
        }
        match self.assume_sent {
            Some(true) => Ok(Record::Sent { sample: g, motor: m, step }),
            Some(false) => Ok(Record::Unsent { sample: g, motor: m, step }),
            None => Err(Refused::Unsettled(format!(
                "`{cmd}` of sample {} ({}) may not have reached the arm as sent, and motor {m} is at rest, so the controller cannot tell: whether motor {m} moved, and by how much, is not known. {}. {}",
                g + 1,
                plan.describe(g),
                report::where_if(plan, st),
                report::ask_operator(&self.command_line(), m, step)
            ))),
        }
    }
}

impl Ready {
    pub fn file(&self) -> &DriveFile {
        &self.prepared.file
    }

    /// Homes (if asked), then plays; the arm's state and the journal are
    /// written ahead of every action. `Err` only for what stops before
    /// the first sample.
    pub fn run(self, host: &mut Host, stop: Arc<AtomicBool>, progress: &mut dyn FnMut(u64)) -> Result<Report, Refused> {
        let p = &self.prepared;
        let write = |e| Refused::JournalWrite { path: p.journal.clone(), error: e };
        let key = canonical(&p.journal);
        let (base, mut journal) = match &p.start {
            Start::Resume { loaded, .. } => {
                p.store.save(&ArmState { counts: None, journal: Some(key.clone()) })?;
                let mut j = Journal::append(&p.journal, loaded.valid_len).map_err(write)?;
                if let Some(r) = self.settle {
                    j.record(r).map_err(write)?;
                }
                (loaded.header.base, j)
            }
            start => {
                let base = match start {
                    Start::Known(c) => *c,
                    _ => {
                        // Nothing is known while homing: recorded first.
                        p.store.save(&ArmState::default())?;
                        let counts = home::home(host, &p.file.header.profile, &p.file.limits())?;
                        p.store.save(&ArmState { counts: Some(counts), journal: None })?;
                        counts
                    }
                };
                let header = journal::Header {
                    file_sha256: p.sha.clone(),
                    drive_path: p.drive_path.display().to_string(),
                    cycles: p.cycles,
                    base,
                };
                // The journal first, then the state that points to it: a
                // kill between the two leaves the counts known.
                let j = Journal::create(&p.journal, &header).map_err(write)?;
                p.store.save(&ArmState { counts: None, journal: Some(key.clone()) })?;
                (base, j)
            }
        };
        let plan = Plan::new(&p.file, base, p.cycles)?;
        let mut done = self.from;
        let outcome = {
            let mut count = |g: u64| {
                done = g + 1;
                progress(g);
            };
            let mut player = Player { plan: &plan, host, journal: &mut journal, stop, progress: &mut count };
            player.play(self.from, &self.sent, &self.ahead)
        };
        let c = &p.file.header.profile.controller;
        let lower_bound_seconds = (self.from..done).map(|g| floor_seconds(&plan.steps(g), c, p.baud)).sum();
        let (arm, mut lines) = report::after(&plan, &outcome, &p.journal, &p.command_line());
        let completed = matches!(outcome, Ok(Outcome::Completed));
        // The report stands even if the state cannot be written: the
        // operator reads where the arm is, and the journal still says.
        match p.store.save(&ArmState { counts: arm, journal: (!completed).then_some(key) }) {
            Ok(()) if completed => {
                let _ = std::fs::remove_file(&p.journal);
            }
            Ok(()) => {}
            Err(e) => lines.push(format!("{e}: the next run will need --resume or --home")),
        }
        let to_start = plan.to_start().saturating_sub(self.from).min(done - self.from);
        Ok(Report { outcome, played: done - self.from, to_start, lower_bound_seconds, lines })
    }
}
