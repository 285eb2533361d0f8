//! What holding `MOVES` lines costs: a line's samples and time against
//! the same motion with no line to hold, the fewest samples the
//! controller's step allows between the same counts (a joint move's
//! sampling). Each is timed by the controller's execution of its samples
//! played alone ([`sample_seconds`]), so the two are timed alike. The
//! compile summary and `rhino dump` print it; both read only the file.

use super::{Controller, MOTORS, SegmentKind, counted, sample_seconds};

/// The lines of a file (or of one segment), summed.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LineCost {
    /// How many `MOVES` segments.
    pub lines: u64,
    /// Their samples and seconds, as planned.
    pub samples: u64,
    pub seconds: f64,
    /// The same motions' samples and seconds, with no line to hold.
    pub free_samples: u64,
    pub free_seconds: f64,
}

impl LineCost {
    /// The cost of one segment of `kind` with `steps`, if it is a line.
    pub fn of_segment(kind: SegmentKind, steps: &[[i8; MOTORS]], c: &Controller) -> Option<LineCost> {
        if kind != SegmentKind::Moves {
            return None;
        }
        let seconds = steps.iter().map(|s| sample_seconds(s, c, c.baud)).sum();
        let free = free_steps(steps, i64::from(c.max_counts_per_command));
        Some(LineCost {
            lines: 1,
            samples: steps.len() as u64,
            seconds,
            free_samples: free.len() as u64,
            free_seconds: free.iter().map(|s| sample_seconds(s, c, c.baud)).sum(),
        })
    }

    /// Adds `other`, `times` over (a segment that repeats).
    pub fn add(&mut self, other: &LineCost, times: u64) {
        let n = times as f64;
        self.lines += other.lines * times;
        self.samples += other.samples * times;
        self.seconds += other.seconds * n;
        self.free_samples += other.free_samples * times;
        self.free_seconds += other.free_seconds * n;
    }

    /// `7 samples, 1.32 s; 2 samples, 0.61 s with no line to hold`.
    pub fn text(&self) -> String {
        format!(
            "{}, {:.2} s; {}, {:.2} s with no line to hold",
            counted(self.samples, "sample"),
            self.seconds,
            counted(self.free_samples, "sample"),
            self.free_seconds
        )
    }
}

/// The fewest samples from one count to another with no motor stepping
/// more than `max_step` in one: each motor's total split evenly (integer
/// shares, so they sum exactly).
pub fn free_steps(steps: &[[i8; MOTORS]], max_step: i64) -> Vec<[i8; MOTORS]> {
    let mut net = [0i64; MOTORS];
    for s in steps {
        for (n, &x) in net.iter_mut().zip(s) {
            *n += i64::from(x);
        }
    }
    let widest = net.iter().map(|x| x.abs()).max().unwrap_or(0);
    if widest == 0 || max_step <= 0 {
        return Vec::new();
    }
    let n = (widest + max_step - 1) / max_step;
    (1..=n)
        .map(|k| std::array::from_fn(|m| (net[m] * k / n - net[m] * (k - 1) / n) as i8))
        .filter(|s: &[i8; MOTORS]| s.iter().any(|&x| x != 0))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_free_motion_sums_to_the_line_and_keeps_to_the_step() {
        let line = [[0, 0, 0, 30, -49, 7], [0, 0, 0, 20, -31, 2], [0, 0, 0, 10, -20, 1]];
        let free = free_steps(&line, 50);
        assert_eq!(free.len(), 2, "{free:?}");
        for m in 0..MOTORS {
            let sum: i64 = free.iter().map(|s| i64::from(s[m])).sum();
            let want: i64 = line.iter().map(|s| i64::from(s[m])).sum();
            assert_eq!(sum, want, "motor {m}");
        }
        assert!(free.iter().flatten().all(|x| x.abs() <= 50));
        assert!(free_steps(&[[0; MOTORS]], 50).is_empty());
    }

    #[test]
    fn only_a_line_has_a_cost_and_it_is_never_less_than_the_free_motion() {
        let c = crate::xr2().controller;
        let steps = [[0, 0, 0, 30, -49, 7], [0, 0, 0, 20, -31, 2], [0, 0, 0, 10, -20, 1]];
        assert!(LineCost::of_segment(SegmentKind::Move, &steps, &c).is_none());
        let cost = LineCost::of_segment(SegmentKind::Moves, &steps, &c).expect("a line");
        assert_eq!((cost.lines, cost.samples, cost.free_samples), (1, 3, 2));
        assert!(cost.seconds >= cost.free_seconds, "{cost:?}");
        let mut sum = LineCost::default();
        sum.add(&cost, 3);
        assert_eq!((sum.lines, sum.samples, sum.free_samples), (3, 9, 6));
        assert!((sum.seconds - 3.0 * cost.seconds).abs() < 1e-9);
    }
}
