//! The work cell along the whole motion: every link, the fingers and the
//! carried part against every object and the table, between samples too;
//! what CLOSE takes and where OPEN leaves it. Entry: [`check`].
//!
//! Between two samples the arm goes as the controller runs the motors
//! (`rhino_drive::controller::execution`): from corner to corner of a
//! staircase in counts, each leg a straight line. Each leg is walked by
//! conservative advancement,
//! each body on its own: from a checked point, the next is as far on as no
//! point of the body can close its gap to anything (less the clearance, for
//! a link), nor cross a plane between it and a near solid, before it
//! ([`Budget`]), and never more than 1 mm of motion once a gap is under
//! that. A budget runs on across samples. So a contact that falls between
//! two checks and is missed is at most half that stride deeper than the
//! tolerance ([`CONTACT_MM`]): 0.6 mm. A contact's depth is the deepest
//! the checks measured (chosen by depth, not by where they fall).
//!
//! Where the arm starts is measured too (a body that never moves, as the
//! base, only there). A cycling program is checked over the passes its
//! motion holds, and then pass after pass while one leaves the cell
//! otherwise than it found it (a part it moved is where the next pass
//! finds it), up to [`CELL_PASSES`] more; a motor goes ahead only where it
//! may in every pass walked.
//!
//! What may touch (everything else is an error):
//! - the base link and the table (it stands on it);
//! - the fingers and the object a CLOSE takes, during that CLOSE, and in
//!   the motion just before it (the last approach) by up to the world
//!   file's `grasp_contact_mm`;
//! - the fingers and the gripper's housing and the part they carry;
//! - the fingers and the part an OPEN releases, during that OPEN.

mod ahead;
#[cfg(test)]
mod ahead_tests;
mod bodies;
mod diagnostics;
mod grip;
pub mod jog;
mod measure;
mod report;
mod state;
#[cfg(test)]
mod tests;
mod walk;

use measure::body_distance;
pub(crate) use walk::check_walk;

use nalgebra::Isometry3;

use crate::diag::Diagnostics;
use crate::geom::{self, Pose, Solid, V};
use crate::kin::{Arm, CountsToLinks, Links};
use crate::lower::ir::{Ir, OpKind};
use crate::motion::Motion;
use crate::robot::Profile;
use crate::world::World;
use crate::world::object::{CellSettings, Object};
use bodies::{Arm3d, Kind};
use rhino_drive::controller::execution;
use rhino_drive::{Ahead, JOINTS, MOTORS, SegmentKind};

/// How deep two solids may overlap and still only touch: what a count's
/// rounding and the arithmetic leave.
pub const CONTACT_MM: f64 = 0.1;

/// How far below a released part something must be to hold it up.
pub const REST_MM: f64 = 2.0;

/// Where an object is from a sample on: resting at `pose` (base frame), or
/// carried, `pose` then being its place in the tip's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Placement {
    pub from_sample: usize,
    pub pose: Isometry3<f64>,
    pub carried: bool,
}

/// What the check found besides its diagnostics.
#[derive(Clone, Debug, Default)]
pub struct CellRun {
    /// Per object of the world, in order: where it is over the motion.
    pub paths: Vec<Vec<Placement>>,
    /// For a drive file ([`check_for_drive`]): per sample of the motion,
    /// whether a motor may go on to the next sample while others finish it
    /// (see `cell::ahead`). `None` from [`check`].
    pub ahead: Option<Ahead>,
    /// The ops, other than a CLOSE, whose fingers touch the part the CLOSE
    /// after them takes (within `grasp_contact_mm`, as its last approach):
    /// without that CLOSE the touch is a collision, so what is found at
    /// them depends on a later statement.
    pub approaches: Vec<usize>,
}

impl CellRun {
    /// The objects that moved, with where they end.
    pub fn moved(&self) -> impl Iterator<Item = (usize, &Isometry3<f64>)> {
        self.paths.iter().enumerate().filter(|(_, p)| p.len() > 1).filter_map(|(i, p)| {
            let last = p.last()?;
            (!last.carried).then_some((i, &last.pose))
        })
    }
}

/// A contact or near pass found in one op.
#[derive(Clone, Debug)]
struct Hit {
    body: String,
    /// `None`: the table.
    object: Option<usize>,
    /// The sample the step ends at (in the segment), the fraction of the
    /// step, and the playback time.
    sample: usize,
    samples: usize,
    fraction: f64,
    t: f64,
    /// Negative: how deep; positive: the gap (a near pass).
    distance: f64,
    /// A finger touching a movable object: allowed if a CLOSE takes it next.
    grasp: Option<usize>,
    /// For a contact with an object: the two bodies' solids then, for its
    /// exact depth, measured only if it is reported.
    solids: Option<(Vec<Solid>, Vec<Solid>)>,
}

impl Hit {
    /// How deep the deepest point of the body is inside the object (the
    /// fast rule only tells that they overlap).
    fn depth(&self) -> f64 {
        match &self.solids {
            None => -self.distance,
            Some((a, b)) => {
                let mut deepest: f64 = 0.0;
                for s in a {
                    for t in b {
                        if geom::distance(s, t) < 0.0 {
                            deepest = deepest.max(-geom::solid_min_sdf(s, t));
                        }
                    }
                }
                deepest
            }
        }
    }
}

/// What one op met.
#[derive(Default)]
struct OpHits {
    op: usize,
    contacts: Vec<Hit>,
    near: Option<Hit>,
    /// The part this op let go (an OPEN, or any op that opens the gripper):
    /// the fingers may touch it.
    released: Option<usize>,
}

impl OpHits {
    /// Contacts and a near pass found at `w`.
    fn record(&mut self, found: Vec<Hit>, near: Option<Hit>, w: Where) {
        for mut h in found {
            (h.sample, h.samples, h.fraction, h.t) = (w.sample, w.samples, w.fraction, w.t);
            self.contacts.push(h);
        }
        if let Some(mut n) = near
            && self.near.as_ref().is_none_or(|x| n.distance < x.distance)
        {
            (n.sample, n.samples, n.fraction, n.t) = (w.sample, w.samples, w.fraction, w.t);
            self.near = Some(n);
        }
    }
}

struct Checker<'a> {
    ir: &'a Ir,
    objects: &'a [Object],
    settings: CellSettings,
    profile: &'a Profile,
    to_links: CountsToLinks,
    arm3d: Arm3d<'a>,
    /// Every object's pose now (a carried one's as of its attaching).
    poses: Vec<Pose>,
    /// Every object's solids now (a carried one's are empty).
    placed: Vec<Vec<Solid>>,
    /// Every object's hull now, if it has more than one solid (none for a
    /// carried one).
    hulls: Vec<Option<Solid>>,
    carried: Option<(usize, Pose)>,
    /// The part the fingers may touch in the op being walked (the one its
    /// CLOSE takes at its end, or the one it let go opening the gripper):
    /// they are not walked against it.
    gripped: Option<usize>,
    paths: Vec<Vec<Placement>>,
    /// Per body: how far it may still move before it is checked again.
    budgets: Vec<Budget>,
    /// How near a pair must be for its slab to be looked for.
    near: f64,
    /// The links' turn and the fingers' slide over the step last walked:
    /// which of a pair's slabs lasts longest.
    motion: Option<([f64; JOINTS], f64)>,
    /// Per body and object solid (flattened, table excluded): a bound.
    bounds: Vec<Bound>,
    /// Per body: how far it has travelled at most, from the bounds' start.
    travel: Vec<f64>,
    t: f64,
    sample: usize,
    gripper: usize,
    open: f64,
    report: report::Reporter<'a>,
    /// Checks between samples; else at the samples alone.
    between: bool,
    /// Skips a segment checked clean before from the same start.
    reuse: bool,
    /// Segments checked clean (a loop's passes that start alike are
    /// checked once).
    clean: crate::hash::FastMap<CleanKey, Clean>,
    /// Where the parts are, as a number ([`state::Cells::id`]): the same
    /// cell, the same number.
    cell: u64,
    cells: state::Cells,
    /// The bodies are not where the counts reached put them (a segment
    /// was skipped).
    stale: bool,
    /// The samples' bits, when they are asked for.
    ahead: Option<ahead::Bits>,
    /// Walking a cycle's pass past those the motion holds: the objects'
    /// paths (what the views show) are not extended.
    following: bool,
    /// The part the segment being walked let go, if any.
    released: Option<Released>,
    /// CLOSEs that took a part saying nothing, by the cell and the counts:
    /// the part, where it is held, and its budget there.
    grasps: crate::hash::FastMap<(u64, [i64; MOTORS]), (usize, Pose, Budget)>,
}

/// A segment's samples (by their id), its start, the carried part and
/// how, the part the fingers may touch, where the parts are, and (for
/// the bits) the step before it.
type CleanKey = (usize, [i64; MOTORS], Option<(usize, [u64; 12])>, Option<usize>, u64, Option<[i8; MOTORS]>, bool);

/// What a segment walked in a cell it leaves as it found it left: how
/// long it took, the bodies' budgets at its end, the bits its walk set
/// (for [`ahead::Bits::skip`] to copy), and what it met: its contacts and
/// its nearest pass, their times from its start (a loop's passes that
/// meet the same contact are walked once, and each counted).
struct Clean {
    dt: f64,
    budgets: Vec<Budget>,
    ahead: ahead::SegmentBits,
    contacts: Vec<Hit>,
    near: Option<Hit>,
    /// The part the segment let go, where, and at which of its samples:
    /// the same segment from the same cell lets it go there again.
    released: Option<Released>,
}

#[derive(Clone, Copy)]
struct Released {
    object: usize,
    pose: Pose,
    sample: usize,
}

/// How [`check_walk`] walks: between samples or at them alone, skipping
/// segments checked clean before or not, setting the samples' bits or not.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Walk {
    pub between: bool,
    pub reuse: bool,
    pub ahead: bool,
}

impl Walk {
    /// What `rhino check` does.
    pub(crate) const CHECK: Walk = Walk { between: true, reuse: true, ahead: false };
}

/// Checks `motion` (planned without errors) in `world`'s cell.
pub fn check(ir: &Ir, motion: &Motion, world: &World, profile: &Profile, arm: &Arm) -> (CellRun, Diagnostics) {
    check_walk(ir, motion, world, profile, arm, Walk::CHECK)
}

/// [`check`], and the samples' bits ([`CellRun::ahead`]) for a drive
/// file, at the cost of a measure per sample walked: the same walk, save
/// that a segment checked clean is skipped only after the same step as
/// when it was walked (its first bit spans that step).
pub fn check_for_drive(
    ir: &Ir,
    motion: &Motion,
    world: &World,
    profile: &Profile,
    arm: &Arm,
) -> (CellRun, Diagnostics) {
    // A controller whose motors never go ahead gets no bit to use.
    let ahead = profile.drive.controller.kind.protocol().goes_ahead();
    check_walk(ir, motion, world, profile, arm, Walk { ahead, ..Walk::CHECK })
}

/// How many passes of a cycle are followed past the first, while each
/// leaves the cell otherwise than it found it.
const CELL_PASSES: usize = 4;

/// How far past this a pair is not looked at by its slab: far pairs
/// only bound the stride by their gap.
const NEAR_MM: f64 = 40.0;

/// Where the arm stops, a body is measured again if something was this
/// near it (beyond the clearance, for a link) when it was last measured.
const STOP_MM: f64 = 10.0;

/// A slab is looked for only within this many of a body's motion over a
/// step (two steps' worth): a pair farther than that cannot stop it.
const NEAR_STEPS: f64 = 2.0;

/// Within one step, the most any point of a body moves before it is
/// measured again (or its gap, if more): how far the bound on how its speed
/// changes is made to hold. A slab's budget may still carry it across many
/// steps, its speed bounded afresh at each.
const CAP_MM: f64 = 50.0;

/// How far a body may still move before it is measured again: what every
/// pair it was measured against allows, or 1 mm (the floor), whichever is
/// more. What it says of the pairs holds of where the body is, whatever
/// way it came there: a later pass that skips a segment takes up the
/// budgets its first pass ended with.
#[derive(Clone, Debug)]
struct Budget {
    /// By the gaps of the pairs without a slab (less the clearance, for a
    /// link): a motion of this much.
    iso: f64,
    /// A motion of this much, whatever the pairs allow.
    floor: f64,
    /// The near pairs: a motion of their gap, or across their slab.
    slabs: Vec<Slab>,
    /// The body moved since it was measured.
    moved: bool,
}

impl Default for Budget {
    fn default() -> Budget {
        Budget { iso: 0.0, floor: 1.0, slabs: Vec::new(), moved: false }
    }
}

/// toward the other solid), keeps the body off it.
#[derive(Clone, Debug)]
struct Slab {
    n: V,
    width: f64,
    iso: f64,
    /// Scratch: the body's most speed along `n` over the step walked.
    speed: f64,
}

#[derive(Clone, Copy)]
struct Where {
    sample: usize,
    samples: usize,
    fraction: f64,
    t: f64,
}

/// A lower bound of a body's distance to one solid, and how far the body
/// had travelled (at most) when it was taken: it stays a lower bound less
/// whatever the body has travelled since.
#[derive(Clone, Copy)]
struct Bound {
    gap: f64,
    travel: f64,
}
