//! Playback of a verified drive file over a serial line, the grbl way:
//! send, then wait for the controller's answer, never ahead of it. Each
//! command is announced in the journal, then sent with a query of its
//! motor; the reply settles what the controller executed, or playback
//! stops saying it is not known. Each sample ends only when every
//! commanded motor reports 0; a motor starts the next sample's step before
//! that only where the file lets it ([`Plan::ahead`]), one sample ahead at
//! most. Nothing is skipped, nothing sent twice, nothing sent to a moving
//! motor, nothing counted as sent or unsent on a guess.
//!
//! The public surface:
//! - a run, in the order its checks go: [`prepare`] (no port) →
//!   [`Prepared::probe`] (queries only) → [`Ready::run`] → [`Report`];
//!   [`Options`], [`Refused`], [`read_file`], [`settings_text`];
//! - the host's side of the line: [`Host`] with its [`Timing`], over a
//!   [`Line`] on any [`Link`] (a serial port is one), logging to a [`Log`];
//! - what a run plays and why it stopped: [`Plan`], [`Player`],
//!   [`Outcome`], [`Failure`];
//! - [`journal`], the write-ahead journal's format, reader and writer;
//! - [`state`], where the arm on each port is and which robot profile it
//!   was homed with;
//! - [`schedule`], the order of a sample's commands and the timing of its
//!   polls, and the least time a sample can take;
//! - [`pendant`], the arm moved a step at a time (the monitor's teach
//!   commands), under the player's rules;
//! - [`sim`], a virtual Mark III: the controller's side of the line;
//! - [`Args`] and [`command`]: the `rhino-play` command line; [`shell`],
//!   the command's whole run (port, probe, typed confirmation, Ctrl-C),
//!   which the binary and the monitor's ROBOT both call;

#![forbid(unsafe_code)]

mod args;
mod arm;
mod failure;
mod home;
mod host;
pub mod journal;
mod line;
mod link;
mod log;
mod mark4;
pub mod pendant;
mod plan;
mod report;
pub mod schedule;
mod session;
pub mod shell;
pub mod sim;
pub mod state;
mod verdict;

pub use args::{Args, command};
pub use failure::{Failure, InFlight};
pub use host::{Host, SPEED_MARGIN, Timing};
pub use line::Line;
pub use link::Link;
pub use log::Log;
pub use plan::{Counts, Place, Plan};
pub use report::Report;
pub use session::{Options, Prepared, Ready, Refused, prepare, read_file, settings_text};

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use host::{HostError, Sent};
use journal::{Journal, Record};
use rhino_drive::{MOTORS, Motor};
use schedule::Polling;
use verdict::Verdict;

pub enum Outcome {
    Completed,
    /// Stopped on request before sample `next` was done, every earlier one
    /// done, every motor at rest: the motors in `sent` had gone ahead and
    /// made their step of `next`, the others nothing of it.
    Stopped {
        next: u64,
        sent: Vec<Motor>,
    },
}

pub struct Player<'a, 'h> {
    pub plan: &'a Plan<'a>,
    pub host: &'a mut Host<'h>,
    pub journal: &'a mut Journal,
    pub stop: Arc<AtomicBool>,
    /// Called after each finished sample, with its number.
    pub progress: &'a mut dyn FnMut(u64),
}

fn on_line(sample: u64, in_flight: InFlight, motor: Motor) -> impl Fn(HostError) -> Failure {
    move |e| match e {
        HostError::Line(e) => Failure::Line { sample, error: e.to_string(), in_flight },
        HostError::NoReply { queries } => Failure::NoReply { motor, sample, queries, in_flight },
    }
}

impl Player<'_, '_> {
    /// Plays the plan from sample `from`, whose commands to the motors in
    /// `sent` (and to those in `ahead`, of the sample after it) were
    /// executed before a restart: those are waited for, not sent again.
    pub fn play(&mut self, from: u64, sent: &[Motor], ahead: &[Motor]) -> Result<Outcome, Failure> {
        let outcome = match self.plan.file.header.profile.controller.kind {
            rhino_drive::ControllerKind::Mark3 => self.play_samples(from, sent, ahead),
            // Absolute positions, read back: what a restart sent is sent again.
            rhino_drive::ControllerKind::Mark4 => mark4::play(self, from),
        };
        // A sample's `done` waits for the next record; whatever ended the
        // run, it goes to disk now (a failure here only leaves the journal
        // short of it: see `Journal::defer`).
        if let Err(e) = self.journal.flush() {
            self.host.log.info(format_args!("could not record the last sample's end in the journal: {e}"));
        }
        outcome
    }

    /// The samples on the schedule of [`schedule`]: each sample's commands,
    /// largest step first, each confirmed before the next; then each motor
    /// polled when it is due to be done, the one due first first. A sample
    /// is done when every motor of it has reported 0. Where the file lets a
    /// motor ahead ([`Plan::ahead`]), a motor done with this sample starts
    /// its step of the next one while the others finish, once every command
    /// of this one is confirmed; never further ahead than that.
    fn play_samples(&mut self, from: u64, sent: &[Motor], ahead: &[Motor]) -> Result<Outcome, Failure> {
        let timing = Polling::of(self.host);
        if self.plan.total().is_some_and(|t| from >= t) {
            return self.completed();
        }
        let mut w = Window::new(self.plan, from, self.plan.position_after(from));
        w.enter(self.plan, sent)?;
        let now = Instant::now();
        let steps = w.steps;
        // A motor that went ahead had reported 0 for this sample: it is
        // under way in the next one only.
        for &m in sent.iter().filter(|m| steps[m.index()] != 0 && !ahead.contains(m)) {
            w.resumed(m, w.g, steps[m.index()], now, self.host);
        }
        w.open_next(self.plan);
        for &m in ahead {
            let step = self.plan.steps(w.g + 1)[m.index()];
            w.next_to_send.retain(|x| *x != m);
            w.next_sent.push(m);
            w.resumed(m, w.g + 1, step, now, self.host);
        }
        let mut stopping = false;
        let mut last: Option<Motor> = None;
        let (mut polled, mut since) = (self.host.line_queries(), Instant::now());
        loop {
            if !stopping && w.to_send.is_empty() && !w.running.iter().any(|r| r.sample == w.g) {
                let polls = self.host.line_queries() - polled;
                self.host.log.info(format_args!(
                    "sample {}: every motor done after {polls} polls, {:.0?}",
                    w.g + 1,
                    since.elapsed()
                ));
                (polled, since) = (self.host.line_queries(), Instant::now());
                // Written with the next announcement: one sync less between
                // this sample's end and the next one's start.
                self.journal.defer(Record::Done { sample: w.g });
                (self.progress)(w.g);
                if self.plan.total().is_some_and(|t| w.g + 1 >= t) {
                    break;
                }
                let sent = w.advance();
                w.enter(self.plan, &sent)?;
                if !self.stop.load(Ordering::SeqCst) {
                    w.open_next(self.plan);
                } else if !w.to_send.is_empty() || w.cur_sent.is_empty() {
                    // A sample whose motors all went ahead is let finish:
                    // the run stops at the next, with nothing of it sent.
                    stopping = true;
                }
            } else if self.stop.load(Ordering::SeqCst) && !stopping && w.cur_sent.is_empty() {
                // Nothing of this sample sent yet: it stops here.
                stopping = true;
            }
            if stopping {
                w.to_send.clear();
                w.next_to_send.clear();
                if w.running.is_empty() {
                    return Ok(Outcome::Stopped { next: w.g, sent: w.cur_sent.clone() });
                }
            }
            // This sample's commands first, back to back.
            if let Some(&m) = w.to_send.first() {
                let step = w.steps[m.index()];
                let s = self.send(w.g, m, step)?;
                w.to_send.remove(0);
                w.cur_sent.push(m);
                w.running.push(Running::sent(m, w.g, step, &s, self.host, &timing));
                last = None;
                continue;
            }
            let due = (0..w.running.len()).min_by_key(|&i| w.running[i].poll_at);
            let go = if self.stop.load(Ordering::SeqCst) { None } else { w.free_ahead() };
            // A poll that is due goes first; until one is, a motor goes ahead.
            if let Some(i) = due.filter(|&i| go.is_none() || w.running[i].poll_at <= Instant::now()) {
                self.poll(&mut w, i, &mut last, &timing)?;
            } else if let Some(j) = go {
                let m = w.next_to_send.remove(j);
                let (g, step) = (w.g + 1, w.next_steps[m.index()]);
                self.host.log.info(format_args!("motor {m} goes ahead into sample {}", g + 1));
                let s = self.send(g, m, step)?;
                w.next_sent.push(m);
                w.running.push(Running::sent(m, g, step, &s, self.host, &timing));
                last = None;
            }
        }
        self.completed()
    }

    /// Every sample is done: the run is complete whatever the journal's
    /// last line says.
    pub(crate) fn completed(&mut self) -> Result<Outcome, Failure> {
        if let Err(e) = self.journal.record(Record::End) {
            self.host.log.info(format_args!("could not record the run's end in the journal: {e}"));
        }
        Ok(Outcome::Completed)
    }

    /// Asks motor `w.running[i]` how far it has to go, when it is due.
    fn poll(&mut self, w: &mut Window, i: usize, last: &mut Option<Motor>, timing: &Polling) -> Result<(), Failure> {
        let Running { motor: m, sample: g, n, deadline, poll_at } = w.running[i];
        // The line is quiet until then: nothing else is owed an answer.
        std::thread::sleep(poll_at.saturating_duration_since(Instant::now()));
        let again = *last == Some(m);
        *last = Some(m);
        let answer = self.host.remaining(m, again).map_err(on_line(g, InFlight::None, m))?;
        let remaining = answer.value;
        if remaining == 0 {
            w.running.swap_remove(i);
            return Ok(());
        }
        if remaining > n {
            let what = format!("{remaining} counts remaining of a move of {n}: another command is moving it");
            return Err(Failure::Inconsistent { motor: m, sample: g, what });
        }
        // A stall only on word from after the deadline: a late reply
        // tells of the motor when it was asked.
        if answer.asked > deadline {
            return Err(Failure::Stall { motor: m, sample: g, remaining });
        }
        w.running[i].poll_at = timing.next_poll(answer.asked, m, remaining).max(poll_at);
        Ok(())
    }

    /// Sends one command, announced first; returns when it is confirmed.
    fn send(&mut self, g: u64, m: Motor, step: i8) -> Result<Sent, Failure> {
        let journal_failure = |e: std::io::Error, in_flight, unrecorded| Failure::Journal {
            sample: g,
            error: e.to_string(),
            in_flight,
            unrecorded,
        };
        self.host.settle().map_err(on_line(g, InFlight::None, m))?;
        self.journal
            .record(Record::Intent { sample: g, motor: m, step })
            .map_err(|e| journal_failure(e, InFlight::None, None))?;
        let pending = InFlight::Pending { motor: m, step };
        let sent = match self.host.command(m, step) {
            Ok(sent) => sent,
            Err(HostError::Line(e)) if !e.may_have_sent() => {
                // The port took none of the bytes: none reached the line.
                let recorded = self.journal.record(Record::Unsent { sample: g, motor: m, step });
                let in_flight = if recorded.is_ok() { InFlight::None } else { pending };
                return Err(Failure::Line { sample: g, error: e.to_string(), in_flight });
            }
            Err(e) => return Err(on_line(g, pending, m)(e)),
        };
        match sent.verdict {
            Verdict::Confirmed => {
                self.journal
                    .record(Record::Sent { sample: g, motor: m, step })
                    .map_err(|e| journal_failure(e, InFlight::None, Some((m, step))))?;
                Ok(sent)
            }
            Verdict::NotExecuted => {
                self.journal
                    .record(Record::Unsent { sample: g, motor: m, step })
                    .map_err(|e| journal_failure(e, pending, None))?;
                Err(Failure::NotExecuted { motor: m, sample: g, step })
            }
            Verdict::Uncertain { fits } => {
                // A note for the reader: the unsettled intent says as much.
                let _ = self.journal.record(Record::Uncertain { sample: g, motor: m, step });
                Err(Failure::Uncertain { motor: m, sample: g, step, remaining: sent.remaining, fits })
            }
        }
    }
}

/// The samples under way: `g`, the first not done, and, where the file lets
/// a motor ahead, `g + 1`.
struct Window {
    g: u64,
    /// The counts after the samples before `g`.
    pos: Counts,
    steps: [i8; MOTORS],
    /// `g`'s commands not yet sent, in sending order.
    to_send: Vec<Motor>,
    /// `g`'s motors whose commands were executed (for a stop; none: nothing
    /// of `g` has been sent).
    cur_sent: Vec<Motor>,
    /// `g + 1`'s, once a motor may go ahead: its steps, the motors not yet
    /// sent, those sent.
    next_steps: [i8; MOTORS],
    next_to_send: Vec<Motor>,
    next_sent: Vec<Motor>,
    /// The motors under way, of either sample.
    running: Vec<Running>,
}

impl Window {
    fn new(plan: &Plan, g: u64, pos: Counts) -> Window {
        Window {
            g,
            pos,
            steps: plan.steps(g),
            to_send: Vec::new(),
            cur_sent: Vec::new(),
            next_steps: [0; MOTORS],
            next_to_send: Vec::new(),
            next_sent: Vec::new(),
            running: Vec::new(),
        }
    }

    /// Makes `g` the sample under way, the motors in `sent` already sent:
    /// whatever the file says, no command leaves the limits.
    fn enter(&mut self, plan: &Plan, sent: &[Motor]) -> Result<(), Failure> {
        self.steps = plan.steps(self.g);
        if let Some((m, counts)) = beyond(plan, &self.pos, &self.steps) {
            return Err(Failure::Limit { motor: m, sample: self.g, counts });
        }
        self.to_send = schedule::order(&self.steps).into_iter().filter(|m| !sent.contains(m)).collect();
        self.cur_sent = sent.to_vec();
        Ok(())
    }

    /// Lets motors go ahead into `g + 1`, if the file does and its counts
    /// are within the limits (if not, nothing goes ahead, and `g + 1`
    /// stops the run when it comes).
    fn open_next(&mut self, plan: &Plan) {
        self.next_to_send.clear();
        if !plan.ahead(self.g) {
            return;
        }
        let mut after = self.pos;
        plan::add(&mut after, &self.steps);
        self.next_steps = plan.steps(self.g + 1);
        if beyond(plan, &after, &self.next_steps).is_none() {
            self.next_to_send = schedule::order(&self.next_steps);
        }
    }

    /// `g` done: moves on to `g + 1`, and gives the motors of it already sent.
    fn advance(&mut self) -> Vec<Motor> {
        plan::add(&mut self.pos, &self.steps);
        self.g += 1;
        self.next_to_send.clear();
        std::mem::take(&mut self.next_sent)
    }

    /// The first motor of `g + 1` not sent that may go now: every command
    /// of `g` is confirmed, and the motor is not under way.
    fn free_ahead(&self) -> Option<usize> {
        if !self.to_send.is_empty() {
            return None;
        }
        self.next_to_send.iter().position(|m| !self.running.iter().any(|r| r.motor == *m))
    }

    /// A motor sent before a restart: asked first, its deadline counted
    /// from now.
    fn resumed(&mut self, m: Motor, sample: u64, step: i8, now: Instant, host: &Host) {
        let n = step.unsigned_abs();
        self.running.push(Running { motor: m, sample, n, deadline: now + host.timing.deadline(n), poll_at: now });
    }
}

/// The first motor `steps` take outside its limits from `pos`, and where.
pub(crate) fn beyond(plan: &Plan, pos: &Counts, steps: &[i8; MOTORS]) -> Option<(Motor, i64)> {
    let limits = plan.file.limits();
    Motor::driven().find_map(|m| {
        let next = pos[m.index()] + i64::from(steps[m.index()]);
        (!limits[m.index()].contains(next)).then_some((m, next))
    })
}

/// A motor under way: its sample and counts, the stall deadline, and when
/// to ask it next.
#[derive(Clone, Copy)]
struct Running {
    motor: Motor,
    sample: u64,
    n: u8,
    deadline: Instant,
    poll_at: Instant,
}

impl Running {
    /// A motor whose command `s` was just confirmed.
    fn sent(motor: Motor, sample: u64, step: i8, s: &Sent, host: &Host, timing: &Polling) -> Running {
        let n = step.unsigned_abs();
        Running {
            motor,
            sample,
            n,
            deadline: s.at + host.timing.deadline(n),
            poll_at: timing.first_poll(s.at, motor, step),
        }
    }
}
