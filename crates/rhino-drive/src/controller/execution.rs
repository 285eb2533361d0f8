//! How a controller executes a drive file's samples: when each motor
//! starts and stops, so that the path the arm takes between two samples,
//! and the time it takes, are computed once, here, for every view and
//! every check (and for the player's own timing of its polls).
//!
//! A sample's counts are not reached along the straight line in counts:
//! each motor runs at its own speed from the moment its command is through
//! the line until its own count is done. The path between two samples is
//! therefore a polyline in counts with a corner wherever a motor starts or
//! stops ([`Run`]s are linear in time), inside the box of the two samples'
//! counts. [`Executor`] gives those runs sample after sample;
//! [`counts_at`] and [`corners`] read the path off them.
//!
//! What the model assumes (see DRIVE_FORMAT.md, "Execution"): a motor
//! starts when its command's last character reaches the controller and
//! runs at a constant speed (the profile's, per motor) with no ramp; the
//! line carries one question at a time at the profile's character time;
//! the host's own latency is nil. None of this is trusted for safety: the
//! checks that must hold whatever the timing hold over the box of counts.

use std::collections::HashMap;

use crate::{Controller, MOTORS, Motor};

/// How long after a motor is due to be done the host's query of it
/// arrives: the line's and the two processes' jitter, so that a timed poll
/// rarely comes early (which costs another round trip). Seconds.
pub const POLL_MARGIN_SECONDS: f64 = 300e-6;

/// The line and the motors, as the model sees them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    /// One character on the line, seconds.
    pub char_seconds: f64,
    /// Each motor's speed (A..F), counts a second.
    pub speeds: [f64; MOTORS],
}

impl Timing {
    /// The profile's controller at `baud`.
    pub fn of(c: &Controller, baud: u32) -> Timing {
        Timing { char_seconds: c.char_seconds(baud), speeds: c.speeds() }
    }

    /// Seconds motor `m` takes for `counts`.
    pub fn run_seconds(&self, m: Motor, counts: u8) -> f64 {
        f64::from(counts) / self.speeds[m.index()]
    }
}

/// One motor's run: `step` counts at a constant speed from `start` to
/// `end`, seconds from the start of playback.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Run {
    pub motor: Motor,
    pub step: i8,
    pub start: f64,
    pub end: f64,
}

impl Run {
    /// The counts it has moved by time `t` (signed, fractional).
    pub fn moved(&self, t: f64) -> f64 {
        if t <= self.start {
            0.0
        } else if t >= self.end {
            f64::from(self.step)
        } else {
            f64::from(self.step) * (t - self.start) / (self.end - self.start)
        }
    }
}

/// One sample as executed: the runs of its motors (those that went ahead
/// during the sample before first, then in the order they were sent), and
/// when it is done: its last motor heard to be done, when the next
/// sample's commands may start (but for motors that went ahead).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Executed {
    pub runs: Vec<Run>,
    pub done: f64,
}

/// A controller's execution of samples, one after the other.
pub trait Executor {
    /// Executes the next sample, `steps`; `next` is the sample after it
    /// where a motor done with this one may start it meanwhile (the
    /// file's [`crate::Ahead`] bit), `None` where it may not.
    fn sample(&mut self, steps: &[i8; MOTORS], next: Option<&[i8; MOTORS]>) -> Executed;

    /// When everything executed so far is done, seconds.
    fn now(&self) -> f64;

    /// The motors' counts before the first sample, for a controller
    /// whose commands' lengths depend on where the motors are (the Mark
    /// IV's absolute destinations); others need not know.
    fn start_at(&mut self, counts: &[i32; MOTORS]) {
        let _ = counts;
    }
}

/// The counts at time `t` of a path that starts at `start` and runs
/// `runs` (any order; motors may repeat, runs of one motor do not
/// overlap).
pub fn counts_at(start: &[f64; MOTORS], runs: &[Run], t: f64) -> [f64; MOTORS] {
    let mut c = *start;
    for r in runs {
        c[r.motor.index()] += r.moved(t);
    }
    c
}

/// The corners of the path of `runs` from `start`: the counts at every
/// time a motor starts or stops, in time order, from the first start to
/// the last end. Between two corners the path is a straight line in
/// counts. `start` itself is the first corner.
pub fn corners(start: &[f64; MOTORS], runs: &[Run]) -> Vec<(f64, [f64; MOTORS])> {
    let mut times: Vec<f64> = runs.iter().flat_map(|r| [r.start, r.end]).collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    times.into_iter().map(|t| (t, counts_at(start, runs, t))).collect()
}

/// The executed path of one sample played alone (no motor ahead, nothing
/// before it): its runs from time 0. What the planner holds a step to.
pub fn alone(protocol: &'static dyn super::Protocol, steps: &[i8; MOTORS], timing: Timing) -> Executed {
    protocol.executor(timing).sample(steps, None)
}

/// The order a sample's commands go out: the motors with a step, the
/// largest step first, equal steps in the file's order (F, E, D, C, B, A):
/// the slowest motor started first costs the line's time least (each
/// command waits for the one before it to be confirmed).
pub fn order(steps: &[i8; MOTORS]) -> Vec<Motor> {
    let mut motors: Vec<Motor> =
        crate::dump::SEND_ORDER.iter().map(|&i| Motor::ALL[i]).filter(|m| steps[m.index()] != 0).collect();
    // A stable sort keeps the file's order among equal steps.
    motors.sort_by_key(|m| std::cmp::Reverse(steps[m.index()].unsigned_abs()));
    motors
}

/// When the host writes the first query of motor `m`, whose command of
/// `step` was confirmed at `confirmed`: the motor started the confirming
/// query's and the reply's characters before that, runs its counts, and
/// the query's last character arrives [`POLL_MARGIN_SECONDS`] after it is
/// due to be done. Never before the confirmation itself.
pub fn first_poll(protocol: &dyn super::Protocol, timing: &Timing, confirmed: f64, m: Motor, step: i8) -> f64 {
    let before = (protocol.query_chars() + protocol.query_tail_chars()) as f64 * timing.char_seconds;
    (confirmed + timing.run_seconds(m, step.unsigned_abs()) + POLL_MARGIN_SECONDS - before).max(confirmed)
}

/// When to ask again a motor that had `remaining` counts to go when a
/// query written at `asked` reached it: all but one of those counts' time
/// later (the new query then reaches it as long after the old one did), at
/// once for the last.
pub fn next_poll(timing: &Timing, asked: f64, m: Motor, remaining: u8) -> f64 {
    asked + timing.run_seconds(m, remaining.saturating_sub(1)) + POLL_MARGIN_SECONDS
}

/// The model's total time for a file's samples, seconds: every sample
/// executed in order, motors ahead where `ahead(k)` says.
pub fn total_seconds<'a>(
    protocol: &'static dyn super::Protocol,
    timing: Timing,
    start: &[i32; MOTORS],
    samples: impl Iterator<Item = &'a [i8; MOTORS]> + Clone,
    ahead: impl Fn(u64) -> bool,
) -> f64 {
    if protocol.timed_by_position() {
        // Each sample's time depends on where it starts: every one in turn.
        let mut e = protocol.executor(timing);
        e.start_at(start);
        let mut next = samples.clone().skip(1);
        for (k, s) in samples.enumerate() {
            e.sample(s, next.next().filter(|_| ahead(k as u64)));
        }
        return e.now();
    }
    let mut next = samples.clone().skip(1);
    // A sample no motor goes ahead into or out of takes the time it takes
    // alone, whatever came before (nothing is under way when it starts):
    // timed once per distinct step, a loop's samples cost a lookup. So
    // does a chain of samples each going ahead into the next, from the
    // first (nothing under way before it) to the last (none ahead out of
    // it): timed once per distinct chain, a loop's pass costs a lookup.
    let mut alone_seconds: HashMap<[i8; MOTORS], f64> = HashMap::new();
    let mut chain_seconds: HashMap<Vec<[i8; MOTORS]>, f64> = HashMap::new();
    let mut chain: Vec<[i8; MOTORS]> = Vec::new();
    let mut total = 0.0;
    for (k, s) in samples.enumerate() {
        let go = next.next().filter(|_| ahead(k as u64));
        if go.is_none() && chain.is_empty() {
            total += *alone_seconds.entry(*s).or_insert_with(|| alone(protocol, s, timing).done);
            continue;
        }
        chain.push(*s);
        if go.is_none() {
            total += match chain_seconds.get(&chain) {
                Some(seconds) => *seconds,
                None => {
                    let mut e = protocol.executor(timing);
                    for (i, c) in chain.iter().enumerate() {
                        e.sample(c, chain.get(i + 1));
                    }
                    *chain_seconds.entry(chain.clone()).or_insert(e.now())
                }
            };
            chain.clear();
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(c: char) -> Motor {
        Motor::from_letter(c).unwrap()
    }

    #[test]
    fn the_largest_step_goes_first_and_ties_keep_the_files_order() {
        // A..F: A+30, B-21, C0, D+48, E+40, F-12.
        assert_eq!(order(&[30, -21, 0, 48, 40, -12]), vec![m('D'), m('E'), m('A'), m('B'), m('F')]);
        assert_eq!(order(&[0, 0, 0, -7, 7, 7]), vec![m('F'), m('E'), m('D')]);
        assert!(order(&[0; MOTORS]).is_empty());
    }

    #[test]
    fn a_path_bends_where_a_motor_starts_or_stops() {
        let runs = [
            Run { motor: m('F'), step: 10, start: 0.0, end: 1.0 },
            Run { motor: m('E'), step: -4, start: 0.5, end: 0.9 },
        ];
        let c = corners(&[0.0; MOTORS], &runs);
        let times: Vec<f64> = c.iter().map(|x| x.0).collect();
        assert_eq!(times, [0.0, 0.5, 0.9, 1.0]);
        assert_eq!(c[2].1[5], 9.0);
        assert_eq!(c[2].1[4], -4.0);
        assert!((counts_at(&[0.0; MOTORS], &runs, 0.7)[4] + 2.0).abs() < 1e-12);
    }

    /// The total, with the samples timed alone looked up, is the executor's
    /// own run over every sample, whatever the bits.
    #[test]
    fn the_total_is_every_sample_executed_in_turn() {
        let c = crate::xr2().controller;
        let timing = Timing::of(&c, c.baud);
        let protocol = c.kind.protocol();
        // A loop's samples: a few steps over and over, the bits in runs.
        let steps: [[i8; MOTORS]; 4] =
            [[0, 0, 0, 12, -40, 48], [0, -21, 0, 48, 40, -12], [30, 0, 0, 0, 0, 0], [0, 0, 0, 3, 3, 50]];
        let samples: Vec<[i8; MOTORS]> = (0..400).map(|k| steps[(k * 7 + k / 5) % 4]).collect();
        for pattern in [0u64, 1, 0b0110, 0b1011_0111] {
            let bit = |k: u64| pattern >> (k % 8) & 1 == 1;
            let mut e = protocol.executor(timing);
            for (k, s) in samples.iter().enumerate() {
                e.sample(s, samples.get(k + 1).filter(|_| bit(k as u64)));
            }
            let total = total_seconds(protocol, timing, &[0; MOTORS], samples.iter(), bit);
            assert!((total - e.now()).abs() < 1e-9 * e.now(), "pattern {pattern:b}: {total} against {}", e.now());
        }
    }
}
