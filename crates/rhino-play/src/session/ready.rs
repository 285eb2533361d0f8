//! A run that passed its checks and its probe: played, with the arm's
//! state and the journal written ahead of every action.

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use super::{Prepared, Refused, Start, canonical};
use crate::host::Host;
use crate::journal::{self, Journal, Record};
use crate::plan::Plan;
use crate::report::{self, Report};
use crate::schedule::floor_seconds;
use crate::state::ArmState;
use crate::{Outcome, Player, mark3, mark4};
use rhino_drive::{ControllerKind, DriveFile, Motor};

pub struct Ready {
    pub(super) prepared: Prepared,
    /// The first sample, the motors of it already sent (and of the sample
    /// after it, ahead), and the settlement of a command a killed run left
    /// pending, to record first.
    pub(super) from: u64,
    pub(super) sent: Vec<Motor>,
    pub(super) ahead: Vec<Motor>,
    pub(super) settle: Option<Record>,
    /// What the probe saw that the operator must know: for the report.
    pub(super) notes: Vec<String>,
}

impl Ready {
    pub fn file(&self) -> &DriveFile {
        &self.prepared.file
    }

    /// See [`Prepared::arm_text`].
    pub fn arm_text(&self) -> String {
        self.prepared.arm_text()
    }

    /// What the probe saw that the operator must know before starting
    /// (the report repeats it).
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// Homes (if asked), then plays; the arm's state and the journal are
    /// written ahead of every action. `Err` only for what stops before
    /// the first sample.
    pub fn run(self, host: &mut Host, stop: Arc<AtomicBool>, progress: &mut dyn FnMut(u64)) -> Result<Report, Refused> {
        let p = &self.prepared;
        let write = |e| Refused::JournalWrite { path: p.journal.clone(), error: e };
        let key = canonical(&p.journal);
        // The arm's from here on: the file's is it, or was stated to be.
        let profile = p.file.header.profile.clone();
        let (base, mut journal) = match &p.start {
            Start::Resume { loaded, .. } => {
                p.store.save(&ArmState { counts: None, journal: Some(key.clone()), profile: Some(profile.clone()) })?;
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
                        p.store.save(&ArmState { profile: Some(profile.clone()), ..ArmState::default() })?;
                        let (profile, limits) = (&p.file.header.profile, p.file.limits());
                        let counts = match profile.controller.kind {
                            ControllerKind::Mark3 => mark3::home::home(host, profile, &limits)?,
                            ControllerKind::Mark4 => mark4::home(host, profile, &limits)?,
                        };
                        p.store.save(&ArmState {
                            counts: Some(counts),
                            journal: None,
                            profile: Some(profile.clone()),
                        })?;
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
                p.store.save(&ArmState { counts: None, journal: Some(key.clone()), profile: Some(profile.clone()) })?;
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
        lines.splice(0..0, self.notes);
        match p.store.save(&ArmState { counts: arm, journal: (!completed).then_some(key), profile: Some(profile) }) {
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
