//! Playback of a verified drive file over a serial line, the grbl way:
//! send, then wait for the controller's answer, never ahead of it. Each
//! command is announced in the journal, then sent with a query of its
//! motor; the reply settles what the controller executed, or playback
//! stops saying it is not known. Each sample ends only when every
//! commanded motor reports 0. Nothing is skipped, nothing sent twice,
//! nothing counted as sent or unsent on a guess.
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
//! - [`schedule`], the order of a sample's commands and the timing of its
//!   polls, and the least time a sample can take;
//! - [`sim`], a virtual Mark III: the controller's side of the line;
//! - [`Args`] and [`command`]: the `rhino-play` command line.

#![forbid(unsafe_code)]

mod args;
mod failure;
mod home;
mod host;
pub mod journal;
mod line;
mod link;
mod log;
mod plan;
mod report;
pub mod schedule;
mod session;
pub mod sim;
mod state;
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
    /// Stopped on request before sample `next`, every earlier one done.
    Stopped {
        next: u64,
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
    /// `sent` were executed before a restart: those are waited for, not
    /// sent again.
    pub fn play(&mut self, from: u64, sent: &[Motor]) -> Result<Outcome, Failure> {
        let outcome = self.play_samples(from, sent);
        // A sample's `done` waits for the next record; whatever ended the
        // run, it goes to disk now (a failure here only leaves the journal
        // short of it: see `Journal::defer`).
        if let Err(e) = self.journal.flush() {
            self.host.log.info(format_args!("could not record the last sample's end in the journal: {e}"));
        }
        outcome
    }

    fn play_samples(&mut self, from: u64, sent: &[Motor]) -> Result<Outcome, Failure> {
        let limits = self.plan.file.limits();
        let mut pos = self.plan.position_after(from);
        let mut g = from;
        while self.plan.total().is_none_or(|t| g < t) {
            if self.stop.load(Ordering::SeqCst) {
                return Ok(Outcome::Stopped { next: g });
            }
            let steps = self.plan.steps(g);
            // Whatever the file says, no command leaves the limits.
            for m in Motor::driven() {
                let next = pos[m.index()] + i64::from(steps[m.index()]);
                if !limits[m.index()].contains(next) {
                    return Err(Failure::Limit { motor: m, sample: g, counts: next });
                }
            }
            self.sample(g, &steps, if g == from { sent } else { &[] })?;
            // Written with the next sample's first announcement: one sync
            // less between this sample's end and the next one's start.
            self.journal.defer(Record::Done { sample: g });
            plan::add(&mut pos, &steps);
            (self.progress)(g);
            g += 1;
        }
        if let Err(e) = self.journal.record(Record::End) {
            // Every sample is done: the run is complete whatever the
            // journal's last line says.
            self.host.log.info(format_args!("could not record the run's end in the journal: {e}"));
        }
        Ok(Outcome::Completed)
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

    /// Plays sample `g` on the schedule of [`schedule`]: its commands,
    /// largest step first, each confirmed before the next; then each motor
    /// polled when it is due to be done, the one due first first, until
    /// every one has reported 0.
    fn sample(&mut self, g: u64, steps: &[i8; MOTORS], sent: &[Motor]) -> Result<(), Failure> {
        let timing = Polling::of(self.host);
        let mut moving: Vec<Running> = Vec::new();
        // Motors sent before a restart are already under way: asked first,
        // their deadline counted from now.
        for &m in sent.iter().filter(|m| steps[m.index()] != 0) {
            let (n, now) = (steps[m.index()].unsigned_abs(), Instant::now());
            moving.push(Running { motor: m, n, deadline: now + self.host.timing.deadline(n), poll_at: now });
        }
        for m in schedule::order(steps).into_iter().filter(|m| !sent.contains(m)) {
            let step = steps[m.index()];
            let n = step.unsigned_abs();
            let s = self.send(g, m, step)?;
            let deadline = s.at + self.host.timing.deadline(n);
            moving.push(Running { motor: m, n, deadline, poll_at: timing.first_poll(s.at, step) });
        }
        let mut last: Option<Motor> = None;
        let (polled, since) = (self.host.line_queries(), Instant::now());
        while let Some(i) = (0..moving.len()).min_by_key(|&i| moving[i].poll_at) {
            let Running { motor: m, n, deadline, poll_at } = moving[i];
            // The line is quiet until then: nothing else is owed an answer.
            std::thread::sleep(poll_at.saturating_duration_since(Instant::now()));
            let again = last == Some(m);
            last = Some(m);
            let answer = self.host.remaining(m, again).map_err(on_line(g, InFlight::None, m))?;
            let remaining = answer.value;
            if remaining == 0 {
                moving.swap_remove(i);
                continue;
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
            moving[i].poll_at = timing.next_poll(answer.asked, remaining).max(poll_at);
        }
        let polls = self.host.line_queries() - polled;
        self.host.log.info(format_args!(
            "sample {}: every motor done after {polls} polls, {:.0?}",
            g + 1,
            since.elapsed()
        ));
        Ok(())
    }
}

/// A motor of the sample under way: its counts, the stall deadline, and
/// when to ask it next.
#[derive(Clone, Copy)]
struct Running {
    motor: Motor,
    n: u8,
    deadline: Instant,
    poll_at: Instant,
}
