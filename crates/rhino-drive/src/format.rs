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
/// The format version this code writes (it reads this one and the two
/// before: a version 3 file's profile gives all motors one speed, and a
/// version 2 file has no [`Ahead`] either, and lets no motor ahead).
pub const VERSION: u16 = 4;

/// The versions before [`VERSION`], still read.
pub const VERSION_3: u16 = 3;
pub const VERSION_2: u16 = 2;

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
    pub ahead: Ahead,
}

/// Per sample of one pass through the file, in play order: whether a motor
/// that has finished it may start its step of the next sample while other
/// motors still finish this one. The compiler sets it only where every mix
/// of the three samples' counts (the box between them) is within the
/// limits and clear of the work cell; the player never takes a motor
/// further ahead than one sample, nor across a gripper step.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Ahead {
    /// Bit `i % 8` of byte `i / 8`: sample `i`.
    bits: Vec<u8>,
    len: u64,
}

impl Ahead {
    /// `samples` samples, none letting a motor ahead.
    pub fn none(samples: u64) -> Ahead {
        Ahead { bits: vec![0; samples.div_ceil(8) as usize], len: samples }
    }

    /// From the bytes a file holds, for `samples` samples: exactly as many
    /// bytes as they need, the bits past the last sample clear.
    pub fn from_bytes(bits: Vec<u8>, samples: u64) -> Result<Ahead, String> {
        let need = samples.div_ceil(8);
        if bits.len() as u64 != need {
            return Err(format!(
                "the samples' ahead bits take {} bytes, but {samples} samples need {need}",
                bits.len()
            ));
        }
        if !samples.is_multiple_of(8) && bits.last().is_some_and(|b| b >> (samples % 8) != 0) {
            return Err("bits are set past the last sample".into());
        }
        Ok(Ahead { bits, len: samples })
    }

    pub fn len(&self) -> u64 {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Whether sample `i` lets a motor ahead (none past the last).
    pub fn get(&self, i: u64) -> bool {
        i < self.len && self.bits[(i / 8) as usize] & (1 << (i % 8)) != 0
    }

    /// Lets a motor ahead at sample `i`, which must be within.
    pub fn set(&mut self, i: u64) {
        assert!(i < self.len, "sample {i} of {}", self.len);
        self.bits[(i / 8) as usize] |= 1 << (i % 8);
    }

    /// How many samples let a motor ahead.
    pub fn count(&self) -> u64 {
        self.bits.iter().map(|b| u64::from(b.count_ones())).sum()
    }

    /// The bytes as the file holds them.
    pub fn bytes(&self) -> &[u8] {
        &self.bits
    }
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
