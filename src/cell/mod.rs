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
pub mod geom;
#[cfg(test)]
mod geom_tests;
mod report;
mod state;
#[cfg(test)]
mod tests;

use nalgebra::Isometry3;

use crate::diag::Diagnostics;
use crate::kin::{Arm, CountsToLinks, Links};
use crate::lower::ir::{Ir, OpKind};
use crate::motion::Motion;
use crate::robot::Profile;
use crate::world::World;
use crate::world::object::{CellSettings, Object};
use bodies::{Arm3d, Kind};
use geom::{Pose, Solid, V};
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

/// What a segment checked clean left: how long it took, the bodies'
/// budgets at its end, and the bits its walk set (for
/// [`ahead::Bits::skip`] to copy).
struct Clean {
    dt: f64,
    budgets: Vec<Budget>,
    ahead: ahead::SegmentBits,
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
    check_walk(ir, motion, world, profile, arm, Walk { ahead: true, ..Walk::CHECK })
}

/// [`check`] as `how` says: between samples or at the samples alone (what
/// a check without sub-sampling would see), with the reuse or without it
/// (for the tests), with the bits or without them.
pub(crate) fn check_walk(
    ir: &Ir,
    motion: &Motion,
    world: &World,
    profile: &Profile,
    arm: &Arm,
    how: Walk,
) -> (CellRun, Diagnostics) {
    let Some(to_links) = CountsToLinks::new(profile) else { return (CellRun::default(), Diagnostics::default()) };
    let objects = &world.objects;
    let poses: Vec<Pose> = objects.iter().map(|o| Pose::from_isometry(&o.pose)).collect();
    let cells = state::Cells::new(&poses);
    let ahead = how.ahead.then(|| ahead::Bits::new(ahead::Rule::new(profile, &to_links)));
    let mut c = Checker {
        ir,
        objects,
        settings: world.cell,
        profile,
        to_links,
        arm3d: Arm3d::new(profile, arm),
        placed: objects.iter().zip(&poses).map(|(o, p)| o.solids_at(p).collect()).collect(),
        hulls: objects.iter().zip(&poses).map(|(o, p)| o.hull_at(p)).collect(),
        poses,
        carried: None,
        gripped: None,
        paths: objects.iter().map(|o| vec![Placement { from_sample: 0, pose: o.pose, carried: false }]).collect(),
        budgets: Vec::new(),
        near: NEAR_MM,
        motion: None,
        bounds: Vec::new(),
        travel: Vec::new(),
        t: 0.0,
        sample: 0,
        gripper: profile.drive.gripper.motor.index(),
        open: f64::from(profile.drive.gripper.open_counts),
        report: report::Reporter::new(ir, objects, world.cell),
        between: how.between,
        reuse: how.reuse,
        clean: Default::default(),
        cell: 0,
        cells,
        stale: false,
        ahead,
        following: false,
        released: None,
        grasps: Default::default(),
    };
    c.recell();
    c.run(motion);

    let samples = c.sample;
    (CellRun { paths: c.paths, ahead: c.ahead.map(|b| b.ahead(samples)) }, c.report.finish())
}

impl Checker<'_> {
    fn run(&mut self, motion: &Motion) {
        let mut counts = motion.start;
        // Where the arm starts: what touches there is the first motion's.
        let samples = motion.segments.first().map_or(0, |s| s.samples().len());
        let mut current = OpHits { op: motion.segments.first().map_or(0, |s| s.op), ..OpHits::default() };
        let start = Where { sample: 0, samples, fraction: 0.0, t: 0.0 };
        self.evaluate(&counts.map(|c| c as f64), start, &mut current);
        let Some(k) = motion.cycle_from else {
            self.walk_segments(motion, 0, &mut counts, current, None);
            return;
        };
        let mut found = None;
        self.walk_segments(motion, 0, &mut counts, current, Some((k, &mut found)));
        // The passes the motion holds, and then more while a pass leaves
        // the cell otherwise than it found it: the next runs in the cell
        // the last one left, until one leaves it as it found it.
        let (first_sample, samples) = (self.sample_of(motion, k), self.sample);
        let mut pass = 1;
        while let Some(cell) = found.take()
            && cell != self.cell
        {
            if pass > CELL_PASSES {
                self.report.pass = 1;
                self.report.unsettled(motion.segments[k].op, pass);
                break;
            }
            pass += 1;
            self.report.pass = pass;
            self.following = true;
            // This pass's bits are its own, at the file's samples: a motor
            // goes ahead only where it may in every pass.
            self.sample = first_sample;
            let kept = self.ahead.as_mut().map(ahead::Bits::begin_pass);
            found = Some(self.cell);
            let next = OpHits { op: motion.segments[k].op, ..OpHits::default() };
            self.walk_segments(motion, k, &mut counts, next, None);
            if let (Some(b), Some(kept)) = (self.ahead.as_mut(), kept) {
                b.end_pass(kept, first_sample);
            }
        }
        (self.report.pass, self.following, self.sample) = (1, false, samples);
    }

    /// The sample segment `k` starts at.
    fn sample_of(&self, motion: &Motion, k: usize) -> usize {
        motion.segments[..k].iter().map(|s| s.samples().len()).sum()
    }

    /// The parts were taken or left: the cell's number afresh.
    fn recell(&mut self) {
        self.cell = self.cells.id(&self.poses, self.carried);
    }

    /// The motion's segments from `from` on, from `counts`, the hits of
    /// the op under way in `current`; `cycle`: the segment a cycle starts
    /// at, and where to keep the cell as it finds it.
    fn walk_segments(
        &mut self,
        motion: &Motion,
        from: usize,
        counts: &mut [i64; MOTORS],
        mut current: OpHits,
        mut cycle: Option<(usize, &mut Option<u64>)>,
    ) {
        let mut pending: Option<OpHits> = None;
        for (si, seg) in motion.segments.iter().enumerate().skip(from) {
            if let Some((k, found)) = cycle.as_mut()
                && *k == si
            {
                **found = Some(self.cell);
            }
            // The segment before a pass's first is the last of the pass
            // before.
            let before = if si == from && self.following {
                motion.segments.last()
            } else {
                si.checked_sub(1).map(|i| &motion.segments[i])
            };
            let new_op = before.is_none_or(|b| b.op != seg.op);
            if new_op && before.is_some() {
                self.finish_op(&mut pending, std::mem::take(&mut current), None);
            }
            current.op = seg.op;
            if new_op {
                let next = self.will_take(motion, si);
                self.grip(next);
            }
            let key = self.clean_key(seg, counts);
            if let Some(done) = self.clean.get(&key).filter(|_| self.reuse) {
                // Checked clean before from the same start in the same cell:
                // the same samples meet the same nothing, and let go the
                // same part at the same place.
                if let Some(b) = self.ahead.as_mut() {
                    b.skip(self.sample, counts, seg.samples(), &done.ahead, seg.kind == SegmentKind::Moves);
                }
                let (dt, released) = (done.dt, done.released);
                self.budgets.clone_from(&done.budgets);
                if let Some(r) = released {
                    let budgets = std::mem::take(&mut self.budgets);
                    self.let_go(r.object, r.pose, self.sample + r.sample);
                    self.budgets = budgets;
                    current.released = Some(r.object);
                }
                self.t += dt;
                self.sample += seg.samples().len();
                *counts = seg.end_counts();
                // The bodies are placed at the end only when next needed.
                self.stale = true;
                self.forget();
            } else {
                let (t0, found, near) = (self.t, current.contacts.len(), current.near.is_some());
                let (cell, said, first) = (self.cell, self.report.said(), self.sample);
                self.released = None;
                self.walk(seg, counts, &mut current);
                let clean = current.contacts.len() == found && current.near.is_some() == near && !near;
                // A segment that let a part go is reused only if it said
                // nothing of it (a part left floating is warned about).
                let released = self.released.take().map(|r| Released { sample: r.sample - first, ..r });
                let same_cell = self.cell == cell || released.is_some() && self.report.said() == said;
                if clean && same_cell {
                    let ahead = self.ahead.as_ref().map(ahead::Bits::walked).unwrap_or_default();
                    let budgets = self.budgets.clone();
                    self.clean.insert(key, Clean { dt: self.t - t0, budgets, ahead, released });
                }
            }
            let last_of_op = motion.segments.get(si + 1).is_none_or(|n| n.op != seg.op);
            if last_of_op && matches!(self.ir.ops[seg.op].kind, OpKind::Close(_)) && self.carried.is_some() {
                // A tighter CLOSE on the part already held.
                let (q, closed) = self.links(&counts.map(|c| c as f64));
                let tip = self.arm3d.set(&q, closed);
                if let (Some((i, _)), Some(body)) = (self.carried, self.arm3d.bodies.last()) {
                    let solids = body.solids.clone();
                    self.squeezes(seg.op, i, &solids, &tip, closed);
                }
            }
            if last_of_op && matches!(self.ir.ops[seg.op].kind, OpKind::Close(_)) && self.carried.is_none() {
                let taken = self.grasp(counts, seg.op);
                // What it was known to take, unless it let a part go first.
                debug_assert!(
                    current.released.is_some() || taken == self.gripped,
                    "a CLOSE takes what it was known to take"
                );
                let done = std::mem::take(&mut current);
                self.finish_op(&mut pending, done, taken);
            }
        }
        if let Some(p) = pending.take() {
            self.report.op(p, None);
        }
        self.report.op(current, None);
    }

    /// Every step of `seg` from `counts`.
    fn walk(&mut self, seg: &crate::motion::Segment, counts: &mut [i64; MOTORS], current: &mut OpHits) {
        if std::mem::take(&mut self.stale) {
            self.place_all(&counts.map(|c| c as f64));
        }
        self.ahead_begin();
        let samples = seg.samples().len();
        for (k, next) in seg.samples().iter().enumerate() {
            // Every body is where `counts` put it: the bit of the sample
            // that ended there.
            self.ahead_step(counts, next, seg.kind == SegmentKind::Moves);
            // Where the gripper opens: the end of the step before.
            let here = match k {
                0 => Where { sample: 0, samples, fraction: 0.0, t: self.t },
                _ => Where { sample: k - 1, samples, fraction: 1.0, t: self.t },
            };
            if self.opens(counts, next)
                && let Some(i) = self.release(seg.op, counts, here, current)
            {
                current.released = Some(i);
            }
            self.step(counts, next, (k, samples), current);
            *counts = *next;
        }
    }

    /// Every body, and a carried part, where `counts` put them.
    fn place_all(&mut self, counts: &[f64; MOTORS]) {
        let (q, closed) = self.links(counts);
        let tip = self.arm3d.set(&q, closed);
        if let Some((i, offset)) = self.carried {
            self.poses[i] = tip.then(&offset);
        }
    }

    /// What a segment's check depends on: its samples, where it starts, what
    /// is carried and how, what the fingers may touch, and where the objects
    /// are (by the cell's number); and its bits, on the step before it.
    fn clean_key(&self, seg: &crate::motion::Segment, start: &[i64; MOTORS]) -> CleanKey {
        let carried = self.carried.map(|(i, o)| {
            let mut bits = [0u64; 12];
            for (b, x) in bits.iter_mut().zip(o.r.iter().flatten().chain(&o.t)) {
                *b = x.to_bits();
            }
            (i, bits)
        });
        // A step is within ±95 counts (the reader's largest).
        let before = self.ahead.as_ref().and_then(|b| b.prev).map(|p| std::array::from_fn(|m| (start[m] - p[m]) as i8));
        let prev_moves = self.ahead.as_ref().is_some_and(|b| b.prev_moves);
        (seg.samples_id(), *start, carried, self.gripped, self.cell, before, prev_moves)
    }

    /// An op's hits are reported once the next op is known: finger contacts
    /// with the part a CLOSE takes next are its last approach. `taken`: what
    /// the op just finished (a CLOSE) took.
    fn finish_op(&mut self, pending: &mut Option<OpHits>, done: OpHits, taken: Option<usize>) {
        if let Some(p) = pending.take() {
            self.report.op(p, taken);
        }
        if taken.is_some() {
            self.report.op(done, taken);
        } else {
            *pending = Some(done);
        }
    }

    /// Whether the gripper opens on this step (a carried part is let go).
    fn opens(&self, from: &[i64; MOTORS], to: &[i64; MOTORS]) -> bool {
        let g = self.gripper;
        (to[g] as f64 - self.open).abs() < (from[g] as f64 - self.open).abs()
    }

    fn links(&self, counts: &[f64; MOTORS]) -> (Links, f64) {
        (self.to_links.links_f(counts), (counts[self.gripper] - self.open).abs())
    }

    /// One step between samples, walked by conservative advancement.
    ///
    /// The step is walked as the controller executes it: each motor runs
    /// its own count at its own speed, so the arm goes from corner to corner
    /// of a staircase in counts (a motor starting or stopping), not along
    /// the straight line between the samples. Each leg between two corners
    /// is a straight line in counts, walked as one.
    fn step(&mut self, from: &[i64; MOTORS], to: &[i64; MOTORS], at: (usize, usize), hits: &mut OpHits) {
        let c = &self.profile.drive.controller;
        let steps = crate::motion::interp::step(from, to);
        let t0 = self.t;
        let executed = execution::alone(c.kind.protocol(), &steps, execution::Timing::of(c, c.baud));
        let dt = executed.done;
        self.t += dt;
        self.sample += 1;
        let (fa, fb) = (from.map(|x| x as f64), to.map(|x| x as f64));
        let corners = execution::corners(&fa, &executed.runs);
        for (k, leg) in corners.windows(2).enumerate() {
            if k > 0 {
                self.place_all(&leg[0].1);
            }
            let span = (t0 + leg[0].0, leg[1].0 - leg[0].0);
            self.leg(&leg[0].1, &leg[1].1, span, (at.0, at.1, dt), hits);
        }
        self.near = NEAR_MM;
        // Where the arm stops, a body that came near something is measured:
        // a pass is often nearest there.
        if at.0 + 1 == at.1 {
            let when = Where { sample: at.0, samples: at.1, fraction: 1.0, t: t0 + dt };
            for bi in 0..self.arm3d.bodies.len() {
                if self.budgets[bi].moved && self.budgets[bi].tight() {
                    self.evaluate_one(bi, &fb, when, hits);
                }
            }
        }
        // Every body where the step ends, the carried part's pose with it.
        self.place_all(&fb);
    }

    /// One leg of a step, a straight line in counts from `fa` to `fb`,
    /// walked by conservative advancement: from `span.0` for `span.1`
    /// seconds, in a sample of `at.2` seconds.
    fn leg(
        &mut self,
        fa: &[f64; MOTORS],
        fb: &[f64; MOTORS],
        span: (f64, f64),
        at: (usize, usize, f64),
        hits: &mut OpHits,
    ) {
        let (fa, fb) = (*fa, *fb);
        let (qa, ga) = self.links(&fa);
        let (qb, gb) = self.links(&fb);
        let dq: [f64; JOINTS] = std::array::from_fn(|j| qb[j] - qa[j]);
        let dg = (gb - ga).abs() * self.arm3d.finger_rate();
        self.fit();
        self.motion = Some((dq, dg));
        // The most a body may move between checks, for the reach's bound.
        let cap_of = |iso: f64| if iso.is_finite() { iso.max(CAP_MM) } else { CAP_MM };
        // Each body is walked on its own: one far from everything takes a
        // long stride while one near something takes short ones. A budget
        // not used up in this step is carried into the next.
        for bi in 0..self.arm3d.bodies.len() {
            let mut cap = cap_of(self.budgets[bi].iso);
            let Some(mut reach) = self.arm3d.reach(bi, &dq, dg, cap) else { continue };
            self.near = (NEAR_STEPS * reach.over(1.0)).min(NEAR_MM);
            let mut lam = 0.0;
            while lam < 1.0 {
                let (arm, b) = (&self.arm3d, &mut self.budgets[bi]);
                // As far as every pair allows (by its gap, or by its slab if
                // the body moves across it), or the floor's 1 mm.
                let mut allow = reach.within(cap).min(reach.within(b.iso));
                for s in &mut b.slabs {
                    s.speed = arm.along(bi, &dq, dg, s.n);
                    allow = allow.min(reach.within(s.iso).max(reach.within_along(s.speed, s.width)));
                }
                let allow = allow.max(reach.within(b.floor));
                let rest = 1.0 - lam;
                let mu = if self.between { allow.min(rest) } else { rest };
                let moved = reach.over(mu);
                b.iso -= moved;
                b.floor -= moved;
                for s in &mut b.slabs {
                    s.iso -= moved;
                    s.width -= reach.over_along(s.speed, mu);
                }
                b.moved = true;
                self.travel[bi] += moved;
                lam = if mu >= rest { 1.0 } else { lam + mu };
                if mu >= rest && self.between {
                    // The rest of the step is within the budget.
                    break;
                }
                let counts: [f64; MOTORS] = std::array::from_fn(|m| fa[m] + (fb[m] - fa[m]) * lam);
                let t = span.0 + span.1 * lam;
                let fraction = if at.2 > 0.0 { ((t - self.t + at.2) / at.2).clamp(0.0, 1.0) } else { 1.0 };
                let when = Where { sample: at.0, samples: at.1, fraction, t };
                self.evaluate_one(bi, &counts, when, hits);
                cap = cap_of(self.budgets[bi].iso);
                let Some(r) = self.arm3d.reach(bi, &dq, dg, cap) else { break };
                reach = r;
            }
        }
    }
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

impl Budget {
    /// Something was within [`STOP_MM`] (beyond the clearance, for a link)
    /// when the body was measured, by its gap and its slab.
    fn tight(&self) -> bool {
        self.iso < STOP_MM || self.slabs.iter().any(|s| s.iso.max(s.width) < STOP_MM)
    }

    /// A pair `gap` apart (less the margin), and a slab between them.
    fn add(&mut self, gap: f64, slab: Option<(V, f64)>) {
        match slab {
            Some((n, width)) => {
                // Solids that share a face (a block's, beside its holes)
                // share its plane: the nearer one stands for both.
                if let Some(s) = self.slabs.iter_mut().find(|s| geom::dot(s.n, n) > 1.0 - 1e-12) {
                    s.width = s.width.min(width);
                    s.iso = s.iso.min(gap);
                } else {
                    self.slabs.push(Slab { n, width, iso: gap, speed: 0.0 });
                }
            }
            _ => self.iso = self.iso.min(gap),
        }
    }
}

/// A near pair: a motion of `iso`, or of `width` along `n` (from the body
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

impl Checker<'_> {
    /// Forgets every bound (the objects' solids changed, or a segment was
    /// skipped).
    fn forget(&mut self) {
        self.bounds.fill(Bound { gap: f64::NEG_INFINITY, travel: 0.0 });
        self.travel.fill(0.0);
    }

    /// Places the arm at `counts` and measures every body (at the start, and
    /// after the cell changed), what they meet recorded in `hits` at `w` (a
    /// body that never moves, as the base, is measured only at the start).
    fn evaluate(&mut self, counts: &[f64; MOTORS], w: Where, hits: &mut OpHits) {
        self.place_all(counts);
        self.fit();
        for bi in 0..self.arm3d.bodies.len() {
            let (budget, found, near) = self.measure(bi);
            self.budgets[bi] = budget;
            hits.record(found, near, w);
        }
    }

    /// Sizes the bounds to the bodies and the objects' solids.
    fn fit(&mut self) {
        let parts: usize = self.placed.iter().map(Vec::len).sum();
        let bodies = self.arm3d.bodies.len();
        if self.bounds.len() != bodies * parts || self.travel.len() != bodies {
            self.bounds = vec![Bound { gap: f64::NEG_INFINITY, travel: 0.0 }; bodies * parts];
            self.travel = vec![0.0; bodies];
        }
        // A body carried or let go since (a segment skipped may have let a
        // part go): a new one is measured before it moves.
        self.budgets.resize(bodies, Budget::default());
    }

    /// Body `bi` placed at `counts`, measured, its contacts and near pass
    /// recorded.
    fn evaluate_one(&mut self, bi: usize, counts: &[f64; MOTORS], w: Where, hits: &mut OpHits) {
        let (q, closed) = self.links(counts);
        self.arm3d.set_one(bi, &q, closed);
        self.fit();
        let (budget, found, near) = self.measure(bi);
        self.budgets[bi] = budget;
        hits.record(found, near, w);
    }

    /// Body `bi` where it is against the table and every object: how far it
    /// may move before it is measured again, its contacts, its nearest pass
    /// within the clearance.
    fn measure(&mut self, bi: usize) -> (Budget, Vec<Hit>, Option<Hit>) {
        let clearance = self.settings.clearance_mm;
        let parts: usize = self.placed.iter().map(Vec::len).sum();
        let b = &self.arm3d.bodies[bi];
        let is_link = matches!(b.kind, Kind::Link { .. });
        let mut found: Vec<Hit> = Vec::new();
        let mut near: Option<Hit> = None;
        let margin = if is_link { clearance } else { 0.0 };
        let mut budget = Budget { iso: f64::INFINITY, ..Budget::default() };
        if !matches!(b.kind, Kind::Link { base: true, .. }) {
            let low = b.solids.iter().map(Solid::height).fold(f64::INFINITY, f64::min);
            // The table's plane is its slab: a body may go any way but down.
            budget.add(low - margin, Some(([0.0, 0.0, -1.0], low - margin)));
            if low < -CONTACT_MM {
                found.push(hit(b, None, low, None));
            }
        }
        // A gap under this must be measured: a link's within its clearance is
        // a warning; any other body's is a contact only when deeper than the
        // contact tolerance (above it the stride is 1 mm either way).
        let need = if is_link { clearance + 1.0 } else { -CONTACT_MM };
        let travel = self.travel[bi];
        let mut k = bi * parts;
        for (oi, solids) in self.placed.iter().enumerate() {
            if solids.is_empty() || (b.kind == Kind::Finger && self.gripped == Some(oi)) {
                k += solids.len();
                continue;
            }
            // An object of many solids far enough off by its hull is off by
            // all of them: the pair needs no measure and no slab.
            if let Some(hull) = &self.hulls[oi] {
                let far = need.max(self.near + margin);
                let gap = quick_gap(&b.solids, hull);
                if gap > far {
                    budget.add(gap - margin, None);
                    k += solids.len();
                    continue;
                }
            }
            let mut d = f64::INFINITY;
            for t in solids {
                let known = &mut self.bounds[k];
                k += 1;
                let now = known.gap - (travel - known.travel);
                // A bound that still says "far", and has not shrunk to half
                // of what was measured, stands.
                let solid_gap = if now > need && now > known.gap * 0.5 {
                    now
                } else {
                    let fresh = body_distance(&b.solids, std::slice::from_ref(t), need);
                    *known = Bound { gap: fresh, travel };
                    fresh
                };
                d = d.min(solid_gap);
                let x = solid_gap - margin;
                let slab = (x < self.near).then(|| self.slab_for(bi, t)).flatten();
                budget.add(x, slab.map(|(n, w)| (n, w - margin)));
            }
            if d < -CONTACT_MM {
                let grasp = (b.kind == Kind::Finger && self.objects[oi].movable).then_some(oi);
                let mut h = hit(b, Some(oi), d, grasp);
                h.solids = Some((b.solids.clone(), solids.clone()));
                found.push(h);
            } else if is_link && d < clearance && near.as_ref().is_none_or(|n| d < n.distance) {
                near = Some(hit(b, Some(oi), d, None));
            }
        }
        (budget, found, near)
    }

    /// Of the slabs between body `bi` and solid `t`, the one the body takes
    /// longest to cross moving as over the last step (the widest, before
    /// any step).
    fn slab_for(&self, bi: usize, t: &Solid) -> Option<(V, f64)> {
        let lasts = |(n, w): (V, f64)| match self.motion {
            Some((dq, dg)) => {
                let speed = self.arm3d.along(bi, &dq, dg, n);
                (if speed > 0.0 { w / speed } else { f64::INFINITY }, w)
            }
            None => (0.0, w),
        };
        let mut best: Option<((f64, f64), (V, f64))> = None;
        for c in geom::slabs(&self.arm3d.bodies[bi].solids, t).into_iter().flatten() {
            let l = lasts(c);
            if best.is_none_or(|(b, _)| l > b) {
                best = Some((l, c));
            }
        }
        best.map(|(_, c)| c)
    }

    /// At the end of a CLOSE: the movable object whose grasp frame is at
    /// the tip, within the cell's tolerance, is taken.
    fn grasp(&mut self, counts: &[i64; MOTORS], op: usize) -> Option<usize> {
        let (q, closed) = self.links(&counts.map(|c| c as f64));
        // The same CLOSE in the same cell, taken before saying nothing,
        // takes the same part the same way.
        let key = (self.cell, *counts);
        if let Some(&(i, offset, ref budget)) = self.grasps.get(&key).filter(|_| self.reuse) {
            let budget = budget.clone();
            self.take(i, offset, &q, closed);
            let carried_body = self.arm3d.bodies.len() - 1;
            self.budgets[carried_body] = budget;
            return Some(i);
        }
        let tip = self.arm3d.set(&q, closed);
        match self.choose(&tip) {
            Some((i, mm, deg)) if self.within_grasp(mm, deg) => {
                let solids = self.placed[i].clone();
                let said = self.report.said();
                self.squeezes(op, i, &solids, &tip, closed);
                let offset = self.cells.snap(i, true, tip.inverse().then(&self.poses[i]));
                self.take(i, offset, &q, closed);
                // The part's solids where the tip is, measured before it moves.
                let carried_body = self.arm3d.bodies.len() - 1;
                self.budgets[carried_body] = self.measure(carried_body).0;
                if self.report.said() == said {
                    self.grasps.insert(key, (i, offset, self.budgets[carried_body].clone()));
                }
                Some(i)
            }
            // A world without a part to take models no parts (its objects,
            // if any, are fixtures): nothing to grip, nothing to warn about.
            _ if !self.objects.iter().any(|o| o.movable && o.grasp.is_some()) => None,
            other => {
                self.report.grips_nothing(op, other);
                None
            }
        }
    }

    /// The fingers, `closed` counts closed with the tip at `tip`, close
    /// narrower than part `i` (its `solids`) is across the jaw: the Mark III
    /// closes by count, so its motor stalls there or crushes the part. An
    /// error at the CLOSE `op`, with the count at which the fingers meet it.
    fn squeezes(&mut self, op: usize, i: usize, solids: &[Solid], tip: &Pose, closed: f64) {
        let y = tip.axis(1);
        let reach = |d: V| solids.iter().map(|s| s.extent(d)).fold(f64::NEG_INFINITY, f64::max);
        // Half the part's width across the jaw: a part off the jaw's centre
        // is pushed by the finger that meets it first until both do.
        let half = (reach(y) + reach([-y[0], -y[1], -y[2]])) / 2.0;
        let f = self.profile.body.fingers;
        let past = half - f.half_gap(closed);
        if past > CONTACT_MM && half < f.open_gap_mm / 2.0 {
            let meet = ((f.open_gap_mm / 2.0 - half) / f.mm_per_count + 1e-9).floor();
            self.report.squeeze(op, i, past, closed, meet);
        }
    }

    /// A grasp frame this far (mm) from the tip and this turned (°) from it
    /// is within the cell's tolerances.
    fn within_grasp(&self, mm: f64, deg: f64) -> bool {
        mm <= self.settings.grasp_mm && deg <= self.settings.grasp_deg
    }

    /// What a CLOSE with the tip at `tip` takes: the nearest movable
    /// object whose grasp frame is within both tolerances, or else the
    /// nearest of all (to name): with how far (mm) and how turned (°).
    fn choose(&self, tip: &Pose) -> Option<(usize, f64, f64)> {
        let tip_iso = tip.to_isometry();
        let mut best: Option<(usize, f64, f64)> = None;
        let mut nearest = best;
        for (i, o) in self.objects.iter().enumerate() {
            let Some(g) = o.grasp.filter(|_| o.movable) else { continue };
            let at = self.poses[i].to_isometry() * g;
            let off = tip_iso.inverse() * at;
            let (mm, deg) = (off.translation.vector.norm(), off.rotation.angle().to_degrees());
            if nearest.is_none_or(|b| mm < b.1) {
                nearest = Some((i, mm, deg));
            }
            if self.within_grasp(mm, deg) && best.is_none_or(|b| mm < b.1) {
                best = Some((i, mm, deg));
            }
        }
        best.or(nearest)
    }

    /// The part the CLOSE `seg` belongs to will take where it ends, if
    /// any: known before it is walked, so the fingers are not walked
    /// against it (they may touch it).
    fn will_take(&self, motion: &Motion, si: usize) -> Option<usize> {
        let seg = &motion.segments[si];
        if self.carried.is_some() || !matches!(self.ir.ops[seg.op].kind, OpKind::Close(_)) {
            return None;
        }
        let last = motion.segments[si..].iter().take_while(|s| s.op == seg.op).last()?;
        let (q, _) = self.links(&last.end_counts().map(|c| c as f64));
        self.choose(&self.arm3d.tip_at(&q)).filter(|&(_, mm, deg)| self.within_grasp(mm, deg)).map(|(i, ..)| i)
    }

    /// From now on the fingers may touch `next` (and not what they could
    /// before). Their budgets left out the part they could touch: if it
    /// stays in the cell, they are measured again within 1 mm.
    fn grip(&mut self, next: Option<usize>) {
        let free = self.gripped.filter(|&i| next != Some(i) && self.carried.is_none_or(|(c, _)| c != i));
        if free.is_some() {
            for (b, body) in self.budgets.iter_mut().zip(&self.arm3d.bodies) {
                if body.kind == Kind::Finger {
                    *b = Budget::default();
                }
            }
        }
        self.gripped = next;
    }

    /// The carried part is let go where it is, by op `op`; a part with
    /// nothing under it is left there, and warned about (no physics). Every
    /// body is measured again there (against the part too), what it meets
    /// recorded in `hits` at `here`.
    fn release(&mut self, op: usize, at: &[i64; MOTORS], here: Where, hits: &mut OpHits) -> Option<usize> {
        let (i, _) = self.carried?;
        let pose = self.cells.snap(i, false, self.poses[i]);
        self.let_go(i, pose, self.sample);
        self.released = Some(Released { object: i, pose, sample: self.sample });
        let lowered: Vec<Solid> = self.placed[i]
            .iter()
            .map(|s| Solid { pose: Pose { t: geom::sub(s.pose.t, [0.0, 0.0, REST_MM]), ..s.pose }, ..*s })
            .collect();
        let low = self.placed[i].iter().map(Solid::height).fold(f64::INFINITY, f64::min);
        // Held up by what lowering it reaches: lowered, it comes nearer by
        // most of the drop and touches (a wall beside it comes no nearer).
        let on_object = self.placed.iter().enumerate().filter(|(j, _)| *j != i).any(|(_, other)| {
            let (before, after) =
                (body_distance(&self.placed[i], other, 2.0 * REST_MM), body_distance(&lowered, other, 2.0 * REST_MM));
            after <= 0.0 && before - after >= REST_MM / 2.0
        });
        // No body was measured against the part while it was carried.
        self.evaluate(&at.map(|c| c as f64), here, hits);
        if low > REST_MM && !on_object {
            self.report.floating(op, i, low);
        }
        Some(i)
    }
}

impl Checker<'_> {
    /// Part `i` is taken, held at `offset` in the tip's frame, the arm at
    /// links `q` with the gripper `closed`.
    fn take(&mut self, i: usize, offset: Pose, q: &Links, closed: f64) {
        self.carried = Some((i, offset));
        self.placed[i].clear();
        self.hulls[i] = None;
        self.arm3d.carry(i, &self.objects[i], &offset);
        self.arm3d.set(q, closed);
        self.forget();
        self.fit();
        self.recell();
        if !self.following {
            self.paths[i].push(Placement { from_sample: self.sample, pose: offset.to_isometry(), carried: true });
        }
    }

    /// The carried part `i` is let go at `pose`, at sample `sample`.
    fn let_go(&mut self, i: usize, pose: Pose, sample: usize) {
        self.carried = None;
        self.poses[i] = pose;
        self.arm3d.release();
        self.grip(Some(i));
        self.placed[i] = self.objects[i].solids_at(&pose).collect();
        self.hulls[i] = self.objects[i].hull_at(&pose);
        self.forget();
        self.recell();
        if !self.following {
            self.paths[i].push(Placement { from_sample: sample, pose: pose.to_isometry(), carried: false });
        }
    }
}

fn hit(b: &bodies::Body, object: Option<usize>, distance: f64, grasp: Option<usize>) -> Hit {
    Hit { body: b.name.clone(), object, sample: 0, samples: 0, fraction: 0.0, t: 0.0, distance, grasp, solids: None }
}

/// A cheap lower bound of the distance from `a`'s solids to `b`: each
/// one's, or the widest slab between them.
fn quick_gap(a: &[Solid], b: &Solid) -> f64 {
    let each = a.iter().map(|s| bound_under(s, b, f64::INFINITY)).fold(f64::INFINITY, f64::min);
    each.max(geom::slab(a, b).map_or(f64::NEG_INFINITY, |(_, w)| w))
}

/// A lower bound of the distance between two solids, as cheap as it can
/// be while it is not over `cut`: the bounding spheres, then the SDF at
/// either's centre (a call each), then the solids' own bound.
fn bound_under(s: &Solid, t: &Solid, cut: f64) -> f64 {
    let r = (s.shape.bounding_radius(), t.shape.bounding_radius());
    let mut d = geom::norm(geom::sub(s.centre(), t.centre())) - r.0 - r.1;
    if d <= cut {
        d = d.max(t.sdf(s.centre()) - r.0).max(s.sdf(t.centre()) - r.1);
    }
    if d <= cut {
        d = d.max(geom::lower_bound(s, t));
    }
    d
}

/// The least distance between two sets of solids, exact where it is under
/// `exact_within`: a pair farther apart counts by a lower bound, which is
/// all the advancement needs (it steps at least 1 mm, and a link's
/// clearance is all a warning needs).
fn body_distance(a: &[Solid], b: &[Solid], exact_within: f64) -> f64 {
    let mut best = f64::INFINITY;
    for s in a {
        for t in b {
            let cut = exact_within.min(best);
            // The cheap bounds first, then exactly.
            let mut d = bound_under(s, t, cut);
            if d <= cut {
                d = geom::distance_under(s, t, cut);
            }
            best = best.min(d);
        }
    }
    best
}
