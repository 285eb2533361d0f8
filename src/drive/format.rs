//! The drive file's types, in the order they are written. DRIVE_FORMAT.md
//! specifies the bytes; a change here is a change of format version.

use serde::{Deserialize, Serialize};

/// The first eight bytes of every drive file.
pub const MAGIC: [u8; 8] = *b"RHINODRV";
/// The format version this code writes and reads.
pub const VERSION: u16 = 1;
/// Motors A..F, in this order wherever a per-motor array appears.
pub const MOTORS: usize = 6;
pub const LETTERS: [char; MOTORS] = ['A', 'B', 'C', 'D', 'E', 'F'];

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Parity {
    None,
    Even,
    Odd,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    pub kind: String,
    pub baud: u32,
    pub data_bits: u8,
    pub parity: Parity,
    pub stop_bits: u8,
    pub max_counts_per_command: u8,
    /// Motor speed, for time estimates.
    pub counts_per_second: f64,
}

/// A motor's allowed absolute counts, inclusive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Limit {
    pub min: i32,
    pub max: i32,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Header {
    pub profile_name: String,
    /// SHA-256 of `profile_toml`.
    pub profile_sha256: [u8; 32],
    /// The robot profile, canonical form: the file describes its arm.
    pub profile_toml: String,
    pub controller: Controller,
    /// The program's file name, without its folder.
    pub program_name: String,
    pub program_sha256: [u8; 32],
    pub world_sha256: Option<[u8; 32]>,
    pub compiler_version: String,
    pub limits: [Limit; MOTORS],
    /// Counts at the start: the reference position, gripper open.
    pub start_counts: [i32; MOTORS],
    pub segment_count: u32,
    pub sample_count: u64,
    /// For a program that cycles: segments from this index on repeat.
    pub cycle_start: Option<u32>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SegmentKind {
    Move,
    Gripper,
    Reset,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// Source line (1-based) of the statement.
    pub line: u32,
    /// The statement as written.
    pub text: String,
    pub kind: SegmentKind,
    /// Link angles at the end, degrees, in the profile's joint order.
    pub end_links_deg: [f64; 5],
    pub end_counts: [i32; MOTORS],
    /// For a MOVE: the requested pose, 4×4 row-major, mm.
    pub target: Option<[f64; 16]>,
    /// Signed counts per sample for motors A..F.
    pub steps: Vec<[i8; MOTORS]>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct DriveFile {
    pub header: Header,
    pub segments: Vec<Segment>,
}
