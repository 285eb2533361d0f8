//! The drive file's types, in the order they are written. DRIVE_FORMAT.md
//! specifies the bytes; a change here is a change of format version.

use serde::{Deserialize, Serialize};

pub use super::motor::{MOTORS, Motor, PORTS};
pub use super::profile::{
    BAUD, COUNTS_PER_SECOND, Controller, ControllerKind, Gripper, JOINTS, Joint, JointMotor, Limit, Parity, Profile,
    Tool,
};

/// The first eight bytes of every drive file.
pub const MAGIC: [u8; 8] = *b"RHINODRV";
/// The format version this code writes and reads.
pub const VERSION: u16 = 2;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// The robot the file was compiled for: its limits are derived from
    /// this, never stored beside it.
    pub profile: Profile,
    /// The program's file name, without its folder.
    pub program_name: String,
    pub program_sha256: [u8; 32],
    pub world_sha256: Option<[u8; 32]>,
    pub compiler_version: String,
    /// Counts at the start: the reference position, gripper open.
    pub start_counts: [i32; MOTORS],
    pub segment_count: u32,
    pub sample_count: u64,
    /// For a program that cycles: segments from this index on repeat.
    pub cycle_start: Option<u32>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum SegmentKind {
    Move,
    Gripper,
    Reset,
    /// A MOVES: the tip along a straight line (index 3, after the others,
    /// so files without one keep their bytes).
    Moves,
}

impl SegmentKind {
    /// How dumps, traces and messages name the kind.
    pub fn name(self) -> &'static str {
        match self {
            SegmentKind::Move => "move",
            SegmentKind::Gripper => "gripper",
            SegmentKind::Reset => "reset",
            SegmentKind::Moves => "moves",
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// Source line (1-based) of the statement.
    pub line: u32,
    /// The statement as written.
    pub text: String,
    pub kind: SegmentKind,
    /// Link angles at the end, degrees, in the profile's joint order.
    pub end_links_deg: [f64; JOINTS],
    pub end_counts: [i32; MOTORS],
    /// For a MOVE: the requested pose, 4×4 row-major, mm.
    pub target: Option<[f64; 16]>,
    /// Signed counts per sample for motors A..F.
    pub steps: Vec<[i8; MOTORS]>,
}

impl Segment {
    /// The segment as it is encoded.
    pub fn view(&self) -> SegmentView<'_> {
        SegmentView {
            line: self.line,
            text: &self.text,
            kind: self.kind,
            end_links_deg: self.end_links_deg,
            end_counts: self.end_counts,
            target: self.target,
            steps: &self.steps,
        }
    }
}

/// A [`Segment`]'s fields, borrowed: what a segment's bytes are made from
/// (a `&str` and a slice encode as a `String` and a `Vec` do), so a
/// writer encodes from its own data without building a `Segment`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SegmentView<'a> {
    pub line: u32,
    pub text: &'a str,
    pub kind: SegmentKind,
    pub end_links_deg: [f64; JOINTS],
    pub end_counts: [i32; MOTORS],
    pub target: Option<[f64; 16]>,
    pub steps: &'a [[i8; MOTORS]],
}

#[derive(Clone, Debug, PartialEq)]
pub struct DriveFile {
    pub header: Header,
    pub segments: Vec<Segment>,
}

impl DriveFile {
    /// The counts each motor may reach, from the embedded profile.
    pub fn limits(&self) -> [Limit; MOTORS] {
        self.header.profile.limits()
    }

    /// The counts after the last segment (the start, for an empty file).
    pub fn end_counts(&self) -> [i32; MOTORS] {
        self.segments.last().map_or(self.header.start_counts, |s| s.end_counts)
    }
}
