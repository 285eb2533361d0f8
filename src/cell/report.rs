//! What the cell check says: per op, its first contact (an error) or its
//! nearest pass within the clearance (a warning); a CLOSE that takes
//! nothing; a part left with nothing under it. Once per statement and
//! code, with a count of repeats, as the planner's.

use super::{CONTACT_MM, Hit, OpHits, REST_MM};
use crate::diag::{Diagnostic, Diagnostics, codes};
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

    fn name(&self, object: Option<usize>) -> String {
        match object {
            Some(i) => format!("`{}`", self.objects[i].name),
            None => "the table".to_string(),
        }
    }

    fn at(h: &Hit) -> String {
        let place = if h.fraction >= 1.0 {
            format!("at sample {} of {}", h.sample + 1, h.samples)
        } else if h.sample == 0 {
            format!("before sample 1 of {}", h.samples)
        } else {
            format!("between samples {} and {} of {}", h.sample, h.sample + 1, h.samples)
        };
        format!("{place} (t = {:.2} s)", h.t)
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
            let (what, into) = (first.body.as_str(), self.name(first.object));
            let at_start = first.sample == 0 && first.fraction == 0.0 && first.t == 0.0;
            let message = if at_start {
                format!("the {what} is in {into} where the arm starts, {depth:.1} mm deep")
            } else {
                format!("the {what} runs into {into} during this motion, {depth:.1} mm deep")
            };
            let mut d = Diagnostic::error(codes::COLLISION, message);
            if let Some(op) = op {
                d = d.with_label(op.span, format!("first touches {}", Self::at(first)));
            }
            if let Some(i) = first.object {
                d = d.with_label(self.objects[i].span, format!("`{}` is here in the world file", self.objects[i].name));
            } else {
                d = d.with_note("the table is the plane z = 0 of the base frame");
            }
            let mut others: Vec<String> = Vec::new();
            for (h, _) in &contacts {
                let pair = format!("the {} and {}", h.body, self.name(h.object));
                let is_first = h.body == first.body && h.object == first.object;
                if !is_first && !others.contains(&pair) {
                    others.push(pair);
                }
            }
            if !others.is_empty() {
                d = d.with_note(format!("in the same motion also: {}", others.join("; ")));
            }
            let help = match first.object {
                Some(i) if at_start => format!(
                    "move `{}` in the world file: the arm starts at its reference position",
                    self.objects[i].name
                ),
                Some(i) => format!(
                    "add a MOVE that takes the arm around or above `{}` first, or move it in the world file",
                    self.objects[i].name
                ),
                None => "add a MOVE before this one to a pose higher above the table".to_string(),
            };
            self.push(
                hits.op,
                d.with_help(help).with_note(format!("solids may touch, or overlap by up to {CONTACT_MM} mm")),
            );
        } else if let Some(n) = &hits.near {
            let into = self.name(n.object);
            let mut d = Diagnostic::warning(
                codes::CLEARANCE,
                format!(
                    "the {} passes {:.1} mm from {into}, within the cell's clearance of {} mm",
                    n.body, n.distance, self.settings.clearance_mm
                ),
            );
            if let Some(op) = op {
                d = d.with_label(op.span, format!("nearest {}", Self::at(n)));
            }
            if let Some(i) = n.object {
                d = d.with_label(self.objects[i].span, format!("`{}` is here", self.objects[i].name));
            }
            self.push(hits.op, d.with_note("`[cell] clearance_mm` in the world file sets the clearance"));
        }
    }

    /// The fingers press `depth` mm into the part a CLOSE takes, in its
    /// last approach (`h` where they first press deepest), deeper than the
    /// cell allows.
    fn presses(&mut self, op: usize, h: &Hit, depth: f64) {
        let Some(i) = h.object else { return };
        let o = &self.objects[i];
        let allow = self.settings.grasp_contact_mm;
        let mut d = Diagnostic::error(
            codes::GRASP_PUSH,
            format!(
                "the {} presses {depth:.1} mm into `{}` before the CLOSE takes it, where the cell allows {allow} mm",
                h.body, o.name
            ),
        );
        if let Some(at) = self.ir.ops.get(op) {
            d = d.with_label(at.span, format!("presses deepest {}", Self::at(h)));
        }
        let d = d
            .with_label(o.span, "this part")
            .with_note("a finger that presses into a part before it closes pushes the part off its place")
            .with_note(format!("`[cell] grasp_contact_mm` in the world file sets how deep it may press ({allow} mm)"))
            .with_help(format!(
                "approach `{}` with the fingers open around it, or raise `[cell] grasp_contact_mm` in the world file",
                o.name
            ));
        self.push(op, d);
    }

    /// A CLOSE at `op` that took nothing; `nearest`: the movable object
    /// with a grasp frame nearest the tip, how far and how turned.
    pub(super) fn grips_nothing(&mut self, op: usize, nearest: Option<(usize, f64, f64)>) {
        let span = self.ir.ops[op].span;
        let s = self.settings;
        let d = Diagnostic::warning(
            codes::GRIPS_NOTHING,
            "this CLOSE grips nothing: no part's grasp frame is at the gripper",
        );
        let d = match nearest {
            Some((i, mm, deg)) => d
                .with_label(
                    span,
                    format!(
                        "the nearest, `{}`'s grasp frame, is {mm:.1} mm from the tip and turned {deg:.1}° from it",
                        self.objects[i].name
                    ),
                )
                .with_label(self.objects[i].span, "this part")
                .with_note(format!(
                    "a CLOSE takes a part within {} mm and {}° of its grasp frame",
                    s.grasp_mm, s.grasp_deg
                )),
            None => d.with_label(span, "the world file has no movable object with a grasp frame"),
        };
        self.push(
            op,
            d.with_help("MOVE to the part's grasp frame before CLOSE, or give the part `grasp` and `movable = true`"),
        );
    }

    /// A part released at `op` with its lowest point `low` mm above the
    /// table and nothing within [`REST_MM`] under it.
    pub(super) fn floating(&mut self, op: usize, object: usize, low: f64) {
        let o = &self.objects[object];
        let d = Diagnostic::warning(
            codes::FLOATING,
            format!(
                "`{}` is released with nothing under it: it is left where it is, {low:.1} mm above the table",
                o.name
            ),
        )
        .with_label(self.ir.ops[op].span, "released here")
        .with_label(o.span, "this part")
        .with_note(format!("a part rests on the table or an object within {REST_MM} mm below it; there is no physics"))
        .with_help("lower the part onto what should hold it before OPEN");
        self.push(op, d);
    }

    /// A CLOSE at `op` whose fingers, `closed` counts from open, close `past`
    /// mm a side narrower than part `i`; they meet it at `meet` counts.
    pub(super) fn squeeze(&mut self, op: usize, i: usize, past: f64, closed: f64, meet: f64) {
        let o = &self.objects[i];
        let d = Diagnostic::error(
            codes::SQUEEZE,
            format!(
                "this CLOSE closes the fingers {past:.1} mm into `{}` on each side: they meet it at {meet:.0} counts closed, and it closes {closed:.0}",
                o.name
            ),
        )
        .with_label(self.ir.ops[op].span, format!("the fingers meet `{}` at {meet:.0} counts", o.name))
        .with_label(o.span, "this part")
        .with_note("the Mark III closes the gripper by count, not by force: past the part its motor stalls or crushes it")
        .with_help(format!("close to where the fingers meet the part: CLOSE {meet:.0}"));
        self.push(op, d);
    }

    /// A cycle whose every pass followed leaves the cell otherwise than it
    /// found it: `passes` of them.
    pub(super) fn unsettled(&mut self, op: usize, passes: usize) {
        let d = Diagnostic::warning(
            codes::CELL_UNSETTLED,
            format!("after {passes} passes this cycle still leaves the parts otherwise than it found them"),
        )
        .with_label(self.ir.ops[op].span, "each pass from here moves a part the next finds elsewhere")
        .with_note(format!("the work cell is checked over {passes} passes; the passes after them are not"))
        .with_help("bring every part the cycle moves back to where the cycle takes it, or end the program");
        self.push(op, d);
    }

    fn push(&mut self, op: usize, d: Diagnostic) {
        let d = if self.pass > 1 {
            d.with_note(format!("in the cycle's pass {}, in the cell pass {} left", self.pass, self.pass - 1))
        } else {
            d
        };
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
