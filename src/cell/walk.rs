//! The walk: the motion's segments in order, each step as the controller
//! executes it, leg by leg, by conservative advancement; a cycle's passes
//! followed while they change the cell; segments checked before reused.

use super::*;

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
    let (diags, approaches) = c.report.finish();
    (CellRun { paths: c.paths, ahead: c.ahead.map(|b| b.ahead(samples)), approaches }, diags)
}

impl Checker<'_> {
    pub(super) fn run(&mut self, motion: &Motion) {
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
    pub(super) fn sample_of(&self, motion: &Motion, k: usize) -> usize {
        motion.segments[..k].iter().map(|s| s.samples().len()).sum()
    }

    /// The parts were taken or left: the cell's number afresh.
    pub(super) fn recell(&mut self) {
        self.cell = self.cells.id(&self.poses, self.carried);
    }

    /// The motion's segments from `from` on, from `counts`, the hits of
    /// the op under way in `current`; `cycle`: the segment a cycle starts
    /// at, and where to keep the cell as it finds it.
    pub(super) fn walk_segments(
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
                // What it met, met again: at the same samples, later.
                let shifted = |h: &Hit| Hit { t: h.t + self.t, ..h.clone() };
                current.contacts.extend(done.contacts.iter().map(shifted));
                if let Some(n) = done.near.as_ref().map(shifted)
                    && current.near.as_ref().is_none_or(|x| n.distance < x.distance)
                {
                    current.near = Some(n);
                }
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
                let (t0, found) = (self.t, current.contacts.len());
                let near_before = current.near.as_ref().map(|n| (n.distance, n.t));
                let (cell, said, first) = (self.cell, self.report.said(), self.sample);
                self.released = None;
                self.walk(seg, counts, &mut current);
                // Its nearest pass is known only if the op had none before
                // it, or it found a nearer one (a pass farther than the
                // op's own is not kept).
                let near_now = current.near.as_ref().map(|n| (n.distance, n.t));
                let known = near_before.is_none() || near_now != near_before;
                // A segment that let a part go is reused only if it said
                // nothing of it (a part left floating is warned about).
                let released = self.released.take().map(|r| Released { sample: r.sample - first, ..r });
                let same_cell = self.cell == cell || released.is_some() && self.report.said() == said;
                if known && same_cell {
                    let ahead = self.ahead.as_ref().map(ahead::Bits::walked).unwrap_or_default();
                    let budgets = self.budgets.clone();
                    let from_start = |h: &Hit| Hit { t: h.t - t0, ..h.clone() };
                    let contacts = current.contacts[found..].iter().map(from_start).collect();
                    let near = current.near.as_ref().filter(|_| near_now != near_before).map(from_start);
                    self.clean.insert(key, Clean { dt: self.t - t0, budgets, ahead, released, contacts, near });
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
    pub(super) fn walk(&mut self, seg: &crate::motion::Segment, counts: &mut [i64; MOTORS], current: &mut OpHits) {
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
    pub(super) fn place_all(&mut self, counts: &[f64; MOTORS]) {
        let (q, closed) = self.links(counts);
        let tip = self.arm3d.set(&q, closed);
        if let Some((i, offset)) = self.carried {
            self.poses[i] = tip.then(&offset);
        }
    }

    /// What a segment's check depends on: its samples, where it starts, what
    /// is carried and how, what the fingers may touch, and where the objects
    /// are (by the cell's number); and its bits, on the step before it.
    pub(super) fn clean_key(&self, seg: &crate::motion::Segment, start: &[i64; MOTORS]) -> CleanKey {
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
    pub(super) fn finish_op(&mut self, pending: &mut Option<OpHits>, done: OpHits, taken: Option<usize>) {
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
    pub(super) fn opens(&self, from: &[i64; MOTORS], to: &[i64; MOTORS]) -> bool {
        let g = self.gripper;
        (to[g] as f64 - self.open).abs() < (from[g] as f64 - self.open).abs()
    }

    pub(super) fn links(&self, counts: &[f64; MOTORS]) -> (Links, f64) {
        (self.to_links.links_f(counts), (counts[self.gripper] - self.open).abs())
    }

    /// One step between samples, walked by conservative advancement.
    ///
    /// The step is walked as the controller executes it: each motor runs
    /// its own count at its own speed, so the arm goes from corner to corner
    /// of a staircase in counts (a motor starting or stopping), not along
    /// the straight line between the samples. Each leg between two corners
    /// is a straight line in counts, walked as one.
    pub(super) fn step(&mut self, from: &[i64; MOTORS], to: &[i64; MOTORS], at: (usize, usize), hits: &mut OpHits) {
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
    pub(super) fn leg(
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
