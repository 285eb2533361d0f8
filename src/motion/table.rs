//! The table under the arm: where a move dips below the plane z = 0, and
//! the error that says how deep, when and what to change.

use nalgebra::Point3;

use super::diagnostics;
use crate::diag::Diagnostic;
use crate::kin::{Arm, Links};
use crate::span::Span;

use super::Counts;
use super::executed::StepPath;

/// The deepest point below the table of one move.
pub(super) struct Dip {
    /// How high (negative: below the table), in mm.
    pub z: f64,
    /// The sample at which it is deepest.
    pub sample: usize,
    /// The part of the arm that is deepest.
    pub what: &'static str,
    /// Where the gripper tip is then.
    pub tip: Point3<f64>,
}

/// The lowest point of the arm over the samples `samples` from counts
/// `start`, all along each step as the controller executes it: where it
/// dips deepest, not merely where it first dips, says what to change.
pub(super) fn lowest(arm: &Arm, path: &StepPath, start: &Counts, samples: &[Counts]) -> Option<Dip> {
    let mut at: Vec<(usize, Links)> = Vec::new();
    let mut prev = *start;
    for (k, s) in samples.iter().enumerate() {
        path.all(&prev, s, |c| {
            at.push((k, path.links(c)));
            true
        });
        prev = *s;
    }
    lowest_of(arm, at.into_iter())
}

/// The lowest point of the arm at the link angles given, each with the
/// sample it belongs to.
pub(super) fn lowest_of(arm: &Arm, at: impl Iterator<Item = (usize, Links)>) -> Option<Dip> {
    let mut lowest: Option<Dip> = None;
    for (k, q) in at {
        let points = arm.points(&q);
        for (what, p) in [("gripper tip", points.tcp), ("wrist", points.wrist), ("elbow", points.elbow)] {
            if p.z < 0.0 && lowest.as_ref().is_none_or(|d| p.z < d.z) {
                lowest = Some(Dip { z: p.z, sample: k, what, tip: points.tcp });
            }
        }
    }
    lowest
}

/// The error for `dip` in a move of `n` samples, at `t` seconds into the
/// program's playback, for the MOVE at `span`; `along_mm`, for a MOVES,
/// how far along its line the dip is.
pub(super) fn diagnostic(dip: &Dip, n: usize, t: f64, span: Span, along_mm: Option<f64>) -> Diagnostic {
    let Dip { z, sample, what, tip } = *dip;
    diagnostics::below_table(diagnostics::Dip { z, sample, n, t, what, tip, along_mm }, span)
}
