//! The Mark IV, as its host command set gives it (DRIVE_FORMAT.md, "The
//! Mark IV"): two letters, arguments after commas, a carriage return;
//! positions are absolute encoder counts, -32767..32767. A sample is
//! `PD,m,n` for each joint motor it moves (its destination, absolute),
//! each read back by `PW,m`, then one `MC`: the motors start together and
//! end together, a coordinated move. The gripper (port A in XR-3 mode) is
//! not positioned: `GC` closes it, `GO` opens it. `SA` answers the motors
//! still moving as a bitmask, bit 0 motor A, in decimal and a carriage
//! return, as every reply is.

use super::execution::{Executor, Timing};
use super::mark4_execution::Mark4Executor;
use super::{Frame, Protocol};
use crate::{MOTORS, Motor};

pub struct Mark4;

pub static MARK4: Mark4 = Mark4;

pub use super::mark4_line::{
    GRIPPER, GRIPPER_READBACK_CHARS, PD_CHARS, POSITION_LIMIT, READBACK_CHARS, START_CHARS, STATUS_CHARS,
};

/// Motor `m`'s destination `at`, absolute: `PD,F,-120`.
pub fn destination(m: Motor, at: i32) -> String {
    format!("PD,{},{at}", m.letter())
}

/// The gripper command a step of it sends: closing (counts up from open)
/// `GC`, opening `GO`.
pub fn gripper_command(step: i8) -> &'static str {
    if step > 0 { "GC" } else { "GO" }
}

/// A decimal number, then a carriage return: the controller's every reply
/// (`None` for anything else: a reply garbled or cut short on the line).
pub fn number(reply: &[u8]) -> Option<i64> {
    let text = std::str::from_utf8(reply.strip_suffix(b"\r")?).ok()?;
    let digits = text.strip_prefix('-').unwrap_or(text);
    if digits.is_empty() || digits.len() > 10 || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    text.parse().ok()
}

impl Protocol for Mark4 {
    fn name(&self) -> &'static str {
        "Mark IV"
    }

    fn largest_step(&self) -> u8 {
        // Its positions reach 32767; a drive file's step is a signed byte.
        127
    }

    fn largest_step_why(&self) -> &'static str {
        "a drive file's step is a signed byte; the Mark IV's positions themselves reach 32767"
    }

    fn step_advice(&self) -> &'static str {
        "a step is one sample's coordinated move: smaller steps follow a MOVES line closer"
    }

    fn step_text(&self, m: Motor, step: i8) -> String {
        // One motor's step alone, as a relative destination (what a dump
        // of a sample writes is `sample_text`'s absolute ones).
        format!("PR,{},{step}", m.letter())
    }

    fn step_and_query(&self, m: Motor, step: i8) -> Vec<u8> {
        // The step, the motor started alone (`MS`), the motors moving.
        format!("{}\rMS,{}\rSA\r", self.step_text(m, step), m.letter()).into_bytes()
    }

    fn query(&self, _m: Motor) -> Vec<u8> {
        b"SA\r".to_vec()
    }

    fn step_chars(&self, _step: i8) -> usize {
        // A destination is absolute: its length is its position's, which a
        // step alone does not say; the longest.
        PD_CHARS
    }

    fn query_chars(&self) -> usize {
        STATUS_CHARS
    }

    fn query_tail_chars(&self) -> usize {
        // `SA` CR: the controller answers once the carriage return is in.
        3
    }

    fn frame(&self) -> Frame {
        Frame::Line
    }

    fn remaining(&self, reply: &[u8]) -> Option<u8> {
        // `SA`'s motors still moving, A..H: a byte, 0 when all are done
        // (no count to go: the Mark IV does not report one).
        number(reply).and_then(|n| u8::try_from(n).ok())
    }

    fn switch_query(&self) -> &'static [u8] {
        b"RL\r"
    }

    /// CAN, then CR: the peer's tokenizer refuses any byte outside its
    /// tokens (`gpcore/shell.c`, "Other characters: error"), so a held
    /// `PD,D,12` becomes an error, which it answers with nothing.
    fn cancel_partial(&self) -> &'static [u8] {
        b"\x18\r"
    }

    fn switches(&self, reply: &[u8]) -> Option<u8> {
        number(reply).and_then(|n| u8::try_from(n).ok())
    }

    fn switch_bit(&self, m: Motor) -> Option<u8> {
        // `RL`: bit 0 motor A … bit 7 motor H, set while the switch is open.
        Some(1 << m.index())
    }

    fn gripper(&self) -> Option<Motor> {
        Some(GRIPPER)
    }

    fn position_limit(&self) -> Option<i32> {
        Some(POSITION_LIMIT)
    }

    fn timed_by_position(&self) -> bool {
        true
    }

    fn goes_ahead(&self) -> bool {
        // A destination is refused while a motor moves.
        false
    }

    fn sample_text(&self, at: &[i32; MOTORS], steps: &[i8; MOTORS]) -> Vec<String> {
        let mut out: Vec<String> = crate::dump::SEND_ORDER
            .iter()
            .map(|&i| Motor::ALL[i])
            .filter(|&m| m != GRIPPER && steps[m.index()] != 0)
            .map(|m| destination(m, at[m.index()] + i32::from(steps[m.index()])))
            .collect();
        if !out.is_empty() {
            out.push("MC".into());
        }
        let grip = steps[GRIPPER.index()];
        if grip != 0 {
            out.push(gripper_command(grip).into());
        }
        out
    }

    fn executor(&'static self, timing: Timing) -> Box<dyn Executor> {
        Box::new(Mark4Executor::new(timing))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motor(c: char) -> Motor {
        Motor::from_letter(c).unwrap()
    }

    #[test]
    fn a_sample_is_its_destinations_then_one_coordinated_move() {
        // A..F at A0 B5 C0 D-3 E100 F-7, stepping F-12 E+40 D+48 B-21.
        let at = [0, 5, 0, -3, 100, -7];
        let text = MARK4.sample_text(&at, &[0, -21, 0, 48, 40, -12]);
        assert_eq!(text, ["PD,F,-19", "PD,E,140", "PD,D,45", "PD,B,-16", "MC"]);
        assert_eq!(MARK4.sample_text(&at, &[30, 0, 0, 0, 0, 0]), ["GC"]);
        assert_eq!(MARK4.sample_text(&at, &[-30, 0, 0, 0, 0, 0]), ["GO"]);
        assert!(MARK4.sample_text(&at, &[0; MOTORS]).is_empty());
    }

    #[test]
    fn replies_are_a_decimal_number_and_a_carriage_return() {
        assert_eq!(MARK4.remaining(b"0\r"), Some(0));
        assert_eq!(MARK4.remaining(b"40\r"), Some(40));
        assert_eq!(MARK4.remaining(b"40"), None);
        assert_eq!(MARK4.remaining(b"4a\r"), None);
        assert_eq!(MARK4.remaining(b"\r"), None);
        assert_eq!(MARK4.remaining(b"300\r"), None);
        assert_eq!(number(b"-32767\r"), Some(-32767));
        assert_eq!(MARK4.switches(b"255\r"), Some(255));
        assert_eq!(MARK4.query(motor('E')), b"SA\r");
        assert_eq!(MARK4.step_and_query(motor('E'), -7), b"PR,E,-7\rMS,E\rSA\r");
        assert_eq!(MARK4.switch_query(), b"RL\r");
        assert_eq!((MARK4.switch_bit(motor('A')), MARK4.switch_bit(motor('F'))), (Some(1), Some(32)));
    }

    #[test]
    fn the_longest_destination_is_as_long_as_counted() {
        assert_eq!(destination(motor('F'), -POSITION_LIMIT).len() + 1, PD_CHARS);
        assert_eq!(format!("PW,F\r-{POSITION_LIMIT}\r").len(), READBACK_CHARS);
    }
}
