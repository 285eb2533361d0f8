//! The executed path between samples, read off the samples' runs: where
//! the controller's motors have the arm at any time, as every view draws
//! it and `rhino trace --executed` prints it.

use serde::Serialize;

use super::{Pose, Trace, pose};
use crate::kin::{Arm, CountsToLinks};
use crate::robot::Profile;
use rhino_drive::controller::execution;
use rhino_drive::{JOINTS, MOTORS, Motor};

/// One motor's run, as a trace carries it: `step` counts at a constant
/// speed from `start` to `end`, seconds from the start.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Run {
    pub motor: char,
    pub step: i8,
    pub start: f64,
    pub end: f64,
}

impl Run {
    pub(crate) fn of(r: &execution::Run) -> Run {
        Run { motor: r.motor.letter(), step: r.step, start: r.start, end: r.end }
    }

    fn model(&self) -> execution::Run {
        let motor = Motor::from_letter(self.motor).expect("a trace's runs name motors A..F");
        execution::Run { motor, step: self.step, start: self.start, end: self.end }
    }
}

/// A point of the executed path.
#[derive(Clone, Debug, Serialize)]
pub struct ExecutedPoint {
    pub t: f64,
    /// The sample under way (the first not done at `t`).
    pub sample: usize,
    /// Motors A..F, fractional between counts.
    pub counts: [f64; MOTORS],
    pub links_deg: [f64; JOINTS],
    pub tip: Pose,
}

impl Trace {
    /// The counts at time `t` on the executed path: those of the last
    /// sample done by `t`, plus what the runs of the samples after it have
    /// moved (the one under way, and the next where a motor went ahead).
    pub fn counts_at(&self, t: f64) -> [f64; MOTORS] {
        let done = self.samples.partition_point(|s| s.t <= t).saturating_sub(1);
        let base = &self.samples[done];
        let start: [f64; MOTORS] =
            std::array::from_fn(|m| base.counts.get(&Motor::ALL[m].to_string()).map_or(0.0, |c| *c as f64));
        let runs: Vec<execution::Run> =
            self.samples[done + 1..].iter().take(2).flat_map(|s| s.runs.iter().map(Run::model)).collect();
        execution::counts_at(&start, &runs, t)
    }

    /// The sample under way at `t`: the first not done.
    pub fn sample_at(&self, t: f64) -> usize {
        self.samples.partition_point(|s| s.t <= t).min(self.samples.len().saturating_sub(1))
    }
}

/// The executed path every `dt` seconds and at every corner (a motor
/// starting or stopping), from the start to the last sample's end. `None`
/// when the trace's profile cannot turn counts into link angles.
pub fn executed(trace: &Trace, dt: f64) -> Option<Vec<ExecutedPoint>> {
    let profile = Profile::from_drive(trace.robot.clone());
    let to_links = CountsToLinks::new(&profile)?;
    let arm = Arm::new(&profile);
    let mut times: Vec<f64> = trace.samples.iter().map(|s| s.t).collect();
    times.extend(trace.samples.iter().flat_map(|s| s.runs.iter().flat_map(|r| [r.start, r.end])));
    let end = times.iter().copied().fold(0.0, f64::max);
    if dt > 0.0 && dt.is_finite() {
        let n = (end / dt).floor() as usize;
        times.extend((0..=n).map(|k| k as f64 * dt));
    }
    times.sort_by(f64::total_cmp);
    times.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    Some(
        times
            .into_iter()
            .map(|t| {
                let counts = trace.counts_at(t);
                let q = to_links.links_f(&counts);
                ExecutedPoint {
                    t,
                    sample: trace.sample_at(t),
                    counts,
                    links_deg: q.map(f64::to_degrees),
                    tip: pose(&arm.fk(&q)),
                }
            })
            .collect(),
    )
}
