//! A Mark III run's samples, on the schedule of [`crate::schedule`]: each
//! sample's commands, largest step first, each confirmed before the next;
//! then each motor polled when it is due to be done, the one due first
//! first. A sample is done when every motor of it has reported 0. Where
//! the file lets a motor ahead ([`Plan::ahead`]), a motor done with this
//! sample starts its step of the next one while the others finish, once
//! every command of this one is confirmed; never further ahead than that.

use std::sync::atomic::Ordering;
use std::time::Instant;

use super::verdict::Verdict;
use crate::failure::{Failure, InFlight};
use crate::host::{Host, HostError, Sent};
use crate::journal::Record;
use crate::plan::{self, Counts, Plan};
use crate::schedule::{self, Polling};
use crate::{Outcome, Player};
use rhino_drive::{MOTORS, Motor};

fn on_line(sample: u64, in_flight: InFlight, motor: Motor) -> impl Fn(HostError) -> Failure {
    move |e| match e {
        HostError::Line(e) => Failure::Line { sample, error: e.to_string(), in_flight },
        HostError::NoReply { queries } => Failure::NoReply { motor, sample, queries, in_flight },
    }
}

/// Plays the plan from sample `from`, whose commands to the motors in
/// `sent` (and to those in `ahead`, of the sample after it) were executed
/// before a restart: those are waited for, not sent again.
pub(crate) fn play(p: &mut Player, from: u64, sent: &[Motor], ahead: &[Motor]) -> Result<Outcome, Failure> {
    let timing = Polling::of(p.host);
    if p.plan.total().is_some_and(|t| from >= t) {
        return p.completed();
    }
    let mut w = Window::new(p.plan, from);
    w.enter(p.plan, sent)?;
    let now = Instant::now();
    let (sample, steps) = (w.current.sample, w.current.steps);
    // A motor that went ahead had reported 0 for this sample: it is under
    // way in the next one only.
    for &motor in sent.iter().filter(|m| steps[m.index()] != 0 && !ahead.contains(m)) {
        w.resumed(motor, sample, steps[motor.index()], now, p.host);
    }
    w.open_next(p.plan);
    for &motor in ahead {
        let step = p.plan.steps(sample + 1)[motor.index()];
        w.next.to_send.retain(|x| *x != motor);
        w.next.sent.push(motor);
        w.resumed(motor, sample + 1, step, now, p.host);
    }
    let mut stopping = false;
    let mut last: Option<Motor> = None;
    let (mut polled, mut since) = (p.host.line_queries(), Instant::now());
    loop {
        let sample = w.current.sample;
        if !stopping && w.current.to_send.is_empty() && !w.running.iter().any(|r| r.sample == sample) {
            let polls = p.host.line_queries() - polled;
            p.host.log.info(format_args!(
                "sample {}: every motor done after {polls} polls, {:.0?}",
                sample + 1,
                since.elapsed()
            ));
            (polled, since) = (p.host.line_queries(), Instant::now());
            // Written with the next announcement: one sync less between
            // this sample's end and the next one's start.
            p.journal.defer(Record::Done { sample });
            (p.progress)(sample);
            if p.plan.total().is_some_and(|t| sample + 1 >= t) {
                break;
            }
            let sent = w.advance(p.plan);
            w.enter(p.plan, &sent)?;
            if !p.stop.load(Ordering::SeqCst) {
                w.open_next(p.plan);
            } else if !w.current.to_send.is_empty() || w.current.sent.is_empty() {
                // A sample whose motors all went ahead is let finish: the
                // run stops at the next, with nothing of it sent.
                stopping = true;
            }
        } else if p.stop.load(Ordering::SeqCst) && !stopping && w.current.sent.is_empty() {
            // Nothing of this sample sent yet: it stops here.
            stopping = true;
        }
        if stopping {
            w.current.to_send.clear();
            w.next.to_send.clear();
            if w.running.is_empty() {
                return Ok(Outcome::Stopped { next: w.current.sample, sent: w.current.sent.clone() });
            }
        }
        // This sample's commands first, back to back.
        if let Some(&motor) = w.current.to_send.first() {
            let (sample, step) = (w.current.sample, w.current.steps[motor.index()]);
            let s = send(p, sample, motor, step)?;
            w.current.to_send.remove(0);
            w.current.sent.push(motor);
            w.running.push(Running::sent(motor, sample, step, &s, p.host, &timing));
            last = None;
            continue;
        }
        let due = (0..w.running.len()).min_by_key(|&i| w.running[i].poll_at);
        let go = if p.stop.load(Ordering::SeqCst) { None } else { w.free_ahead() };
        // A poll that is due goes first; until one is, a motor goes ahead.
        if let Some(i) = due.filter(|&i| go.is_none() || w.running[i].poll_at <= Instant::now()) {
            poll(p, &mut w, i, &mut last, &timing)?;
        } else if let Some(j) = go {
            let motor = w.next.to_send.remove(j);
            let (sample, step) = (w.next.sample, w.next.steps[motor.index()]);
            p.host.log.info(format_args!("motor {motor} goes ahead into sample {}", sample + 1));
            let s = send(p, sample, motor, step)?;
            w.next.sent.push(motor);
            w.running.push(Running::sent(motor, sample, step, &s, p.host, &timing));
            last = None;
        }
    }
    p.completed()
}

/// Asks motor `w.running[i]` how far it has to go, when it is due.
fn poll(p: &mut Player, w: &mut Window, i: usize, last: &mut Option<Motor>, timing: &Polling) -> Result<(), Failure> {
    let Running { motor, sample, n, deadline, poll_at } = w.running[i];
    // The line is quiet until then: nothing else is owed an answer.
    std::thread::sleep(poll_at.saturating_duration_since(Instant::now()));
    let again = *last == Some(motor);
    *last = Some(motor);
    let answer = p.host.remaining(motor, again).map_err(on_line(sample, InFlight::None, motor))?;
    let remaining = answer.value;
    if remaining == 0 {
        w.running.swap_remove(i);
        return Ok(());
    }
    if remaining > n {
        let what = format!("{remaining} counts remaining of a move of {n}: another command is moving it");
        return Err(Failure::Inconsistent { motor, sample, what });
    }
    // A stall only on word from after the deadline: a late reply tells of
    // the motor when it was asked.
    if answer.asked > deadline {
        return Err(Failure::Stall { motor, sample, remaining });
    }
    w.running[i].poll_at = timing.next_poll(answer.asked, motor, remaining).max(poll_at);
    Ok(())
}

/// Sends one command, announced first; returns when it is confirmed.
fn send(p: &mut Player, sample: u64, motor: Motor, step: i8) -> Result<Sent, Failure> {
    let journal_failure = |e: std::io::Error, in_flight, unrecorded| Failure::Journal {
        sample,
        error: e.to_string(),
        in_flight,
        unrecorded,
    };
    p.host.settle().map_err(on_line(sample, InFlight::None, motor))?;
    p.journal.record(Record::Intent { sample, motor, step }).map_err(|e| journal_failure(e, InFlight::None, None))?;
    let pending = InFlight::Pending { motor, step };
    let sent = match p.host.command(motor, step) {
        Ok(sent) => sent,
        Err(HostError::Line(e)) if !e.may_have_sent() => {
            // The port took none of the bytes: none reached the line.
            let recorded = p.journal.record(Record::Unsent { sample, motor, step });
            let in_flight = if recorded.is_ok() { InFlight::None } else { pending };
            return Err(Failure::Line { sample, error: e.to_string(), in_flight });
        }
        Err(e) => return Err(on_line(sample, pending, motor)(e)),
    };
    match sent.verdict {
        Verdict::Confirmed => {
            p.journal
                .record(Record::Sent { sample, motor, step })
                .map_err(|e| journal_failure(e, InFlight::None, Some((motor, step))))?;
            Ok(sent)
        }
        Verdict::NotExecuted => {
            p.journal.record(Record::Unsent { sample, motor, step }).map_err(|e| journal_failure(e, pending, None))?;
            Err(Failure::NotExecuted { motor, sample, step })
        }
        Verdict::Uncertain { fits } => {
            // A note for the reader: the unsettled intent says as much.
            let _ = p.journal.record(Record::Uncertain { sample, motor, step });
            Err(Failure::Uncertain { motor, sample, step, remaining: sent.remaining, fits })
        }
    }
}

/// One sample's commands as they go: its steps, the motors not yet sent
/// (in sending order), and those whose commands were executed.
#[derive(Clone, Debug, Default)]
struct Progress {
    sample: u64,
    steps: [i8; MOTORS],
    to_send: Vec<Motor>,
    sent: Vec<Motor>,
}

/// The samples under way: the first not done, and, where the file lets a
/// motor ahead, the one after it.
struct Window {
    /// The counts after the samples before the current one.
    pos: Counts,
    current: Progress,
    /// Once a motor may go ahead into it (none sent: nothing of it).
    next: Progress,
    /// The motors under way, of either sample.
    running: Vec<Running>,
}

impl Window {
    fn new(plan: &Plan, sample: u64) -> Window {
        let current = Progress { sample, steps: plan.steps(sample), ..Progress::default() };
        let next = Progress { sample: sample + 1, ..Progress::default() };
        Window { pos: plan.position_after(sample), current, next, running: Vec::new() }
    }

    /// Makes the current sample the one under way, the motors in `sent`
    /// already sent: whatever the file says, no command leaves the limits.
    fn enter(&mut self, plan: &Plan, sent: &[Motor]) -> Result<(), Failure> {
        let sample = self.current.sample;
        self.current.steps = plan.steps(sample);
        if let Some((motor, counts)) = crate::beyond(plan, &self.pos, &self.current.steps) {
            return Err(Failure::Limit { motor, sample, counts });
        }
        self.current.to_send = schedule::order(&self.current.steps).into_iter().filter(|m| !sent.contains(m)).collect();
        self.current.sent = sent.to_vec();
        Ok(())
    }

    /// Lets motors go ahead into the next sample, if the file does and its
    /// counts are within the limits (if not, nothing goes ahead, and the
    /// next sample stops the run when it comes).
    fn open_next(&mut self, plan: &Plan) {
        self.next.to_send.clear();
        if !plan.ahead(self.current.sample) {
            return;
        }
        let mut after = self.pos;
        plan::add(&mut after, &self.current.steps);
        self.next.steps = plan.steps(self.next.sample);
        if crate::beyond(plan, &after, &self.next.steps).is_none() {
            self.next.to_send = schedule::order(&self.next.steps);
        }
    }

    /// The current sample done: moves on to the next, and gives the motors
    /// of it already sent.
    fn advance(&mut self, plan: &Plan) -> Vec<Motor> {
        plan::add(&mut self.pos, &self.current.steps);
        let sample = self.next.sample;
        let sent = std::mem::take(&mut self.next.sent);
        self.current = Progress { sample, steps: plan.steps(sample), ..Progress::default() };
        self.next = Progress { sample: sample + 1, ..Progress::default() };
        sent
    }

    /// The first motor of the next sample not sent that may go now: every
    /// command of the current one is confirmed, and the motor is not under
    /// way.
    fn free_ahead(&self) -> Option<usize> {
        if !self.current.to_send.is_empty() {
            return None;
        }
        self.next.to_send.iter().position(|m| !self.running.iter().any(|r| r.motor == *m))
    }

    /// A motor sent before a restart: asked first, its deadline counted
    /// from now.
    fn resumed(&mut self, motor: Motor, sample: u64, step: i8, now: Instant, host: &Host) {
        let n = step.unsigned_abs();
        self.running.push(Running { motor, sample, n, deadline: now + host.timing.deadline(n), poll_at: now });
    }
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
