//! Where a journal says the run stands: the first sample not done, and
//! what is known of each of its commands.

use std::path::Path;

use super::{JournalError, Loaded, Record};
use crate::plan::{Counts, Plan};
use rhino_drive::{MOTORS, Motor, command};

/// Where a journal says the run stands.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Standing {
    /// The first sample not done.
    pub next: u64,
    /// Motors of sample `next` whose commands were executed as sent.
    pub sent: Vec<Motor>,
    /// Motors of sample `next + 1` whose commands were executed as sent:
    /// ahead of the others, where the file lets them ([`Plan::ahead`]).
    /// Only once every command of `next` was.
    pub ahead: Vec<Motor>,
    /// A command announced and not settled (of sample `next`, or of
    /// `next + 1` ahead): it may or may not have reached the arm.
    pub pending: Option<Pending>,
    /// The run completed.
    pub ended: bool,
    /// A coordinated move of sample `next` was started ([`Record::Move`]):
    /// its motors, in `sent`, may be anywhere on its straight line.
    pub coordinated: bool,
    /// Bytes that came, answering no question of the run that got them,
    /// while `pending` was unsettled ([`Record::Stray`]).
    pub strays: Vec<u8>,
}

/// A command announced and not settled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pending {
    pub sample: u64,
    pub motor: Motor,
    pub step: i8,
}

impl Standing {
    /// Before the run's first sample.
    pub fn at(next: u64) -> Standing {
        Standing {
            next,
            sent: Vec::new(),
            ahead: Vec::new(),
            pending: None,
            ended: false,
            strays: Vec::new(),
            coordinated: false,
        }
    }

    /// The arm's counts once the motors sent come to rest, a pending
    /// command left out.
    pub fn counts(&self, plan: &Plan) -> Counts {
        let mut pos = plan.position_after(self.next);
        for (g, motors) in [(self.next, &self.sent), (self.next + 1, &self.ahead)] {
            if !motors.is_empty() {
                let steps = plan.steps(g);
                for m in motors {
                    pos[m.index()] += i64::from(steps[m.index()]);
                }
            }
        }
        pos
    }

    /// [`Standing::counts`] with the pending command run as sent.
    pub fn counts_with_pending(&self, plan: &Plan) -> Counts {
        let mut pos = self.counts(plan);
        if let Some(p) = self.pending {
            pos[p.motor.index()] += i64::from(p.step);
        }
        pos
    }

    /// Every motor that may still be moving: those sent, of either sample.
    pub fn moving(&self) -> Vec<Motor> {
        self.sent.iter().chain(&self.ahead).copied().collect()
    }

    /// Records `m`'s command of `sample` as executed as sent.
    pub fn add_sent(&mut self, sample: u64, m: Motor) {
        if sample == self.next { self.sent.push(m) } else { self.ahead.push(m) }
    }
}

/// Checks every record against the run it belongs to: samples in order,
/// each command the one the plan holds, each settled once, no sample done
/// before all its commands were executed, a command of the sample after
/// the next only where the file lets a motor ahead and once every command
/// of the next was executed, nothing past the run's end.
pub fn standing(path: &Path, loaded: &Loaded, plan: &Plan) -> Result<Standing, JournalError> {
    let mut st = Standing::at(0);
    let total = plan.total();
    let within = |g: u64| total.is_none_or(|t| g < t);
    let missing = |st: &Standing| -> Vec<char> {
        let planned = plan.steps(st.next);
        (0..MOTORS)
            .filter(|&m| planned[m] != 0 && !st.sent.iter().any(|s| s.index() == m))
            .map(|m| Motor::ALL[m].letter())
            .collect()
    };
    for &(line, r) in &loaded.records {
        let bad = |what: String| JournalError::Inconsistent { path: path.to_path_buf(), line, what };
        if st.ended {
            return Err(bad("a record after the run's end".into()));
        }
        if !within(st.next) && r != Record::End {
            return Err(bad(format!("a record past the run's last sample ({})", st.next.saturating_sub(1))));
        }
        // The command is the plan's, of the next sample or of the one after
        // it where a motor may go ahead.
        let check = |sample: u64, motor: Motor, step: i8| -> Result<(), JournalError> {
            let ahead = sample == st.next + 1 && plan.ahead(st.next) && within(sample);
            if sample != st.next && !ahead {
                return Err(bad(format!("sample {sample} where sample {} is the next not done", st.next)));
            }
            let want = plan.steps(sample)[motor.index()];
            if want != step || step == 0 {
                let expect = if want == 0 { "no command".to_string() } else { format!("`{}`", command(motor, want)) };
                return Err(bad(format!(
                    "`{}`, but sample {sample} has {expect} for motor {motor}",
                    command(motor, step)
                )));
            }
            Ok(())
        };
        match r {
            Record::Intent { sample, motor, step } => {
                check(sample, motor, step)?;
                let (list, ahead) = if sample == st.next { (&st.sent, false) } else { (&st.ahead, true) };
                if st.pending.is_some() || list.contains(&motor) {
                    return Err(bad(format!("a second command for motor {motor} in sample {sample}")));
                }
                if ahead && !missing(&st).is_empty() {
                    return Err(bad(format!(
                        "motor {motor} went ahead to sample {sample} before motors {:?} were sent",
                        missing(&st)
                    )));
                }
                st.pending = Some(Pending { sample, motor, step });
            }
            Record::Sent { sample, motor, step } | Record::Unsent { sample, motor, step } => {
                check(sample, motor, step)?;
                if st.pending != Some(Pending { sample, motor, step }) {
                    return Err(bad(format!("`{}` settled but never announced", command(motor, step))));
                }
                st.pending = None;
                st.strays.clear();
                if matches!(r, Record::Sent { .. }) {
                    st.add_sent(sample, motor);
                }
            }
            Record::Uncertain { sample, motor, step } => {
                check(sample, motor, step)?;
                if st.pending != Some(Pending { sample, motor, step }) {
                    return Err(bad(format!("`{}` uncertain but never announced", command(motor, step))));
                }
            }
            Record::Stray { sample, motor, step, byte } => {
                check(sample, motor, step)?;
                if st.pending != Some(Pending { sample, motor, step }) {
                    return Err(bad(format!("a stray reply while `{}` was not pending", command(motor, step))));
                }
                st.strays.push(byte);
            }
            Record::Move { sample } => {
                if sample != st.next {
                    return Err(bad(format!("a move of sample {sample} where sample {} is the next", st.next)));
                }
                if st.pending.is_some() || !(st.coordinated || st.sent.is_empty()) || !st.ahead.is_empty() {
                    return Err(bad(format!("a move of sample {sample} beside commands of its motors")));
                }
                // Started again (a resume finishing it) or for the first time.
                let planned = plan.steps(sample);
                st.sent = (0..MOTORS).filter(|&i| planned[i] != 0).map(|i| Motor::ALL[i]).collect();
                st.coordinated = true;
            }
            Record::Done { sample } => {
                if sample != st.next {
                    return Err(bad(format!("sample {sample} done where sample {} is the next", st.next)));
                }
                let missing = missing(&st);
                if st.pending.is_some() || !missing.is_empty() {
                    return Err(bad(format!("sample {sample} done before motors {missing:?} were sent")));
                }
                st = Standing { sent: std::mem::take(&mut st.ahead), ..Standing::at(sample + 1) };
            }
            Record::End => {
                if total != Some(st.next) {
                    return Err(bad("the run's end before its last sample".into()));
                }
                st.ended = true;
            }
        }
    }
    Ok(st)
}
