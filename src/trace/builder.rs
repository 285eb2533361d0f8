//! How a trace is made, sample by sample: each timed by the controller's
//! execution as the next comes, kept within the window, and handed to a
//! [`Sink`] once it can no longer change.

use rhino_drive::{self as drive, JOINTS, MOTORS};

use super::{Error, Flags, Frame, PartOf, Parts, Run, Sample, Segment, SourceText, Trace, by_letter, pose};
use super::{FORMAT, Window};
use crate::kin::{Arm, Links};
use crate::robot::Profile;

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
    pub(super) fn with(mut self, kept: Kept) -> Trace {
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
        let mut executor = c.kind.protocol().executor(drive::controller::execution::Timing::of(c, c.baud));
        executor.start_at(&start.map(|n| n as i32));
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
