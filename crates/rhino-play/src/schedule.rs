//! The schedule inside a sample, and the least time a sample can take.
//!
//! A sample ends when its slowest motor does, and the next one starts only
//! after every motor of this one has reported 0 (but for the motors the
//! file lets go ahead: see [`crate::Plan::ahead`]): what the player can
//! shave off is the time the line keeps a motor from starting, and the time
//! between a motor finishing and the player hearing of it. So:
//!
//! - **Commands go out largest step first** (ties in the file's order, F to
//!   A). Each command still waits for the confirmation of the one before it
//!   (one question on the line at a time, see `line`), so each motor starts
//!   a command's round trip after the one before; the slowest starting
//!   first is what makes that cost nothing: a smaller step started later
//!   still ends before it, and the sample takes its slowest motor's time
//!   (Jackson's rule: longest tail first minimises the latest end).
//! - **Polls are timed, not spun.** Each motor is first asked when, at the
//!   profile's speed, it is due to be done: it started when its command's
//!   carriage return reached the controller, which is its confirming
//!   query's characters and the reply's before that reply came, and runs
//!   its counts; the query is written so that its last byte reaches the
//!   controller just after. A motor that still has `r` counts to go (a
//!   count is reported until travelled in full: somewhere above `r - 1`)
//!   is asked again `r - 1` counts' time after that query was written: at
//!   once for the last count, since a poll timed to the motor's end that
//!   finds it short finds it only just short. The motor due first is asked
//!   first. Between polls the line is quiet, so a poll never queues behind
//!   another's.
//!
//! None of this is trusted for safety: a poll too early only reads a count
//! still to go and is asked again; a motor is done only on its own reply of
//! 0; the stall deadline and the verdicts are the host's, unchanged. A
//! profile slower than the arm paces playback at the profile's speed; one
//! faster costs a poll or two a motor.

use std::time::{Duration, Instant};

use rhino_drive::controller::Protocol;
use rhino_drive::controller::execution::{self, Timing};
use rhino_drive::{Controller, MOTORS, Motor};

use super::host::Host;

/// How long after a motor is due to be done its query arrives (the model's
/// margin: the player and the model of its execution time polls alike).
pub const POLL_MARGIN: Duration = Duration::from_nanos((execution::POLL_MARGIN_SECONDS * 1e9) as u64);

/// The order a sample's commands go out: the motors with a step, the
/// largest step first, equal steps in the file's order (F, E, D, C, B, A).
pub fn order(steps: &[i8; MOTORS]) -> Vec<Motor> {
    execution::order(steps)
}

/// The least time a sample can take on the arm and the line, seconds: the
/// longer of its slowest motor's move at its speed and the time its
/// commands' characters take on the line at `baud`.
pub fn floor_seconds(steps: &[i8; MOTORS], c: &Controller, baud: u32) -> f64 {
    let protocol = c.kind.protocol();
    let timing = Timing::of(c, baud);
    let moving: Vec<Motor> = Motor::driven().filter(|m| steps[m.index()] != 0).collect();
    let chars: usize = moving.iter().map(|m| protocol.step_chars(steps[m.index()])).sum();
    let slowest = moving.iter().map(|&m| timing.run_seconds(m, steps[m.index()].unsigned_abs())).fold(0.0, f64::max);
    slowest.max(chars as f64 * timing.char_seconds)
}

/// When to poll motors, at the profile's speeds and the line's rate: the
/// model's [`execution::first_poll`] and [`execution::next_poll`] on the
/// host's clock.
#[derive(Clone, Copy)]
pub struct Polling {
    pub timing: Timing,
    /// How many characters a command and a query take.
    pub protocol: &'static dyn Protocol,
}

impl Polling {
    /// The host's line rate and speeds, and its controller's byte counts.
    pub fn of(host: &Host) -> Polling {
        Polling { timing: host.timing.model, protocol: host.protocol }
    }

    /// When to write the first query of motor `m` whose command of `step`
    /// was confirmed by a reply that came at `confirmed` (the reply's own
    /// latency only makes this later, never early).
    pub fn first_poll(&self, confirmed: Instant, m: Motor, step: i8) -> Instant {
        confirmed + secs(execution::first_poll(self.protocol, &self.timing, 0.0, m, step))
    }

    /// When to ask again motor `m`, which had `remaining` counts to go when
    /// a query written at `asked` reached it.
    pub fn next_poll(&self, asked: Instant, m: Motor, remaining: u8) -> Instant {
        asked + secs(execution::next_poll(&self.timing, 0.0, m, remaining))
    }
}

fn secs(s: f64) -> Duration {
    Duration::from_secs_f64(s.max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(c: char) -> Motor {
        Motor::from_letter(c).unwrap()
    }

    #[test]
    fn a_poll_is_timed_to_reach_the_controller_as_the_motor_is_due_to_finish() {
        let p = Polling {
            timing: Timing { char_seconds: 1e-3, speeds: [100.0; MOTORS] },
            protocol: rhino_drive::controller::ControllerKind::Mark3.protocol(),
        };
        let t = Instant::now();
        // Within a microsecond: the model counts in seconds of f64.
        let near = |a: Instant, b: Instant| a.max(b) - a.min(b) < Duration::from_micros(1);
        // `D+48` CR `D?`, confirmed at t: D started at the carriage return,
        // 3 characters before (`D?` and the reply), runs 480 ms; the next
        // query's 2 characters are written that much before its end.
        assert!(near(p.first_poll(t, m('D'), 48), t + Duration::from_millis(480 - 3 - 2) + POLL_MARGIN));
        assert!(near(p.first_poll(t, m('D'), -7), t + Duration::from_millis(70 - 3 - 2) + POLL_MARGIN));
        // Never before the confirmation itself.
        assert!(near(p.first_poll(t, m('D'), 0), t));
        assert!(near(p.next_poll(t, m('D'), 3), t + Duration::from_millis(20) + POLL_MARGIN));
        assert!(near(p.next_poll(t, m('D'), 1), t + POLL_MARGIN), "the last count: at once");
    }
}
