//! Joint interpolation, the paper's P = A·t + C: links move linearly from
//! one target to the next, sampled so that no motor moves more than the
//! controller's chunk in one sample. Samples are absolute counts, rounded;
//! steps are differences of rounded absolutes, so they sum exactly to each
//! target, with no drift however long the program.

use rhino_drive::{JOINTS, MOTORS, Motor};

use crate::kin::{Arm, Links};

/// Counts of motors A..F, indexed by [`Motor::index`].
pub type Counts = [i64; MOTORS];

/// One sample of an arm move: the link angles at it and the counts.
pub struct ArmSample {
    pub fraction: f64,
    pub counts: Counts,
}

/// Samples from `from` to `to` (links). `motors[i]` is joint i's motor; `start` holds the counts now, which are the rounded
/// counts of `from`. Empty when no motor's count changes.
pub fn arm(
    arm: &Arm,
    motors: &[Motor; JOINTS],
    from: &Links,
    to: &Links,
    start: &Counts,
    max_step: i64,
) -> Vec<ArmSample> {
    let c0 = arm.motor_counts(from);
    let c1 = arm.motor_counts(to);
    let end: [i64; JOINTS] = std::array::from_fn(|i| c1[i].round() as i64);
    if (0..JOINTS).all(|i| end[i] == start[motors[i].index()]) {
        return Vec::new();
    }
    let span = (0..JOINTS).map(|i| (c1[i] - c0[i]).abs()).fold(0.0, f64::max);
    let fewest = ((span / max_step as f64).ceil() as usize).max(1);
    // Rounding can, at a tie, make a step one count larger than its share.
    // With a share of at most max_step - 1 it never exceeds max_step, so
    // the search below always ends by `enough`.
    let enough = ((span / (max_step - 1).max(1) as f64).ceil() as usize).max(1) + 1;
    for n in fewest..enough {
        let out = sample(motors, &c0, &c1, &end, start, n);
        let mut prev = *start;
        let ok = out.iter().all(|s| {
            let fine = s.counts.iter().zip(&prev).all(|(c, p)| (c - p).abs() <= max_step);
            prev = s.counts;
            fine
        });
        if ok {
            return out;
        }
    }
    sample(motors, &c0, &c1, &end, start, enough)
}

/// The samples at n even fractions, less those at which no count changes
/// (possible when a share is under one count): they would send nothing.
fn sample(
    motors: &[Motor; JOINTS],
    c0: &[f64; JOINTS],
    c1: &[f64; JOINTS],
    end: &[i64; JOINTS],
    start: &Counts,
    n: usize,
) -> Vec<ArmSample> {
    let mut prev = *start;
    (1..=n)
        .map(|k| {
            let f = k as f64 / n as f64;
            let mut counts = *start;
            for i in 0..JOINTS {
                counts[motors[i].index()] = if k == n { end[i] } else { (c0[i] + (c1[i] - c0[i]) * f).round() as i64 };
            }
            ArmSample { fraction: f, counts }
        })
        .filter(|s| {
            let changed = s.counts != prev;
            prev = s.counts;
            changed
        })
        .collect()
}

/// Samples moving one motor from its count in `start` to `target`.
pub fn single(m: Motor, target: i64, start: &Counts, max_step: i64) -> Vec<Counts> {
    let m = m.index();
    let from = start[m];
    let delta = target - from;
    let n = (delta.abs() + max_step - 1) / max_step;
    (1..=n)
        .map(|k| {
            let mut c = *start;
            c[m] = from + delta * k / n;
            c
        })
        .collect()
}

/// The link angles a fraction of the way from `from` to `to`.
/// The step of each motor from counts `from` to `to`, as a sample sends it
/// (held to a signed byte: a planned step is within ±95 anyway).
pub fn step(from: &Counts, to: &Counts) -> [i8; MOTORS] {
    std::array::from_fn(|m| (to[m] - from[m]).clamp(-128, 127) as i8)
}

pub fn lerp(from: &Links, to: &Links, f: f64) -> Links {
    std::array::from_fn(|i| if f >= 1.0 { to[i] } else { from[i] + (to[i] - from[i]) * f })
}
