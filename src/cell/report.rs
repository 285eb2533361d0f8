//! What the cell check says: per op, its first contact (an error) or its
//! nearest pass within the clearance (a warning); a CLOSE that takes
//! nothing; a part left with nothing under it. Once per statement and
//! code, with a count of repeats, as the planner's.

use super::{CONTACT_MM, Hit, OpHits, diagnostics};
use crate::diag::{Diagnostic, Diagnostics};
use crate::lower::ir::{Ir, OpKind};
use crate::world::object::{CellSettings, Object};

/// How many of one op's contacts are measured exactly: the first ones and
/// as many of the deepest.
const MEASURED: usize = 16;

/// Each contact's exact depth (a costly search), for the first ones, which
/// find the first that counts, and for the deepest by the walk's own
/// measure, which find how deep it goes: chosen by their depth, not by
/// where they fall, so a contact met more often is not measured shallower.
/// A touch within the tolerance is none. In the order they happened.
fn measured<'h>(candidates: &[&'h Hit], depths: &mut Depths) -> Vec<(&'h Hit, f64)> {
    let n = candidates.len();
    let mut deepest: Vec<usize> = (0..n).collect();
    deepest.sort_by(|&a, &b| candidates[a].distance.total_cmp(&candidates[b].distance).then(a.cmp(&b)));
    let mut chosen: Vec<usize> = (0..n.min(MEASURED)).chain(deepest.into_iter().take(MEASURED)).collect();
    chosen.sort_unstable();
    chosen.dedup();
    chosen
        .into_iter()
        .map(|i| (candidates[i], depths.of(candidates[i])))
        .filter(|(_, depth)| *depth > CONTACT_MM)
        .collect()
}

/// Contacts' exact depths, by the two bodies' solids: a loop's passes meet
/// the same contacts, where the arm is at the same counts, and each is
/// measured once.
#[derive(Default)]
pub(super) struct Depths(std::collections::HashMap<Vec<u64>, f64>);

impl Depths {
    fn of(&mut self, h: &Hit) -> f64 {
        let Some((a, b)) = &h.solids else { return h.depth() };
        let mut key = Vec::with_capacity((a.len() + b.len()) * 17 + 1);
        key.push(a.len() as u64);
        for s in a.iter().chain(b) {
            crate::geom::solid_bits(s, &mut key);
        }
        *self.0.entry(key).or_insert_with(|| h.depth())
    }
}

pub(super) struct Reporter<'a> {
    ir: &'a Ir,
    objects: &'a [Object],
    settings: CellSettings,
    shown: crate::repeats::PerStatement,
    depths: Depths,
    /// Which pass of a cycle is walked: past the first, what is found is
    /// in the cell the pass before left.
    pub(super) pass: usize,
    /// The ops other than a CLOSE whose fingers touched the part a CLOSE
    /// after them takes: allowed there only as that CLOSE's last approach.
    pub(super) approaches: Vec<usize>,
}

impl<'a> Reporter<'a> {
    pub(super) fn new(ir: &'a Ir, objects: &'a [Object], settings: CellSettings) -> Reporter<'a> {
        Reporter {
            ir,
            objects,
            settings,
            shown: Default::default(),
            depths: Depths::default(),
            pass: 1,
            approaches: Vec::new(),
        }
    }

    /// The hits of one op; finger contacts with `taken` (the part a CLOSE
    /// took next or there) are the grasp, not a collision.
    pub(super) fn op(&mut self, mut hits: OpHits, taken: Option<usize>) {
        if hits.contacts.is_empty() && hits.near.is_none() {
            return;
        }
        // In the order they happened (each body is walked on its own).
        hits.contacts.sort_by(|a, b| {
            (a.sample, a.fraction).partial_cmp(&(b.sample, b.fraction)).unwrap_or(std::cmp::Ordering::Equal)
        });
        // The fingers on the part a CLOSE takes next or there (its last
        // approach) may press into it as far as the world file allows; on
        // the part an OPEN lets go, during that OPEN, at any depth.
        let grasping = |h: &&Hit| h.grasp.is_some() && h.grasp == taken && h.grasp != hits.released;
        let allowed = |h: &&Hit| h.grasp.is_some() && (h.grasp == taken || h.grasp == hits.released);
        let presses: Vec<&Hit> = hits.contacts.iter().filter(grasping).collect();
        if !presses.is_empty()
            && self.ir.ops.get(hits.op).is_some_and(|o| !matches!(o.kind, OpKind::Close(_)))
            && !self.approaches.contains(&hits.op)
        {
            self.approaches.push(hits.op);
        }
        let deepest =
            measured(&presses, &mut self.depths).into_iter().fold(None, |best: Option<(&Hit, f64)>, x| match best {
                Some(b) if b.1 >= x.1 => Some(b),
                _ => Some(x),
            });
        if let Some((h, depth)) = deepest
            && depth > self.settings.grasp_contact_mm
        {
            self.presses(hits.op, h, depth);
        }
        let candidates: Vec<&Hit> = hits.contacts.iter().filter(|h| !allowed(h)).collect();
        let contacts = measured(&candidates, &mut self.depths);
        // A program that never moves has no op to point at: what touches
        // where the arm stands is told at the object alone.
        let op = self.ir.ops.get(hits.op);
        if let Some(&(first, _)) = contacts.first() {
            let same = |h: &&(&Hit, f64)| h.0.body == first.body && h.0.object == first.object;
            let depth = contacts.iter().filter(same).map(|h| h.1).fold(0.0, f64::max);
            let all: Vec<&Hit> = contacts.iter().map(|c| c.0).collect();
            let d = diagnostics::collision(self.objects, first, depth, &all, op.map(|o| o.span));
            self.push(hits.op, d);
        } else if let Some(n) = &hits.near {
            let d = diagnostics::clearance(self.objects, n, self.settings.clearance_mm, op.map(|o| o.span));
            self.push(hits.op, d);
        }
    }

    /// The fingers press `depth` mm into the part a CLOSE takes, in its
    /// last approach (`h` where they first press deepest), deeper than the
    /// cell allows.
    fn presses(&mut self, op: usize, h: &Hit, depth: f64) {
        let Some(i) = h.object else { return };
        let o = &self.objects[i];
        let d =
            diagnostics::grasp_push(o, h, depth, self.settings.grasp_contact_mm, self.ir.ops.get(op).map(|o| o.span));
        self.push(op, d);
    }

    /// A CLOSE at `op` that took nothing; `nearest`: the movable object
    /// with a grasp frame nearest the tip, how far and how turned.
    pub(super) fn grips_nothing(&mut self, op: usize, nearest: Option<(usize, f64, f64)>) {
        let nearest = nearest.map(|(i, mm, deg)| (&self.objects[i], mm, deg));
        let d = diagnostics::grips_nothing(self.ir.ops[op].span, nearest, &self.settings);
        self.push(op, d);
    }

    /// A part released at `op` with its lowest point `low` mm above the
    /// table and nothing within [`REST_MM`] under it.
    pub(super) fn floating(&mut self, op: usize, object: usize, low: f64) {
        let o = &self.objects[object];
        let d = diagnostics::floating(o, low, self.ir.ops[op].span);
        self.push(op, d);
    }

    /// A CLOSE at `op` whose fingers, `closed` counts from open, close `past`
    /// mm a side narrower than part `i`; they meet it at `meet` counts.
    pub(super) fn squeeze(&mut self, op: usize, i: usize, past: f64, closed: f64, meet: f64) {
        let o = &self.objects[i];
        let d = diagnostics::squeeze(o, past, closed, meet, self.ir.ops[op].span);
        self.push(op, d);
    }

    /// A cycle whose every pass followed leaves the cell otherwise than it
    /// found it: `passes` of them.
    pub(super) fn unsettled(&mut self, op: usize, passes: usize) {
        let d = diagnostics::cell_unsettled(passes, self.ir.ops[op].span);
        self.push(op, d);
    }

    fn push(&mut self, op: usize, d: Diagnostic) {
        let d = if self.pass > 1 { diagnostics::in_pass(d, self.pass) } else { d };
        match self.ir.ops.get(op) {
            Some(op) => self.shown.push(op, d),
            None => self.shown.push_plain(d),
        }
    }

    /// How many diagnostics have been said so far (to tell a segment that
    /// said nothing).
    pub(super) fn said(&self) -> usize {
        self.shown.pushed()
    }

    /// The diagnostics, and [`Reporter::approaches`].
    pub(super) fn finish(self) -> (Diagnostics, Vec<usize>) {
        (self.shown.finish(), self.approaches)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact(distance: f64) -> Hit {
        Hit {
            body: "right finger".into(),
            object: Some(0),
            sample: 0,
            samples: 1,
            fraction: 0.5,
            t: 0.0,
            distance,
            grasp: None,
            solids: None,
        }
    }

    /// However many contacts an op has and wherever the deepest falls
    /// among them, it is measured: the depth reported is the deepest.
    #[test]
    fn the_deepest_contact_is_measured_wherever_it_falls() {
        for n in [1usize, 5, 33, 100, 1000] {
            for at in [0, n / 3, n / 2 + 1, n - 1] {
                let hits: Vec<Hit> =
                    (0..n).map(|i| contact(if i == at.min(n - 1) { -4.0 } else { -0.5 - i as f64 * 1e-4 })).collect();
                let refs: Vec<&Hit> = hits.iter().collect();
                let got = measured(&refs, &mut Depths::default());
                let deepest = got.iter().map(|h| h.1).fold(0.0, f64::max);
                assert_eq!(deepest, 4.0, "{n} contacts, the deepest at {at}");
                // The first that counts is still among them.
                assert!(std::ptr::eq(got[0].0, &hits[0]), "{n} contacts");
                assert!(got.len() <= 2 * MEASURED);
            }
        }
    }
}
