//! Where the parts are, as one number ([`Cells::id`]): a pass of a loop
//! that leaves the cell as it found it finds the same number, so the
//! walk's reuse of segments checked clean (keyed by it) spans passes, and
//! a cycle's pass is known to repeat. A part put back where it was taken
//! is placed through the tip, a few ulps off: a pose within rounding of
//! one the part had before is taken as that one ([`Cells::snap`]), so the
//! cell repeats exactly.

use crate::geom::Pose;
use crate::hash::FastMap;

/// How far apart two poses may be and be one: far below a count's
/// motion (a micrometre, a nanoradian).
const SAME_MM: f64 = 1e-6;
const SAME_ROTATION: f64 = 1e-9;

/// How many poses of one part are remembered to snap to: a loop's places.
const REMEMBERED: usize = 64;

#[derive(Default)]
pub(super) struct Cells {
    ids: FastMap<Vec<u64>, u64>,
    /// Per object: the poses it rested at, and where it was held in the
    /// tip's frame.
    rested: Vec<Vec<Pose>>,
    held: Vec<Vec<Pose>>,
}

impl Cells {
    /// The cell with the objects at `poses`, where they start.
    pub(super) fn new(poses: &[Pose]) -> Cells {
        let rested = poses.iter().map(|p| vec![*p]).collect();
        Cells { ids: FastMap::default(), rested, held: vec![Vec::new(); poses.len()] }
    }

    /// `pose` of `object` (resting, or `held` in the tip's frame), or the
    /// one it had before within rounding of it.
    pub(super) fn snap(&mut self, object: usize, held: bool, pose: Pose) -> Pose {
        let seen = if held { &mut self.held[object] } else { &mut self.rested[object] };
        if let Some(p) = seen.iter().find(|p| same(p, &pose)) {
            return *p;
        }
        if seen.len() < REMEMBERED {
            seen.push(pose);
        }
        pose
    }

    /// The cell's number: every resting object's pose and the carried
    /// one's place in the tip's frame. The same cell, the same number.
    pub(super) fn id(&mut self, poses: &[Pose], carried: Option<(usize, Pose)>) -> u64 {
        let mut key = Vec::with_capacity(poses.len() * 12 + 1);
        for (i, p) in poses.iter().enumerate() {
            let (p, mark) = match carried {
                Some((c, offset)) if c == i => (offset, 1),
                _ => (*p, 0),
            };
            key.push(mark);
            key.extend(p.r.iter().flatten().chain(&p.t).map(|x| x.to_bits()));
        }
        let next = self.ids.len() as u64;
        *self.ids.entry(key).or_insert(next)
    }
}

fn same(a: &Pose, b: &Pose) -> bool {
    let r = a.r.iter().flatten().zip(b.r.iter().flatten()).all(|(x, y)| (x - y).abs() < SAME_ROTATION);
    r && a.t.iter().zip(&b.t).all(|(x, y)| (x - y).abs() < SAME_MM)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_pose_within_rounding_is_the_one_before_and_the_cell_repeats() {
        let a = Pose { t: [300.0, -80.0, 0.0], ..Pose::IDENTITY };
        let off = Pose { t: [300.0, -80.0, 3e-13], ..Pose::IDENTITY };
        let moved = Pose { t: [220.0, -100.0, 10.2], ..Pose::IDENTITY };
        let mut cells = Cells::new(&[a, moved]);
        let first = cells.id(&[a, moved], None);
        assert_eq!(cells.snap(0, false, off), a, "a few ulps off: the pose before");
        assert_eq!(cells.snap(0, false, moved), moved, "elsewhere: itself");
        let back = cells.snap(0, false, off);
        assert_eq!(cells.id(&[back, moved], None), first);
        assert_ne!(cells.id(&[moved, moved], None), first);
        // Held, the part's pose in the base frame does not count: its place
        // in the tip's frame does.
        let held = cells.id(&[a, moved], Some((0, Pose::IDENTITY)));
        assert_eq!(cells.id(&[moved, moved], Some((0, Pose::IDENTITY))), held);
        assert_ne!(held, first);
    }
}
