//! One run of a drive file on a port, in the order its checks must go:
//! [`prepare`] verifies the file, the journal and where the arm is, with no
//! port open; [`Prepared::probe`] asks the controller (queries only, no
//! motion); [`Ready::run`] moves the arm and says where it left it.

use std::path::{Path, PathBuf};
use std::time::Duration;

mod absent;
mod checks;
mod probe;
mod probe_mark4;
mod ready;

pub use ready::Ready;

use super::arm;
use super::home::HomeError;
use super::host::SPEED_MARGIN;
use super::journal::{self, JournalError, Loaded, Standing};
use super::plan::{Counts, Plan, PlanError};
use super::report::{self};
use super::state::{ArmState, StateError, Store, counts_text};
use checks::check_speed;
pub use checks::read_file;
use rhino_drive::{self as drive, DriveFile, Profile, ReadError};

pub struct Options {
    pub drive_path: PathBuf,
    /// The port as the operator names it.
    pub port: String,
    pub baud: Option<u32>,
    pub journal: PathBuf,
    pub resume: bool,
    /// The operator's word on a command the journal leaves unsettled.
    pub assume_sent: Option<bool>,
    /// The operator's word stands though a stray reply is on record
    /// (`--despite-reply`).
    pub despite_reply: bool,
    /// With `home`: the operator states the arm's robot profile afresh,
    /// by its SHA-256 (16 to 64 hex digits): the file's (`--arm-profile`).
    pub arm_profile: Option<String>,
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
    Profile(String),
    #[error("{0}")]
    Position(String),
    #[error(
        "no reply on {port} at {settings}: is the controller on and in host mode? {where_}. Switching the controller off and on loses where the arm is (its motors hold nothing while it is off, and a command under way is lost): after that, home it: {command} --home. Otherwise, once it answers: {command}{again}"
    )]
    NoController { port: String, settings: String, where_: String, command: String, again: &'static str },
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
    Resume { loaded: Box<Loaded>, standing: Standing },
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
    despite_reply: bool,
    repeat: Vec<String>,
    /// Homing: the profile the state recorded for the arm, which the
    /// file's replaces as the operator stated (`--arm-profile`).
    replaces: Option<Profile>,
}

fn command_line(drive_path: &Path, port: &str, repeat: &[String]) -> String {
    let mut s = format!("rhino-play {} --port {port}", drive_path.display());
    for a in repeat {
        s.push(' ');
        s.push_str(a);
    }
    s
}

/// The arm's state for a run that homes, and the profile recorded for
/// the arm that the file's replaces. The file's profile becomes the
/// arm's where none is recorded, or where the operator states it
/// (`--arm-profile`); where another is recorded, the run is refused with
/// the differences named.
fn homing_state(
    opts: &Options,
    file: &DriveFile,
    loaded: Result<ArmState, StateError>,
) -> Result<(ArmState, Option<Profile>), Refused> {
    let fp = &file.header.profile;
    let (name, cmd) = (opts.drive_path.display(), command_line(&opts.drive_path, &opts.port, &opts.repeat));
    let stated = match &opts.arm_profile {
        Some(h) => {
            let full = drive::hex(&drive::profile_sha256(fp));
            let h = h.to_ascii_lowercase();
            if !(16..=64).contains(&h.len()) || !full.starts_with(&h) {
                return Err(Refused::Profile(format!(
                    "--arm-profile {h} is not the robot profile {name} was compiled for, {} (give its SHA-256, 16 to 64 hex digits of it)",
                    arm::describe(fp)
                )));
            }
            true
        }
        None => false,
    };
    let state = match loaded {
        Ok(s) => s,
        Err(_) if stated => ArmState::default(),
        // Counts the arm cannot be at: homing finds them; the profile stands.
        Err(StateError::Outside { arm, .. }) => ArmState { profile: Some(*arm), ..ArmState::default() },
        Err(e) => return Err(unknown_profile(opts, file, e)),
    };
    let replaces = match &state.profile {
        Some(p) if p != fp && !stated => {
            return Err(Refused::Profile(format!(
                "{name} was compiled for the robot profile {}, but the arm on {} was homed with {}; the file's values, the arm's in brackets: {}. The limits are the arm's: play a file compiled for its profile, or, if the arm is now the file's, home it stating so: {cmd} --home --arm-profile {}",
                arm::describe(fp),
                opts.port,
                arm::describe(p),
                arm::differences_text(p, fp),
                arm::short_hash(fp)
            )));
        }
        Some(p) if p != fp => Some(p.clone()),
        _ => None,
    };
    Ok((state, replaces))
}

/// A state file that cannot be read: nothing is known of the arm, not
/// even its profile, which homing must then be told.
fn unknown_profile(opts: &Options, file: &DriveFile, e: StateError) -> Refused {
    if !matches!(e, StateError::Damaged { .. }) {
        return e.into();
    }
    let fp = &file.header.profile;
    Refused::Profile(format!(
        "{e}: where the arm on {} is, and the robot profile it was homed with, are not known. If that profile is the one {} was compiled for, {}, home the arm stating so: {} --home --arm-profile {}",
        opts.port,
        opts.drive_path.display(),
        arm::describe(fp),
        command_line(&opts.drive_path, &opts.port, &opts.repeat),
        arm::short_hash(fp)
    ))
}

/// Refuses a run from a recorded state unless it names the file's
/// profile as the arm's.
fn check_arm(opts: &Options, file: &DriveFile, store: &Store, state: &ArmState) -> Result<(), Refused> {
    let fp = &file.header.profile;
    let (name, port) = (opts.drive_path.display(), &opts.port);
    let cmd = command_line(&opts.drive_path, port, &opts.repeat);
    match &state.profile {
        None => Err(Refused::Profile(format!(
            "the arm's state file `{}` does not say which robot profile the arm on {port} was homed with (an earlier rhino-play wrote it), so its limits are not known: home it: {cmd} --home",
            store.path().display()
        ))),
        Some(p) if p != fp => Err(Refused::Profile(format!(
            "{name} was compiled for the robot profile {}, but the arm on {port} was homed with {} (`{}`); the file's values, the arm's in brackets: {}. The limits are the arm's: play a file compiled for its profile, or, if the arm is now the file's, home it stating so: {cmd} --home --arm-profile {}",
            arm::describe(fp),
            arm::describe(p),
            store.path().display(),
            arm::differences_text(p, fp),
            arm::short_hash(fp)
        ))),
        Some(_) => Ok(()),
    }
}

fn canonical(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf())
}

/// Every check that needs no port: the file, the speed it asks for, the
/// journal, and where the arm is.
pub fn prepare(opts: &Options) -> Result<Prepared, Refused> {
    let (file, bytes) = read_file(&opts.drive_path)?;
    if let Some(why) = arm::not_builtin(&file.header.profile) {
        return Err(Refused::Profile(format!("{} is refused: {why}", opts.drive_path.display())));
    }
    let baud = opts.baud.unwrap_or(file.header.profile.controller.baud);
    if file.header.profile.controller.kind == drive::ControllerKind::Mark3 {
        // The verdicts of a step's reply; a Mark IV's positions are read back.
        check_speed(&opts.drive_path, &file, baud)?;
    }
    let sha = drive::hex(&drive::sha256(&bytes));
    let store = Store::for_port(&opts.port)?;
    let (state, replaces) = if opts.home {
        homing_state(opts, &file, store.load())?
    } else {
        (store.load().map_err(|e| unknown_profile(opts, &file, e))?, None)
    };
    let points_here = state.journal.as_ref().is_some_and(|j| canonical(j) == canonical(&opts.journal));
    let (name, port) = (opts.drive_path.display(), &opts.port);
    let start = if opts.resume {
        if !points_here {
            return Err(absent::refusal(opts, &file, &store, &state, &sha));
        }
        let loaded = journal::load(&opts.journal).map_err(|e| match e {
            // The state points here, so the journal was whole once: only
            // it said where the arm is.
            JournalError::Read { .. } | JournalError::NotAJournal { .. } => Refused::Position(format!(
                "{e}, and the arm's state `{}` says only it knows where the arm on {port} is: where the arm is, is not known. Home it: {} --home",
                store.path().display(),
                command_line(&opts.drive_path, port, &opts.repeat)
            )),
            e => e.into(),
        })?;
        if loaded.header.file_sha256 != sha {
            return Err(JournalError::OtherFile { path: opts.journal.clone() }.into());
        }
        check_arm(opts, &file, &store, &state)?;
        let plan = journal::plan(&opts.journal, &loaded, &file)?;
        if opts.cycles.is_some() && opts.cycles != loaded.header.cycles {
            let was = loaded.header.cycles.map_or("until stopped".to_string(), |n| n.to_string());
            return Err(Refused::Position(format!(
                "the run being resumed has --cycles {was}: resume without --cycles"
            )));
        }
        let standing = journal::standing(&opts.journal, &loaded, &plan)?;
        Start::Resume { loaded: Box::new(loaded), standing }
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
        check_arm(opts, &file, &store, &state)?;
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
        despite_reply: opts.despite_reply,
        repeat: opts.repeat.clone(),
        replaces,
    })
}

/// The line settings, as `9600 7E2`.
pub fn settings_text(file: &DriveFile, baud: u32) -> String {
    let c = &file.header.profile.controller;
    format!("{baud} {}{}{}", c.data_bits, c.parity.letter(), c.stop_bits)
}

impl Prepared {
    pub fn is_homing(&self) -> bool {
        matches!(self.start, Start::Home)
    }

    /// The probe got no reply: where the arm is, as far as this run
    /// knows, and how to go on.
    fn no_controller(&self) -> Refused {
        let (where_, again) = match &self.start {
            Start::Known(c) => (format!("The arm is at {}, at rest, as the arm's state records", counts_text(c)), ""),
            Start::Home => ("Where the arm is, is not known: homing finds it".to_string(), " --home"),
            Start::Resume { loaded, standing } => match Plan::new(&self.file, loaded.header.base, loaded.header.cycles)
            {
                Ok(plan) => {
                    let mut w = report::where_if(&plan, standing);
                    w[..1].make_ascii_uppercase();
                    (w, " --resume")
                }
                Err(_) => ("Where the arm is, the journal says".to_string(), " --resume"),
            },
        };
        Refused::NoController {
            port: self.port.clone(),
            settings: settings_text(&self.file, self.baud),
            where_,
            command: self.command_line(),
            again,
        }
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
        command_line(&self.drive_path, &self.port, &self.repeat)
    }

    /// The arm's robot profile, by name and hash, for the operator to
    /// confirm: the file's, which it must be (or, homing, becomes).
    pub fn arm_text(&self) -> String {
        let p = &self.file.header.profile;
        let mut s = format!("the arm's robot profile: {}", arm::describe(p));
        if self.is_homing() {
            match &self.replaces {
                Some(old) => s.push_str(&format!(
                    "; homing records it as the arm's, in place of {} (the file's values, the old in brackets: {})",
                    arm::describe(old),
                    arm::differences_text(old, p)
                )),
                None => s.push_str("; homing records it as the arm's"),
            }
        }
        s
    }
}
