//! A body measured against the table and every object: its contacts, its
//! nearest pass, and how far it may move before it is measured again.

use super::*;

impl Budget {
    /// Something was within [`STOP_MM`] (beyond the clearance, for a link)
    /// when the body was measured, by its gap and its slab.
    pub(super) fn tight(&self) -> bool {
        self.iso < STOP_MM || self.slabs.iter().any(|s| s.iso.max(s.width) < STOP_MM)
    }

    /// A pair `gap` apart (less the margin), and a slab between them.
    pub(super) fn add(&mut self, gap: f64, slab: Option<(V, f64)>) {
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

impl Checker<'_> {
    /// Forgets every bound (the objects' solids changed, or a segment was
    /// skipped).
    pub(super) fn forget(&mut self) {
        self.bounds.fill(Bound { gap: f64::NEG_INFINITY, travel: 0.0 });
        self.travel.fill(0.0);
    }

    /// Places the arm at `counts` and measures every body (at the start, and
    /// after the cell changed), what they meet recorded in `hits` at `w` (a
    /// body that never moves, as the base, is measured only at the start).
    pub(super) fn evaluate(&mut self, counts: &[f64; MOTORS], w: Where, hits: &mut OpHits) {
        self.place_all(counts);
        self.fit();
        for bi in 0..self.arm3d.bodies.len() {
            let (budget, found, near) = self.measure(bi);
            self.budgets[bi] = budget;
            hits.record(found, near, w);
        }
    }

    /// Sizes the bounds to the bodies and the objects' solids.
    pub(super) fn fit(&mut self) {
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
    pub(super) fn evaluate_one(&mut self, bi: usize, counts: &[f64; MOTORS], w: Where, hits: &mut OpHits) {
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
    pub(super) fn measure(&mut self, bi: usize) -> (Budget, Vec<Hit>, Option<Hit>) {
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
    pub(super) fn slab_for(&self, bi: usize, t: &Solid) -> Option<(V, f64)> {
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
}

pub(super) fn hit(b: &bodies::Body, object: Option<usize>, distance: f64, grasp: Option<usize>) -> Hit {
    Hit { body: b.name.clone(), object, sample: 0, samples: 0, fraction: 0.0, t: 0.0, distance, grasp, solids: None }
}

/// A cheap lower bound of the distance from `a`'s solids to `b`: each
/// one's, or the widest slab between them.
pub(super) fn quick_gap(a: &[Solid], b: &Solid) -> f64 {
    let each = a.iter().map(|s| bound_under(s, b, f64::INFINITY)).fold(f64::INFINITY, f64::min);
    each.max(geom::slab(a, b).map_or(f64::NEG_INFINITY, |(_, w)| w))
}

/// A lower bound of the distance between two solids, as cheap as it can
/// be while it is not over `cut`: the bounding spheres, then the SDF at
/// either's centre (a call each), then the solids' own bound.
pub(super) fn bound_under(s: &Solid, t: &Solid, cut: f64) -> f64 {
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
pub(super) fn body_distance(a: &[Solid], b: &[Solid], exact_within: f64) -> f64 {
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
