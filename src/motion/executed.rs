//! The executed path of a step between two samples, as the planner checks
//! it: the controller's model (`rhino_drive::controller::execution`) gives
//! when each motor starts and stops, so the step is a staircase in counts
//! whose corners are where a motor starts or stops. [`StepPath::points`]
//! gives the corners and points between them, close enough that the arm
//! between two of them moves as little as a count of its motors; the
//! link angles there come from the counts themselves (rounding included).

use rhino_drive::MOTORS;
use rhino_drive::controller::Protocol;
use rhino_drive::controller::execution::{self, Timing};

use super::Counts;
use crate::kin::{CountsToLinks, Links};
use crate::robot::Profile;

/// Between two points of a step's executed path, no motor moves more
/// than this many counts.
const POINT_COUNTS: f64 = 2.0;

/// How a step is executed, and counts turned into link angles.
pub struct StepPath {
    protocol: &'static dyn Protocol,
    timing: Timing,
    to_links: CountsToLinks,
    /// Each link's range (radians), widened by what rounding a sample's
    /// counts can move it (half a count of every motor): a target within
    /// its range may have its rounded counts that far past it.
    lo: Links,
    hi: Links,
    /// Per motor, the links' turn per count.
    per_count: [Links; MOTORS],
}

/// A link past its range on the executed path of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Excess {
    pub joint: usize,
    /// Radians, at its worst over the step.
    pub angle: f64,
    /// The link's range, radians.
    pub range: (f64, f64),
}

impl StepPath {
    /// `None` for a profile whose coupling cannot be inverted (the profile
    /// check refuses those).
    pub fn new(profile: &Profile) -> Option<StepPath> {
        let c = &profile.drive.controller;
        let to_links = CountsToLinks::new(profile)?;
        let (lo, hi) = to_links.rounded_ranges(profile);
        let per_count = to_links.per_count();
        Some(StepPath { protocol: c.kind.protocol(), timing: Timing::of(c, c.baud), to_links, lo, hi, per_count })
    }

    /// The link that goes farthest past its range anywhere in the box of
    /// counts between `a` and `b`, if any does: whatever the timing (a late
    /// command, a retry, a motor faster or slower than the profile says),
    /// each motor is between its two counts, and the links are linear in
    /// the counts, so each is at its extremes at the box's corners.
    pub fn excess(&self, a: &Counts, b: &Counts) -> Option<Excess> {
        let mut worst: Option<(f64, Excess)> = None;
        for j in 0..self.lo.len() {
            let (mut least, mut most) = (0.0, 0.0);
            for (m, k) in self.per_count.iter().enumerate() {
                let (x, y) = (k[j] * a[m] as f64, k[j] * b[m] as f64);
                least += x.min(y);
                most += x.max(y);
            }
            for angle in [least, most] {
                let past = (self.lo[j] - angle).max(angle - self.hi[j]);
                if past > 0.0 && worst.is_none_or(|(w, _)| past > w) {
                    worst = Some((past, Excess { joint: j, angle, range: (self.lo[j], self.hi[j]) }));
                }
            }
        }
        worst.map(|(_, e)| e)
    }

    pub fn links(&self, counts: &[f64; MOTORS]) -> Links {
        self.to_links.links_f(counts)
    }

    /// The corners of the step from `a` to `b` as executed (the first is
    /// `a`, the last `b`), each with the time from the step's start.
    pub fn corners(&self, a: &Counts, b: &Counts) -> Vec<(f64, [f64; MOTORS])> {
        let steps = super::interp::step(a, b);
        let run = execution::alone(self.protocol, &steps, self.timing);
        let start = a.map(|c| c as f64);
        let mut corners = execution::corners(&start, &run.runs);
        if corners.is_empty() {
            corners.push((0.0, start));
        }
        corners
    }

    /// Points of the executed step from `a` to `b`, `a` and `b` included:
    /// every corner, and between corners every [`POINT_COUNTS`] of the
    /// motor that moves most. Calls `f` with each point's counts until it
    /// returns `false`; says whether every call returned `true`.
    pub fn all(&self, a: &Counts, b: &Counts, mut f: impl FnMut(&[f64; MOTORS]) -> bool) -> bool {
        let corners = self.corners(a, b);
        if !f(&corners[0].1) {
            return false;
        }
        for leg in corners.windows(2) {
            let (p, q) = (&leg[0].1, &leg[1].1);
            let most = (0..MOTORS).map(|m| (q[m] - p[m]).abs()).fold(0.0, f64::max);
            let n = (most / POINT_COUNTS).ceil().max(1.0) as usize;
            for k in 1..=n {
                let s = k as f64 / n as f64;
                let c: [f64; MOTORS] = std::array::from_fn(|m| p[m] + (q[m] - p[m]) * s);
                if !f(&c) {
                    return false;
                }
            }
        }
        true
    }
}
