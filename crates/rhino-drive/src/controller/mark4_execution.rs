//! How a Mark IV executes samples, as a host drives it in its own
//! protocol: each joint motor's destination (`PD,m,n`), each read back
//! (`PW,m`, one question on the line at a time), then `MC`: every motor of
//! the sample starts when `MC`'s carriage return arrives and all end
//! together, at the time the slowest needs (a coordinated move), so the
//! path between two samples is the straight line in counts, not the Mark
//! III's staircase. A gripper step is `GC` or `GO`, its motor running its
//! count at its own speed. The host then asks `SA` when the motors are due
//! to be done; the sample is done when that reply is in. No motor goes
//! ahead: a destination is refused while a motor moves (the peer firmware's
//! `PD`), so the next sample waits for this one whatever its ahead bit.
//! Once `SA` reads 0, each motor of the sample is read back (`PA,m`, as
//! long as a `PW` with its reply), and a gripper's step by `GS`, as the
//! player settles a sample, before the next one's first destination.
//! The model assumes what the Mark III's does: constant speed, no ramp,
//! no host latency.

use super::execution::{Executed, Executor, POLL_MARGIN_SECONDS, Run, Timing};
use super::mark4_line::{GRIPPER, GRIPPER_READBACK_CHARS, START_CHARS, STILL_CHARS, destination_chars, readback_chars};
use crate::{MOTORS, Motor};

pub struct Mark4Executor {
    timing: Timing,
    now: f64,
    /// Each motor's counts: its destinations' (and read-backs') digits.
    at: [i32; MOTORS],
}

impl Mark4Executor {
    pub fn new(timing: Timing) -> Mark4Executor {
        Mark4Executor { timing, now: 0.0, at: [0; MOTORS] }
    }
}

impl Mark4Executor {
    /// The host learns the move that ends at `end` has: `SA` written so
    /// that its carriage return arrives the margin after, read 0; then
    /// what moved read back (`readback` characters: `PA`s, or `GS`).
    fn settle(&mut self, end: f64, readback: usize) {
        let c = self.timing.char_seconds;
        let asked = (end + POLL_MARGIN_SECONDS - 3.0 * c).max(self.now);
        self.now = asked + (STILL_CHARS + readback) as f64 * c;
    }
}

impl Executor for Mark4Executor {
    fn sample(&mut self, steps: &[i8; MOTORS], _next: Option<&[i8; MOTORS]>) -> Executed {
        let c = self.timing.char_seconds;
        let joints: Vec<Motor> = crate::dump::SEND_ORDER
            .iter()
            .map(|&i| Motor::ALL[i])
            .filter(|&m| m != GRIPPER && steps[m.index()] != 0)
            .collect();
        let mut runs = Vec::new();
        let to: Vec<i32> = joints.iter().map(|m| self.at[m.index()] + i32::from(steps[m.index()])).collect();
        // Each motor's destination read back, then (once no motor moves)
        // its position: as many characters as the counts have.
        let readback: usize = to.iter().map(|&n| readback_chars(n)).sum();
        if !joints.is_empty() {
            let set: usize = to.iter().map(|&n| destination_chars(n) + readback_chars(n)).sum();
            self.now += set as f64 * c;
            let start = self.now + START_CHARS as f64 * c;
            let span =
                joints.iter().map(|&m| self.timing.run_seconds(m, steps[m.index()].unsigned_abs())).fold(0.0, f64::max);
            runs.extend(joints.iter().map(|&m| Run { motor: m, step: steps[m.index()], start, end: start + span }));
            self.now = start;
            self.settle(start + span, readback);
        }
        let grip = steps[GRIPPER.index()];
        if grip != 0 {
            let start = self.now + START_CHARS as f64 * c;
            let end = start + self.timing.run_seconds(GRIPPER, grip.unsigned_abs());
            runs.push(Run { motor: GRIPPER, step: grip, start, end });
            self.now = start;
            self.settle(end, GRIPPER_READBACK_CHARS);
        }
        for (m, n) in joints.iter().zip(to) {
            self.at[m.index()] = n;
        }
        self.at[GRIPPER.index()] += i32::from(grip);
        Executed { runs, done: self.now }
    }

    fn now(&self) -> f64 {
        self.now
    }

    fn start_at(&mut self, counts: &[i32; MOTORS]) {
        self.at = *counts;
    }
}

#[cfg(test)]
mod tests {
    use super::super::ControllerKind;
    use super::super::execution::{alone, corners, total_seconds};
    use super::*;

    fn timing(speed: f64) -> Timing {
        Timing { char_seconds: 1e-3, speeds: [speed; MOTORS] }
    }

    #[test]
    fn every_motor_of_a_sample_starts_and_ends_together() {
        let p = ControllerKind::Mark4.protocol();
        // F+8 E-24 D+37 B+15 at 100 counts/s from 0: four destinations
        // and their read-backs (`PD,F,8` CR, `PW,F` CR, `8` CR: 14
        // characters; 18, 16 and 16 for the others), `MC` (3), then 0.37 s
        // for D.
        let e = alone(p, &[0, 15, 0, 37, -24, 8], timing(100.0));
        assert_eq!(e.runs.len(), 4);
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        for r in &e.runs {
            assert!(close(r.start, 0.067) && close(r.end, 0.437), "{r:?}");
        }
        // The path is the straight line: no corner between its ends.
        let c = corners(&[0.0; MOTORS], &e.runs);
        assert_eq!(c.len(), 2, "{c:?}");
        // `SA` and its reply `0` (5), then four `PA`s with theirs (32).
        assert!(close(e.done, 0.437 + POLL_MARGIN_SECONDS - 0.003 + 0.005 + 0.032), "{}", e.done);
    }

    #[test]
    fn the_gripper_goes_by_its_own_command_and_nothing_goes_ahead() {
        let p = ControllerKind::Mark4.protocol();
        let t = timing(100.0);
        let g = alone(p, &[30, 0, 0, 0, 0, 0], t);
        assert_eq!(g.runs.len(), 1);
        assert!((g.runs[0].start - 0.003).abs() < 1e-12 && (g.runs[0].end - 0.303).abs() < 1e-12, "{g:?}");
        let (a, b) = ([0, 0, 0, 0, 10, 40], [0, 0, 0, 0, 30, 10]);
        let whole = total_seconds(p, t, &[0; MOTORS], [a, b].iter(), |_| false);
        let ahead = total_seconds(p, t, &[0; MOTORS], [a, b].iter(), |k| k == 0);
        assert!((whole - ahead).abs() < 1e-12, "{whole} {ahead}");
    }
}
