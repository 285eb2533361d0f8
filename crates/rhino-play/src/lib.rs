//! Playback of a verified drive file over a serial line, the grbl way:
//! send, then wait for the controller's answer, never ahead of it. Each
//! command is announced in the journal before it is sent; the controller's
//! replies settle what it executed, or playback stops saying it is not
//! known. Each sample ends only when every motor of it is done; a motor
//! starts the next sample's step before that only where the file lets it
//! ([`Plan::ahead`]), one sample ahead at most. Nothing is skipped,
//! nothing sent twice, nothing sent to a moving motor, nothing counted as
//! sent or unsent on a guess. Each controller is driven its own way, in
//! its own module: the Mark III's relative steps with their confirming
//! queries (`mark3`), the Mark IV's destinations read back (`mark4`).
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
//! - [`sim`], a virtual Mark III (and [`sim::mark4`], a Mark IV): the
//!   controller's side of the line;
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
mod mark3;
mod mark4;
pub mod pendant;
mod plan;
mod report;
pub mod schedule;
mod session;
pub mod shell;
pub mod sim;
pub mod state;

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
use std::sync::atomic::AtomicBool;

use journal::{Journal, Record};
use rhino_drive::{MOTORS, Motor};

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

impl Player<'_, '_> {
    /// Plays the plan from sample `from`, whose commands to the motors in
    /// `sent` (and to those in `ahead`, of the sample after it) were
    /// executed before a restart: those are waited for, not sent again.
    pub fn play(&mut self, from: u64, sent: &[Motor], ahead: &[Motor]) -> Result<Outcome, Failure> {
        let outcome = match self.plan.file.header.profile.controller.kind {
            rhino_drive::ControllerKind::Mark3 => mark3::play(self, from, sent, ahead),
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

    /// Every sample is done: the run is complete whatever the journal's
    /// last line says.
    pub(crate) fn completed(&mut self) -> Result<Outcome, Failure> {
        if let Err(e) = self.journal.record(Record::End) {
            self.host.log.info(format_args!("could not record the run's end in the journal: {e}"));
        }
        Ok(Outcome::Completed)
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
