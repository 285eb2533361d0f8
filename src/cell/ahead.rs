//! Which samples let a motor ahead ([`Ahead`]): with sample `s`'s bit set,
//! a motor that has finished its step of sample `s` may start its step of
//! sample `s + 1` while the others finish. Each motor is then anywhere
//! between its counts after samples `s − 1`, `s` and `s + 1` (`c_s`,
//! `c_{s+1}`, `c_{s+2}`: the counts after the first k samples are `c_k`),
//! whatever the others do: the arm can be anywhere in the box of those
//! intervals, not only on the straight lines between samples that the
//! walk checks. A bit is set only where the whole box is safe:
//!
//! - every motor's counts: each interval is between counts within its
//!   limits;
//! - every link within its range ([`Rule::links_within`]);
//! - the gripper's motor still over both samples (the fingers do not
//!   slide), and no part the fingers are let touch (the walk leaves it
//!   out of their measure);
//! - neither sample of a MOVES line (whose tolerance holds on the path
//!   the controller executes with every sample whole: a motor ahead would
//!   leave the line);
//! - every body that the box moves is as far from everything it is
//!   measured against (beyond the clearance, for a link) as it can move
//!   over the box from where it is at `c_{s+1}` ([`Arm3d::box_reach`]): so
//!   it comes no nearer than the walk lets it come on the straight lines
//!   (it touches nothing; a link keeps its clearance).
//!
//! The gaps are measured afresh at `c_{s+1}` (exact under the reach, by
//! cheap bounds above it), not taken from the walk's budgets: a budget
//! depends on the way the body came (a skipped segment takes up the
//! budgets its first walk ended with), and a bit must not: a segment
//! skipped as checked clean before from the same start copies the bits
//! its walk set, so the file's bits are the same with the reuse or
//! without it. The walk is as without the bits, but for the step before a
//! segment, which the reuse's key then holds (the segment's first bit
//! spans it).
//!
//! [`Arm3d::box_reach`]: super::bodies::Arm3d::box_reach

use rhino_drive::{Ahead, JOINTS, MOTORS};

use super::Checker;
use super::bodies::Kind;
use super::measure::{body_distance, quick_gap};
use crate::geom::{self, Solid, V};
use crate::kin::{CountsToLinks, Links};
use crate::motion::Counts;
use crate::robot::Profile;

/// What the counts of three samples give the links, over their box.
#[derive(Clone, Debug)]
pub(super) struct Rule {
    /// Per motor (by index), the links' turn per count (radians): the
    /// counts-to-links map is linear, so this is all of it.
    per_count: [Links; MOTORS],
    /// Each link's range (radians), widened by what rounding a sample's
    /// counts can move it (half a count of every motor): how far the
    /// planner's own samples may be past it, a target being within it.
    lo: Links,
    hi: Links,
    gripper: usize,
}

impl Rule {
    pub(super) fn new(profile: &Profile, to_links: &CountsToLinks) -> Rule {
        let (lo, hi) = to_links.rounded_ranges(profile);
        Rule { lo, hi, per_count: to_links.per_count(), gripper: profile.drive.gripper.motor.index() }
    }

    /// Every link within its range over the box of the counts `c`: a
    /// link's angle is linear in the counts, so over the box it is its
    /// value at the centre give or take `Σ |per count|·half-width`.
    pub(super) fn links_within(&self, c: [&Counts; 3]) -> bool {
        let (least, most) = span(c);
        (0..JOINTS).all(|j| {
            let (mut centre, mut spread) = (0.0, 0.0);
            for (m, k) in self.per_count.iter().enumerate() {
                centre += k[j] * (least[m] + most[m]) as f64 / 2.0;
                spread += k[j].abs() * (most[m] - least[m]) as f64 / 2.0;
            }
            centre - spread >= self.lo[j] && centre + spread <= self.hi[j]
        })
    }

    /// The gripper's motor does not move over the two samples.
    pub(super) fn gripper_still(&self, c: [&Counts; 3]) -> bool {
        let g = self.gripper;
        c[0][g] == c[1][g] && c[1][g] == c[2][g]
    }

    /// Per motor, the links' turn over the most it is off its counts at
    /// `c[1]` in the box: the box, about `c[1]`, that
    /// [`Arm3d::box_reach`](super::bodies::Arm3d::box_reach) takes.
    pub(super) fn turns(&self, c: [&Counts; 3]) -> [Links; MOTORS] {
        std::array::from_fn(|m| {
            let half = (c[0][m] - c[1][m]).abs().max((c[2][m] - c[1][m]).abs()) as f64;
            self.per_count[m].map(|k| k * half)
        })
    }
}

/// Each motor's least and most counts of three samples.
fn span(c: [&Counts; 3]) -> (Counts, Counts) {
    let lo = std::array::from_fn(|m| c[0][m].min(c[1][m]).min(c[2][m]));
    let hi = std::array::from_fn(|m| c[0][m].max(c[1][m]).max(c[2][m]));
    (lo, hi)
}

/// The bits as the walk sets them, and what it needs to set them.
pub(super) struct Bits {
    rule: Rule,
    /// Bit `i % 64` of word `i / 64`: sample `i`'s, as far as the last
    /// set. Set a word at a time where a skipped segment's are copied: a
    /// loop's copies set most of them.
    words: Vec<u64>,
    /// The start of the last step walked or skipped: the box of the sample
    /// before a segment spans it.
    pub prev: Option<Counts>,
    /// The sample that ended at `prev`'s step's end is a MOVES line's.
    pub prev_moves: bool,
    /// The sample the segment being walked starts at, and the bits its
    /// walk set.
    first: usize,
    walked: SegmentBits,
}

/// The bits a segment's walk set, by their offset from the sample before
/// it (0: that one's, whose box spans the step before the segment): bit
/// `o` of `near` for an offset under 64, and the offsets of a longer
/// segment beyond them in `far`.
#[derive(Clone, Debug, Default)]
pub(super) struct SegmentBits {
    near: u64,
    far: Vec<u32>,
}

impl Bits {
    pub(super) fn new(rule: Rule) -> Bits {
        Bits { rule, words: Vec::new(), prev: None, prev_moves: false, first: 0, walked: SegmentBits::default() }
    }

    /// The bits of `mask` set from sample `at` on.
    fn or_at(&mut self, at: usize, mask: u64) {
        let (w, shift) = (at / 64, at % 64);
        if w + 1 >= self.words.len() {
            self.words.resize(w + 2, 0);
        }
        self.words[w] |= mask << shift;
        if shift > 0 {
            self.words[w + 1] |= mask >> (64 - shift);
        }
    }

    /// The bits of `samples` samples (every sample walked or skipped), for
    /// the drive file.
    pub(super) fn ahead(self, samples: usize) -> Ahead {
        let mut bytes: Vec<u8> = self.words.iter().flat_map(|w| w.to_le_bytes()).collect();
        bytes.resize(samples.div_ceil(8), 0);
        Ahead::from_bytes(bytes, samples as u64).expect("no bit is set past the last sample")
    }

    /// A segment of `samples` from `start`, checked clean before from the
    /// same start after the same step, at sample `first`: the bits its
    /// walk set.
    pub(super) fn skip(&mut self, first: usize, start: &Counts, samples: &[Counts], set: &SegmentBits, moves: bool) {
        self.prev_moves = moves;
        // Offset 0 is the sample before: there is none before the first.
        match first.checked_sub(1) {
            Some(before) => self.or_at(before, set.near),
            None => self.or_at(0, set.near >> 1),
        }
        for &o in &set.far {
            self.or_at(first + o as usize - 1, 1);
        }
        self.prev = Some(match samples {
            [.., before, _] => *before,
            _ => *start,
        });
    }

    /// A cycle's pass walked again: its bits are set afresh, and the bits
    /// so far given back, for [`Bits::end_pass`].
    pub(super) fn begin_pass(&mut self) -> Vec<u64> {
        std::mem::take(&mut self.words)
    }

    /// After a pass walked again from sample `from`: a bit from the sample
    /// before it on stays set only if the pass set it too (the sample
    /// before's box spans the step into the pass).
    pub(super) fn end_pass(&mut self, kept: Vec<u64>, from: usize) {
        let pass = std::mem::replace(&mut self.words, kept);
        let lo = from.saturating_sub(1);
        for (w, word) in self.words.iter_mut().enumerate() {
            let mask = match (lo / 64).cmp(&w) {
                std::cmp::Ordering::Less => u64::MAX,
                std::cmp::Ordering::Equal => u64::MAX << (lo % 64),
                std::cmp::Ordering::Greater => 0,
            };
            *word &= !mask | pass.get(w).copied().unwrap_or(0);
        }
    }

    #[cfg(test)]
    pub(super) fn set_for_test(&mut self, s: usize) {
        self.or_at(s, 1);
    }

    #[cfg(test)]
    pub(super) fn get_for_test(&self, s: usize) -> bool {
        self.words.get(s / 64).is_some_and(|w| w >> (s % 64) & 1 == 1)
    }

    /// The bits the segment being walked set (for the reuse to copy).
    pub(super) fn walked(&self) -> SegmentBits {
        self.walked.clone()
    }
}

impl Checker<'_> {
    /// A segment's walk begins at the current sample.
    pub(super) fn ahead_begin(&mut self) {
        if let Some(b) = self.ahead.as_mut() {
            b.first = self.sample;
            b.walked = SegmentBits::default();
        }
    }

    /// Before the step from `here` to `next`: the bit of the sample that
    /// ended at `here`, the step before it having started at `prev`.
    /// `moves`: the step is a MOVES line's.
    pub(super) fn ahead_step(&mut self, here: &Counts, next: &Counts, moves: bool) {
        let Some((prev, prev_moves)) = self.ahead.as_ref().map(|b| (b.prev, b.prev_moves)) else { return };
        let ok = !moves && !prev_moves && prev.is_some_and(|prev| self.may_go_ahead([&prev, here, next]));
        let s = self.sample;
        let Some(b) = self.ahead.as_mut() else { return };
        if ok {
            b.or_at(s - 1, 1);
            match s - b.first {
                o @ 0..64 => b.walked.near |= 1 << o,
                o => b.walked.far.push(o as u32),
            }
        }
        b.prev = Some(*here);
        b.prev_moves = moves;
    }

    /// Whether the box of the counts `c` is safe, every body placed at
    /// `c[1]` (see the module's note).
    fn may_go_ahead(&self, c: [&Counts; 3]) -> bool {
        let Some(b) = &self.ahead else { return false };
        // The fingers are not measured against a part they may touch (the
        // op that lets them moves the gripper too, so the gripper's rule
        // refuses it as well).
        if self.gripped.is_some() || !b.rule.gripper_still(c) || !b.rule.links_within(c) {
            return false;
        }
        let turns = b.rule.turns(c);
        (0..self.arm3d.bodies.len())
            .all(|bi| self.arm3d.box_reach(bi, &turns).is_none_or(|reach| self.clear_by(bi, &turns, reach)))
    }

    /// Body `bi`, where it is, is at least `reach` from the table and from
    /// every object's solids (beyond the clearance, for a link). The
    /// carried part is no object's solids: it is not measured against the
    /// arm, as in the walk.
    fn clear_by(&self, bi: usize, turns: &[Links], reach: f64) -> bool {
        let b = &self.arm3d.bodies[bi];
        let margin = if matches!(b.kind, Kind::Link { .. }) { self.settings.clearance_mm } else { 0.0 };
        let need = reach + margin;
        // Or a slab between them that the body, however it goes in the box,
        // does not cross: it moves less than the slab's width along its
        // normal (the table's is straight down). A slab as wide is as far.
        let across = |n: V, width: f64| self.arm3d.box_along(bi, turns, n).is_none_or(|along| width >= along + margin);
        let low = b.solids.iter().map(Solid::height).fold(f64::INFINITY, f64::min);
        (low >= need || across([0.0, 0.0, -1.0], low))
            && self.placed.iter().zip(&self.hulls).all(|(solids, hull)| {
                solids.is_empty()
                    || hull.as_ref().is_some_and(|h| quick_gap(&b.solids, h) >= need)
                    || body_distance(&b.solids, solids, need) >= need
                    || solids.iter().all(|t| {
                        body_distance(&b.solids, std::slice::from_ref(t), need) >= need
                            || geom::slabs(&b.solids, t).into_iter().flatten().any(|(n, w)| across(n, w))
                    })
            })
    }
}
