//! How a Mark III executes samples, as `rhino-play` drives it: each
//! command goes out with a query of its motor and waits for that query's
//! reply (one question on the line at a time), largest step first; the
//! motor starts when the command's carriage return arrives and runs its
//! own count at its own speed, independently of the others. Once every
//! command of a sample is confirmed, each motor is polled when it is due
//! to be done (the one due first first; a poll never overlaps another on
//! the line), and where the file lets it, a motor done with the sample
//! starts its step of the next while the others finish (a poll that is
//! due goes first). The sample is done when the last of its motors is
//! heard to be done. This is the player's loop (`rhino_play::Player`)
//! replayed on a clock of its own, with motors that run exactly at their
//! speed: the two share [`order`], [`first_poll`] and [`next_poll`].

use super::Protocol;
use super::execution::{Executed, Executor, Run, Timing, first_poll, next_poll, order};
use crate::{MOTORS, Motor};

/// A motor under way, as the host sees it.
#[derive(Clone, Copy, Debug)]
struct Running {
    motor: Motor,
    /// Of the next sample (it went ahead), not of this one.
    next: bool,
    end: f64,
    poll_at: f64,
}

pub struct Mark3Executor {
    protocol: &'static dyn Protocol,
    timing: Timing,
    now: f64,
    /// The next sample's runs already under way (its motors went ahead).
    ahead: Vec<Run>,
    running: Vec<Running>,
}

impl Mark3Executor {
    pub fn new(protocol: &'static dyn Protocol, timing: Timing) -> Mark3Executor {
        Mark3Executor { protocol, timing, now: 0.0, ahead: Vec::new(), running: Vec::new() }
    }

    /// Sends `m`'s `step` now: the motor starts when the carriage return
    /// arrives; the line is free again when the confirming reply is in.
    fn send(&mut self, m: Motor, step: i8, next: bool) -> Run {
        let c = self.timing.char_seconds;
        let start = self.now + self.protocol.step_chars(step) as f64 * c;
        let end = start + self.timing.run_seconds(m, step.unsigned_abs());
        self.now = start + self.protocol.query_chars() as f64 * c;
        let poll_at = first_poll(self.protocol, &self.timing, self.now, m, step);
        self.running.push(Running { motor: m, next, end, poll_at });
        Run { motor: m, step, start, end }
    }

    /// Polls `running[i]` when it is due: done if the query arrives once
    /// the motor has stopped, else asked again when it should be.
    fn poll(&mut self, i: usize) {
        let r = self.running[i];
        let c = self.timing.char_seconds;
        self.now = self.now.max(r.poll_at);
        let arrives = self.now + self.protocol.query_tail_chars() as f64 * c;
        let asked = self.now;
        self.now += self.protocol.query_chars() as f64 * c;
        // The counts it still has to go, as the controller reports them (a
        // count is reported until travelled in full).
        let speed = self.timing.speeds[r.motor.index()];
        let left = ((r.end - arrives) * speed - 1e-9).ceil();
        if left <= 0.0 {
            self.running.swap_remove(i);
        } else {
            let remaining = left.min(f64::from(u8::MAX)) as u8;
            self.running[i].poll_at = next_poll(&self.timing, asked, r.motor, remaining).max(r.poll_at);
        }
    }
}

impl Executor for Mark3Executor {
    fn sample(&mut self, steps: &[i8; MOTORS], next: Option<&[i8; MOTORS]>) -> Executed {
        let mut runs = std::mem::take(&mut self.ahead);
        for r in &mut self.running {
            r.next = false;
        }
        let mut to_send: Vec<Motor> =
            order(steps).into_iter().filter(|m| !runs.iter().any(|r| r.motor == *m)).collect();
        let mut next_to_send = next.map(order).unwrap_or_default();
        loop {
            if to_send.is_empty() && !self.running.iter().any(|r| !r.next) {
                break;
            }
            if !to_send.is_empty() {
                let m = to_send.remove(0);
                runs.push(self.send(m, steps[m.index()], false));
                continue;
            }
            let due =
                (0..self.running.len()).min_by(|&a, &b| self.running[a].poll_at.total_cmp(&self.running[b].poll_at));
            let go = next_to_send.iter().position(|m| !self.running.iter().any(|r| r.motor == *m));
            if let Some(i) = due.filter(|&i| go.is_none() || self.running[i].poll_at <= self.now) {
                self.poll(i);
            } else if let (Some(j), Some(next)) = (go, next) {
                let m = next_to_send.remove(j);
                let run = self.send(m, next[m.index()], true);
                self.ahead.push(run);
            } else {
                // A sample not done has a motor under way: never here.
                debug_assert!(false, "nothing to send and nothing to poll");
                break;
            }
        }
        Executed { runs, done: self.now }
    }

    fn now(&self) -> f64 {
        self.now
    }
}

#[cfg(test)]
mod tests {
    use super::super::ControllerKind;
    use super::super::execution::{POLL_MARGIN_SECONDS, alone, counts_at, total_seconds};
    use super::*;

    fn timing(speed: f64) -> Timing {
        // 1 ms a character, for round numbers.
        Timing { char_seconds: 1e-3, speeds: [speed; MOTORS] }
    }

    fn mark3() -> &'static dyn Protocol {
        ControllerKind::Mark3.protocol()
    }

    #[test]
    fn motors_start_a_command_apart_largest_step_first_and_run_their_own_counts() {
        // F+8 E-24 D+37 B+15 at 100 counts/s: D, E, B, F in that order.
        let e = alone(mark3(), &[0, 15, 0, 37, -24, 8], timing(100.0));
        let runs: Vec<(char, f64, f64)> = e.runs.iter().map(|r| (r.motor.letter(), r.start, r.end)).collect();
        // `D+37` CR: 5 characters, then `D?` and the reply: 3.
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        let want = [('D', 0.005, 0.375), ('E', 0.013, 0.253), ('B', 0.021, 0.171), ('F', 0.028, 0.108)];
        for ((m, s, e), (wm, ws, we)) in runs.iter().zip(want) {
            assert!(*m == wm && close(*s, ws) && close(*e, we), "{runs:?}");
        }
        // Done when D is heard done: its poll arrives the margin after it
        // stops, and the reply is one character later.
        assert!(close(e.done, 0.375 + POLL_MARGIN_SECONDS + 0.001), "{}", e.done);
        // Half way through, D has run 0.185 s of its 0.37, E 0.177 of its
        // 0.24, B and F are done.
        let c = counts_at(&[0.0; MOTORS], &e.runs, 0.19);
        assert!(close(c[3], 18.5) && close(c[4], -17.7) && close(c[1], 15.0) && close(c[5], 8.0), "{c:?}");
    }

    #[test]
    fn a_motor_done_goes_ahead_only_where_the_next_sample_is_given() {
        let t = timing(100.0);
        let (a, b) = ([0, 0, 0, 0, 10, 40], [0, 0, 0, 0, 30, 10]);
        let mut e = mark3().executor(t);
        let first = e.sample(&a, Some(&b));
        let second = e.sample(&b, None);
        // E (10 counts) is done long before F (40): it starts its 30 of
        // the next sample while F runs.
        let e_next = second.runs.iter().find(|r| r.motor.letter() == 'E').unwrap();
        assert!(e_next.start < first.done, "{first:?} {second:?}");
        let whole = total_seconds(mark3(), t, &[0; MOTORS], [a, b].iter(), |_| false);
        let ahead = total_seconds(mark3(), t, &[0; MOTORS], [a, b].iter(), |k| k == 0);
        assert!(ahead < whole - 0.05, "{ahead} {whole}");
        assert!((e.now() - ahead).abs() < 1e-12, "the executor's clock is the total's");
    }

    #[test]
    fn a_slow_poll_is_asked_again_until_the_motor_is_done() {
        // Faster than the line: a 1-count step is done before its query's
        // end, a long one polled on time.
        let e = alone(mark3(), &[0, 0, 0, 0, 1, 95], timing(1000.0));
        assert!(e.done > e.runs.iter().map(|r| r.end).fold(0.0, f64::max));
        assert!(e.done < 0.095 + 0.03, "{}", e.done);
    }
}
