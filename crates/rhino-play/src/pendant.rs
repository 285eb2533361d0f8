//! The arm moved a step at a time from a terminal, as a teach pendant
//! moves it (the monitor's CONNECT, JOG, HOME, DISCONNECT), under the
//! player's rules: the port opened and probed as a run opens it, the
//! arm's position known (its per-port state, or homing), the arm's own
//! profile and limits, every command confirmed by its reply, and the
//! state written ahead of every motion, so that a crash never leaves it
//! saying the arm is where it is not.
//!
//! What to move and whether it is safe to (the work cell) is the caller's
//! to decide: [`Pendant::go`] takes the samples, absolute counts, and
//! refuses only what the controller cannot be sent (a step over the
//! profile's largest, counts outside the limits).

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use super::home;
use super::host::{Host, HostError, Timing};
use super::line::Line;
use super::log::Log;
use super::mark3::home as mark3_home;
use super::mark3::verdict::Verdict;
use super::plan::Counts;
use super::state::{ArmState, StateError, Store, counts_text, outside};
use rhino_drive::{MOTORS, Motor, Profile};

/// How long a reply may take on a line the pendant opened: the player's
/// default (`--reply-limit`).
const REPLY_LIMIT: Duration = Duration::from_millis(1000);

#[derive(Debug, thiserror::Error)]
pub enum PendantError {
    #[error("{0}")]
    Open(String),
    #[error(transparent)]
    State(#[from] StateError),
    #[error("{0}")]
    Refused(String),
    /// The line failed or a command was not confirmed: where the arm is
    /// is no longer known.
    #[error("{what}; where the arm is, is not known now: HOME it")]
    Lost { what: String },
    #[error("{0}; where the arm is, is not known: HOME it again")]
    Home(#[from] home::HomeError),
}

pub struct Pendant {
    port: Box<dyn serialport::SerialPort>,
    name: String,
    store: Store,
    profile: Profile,
    /// Known counts: from the state, or from homing.
    counts: Option<Counts>,
    /// Why the state gave no counts.
    why_unknown: String,
    timing: Timing,
    /// Nothing is owed on the line: the next operation need not wait out
    /// replies an earlier process may still be owed.
    settled: bool,
}

impl Pendant {
    /// Opens `port` for an arm of `profile` and asks for its switches.
    /// The state must record no other profile for the arm (its limits
    /// would be another's); counts recorded must agree with the switches.
    pub fn connect(port: &str, profile: &Profile) -> Result<Pendant, PendantError> {
        if profile.controller.kind != rhino_drive::ControllerKind::Mark3 {
            return Err(PendantError::Refused(format!(
                "the teach commands drive a Mark III, and `{}` is for a {}: compile and play its programs with rhino-play instead",
                profile.name,
                profile.controller.kind.protocol().name()
            )));
        }
        let store = Store::for_port(port)?;
        // A state that cannot be believed is no position, not a reason
        // to refuse the port: HOME finds the arm.
        let (state, doubt) = match store.load() {
            Ok(s) => (s, None),
            Err(e @ (StateError::Outside { .. } | StateError::Damaged { .. })) => (ArmState::default(), Some(e)),
            Err(e) => return Err(e.into()),
        };
        if let Some(p) = &state.profile
            && p != profile
        {
            return Err(PendantError::Refused(format!(
                "the arm on {port} was homed with the robot profile {}, not {} (`{}`); the values differ: {}. The limits are the arm's: name its profile in the world file's `robot`, or, if the arm is now this one, home it stating so: rhino-play FILE --port {port} --home --arm-profile {}",
                super::arm::describe(p),
                super::arm::describe(profile),
                store.path().display(),
                super::arm::differences_text(profile, p),
                super::arm::short_hash(profile)
            )));
        }
        let store_path = store.path().display().to_string();
        let c = &profile.controller;
        let port_handle = super::shell::open_port(port, c, c.baud).map_err(PendantError::Open)?;
        let timing = Timing::new(c, c.baud, None);
        let mut pendant = Pendant {
            port: port_handle,
            name: port.to_string(),
            store,
            profile: profile.clone(),
            // As a run: counts only at rest, and only of a known profile.
            counts: state.counts.filter(|_| state.journal.is_none() && state.profile.is_some()),
            why_unknown: match (&doubt, &state.journal) {
                (Some(e), _) => e.to_string(),
                (None, Some(j)) => format!(
                    "a run did not finish, and only its journal `{}` says where the arm is (rhino-play --resume continues it)",
                    j.display()
                ),
                (None, None) => format!("its state `{}` records no resting counts", store_path),
            },
            timing,
            settled: false,
        };
        let bits = pendant.with_host(|h| h.switches()).map_err(|e: HostError| {
            PendantError::Open(format!(
                "no reply on {port}: is the controller on and in host mode? ({e}); nothing was moved"
            ))
        })?;
        if let Some(counts) = pendant.counts {
            mark3_home::switches_agree(profile, &counts, bits, &[]).map_err(PendantError::Refused)?;
        }
        Ok(pendant)
    }

    pub fn port(&self) -> &str {
        &self.name
    }

    /// The arm's counts, if known.
    pub fn counts(&self) -> Option<Counts> {
        self.counts
    }

    /// Why the position is not known and how to know it, if it is not.
    pub fn unknown_text(&self) -> String {
        format!(
            "where the arm on {} is, is not known ({}): HOME drives motors C..F to their limit switches (set the gripper open and the wrist roll at its mark first)",
            self.name, self.why_unknown
        )
    }

    /// A [`Host`] on the port for one operation, which leaves the line
    /// settled.
    fn with_host<T, E: From<HostError>>(&mut self, f: impl FnOnce(&mut Host) -> Result<T, E>) -> Result<T, E> {
        let c = &self.profile.controller;
        let mut line = Line::new(&mut self.port, REPLY_LIMIT).framed(c.kind.protocol().frame());
        if self.settled {
            line.nothing_owed();
        }
        let mut host = Host { line, protocol: c.kind.protocol(), timing: self.timing, log: Log::silent() };
        let out = f(&mut host);
        // Whatever it did, what is owed is waited out before the next.
        let settled = host.settle();
        self.settled = settled.is_ok();
        let v = out?;
        settled?;
        Ok(v)
    }

    fn save(&self, counts: Option<Counts>) -> Result<(), StateError> {
        self.store.save(&ArmState { counts, journal: None, profile: Some(self.profile.clone()) })
    }

    /// Homes the arm by the player's homing, recording the profile as the
    /// arm's; nothing is known while it runs.
    pub fn home(&mut self) -> Result<Counts, PendantError> {
        self.counts = None;
        self.save(None)?;
        let (profile, limits) = (self.profile.clone(), self.profile.limits());
        let counts = self.with_host(|h| mark3_home::home(h, &profile, &limits).map_err(Homing::Home))?;
        self.save(Some(counts))?;
        self.counts = Some(counts);
        Ok(counts)
    }

    /// Moves the arm through `samples` (absolute counts), each sample's
    /// commands largest step first, each confirmed, every motor waited
    /// for; the state says "not known" while it moves and the counts once
    /// it is at rest. `stop` set ends it where a sample is done: the
    /// counts it returns are where the arm rests.
    pub fn go(&mut self, samples: &[Counts], stop: &AtomicBool) -> Result<Counts, PendantError> {
        let Some(mut at) = self.counts else { return Err(PendantError::Refused(self.unknown_text())) };
        let (limits, most) = (self.profile.limits(), i64::from(self.profile.controller.max_counts_per_command));
        let mut prev = at;
        for s in samples {
            if let Some((m, c, l)) = outside(s, &limits) {
                return Err(PendantError::Refused(format!(
                    "motor {m} at {c} counts is outside its limits {} to {}: nothing was sent",
                    l.min, l.max
                )));
            }
            if (0..MOTORS).any(|m| (s[m] - prev[m]).abs() > most) {
                return Err(PendantError::Refused(format!(
                    "a step of more than {most} counts cannot be sent in one command: nothing was sent"
                )));
            }
            prev = *s;
        }
        self.save(None)?;
        self.counts = None;
        for s in samples {
            if stop.load(Ordering::SeqCst) {
                break;
            }
            let steps: [i8; MOTORS] = std::array::from_fn(|m| (s[m] - at[m]) as i8);
            self.sample(&steps).map_err(|what| PendantError::Lost { what })?;
            at = *s;
        }
        self.save(Some(at))?;
        self.counts = Some(at);
        Ok(at)
    }

    /// One sample: each command confirmed, then every motor polled to 0.
    fn sample(&mut self, steps: &[i8; MOTORS]) -> Result<(), String> {
        let order = super::schedule::order(steps);
        self.with_host(|h| {
            let mut due: Vec<(Motor, Instant)> = Vec::new();
            for &m in &order {
                let step = steps[m.index()];
                // As the player: nothing owed, so the reply is this command's.
                h.settle()?;
                let sent = h.command(m, step)?;
                if sent.verdict != Verdict::Confirmed {
                    return Err(HostError::NoReply { queries: 0 });
                }
                due.push((m, sent.at + h.timing.deadline(step.unsigned_abs())));
            }
            for (m, deadline) in due {
                let mut again = false;
                loop {
                    let a = h.remaining(m, again)?;
                    if a.value == 0 {
                        break;
                    }
                    if a.asked > deadline {
                        return Err(HostError::NoReply { queries: 0 });
                    }
                    again = true;
                    std::thread::sleep(h.timing.reply_timeout.min(Duration::from_millis(20)));
                }
            }
            Ok(())
        })
        .map_err(|e| match e {
            HostError::NoReply { queries: 0 } => {
                format!(
                    "a command of {} was not confirmed, or a motor did not finish in time",
                    counts_text(&step_counts(steps))
                )
            }
            e => format!("the line to the controller failed: {e}"),
        })
    }

    /// Records where the arm is for a later `rhino-play`, and closes the
    /// port.
    pub fn disconnect(self) -> Result<Option<Counts>, PendantError> {
        self.save(self.counts)?;
        Ok(self.counts)
    }

    /// The state file of the port.
    pub fn state_path(&self) -> &std::path::Path {
        self.store.path()
    }
}

/// Homing's own failure, or the line's after it.
enum Homing {
    Home(home::HomeError),
    Line(HostError),
}

impl From<HostError> for Homing {
    fn from(e: HostError) -> Self {
        Homing::Line(e)
    }
}

impl From<Homing> for PendantError {
    fn from(e: Homing) -> Self {
        match e {
            Homing::Home(e) => e.into(),
            Homing::Line(e) => PendantError::Lost { what: format!("the line failed after homing: {e}") },
        }
    }
}

fn step_counts(steps: &[i8; MOTORS]) -> Counts {
    std::array::from_fn(|m| i64::from(steps[m]))
}
