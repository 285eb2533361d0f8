//! The gripper and the parts: what a CLOSE takes (and whether it squeezes
//! it), what the fingers may touch, where an OPEN leaves a part.

use super::*;

impl Checker<'_> {
    /// At the end of a CLOSE: the movable object whose grasp frame is at
    /// the tip, within the cell's tolerance, is taken.
    pub(super) fn grasp(&mut self, counts: &[i64; MOTORS], op: usize) -> Option<usize> {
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
    pub(super) fn squeezes(&mut self, op: usize, i: usize, solids: &[Solid], tip: &Pose, closed: f64) {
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
    pub(super) fn within_grasp(&self, mm: f64, deg: f64) -> bool {
        mm <= self.settings.grasp_mm && deg <= self.settings.grasp_deg
    }

    /// What a CLOSE with the tip at `tip` takes: the nearest movable
    /// object whose grasp frame is within both tolerances, or else the
    /// nearest of all (to name): with how far (mm) and how turned (°).
    pub(super) fn choose(&self, tip: &Pose) -> Option<(usize, f64, f64)> {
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
    pub(super) fn will_take(&self, motion: &Motion, si: usize) -> Option<usize> {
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
    pub(super) fn grip(&mut self, next: Option<usize>) {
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
    pub(super) fn release(&mut self, op: usize, at: &[i64; MOTORS], here: Where, hits: &mut OpHits) -> Option<usize> {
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
    pub(super) fn take(&mut self, i: usize, offset: Pose, q: &Links, closed: f64) {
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
    pub(super) fn let_go(&mut self, i: usize, pose: Pose, sample: usize) {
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
