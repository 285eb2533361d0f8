//! The robot profile file as serde reads it: every field the user can get
//! wrong keeps its span, for diagnostics into the profile. Counts are
//! `i32`, as a drive file carries them: a larger one is refused here.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use toml::Spanned;

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ProfileFile {
    pub name: Spanned<String>,
    pub joints: Spanned<Vec<Spanned<JointSpec>>>,
    pub motors: Spanned<BTreeMap<String, Spanned<MotorSpec>>>,
    pub tool: ToolSpec,
    pub gripper: Spanned<GripperSpec>,
    pub controller: Spanned<ControllerSpec>,
    /// The compiler's motion settings; not carried in a drive file (the
    /// player does not need them).
    #[serde(default)]
    pub motion: MotionSpec,
    /// The arm's shape for the work cell's collision checks; the
    /// compiler's alone. Absent: the XR-2's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub links: Option<Spanned<Vec<Spanned<LinkSpec>>>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fingers: Option<Spanned<FingerSpec>>,
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MotionSpec {
    /// How far (mm) a MOVES may let the tip stray from its line between
    /// two samples.
    #[serde(default = "default_line_tolerance")]
    pub line_tolerance_mm: Spanned<f64>,
}

impl Default for MotionSpec {
    fn default() -> Self {
        MotionSpec { line_tolerance_mm: default_line_tolerance() }
    }
}

fn default_line_tolerance() -> Spanned<f64> {
    Spanned::new(0..0, super::LINE_TOLERANCE_MM)
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct JointSpec {
    pub name: String,
    pub motor: Spanned<String>,
    pub d_mm: f64,
    pub a_mm: f64,
    pub alpha_deg: Spanned<f64>,
    pub offset_deg: f64,
    pub min_deg: Spanned<f64>,
    pub max_deg: Spanned<f64>,
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MotorSpec {
    pub counts_per_deg: Spanned<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_counts: Option<Spanned<i32>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_counts: Option<Spanned<i32>>,
    pub coupling: Spanned<Vec<f64>>,
    /// Counts from the reference position at which the motor's limit
    /// switch closes (closed from there on, away from the reference).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub switch_counts: Option<Spanned<i32>>,
}

#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ToolSpec {
    #[serde(default)]
    pub translate: [f64; 3],
    #[serde(default)]
    pub rpy: [f64; 3],
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct GripperSpec {
    pub motor: Spanned<String>,
    pub open_counts: Spanned<i32>,
    pub max_close_counts: Spanned<i32>,
}

fn default_max_counts() -> Spanned<i64> {
    Spanned::new(0..0, 50)
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ControllerSpec {
    pub kind: Spanned<String>,
    pub baud: Spanned<u32>,
    pub data_bits: Spanned<u8>,
    pub parity: Spanned<String>,
    pub stop_bits: Spanned<u8>,
    #[serde(default = "default_max_counts")]
    pub max_counts_per_command: Spanned<i64>,
    pub counts_per_second: Spanned<f64>,
    /// A speed of its own for some motors, by letter (`F = 120.0`): the
    /// others run at `counts_per_second`.
    #[serde(default, skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub motor_counts_per_second: std::collections::BTreeMap<Spanned<String>, Spanned<f64>>,
}

/// A link's capsule: a segment between two points of the frame it moves
/// with, and a radius.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LinkSpec {
    pub name: String,
    /// `base`, a joint's name (the frame after that joint) or `tool`.
    pub frame: Spanned<String>,
    pub from: [f64; 3],
    pub to: [f64; 3],
    pub radius_mm: Spanned<f64>,
}

/// The gripper's two fingers: boxes on the tool frame, across its y axis.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct FingerSpec {
    /// Width (x), thickness (y) and length back from the tip (z), mm.
    pub size_mm: Spanned<[f64; 3]>,
    /// The gap between the fingers' inner faces when open, mm.
    pub open_gap_mm: Spanned<f64>,
    /// How far each finger closes a gripper count, mm.
    pub mm_per_count: Spanned<f64>,
}
