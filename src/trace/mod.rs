//! The trace: every sample of a motion in order, with its time, its
//! statement, the link angles, the motor counts and the tip's pose. The one
//! source of truth of the simulator's views (the page, the terminal, the
//! plots) and of `rhino trace`. Entries: [`Trace::from_motion`] (a program,
//! through the pipeline, errors and all) and [`Trace::from_drive`] (what a
//! drive file will tell the controller).
//!
//! Time is the controller's execution (`rhino_drive::controller::execution`):
//! each sample's `t` is when its last motor is done, and its `runs` say
//! when each of its motors started and stopped, so the executed path
//! between samples (a staircase in counts, not the straight line) is known
//! at any time ([`Trace::counts_at`], [`executed`]). Sample 0 is the start.

mod csv;
mod drive_file;
mod executed;
mod joint_trajectory;
mod objects;
mod program;

use std::collections::BTreeMap;

use nalgebra::Isometry3;
use serde::Serialize;

use crate::kin::{Arm, Links};
use crate::robot::Profile;
use rhino_drive::{self as drive, JOINTS, Limit, MOTORS, Motor, SegmentKind};

pub use csv::{csv, executed_csv};
pub use drive_file::drive_samples;
pub use executed::{ExecutedPoint, Run, executed};
pub use joint_trajectory::{JointTrajectory, joint_trajectory};
pub use objects::{Object, Part, Placement};
pub(crate) use program::ProgramRun;

/// The format's name and version, first in every trace.
pub const FORMAT: &str = "rhino-trace 2";

/// A 4×4 homogeneous transform, rows, mm.
pub type Pose = [[f64; 4]; 4];

#[derive(Clone, Debug, Serialize)]
pub struct Trace {
    pub format: &'static str,
    pub source: SourceText,
    pub robot: drive::Profile,
    /// The counts each motor may reach, by letter.
    pub limits: BTreeMap<String, Limit>,
    /// The world frames that stand for places (see [`places`]).
    pub frames: Vec<Frame>,
    pub segments: Vec<Segment>,
    pub samples: Vec<Sample>,
    pub diagnostics: Vec<Note>,
    /// The pose a failing MOVE asked for, which the arm cannot take.
    pub failed_target: Option<FailedTarget>,
    /// For a program that cycles: the segment its cycle starts at.
    pub cycle_start: Option<usize>,
    /// The work cell's objects and where they are (see [`objects`]).
    pub objects: Vec<Object>,
    /// The gripper's fingers, as the profile gives them (a drive file's
    /// trace: the XR-2's).
    pub fingers: crate::robot::body::Fingers,
    /// For the trace of a part ([`Window`]): where it sits in the whole.
    /// Its samples and segments keep their numbers (`index`), and so do
    /// the references to them (`segment`, `first_sample`, a note's
    /// `sample`, a placement's `from_sample`, `failed_target`,
    /// `cycle_start`): `samples[k]` is sample `first_sample + k`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub part: Option<PartOf>,
}

/// Which samples a trace holds, by their numbers in the whole trace
/// (sample 0 is the start): `from..=to`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Window {
    pub from: usize,
    pub to: usize,
}

impl Window {
    /// Every sample.
    pub const ALL: Window = Window { from: 0, to: usize::MAX };

    pub fn contains(&self, k: usize) -> bool {
        self.from <= k && k <= self.to
    }

    /// The samples it holds of a trace of `total`.
    pub fn len_of(&self, total: usize) -> usize {
        (self.to.min(total.saturating_sub(1)) + 1).saturating_sub(self.from)
    }

    /// Whether it holds some of `lo..=hi`.
    fn meets(&self, lo: usize, hi: usize) -> bool {
        lo <= self.to && hi >= self.from
    }
}

/// Where the trace of a part sits in the whole trace.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct PartOf {
    /// The number of its first sample.
    pub first_sample: usize,
    /// The number of its first segment (that of its first sample).
    pub first_segment: usize,
    /// How many samples and segments the whole trace has.
    pub samples: usize,
    pub segments: usize,
}

#[derive(Clone, Debug, Serialize)]
pub struct SourceText {
    /// `program` or `drive`.
    pub kind: &'static str,
    pub name: String,
    /// The program's lines (`line` n is `lines[n - 1]`). From a drive file:
    /// the statements it carries, at their lines, others empty.
    pub lines: Vec<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Frame {
    pub name: String,
    pub pose: Pose,
}

#[derive(Clone, Debug, Serialize)]
pub struct Segment {
    pub index: usize,
    pub line: u32,
    pub text: String,
    pub kind: &'static str,
    pub first_sample: usize,
    pub samples: usize,
    /// For a MOVE: the pose it asked for.
    pub target: Option<Pose>,
    pub error: Option<Error>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Error {
    pub code: &'static str,
    pub message: String,
}

#[derive(Clone, Debug, Serialize)]
pub struct Sample {
    pub index: usize,
    /// Seconds from the start, when this sample is done (its last motor
    /// heard done).
    pub t: f64,
    /// Its motors' runs from the sample before, as the controller executes
    /// them (a run that went ahead starts before the sample before is done).
    pub runs: Vec<Run>,
    pub segment: Option<usize>,
    pub line: Option<u32>,
    pub links_deg: [f64; JOINTS],
    /// Motors A..F, by letter.
    pub counts: BTreeMap<String, i64>,
    pub gripper: i64,
    pub tip: Pose,
    pub flags: Flags,
}

#[derive(Clone, Debug, Default, Serialize)]
pub struct Flags {
    /// Joints whose link angle is within 5% of its range from a limit.
    pub near_limit: Vec<String>,
    pub error: Option<Error>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Note {
    pub code: &'static str,
    pub severity: &'static str,
    pub message: String,
    pub line: Option<u32>,
    pub sample: Option<usize>,
}

#[derive(Clone, Debug, Serialize)]
pub struct FailedTarget {
    pub segment: usize,
    pub pose: Pose,
    pub code: &'static str,
    pub message: String,
}

pub fn pose(t: &Isometry3<f64>) -> Pose {
    let m = t.to_homogeneous();
    std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)]))
}

fn kind(k: SegmentKind) -> &'static str {
    k.name()
}

fn by_letter<T: Copy>(values: &[T; MOTORS]) -> BTreeMap<String, T> {
    Motor::driven().map(|m| (m.to_string(), values[m.index()])).collect()
}

/// Where a trace's samples and segments go as they are made, each once,
/// in order: kept in the trace ([`Kept`]), or straight into a compact
/// form (the simulator page's columns), so a long motion is never held
/// a sample at a time.
pub trait Sink {
    /// A sample, timed and flagged: it does not change after this.
    fn sample(&mut self, sample: Sample);
    fn segment(&mut self, segment: Segment);
}

/// The sink of a trace that keeps its samples and segments.
#[derive(Default)]
pub struct Kept {
    pub samples: Vec<Sample>,
    pub segments: Vec<Segment>,
}

impl Sink for Kept {
    fn sample(&mut self, sample: Sample) {
        self.samples.push(sample);
    }

    fn segment(&mut self, segment: Segment) {
        self.segments.push(segment);
    }
}

impl Trace {
    /// A copy of its other fields, with no samples and no segments.
    pub fn without_samples(&self) -> Trace {
        Trace {
            format: self.format,
            source: self.source.clone(),
            robot: self.robot.clone(),
            limits: self.limits.clone(),
            frames: self.frames.clone(),
            segments: Vec::new(),
            samples: Vec::new(),
            diagnostics: self.diagnostics.clone(),
            failed_target: self.failed_target.clone(),
            cycle_start: self.cycle_start,
            objects: self.objects.clone(),
            fingers: self.fingers,
            part: self.part,
        }
    }

    /// The trace `kept` went into, which its maker returned without its
    /// samples and segments.
    fn with(mut self, kept: Kept) -> Trace {
        self.samples = kept.samples;
        self.segments = kept.segments;
        self
    }
}

/// What every trace shares: the profile, the start, and how samples are
/// made from links and counts. Each sample is timed by the controller's
/// execution as the next comes (its ahead bit may let a motor start the
/// next meanwhile), kept only within the window (a part of a long motion
/// costs the part) and handed to the sink once it is timed: the builder
/// holds one sample.
pub(crate) struct Builder<'a, S: Sink> {
    profile: &'a Profile,
    arm: &'a Arm,
    window: Window,
    sink: S,
    /// The last sample made within the window, until it is timed and
    /// can no longer be flagged.
    last: Option<Sample>,
    /// The first and last segments kept.
    kept_segments: Option<(usize, usize)>,
    /// How many samples were made, within the window or not.
    made: usize,
    counts: [i64; MOTORS],
    executor: Box<dyn drive::controller::execution::Executor>,
    /// The last sample's steps from the one before, not yet timed.
    pending: Option<[i8; MOTORS]>,
    /// How many samples after the start were timed.
    timed: usize,
    /// Whether motors go ahead after sample k (the start is 0).
    ahead: &'a dyn Fn(u64) -> bool,
}

impl<'a, S: Sink> Builder<'a, S> {
    pub(crate) fn new(
        profile: &'a Profile,
        arm: &'a Arm,
        start: [i64; MOTORS],
        window: Window,
        ahead: &'a dyn Fn(u64) -> bool,
        sink: S,
    ) -> Self {
        let c = &profile.drive.controller;
        let executor = c.kind.protocol().executor(drive::controller::execution::Timing::of(c, c.baud));
        let mut b = Builder {
            profile,
            arm,
            window,
            sink,
            last: None,
            kept_segments: None,
            made: 0,
            counts: start,
            executor,
            pending: None,
            timed: 0,
            ahead,
        };
        b.sample(None, None, &[0.0; JOINTS], start, None);
        b
    }

    /// Whether the next sample is one the trace keeps (else [`Builder::skip`] it).
    pub(crate) fn keeps_next(&self) -> bool {
        self.window.contains(self.made)
    }

    /// Whether the trace keeps a segment whose samples start at `first`,
    /// `samples` of them (none: a MOVE that could not be planned, flagged
    /// on the sample before).
    pub(crate) fn keeps_segment(&self, first: usize, samples: usize) -> bool {
        match samples {
            0 => self.window.contains(first.saturating_sub(1)),
            n => self.window.meets(first, first + n - 1),
        }
    }

    /// Keeps `segment` (one [`Builder::keeps_segment`] keeps; they come
    /// in order).
    pub(crate) fn segment(&mut self, segment: Segment) {
        let index = segment.index;
        self.kept_segments = Some(self.kept_segments.map_or((index, index), |(first, _)| (first, index)));
        self.sink.segment(segment);
    }

    /// Adds the sample that brings the motors to `counts`, at links `q`.
    pub(crate) fn sample(
        &mut self,
        segment: Option<usize>,
        line: Option<u32>,
        q: &Links,
        counts: [i64; MOTORS],
        error: Option<Error>,
    ) {
        let index = self.made;
        self.skip(counts);
        if !self.window.contains(index) {
            return;
        }
        let joints = &self.profile.drive.joints;
        let near_limit = (0..JOINTS)
            .filter(|&i| {
                let (lo, hi) = (joints[i].min_deg, joints[i].max_deg);
                let d = q[i].to_degrees();
                let margin = 0.05 * (hi - lo);
                d < lo + margin || d > hi - margin
            })
            .map(|i| joints[i].name.clone())
            .collect();
        let sample = Sample {
            index,
            t: 0.0,
            runs: Vec::new(),
            segment,
            line,
            links_deg: q.map(f64::to_degrees),
            counts: by_letter(&counts),
            gripper: counts[self.profile.drive.gripper.motor.index()],
            tip: pose(&self.arm.fk(q)),
            flags: Flags { near_limit, error },
        };
        // The one before was timed by `skip` and can no longer be flagged.
        if let Some(done) = self.last.replace(sample) {
            self.sink.sample(done);
        }
    }

    /// Makes the sample that brings the motors to `counts` without keeping
    /// it: it is timed, as every sample is.
    pub(crate) fn skip(&mut self, counts: [i64; MOTORS]) {
        if self.made > 0 {
            let steps = crate::motion::interp::step(&self.counts, &counts);
            if let Some(before) = self.pending.replace(steps) {
                self.time(before, Some(&steps));
            }
        }
        self.counts = counts;
        self.made += 1;
    }

    /// Times the next sample not yet timed, whose steps are `steps`, with
    /// the steps of the one after it when there is one. That sample is
    /// the last one made before the one after it: `last`, if it is kept.
    fn time(&mut self, steps: [i8; MOTORS], next: Option<&[i8; MOTORS]>) {
        let k = self.timed;
        let next = next.filter(|_| (self.ahead)(k as u64));
        let done = self.executor.sample(&steps, next);
        self.timed += 1;
        if let Some(s) = self.last.as_mut().filter(|s| s.index == k + 1) {
            s.t = done.done;
            s.runs = done.runs.iter().map(Run::of).collect();
        }
    }

    /// Marks the last sample with `error`: where the arm stops when the next
    /// move cannot be planned at all.
    pub(crate) fn flag_last(&mut self, error: Error) {
        if self.made > 0
            && let Some(s) = self.last.as_mut().filter(|s| s.index == self.made - 1)
        {
            s.flags.error = Some(error);
        }
    }

    pub(crate) fn next_index(&self) -> usize {
        self.made
    }

    /// The trace, less its samples and segments, which are in the sink.
    pub(crate) fn finish(mut self, source: SourceText, frames: Vec<Frame>, parts: Parts) -> (Trace, S) {
        if let Some(last) = self.pending.take() {
            self.time(last, None);
        }
        if let Some(done) = self.last.take() {
            self.sink.sample(done);
        }
        let whole = self.window.from == 0 && self.window.to >= self.made.saturating_sub(1);
        let kept = self.kept_segments;
        let part = (!whole).then(|| PartOf {
            first_sample: self.window.from,
            first_segment: kept.map_or(0, |(first, _)| first),
            samples: self.made,
            segments: parts.total_segments,
        });
        let failed_target =
            parts.failed_target.filter(|f| kept.is_some_and(|(first, last)| (first..=last).contains(&f.segment)));
        let trace = Trace {
            format: FORMAT,
            source,
            limits: by_letter(&self.profile.drive.limits()),
            robot: self.profile.drive.clone(),
            frames,
            segments: Vec::new(),
            samples: Vec::new(),
            diagnostics: parts.diagnostics,
            failed_target,
            cycle_start: parts.cycle_start,
            objects: parts.objects,
            fingers: self.profile.body.fingers,
            part,
        };
        (trace, self.sink)
    }
}

/// The rest of a trace, as its maker gathers it.
#[derive(Default)]
pub(crate) struct Parts {
    /// How many segments the whole trace has.
    pub total_segments: usize,
    pub diagnostics: Vec<Note>,
    pub failed_target: Option<FailedTarget>,
    pub cycle_start: Option<usize>,
    pub objects: Vec<Object>,
}
