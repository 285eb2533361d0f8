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

mod builder;
mod csv;
mod drive_file;
mod executed;
mod joint_trajectory;
mod objects;
mod program;

use std::collections::BTreeMap;

use nalgebra::Isometry3;
use serde::Serialize;

use rhino_drive::{self as drive, JOINTS, Limit, MOTORS, Motor, SegmentKind};

use crate::diag::Code;

pub(crate) use builder::Builder;
pub use builder::{Kept, Sink};
pub use csv::{csv, executed_csv};
pub use drive_file::drive_samples;
pub use executed::{ExecutedPoint, Run, executed};
pub use joint_trajectory::{JointTrajectory, joint_trajectory};
pub use objects::{Object, Part, PartShape, Placement};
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
    pub code: &'static Code,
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
    pub code: &'static Code,
    pub severity: &'static str,
    pub message: String,
    pub line: Option<u32>,
    pub sample: Option<usize>,
}

#[derive(Clone, Debug, Serialize)]
pub struct FailedTarget {
    pub segment: usize,
    pub pose: Pose,
    pub code: &'static Code,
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
