//! What a run plays, sample by sample: an optional move from where the arm
//! is to the file's start (a joint move in counts, every step within the
//! controller's largest), then the file's samples, with a cycling file's
//! cycle repeated. Samples are numbered from 0 across the whole run; the
//! journal and resume use these numbers. Every lookup is O(1) or O(one
//! segment), however many cycles.

pub use crate::state::Counts;
use rhino_drive::{DriveFile, MOTORS};

/// The most passes through a cycle a run may make (`--cycles`).
pub const MAX_CYCLES: u64 = 1_000_000_000;

pub struct Plan<'f> {
    pub file: &'f DriveFile,
    base: Counts,
    prelude: Vec<[i8; MOTORS]>,
    /// (segment, sample) of each sample of one pass through the file.
    flat: Vec<(u32, u32)>,
    cycle_from: Option<usize>,
    total: Option<u64>,
}

/// Where a sample of the run lies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    /// Sample `index` of the `of` samples of the move to the file's start.
    ToStart { index: u64, of: u64 },
    /// Sample `index` of segment `segment` of the file.
    File { segment: usize, index: usize },
}

#[derive(Debug, PartialEq, Eq, thiserror::Error)]
pub enum PlanError {
    #[error("--cycles {0}: the run would have more samples than can be counted")]
    TooManyCycles(u64),
    #[error("--cycles is for a program that cycles; this one ends after one pass")]
    NotCycling,
    #[error("the run would start with motor {motor} at {counts} counts, outside its limits {min} to {max}")]
    Outside { motor: rhino_drive::Motor, counts: i64, min: i32, max: i32 },
}

/// A joint move in counts from `from` to `to`: every motor moves linearly
/// and all arrive together; no step exceeds `max_step`; the rounded
/// positions make the steps add up exactly.
pub fn joint_move(from: &Counts, to: &Counts, max_step: u8) -> Vec<[i8; MOTORS]> {
    let mut before = *from;
    rhino_drive::joint_move::samples(from, to, max_step)
        .into_iter()
        .map(|at| {
            let step = std::array::from_fn(|m| (at[m] - before[m]) as i8);
            before = at;
            step
        })
        .collect()
}

impl<'f> Plan<'f> {
    /// The run of `file` from counts `base`, `cycles` passes through its
    /// cycle (for a cycling file; `None`: until stopped).
    /// A `base` outside the file's limits is refused: the move from it
    /// would be no arm's (and as long as the counts are far).
    pub fn new(file: &'f DriveFile, base: Counts, cycles: Option<u64>) -> Result<Self, PlanError> {
        if let Some((motor, counts, l)) = super::state::outside(&base, &file.limits()) {
            return Err(PlanError::Outside { motor, counts, min: l.min, max: l.max });
        }
        let start = file.header.start_counts.map(i64::from);
        let prelude = joint_move(&base, &start, file.header.profile.controller.max_counts_per_command);
        let mut flat = Vec::with_capacity(usize::try_from(file.header.sample_count).unwrap_or(0));
        let mut cycle_from = None;
        for (si, seg) in file.segments.iter().enumerate() {
            if file.header.cycle_start == Some(si as u32) {
                cycle_from = Some(flat.len());
            }
            flat.extend((0..seg.steps.len() as u32).map(|k| (si as u32, k)));
        }
        let once = flat.len() as u64;
        let file_total = match (cycle_from, cycles) {
            (None, Some(_)) => return Err(PlanError::NotCycling),
            (None, None) => Some(once),
            (Some(c), Some(n)) => {
                let period = once - c as u64;
                let more = n.max(1) - 1;
                Some(period.checked_mul(more).and_then(|x| x.checked_add(once)).ok_or(PlanError::TooManyCycles(n))?)
            }
            (Some(_), None) => None,
        };
        let total = match file_total {
            Some(t) => Some(t.checked_add(prelude.len() as u64).ok_or(PlanError::TooManyCycles(cycles.unwrap_or(0)))?),
            None => None,
        };
        Ok(Plan { file, base, prelude, flat, cycle_from, total })
    }

    pub fn base(&self) -> Counts {
        self.base
    }

    /// Samples in the run; `None` for a cycling file played until stopped.
    pub fn total(&self) -> Option<u64> {
        self.total
    }

    /// Samples of the move to the file's start.
    pub fn to_start(&self) -> u64 {
        self.prelude.len() as u64
    }

    /// Index into one pass of the file of the run's sample `g` (past the
    /// move to the start).
    fn pass_index(&self, i: u64) -> usize {
        let once = self.flat.len() as u64;
        match self.cycle_from {
            Some(c) if i >= once => c + ((i - once) % (once - c as u64)) as usize,
            _ => i as usize,
        }
    }

    pub fn place(&self, g: u64) -> Place {
        let pre = self.to_start();
        if g < pre {
            return Place::ToStart { index: g, of: pre };
        }
        let (s, k) = self.flat[self.pass_index(g - pre)];
        Place::File { segment: s as usize, index: k as usize }
    }

    /// The steps of sample `g`, which must be within the run.
    pub fn steps(&self, g: u64) -> [i8; MOTORS] {
        match self.place(g) {
            Place::ToStart { index, .. } => self.prelude[index as usize],
            Place::File { segment, index } => self.file.segments[segment].steps[index],
        }
    }

    /// Whether a motor that has finished its step of sample `g` may start
    /// its step of `g + 1` while other motors still finish `g`: only where
    /// the file lets it (the compiler checked every mix of the two
    /// samples' counts, see [`rhino_drive::Ahead`]), never into or out of
    /// a gripper's step, never out of the move to the start, out of the
    /// file's last sample (a cycle starts again whole) or past the run.
    pub fn ahead(&self, g: u64) -> bool {
        let pre = self.to_start();
        if g < pre || self.total.is_some_and(|t| g + 1 >= t) {
            return false;
        }
        let i = self.pass_index(g - pre);
        if i + 1 >= self.flat.len() || !self.file.ahead.get(i as u64) {
            return false;
        }
        let grip = self.file.header.profile.gripper.motor.index();
        self.steps(g)[grip] == 0 && self.steps(g + 1)[grip] == 0
    }

    /// The counts after the first `g` samples of the run.
    pub fn position_after(&self, g: u64) -> Counts {
        let pre = self.to_start();
        let mut pos = self.base;
        if g <= pre {
            for steps in &self.prelude[..g as usize] {
                add(&mut pos, steps);
            }
            return pos;
        }
        // The file's segment ends are absolute: start from the one before.
        let Place::File { segment, index } = self.place(g - 1) else { unreachable!("g - 1 >= pre") };
        pos = if segment == 0 {
            self.file.header.start_counts.map(i64::from)
        } else {
            self.file.segments[segment - 1].end_counts.map(i64::from)
        };
        for steps in &self.file.segments[segment].steps[..=index] {
            add(&mut pos, steps);
        }
        pos
    }

    /// "line 3: CLOSE 30", or the move to the start.
    pub fn describe(&self, g: u64) -> String {
        match self.place(g) {
            Place::ToStart { index, of } => format!("sample {} of {of} of the move to the file's start", index + 1),
            Place::File { segment, index } => {
                let seg = &self.file.segments[segment];
                format!("line {}: {} (sample {} of {})", seg.line, seg.text, index + 1, seg.steps.len())
            }
        }
    }
}

pub fn add(pos: &mut Counts, steps: &[i8; MOTORS]) {
    for (p, s) in pos.iter_mut().zip(steps) {
        *p += i64::from(*s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// A joint move arrives exactly, in steps the controller takes.
        #[test]
        fn a_joint_move_arrives_exactly(
            from in prop::array::uniform6(-5000i64..5000), to in prop::array::uniform6(-5000i64..5000), max in 1u8..=95,
        ) {
            let steps = joint_move(&from, &to, max);
            let mut pos = from;
            for s in &steps {
                prop_assert!(s.iter().all(|x| x.unsigned_abs() <= max));
                add(&mut pos, s);
            }
            prop_assert_eq!(pos, to);
        }
    }
}
