//! A joint move in counts, as the player's move to a run's start and the
//! monitor's JOG both make it: every motor moves linearly and all arrive
//! together, no step over the controller's largest, each sample's counts
//! rounded so that the last is the target exactly.

use crate::MOTORS;

/// The counts of each sample of the joint move from `from` to `to` (not
/// `from` itself), no motor stepping more than `max_step` between two.
pub fn samples(from: &[i64; MOTORS], to: &[i64; MOTORS], max_step: u8) -> Vec<[i64; MOTORS]> {
    let span = (0..MOTORS).map(|m| (to[m] - from[m]).unsigned_abs()).max().unwrap_or(0);
    let n = span.div_ceil(u64::from(max_step.max(1)));
    (1..=n)
        .map(|k| std::array::from_fn(|m| from[m] + ((to[m] - from[m]) as f64 * k as f64 / n as f64).round() as i64))
        .collect()
}
