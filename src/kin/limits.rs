//! The arm's limits, checked in one place: each link's range and each
//! joint motor's counts. The inverse kinematics' choice of solution, the
//! planner's diagnostics and its check of a configuration all ask
//! [`Arm::violation`], so they cannot disagree.

use rhino_drive::{self as drive, JOINTS, Limit, Motor};

use super::{Arm, Links};

/// How far (radians) a link may be past its range: rounding, not motion.
const LINK_EPS: f64 = 1e-9;

/// The first limit that link angles break, in joint order: the links'
/// ranges first, then the motors' counts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Violation {
    /// Joint `joint`'s link at `angle` (radians), outside its range.
    Link { joint: usize, angle: f64 },
    /// Joint `joint`'s motor at `counts` (rounded), outside `limit`.
    Motor { joint: usize, motor: Motor, counts: i64, limit: Limit },
}

#[derive(Clone, Debug)]
pub(super) struct Limits {
    /// The link ranges widened by [`LINK_EPS`].
    lo: Links,
    hi: Links,
    /// Each joint's motor and the counts it may reach: the limits a drive
    /// file's reader and the player derive from the same profile.
    motors: [Motor; JOINTS],
    counts: [Limit; JOINTS],
    /// Motors whose count limit the link ranges already keep them in
    /// (true of every XR-2 motor): their check is skipped.
    implied: [bool; JOINTS],
    all_implied: bool,
}

impl Limits {
    /// `min`, `max`: the link ranges, radians.
    pub(super) fn new(p: &drive::Profile, min: &Links, max: &Links) -> Self {
        let limits = p.limits();
        let counts: [Limit; JOINTS] = std::array::from_fn(|i| limits[p.motors[i].motor.index()]);
        let implied = std::array::from_fn(|i| {
            let (lo, hi) = p.count_box(i);
            counts[i].contains(lo.round() as i64) && counts[i].contains(hi.round() as i64)
        });
        Limits {
            lo: std::array::from_fn(|i| min[i] - LINK_EPS),
            hi: std::array::from_fn(|i| max[i] + LINK_EPS),
            motors: std::array::from_fn(|i| p.motors[i].motor),
            counts,
            all_implied: implied.iter().all(|&m| m),
            implied,
        }
    }
}

impl Limits {
    /// Joint `i`'s link range, radians (without the rounding allowance).
    pub(super) fn range(&self, i: usize) -> (f64, f64) {
        (self.lo[i] + LINK_EPS, self.hi[i] - LINK_EPS)
    }
}

impl Arm {
    /// The first limit link angles `q` break, if any. A motor's counts are
    /// rounded as the samples round them, unless clearly inside.
    pub fn violation(&self, q: &Links) -> Option<Violation> {
        let l = &self.limits;
        if let Some(joint) = (0..JOINTS).find(|&i| q[i] < l.lo[i] || q[i] > l.hi[i]) {
            return Some(Violation::Link { joint, angle: q[joint] });
        }
        if l.all_implied {
            return None;
        }
        (0..JOINTS).filter(|&i| !l.implied[i]).find_map(|i| {
            let limit = l.counts[i];
            let c: f64 = self.counts_per_link[i].iter().zip(q).map(|(k, x)| k * x).sum();
            if c > f64::from(limit.min) - 0.5 && c < f64::from(limit.max) + 0.5 {
                return None;
            }
            let counts = c.round() as i64;
            let motor = l.motors[i];
            (!limit.contains(counts)).then_some(Violation::Motor { joint: i, motor, counts, limit })
        })
    }

    /// Within every link range and motor count range.
    pub fn within_limits(&self, q: &Links) -> bool {
        self.violation(q).is_none()
    }
}
