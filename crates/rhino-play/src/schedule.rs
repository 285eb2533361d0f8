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
use rhino_drive::dump::SEND_ORDER;
use rhino_drive::{Controller, MOTORS, Motor};

use super::host::Host;

/// How long after a motor is due to be done its query arrives: the line's
/// and the two processes' jitter, so that a timed poll rarely comes early
/// (which costs another round trip).
pub const POLL_MARGIN: Duration = Duration::from_micros(300);

/// The order a sample's commands go out: the motors with a step, the
/// largest step first, equal steps in the file's order (F, E, D, C, B, A).
pub fn order(steps: &[i8; MOTORS]) -> Vec<Motor> {
    let mut motors: Vec<Motor> =
        SEND_ORDER.iter().map(|&i| Motor::from_index(i).expect("A..F")).filter(|m| steps[m.index()] != 0).collect();
    // A stable sort keeps the file's order among equal steps.
    motors.sort_by_key(|m| std::cmp::Reverse(steps[m.index()].unsigned_abs()));
    motors
}

/// The least time a sample can take on the arm and the line, seconds: the
/// longer of its slowest motor's move at the profile's speed and the time
/// its commands' characters take on the line at `baud`.
pub fn floor_seconds(steps: &[i8; MOTORS], c: &Controller, baud: u32) -> f64 {
    let protocol = c.kind.protocol();
    let moving = steps.iter().filter(|s| **s != 0);
    let chars: usize = moving.clone().map(|&s| protocol.step_chars(s)).sum();
    let largest = moving.map(|s| s.unsigned_abs()).max().unwrap_or(0);
    (f64::from(largest) / c.counts_per_second).max(chars as f64 * c.char_seconds(baud))
}

/// When to poll motors, at the profile's speed and the line's rate.
#[derive(Clone, Copy)]
pub struct Polling {
    pub char_time: Duration,
    pub counts_per_second: f64,
    /// How many characters a command and a query take.
    pub protocol: &'static dyn Protocol,
}

impl Polling {
    /// The host's line rate and speed, and its controller's byte counts.
    pub fn of(host: &Host) -> Polling {
        Polling {
            char_time: host.timing.char_time,
            counts_per_second: host.timing.counts_per_second,
            protocol: host.protocol,
        }
    }

    fn counts_time(&self, counts: u8) -> Duration {
        Duration::from_secs_f64(f64::from(counts) / self.counts_per_second)
    }

    /// When to write the first query of a motor whose command of `step`
    /// was confirmed by a reply that came at `confirmed`: the motor started
    /// the confirming query's and the reply's characters before that (the
    /// reply's own latency only makes this later, never early), runs its
    /// counts, and the query's last byte arrives [`POLL_MARGIN`] after.
    pub fn first_poll(&self, confirmed: Instant, step: i8) -> Instant {
        let before = self.char_time * (self.protocol.query_chars() + self.protocol.query_tail_chars()) as u32;
        let at = confirmed + self.counts_time(step.unsigned_abs()) + POLL_MARGIN;
        at.checked_sub(before).unwrap_or(confirmed).max(confirmed)
    }

    /// When to ask again a motor that had `remaining` counts to go when a
    /// query written at `asked` reached it: all but one of those counts'
    /// time later (the new query then reaches it as long after the old one
    /// did), at once for the last.
    pub fn next_poll(&self, asked: Instant, remaining: u8) -> Instant {
        asked + self.counts_time(remaining.saturating_sub(1)) + POLL_MARGIN
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(c: char) -> Motor {
        Motor::from_letter(c).unwrap()
    }

    #[test]
    fn the_largest_step_goes_first_and_ties_keep_the_files_order() {
        // A..F: A+30, B-21, C0, D+48, E+40, F-12.
        assert_eq!(order(&[30, -21, 0, 48, 40, -12]), vec![m('D'), m('E'), m('A'), m('B'), m('F')]);
        assert_eq!(order(&[0, 0, 0, -7, 7, 7]), vec![m('F'), m('E'), m('D')]);
        assert!(order(&[0; MOTORS]).is_empty());
    }

    #[test]
    fn a_poll_is_timed_to_reach_the_controller_as_the_motor_is_due_to_finish() {
        let p = Polling {
            char_time: Duration::from_millis(1),
            counts_per_second: 100.0,
            protocol: rhino_drive::controller::ControllerKind::Mark3.protocol(),
        };
        let t = Instant::now();
        // `D+48` CR `D?`, confirmed at t: D started at the carriage return,
        // 3 characters before (`D?` and the reply), runs 480 ms; the next
        // query's 2 characters are written that much before its end.
        assert_eq!(p.first_poll(t, 48), t + Duration::from_millis(480 - 3 - 2) + POLL_MARGIN);
        assert_eq!(p.first_poll(t, -7), t + Duration::from_millis(70 - 3 - 2) + POLL_MARGIN);
        // Never before the confirmation itself.
        assert_eq!(p.first_poll(t, 0), t);
        assert_eq!(p.next_poll(t, 3), t + Duration::from_millis(20) + POLL_MARGIN);
        assert_eq!(p.next_poll(t, 1), t + POLL_MARGIN, "the last count: at once");
    }
}
