//! The Mark III, to the letter of the protocol notes: `X±n` CR moves motor
//! X by n counts (a signed byte); `X?` answers one byte, counts to go +
//! 32; `I` answers one byte, 32 + the switch bits of motors C..H (bit set:
//! the switch is not closed). A printable reply byte carries at most 95.

use super::execution::{Executor, Timing};
use super::mark3_execution::Mark3Executor;
use super::{Frame, Protocol};
use crate::Motor;

pub struct Mark3;

pub static MARK3: Mark3 = Mark3;

/// Decimal digits of a count of at most 95.
fn digits(step: i8) -> usize {
    if step.unsigned_abs() < 10 { 1 } else { 2 }
}

impl Protocol for Mark3 {
    fn name(&self) -> &'static str {
        "Mark III"
    }

    fn largest_step(&self) -> u8 {
        95
    }

    fn largest_step_why(&self) -> &'static str {
        "the controller answers a query with one printable byte, remaining counts + 32: at most 95 counts"
    }

    fn step_advice(&self) -> &'static str {
        "the drivers known to work use 5 to 50"
    }

    fn step_text(&self, m: Motor, step: i8) -> String {
        format!("{}{step:+}", m.letter())
    }

    fn step_and_query(&self, m: Motor, step: i8) -> Vec<u8> {
        format!("{}\r{}?", self.step_text(m, step), m.letter()).into_bytes()
    }

    fn query(&self, m: Motor) -> Vec<u8> {
        vec![m.letter() as u8, b'?']
    }

    fn step_chars(&self, step: i8) -> usize {
        // Letter, sign, digits, carriage return.
        3 + digits(step)
    }

    fn query_chars(&self) -> usize {
        // `X?`, then the one-byte reply.
        3
    }

    fn query_tail_chars(&self) -> usize {
        2
    }

    fn frame(&self) -> Frame {
        Frame::Byte
    }

    fn remaining(&self, reply: &[u8]) -> Option<u8> {
        match reply {
            [b @ 32..=127] => Some(b - 32),
            _ => None,
        }
    }

    fn switch_query(&self) -> &'static [u8] {
        b"I"
    }

    /// CAN, then CR. A bare CR would run a held `D+4` (of a `D+48` cut
    /// short); CAN is no byte of any command, so what is held before it
    /// is malformed whatever its state, and the CR ends it.
    fn cancel_partial(&self) -> &'static [u8] {
        b"\x18\r"
    }

    fn switches(&self, reply: &[u8]) -> Option<u8> {
        match reply {
            [b @ 32..=95] => Some(b - 32),
            _ => None,
        }
    }

    fn switch_bit(&self, m: Motor) -> Option<u8> {
        // C is bit 0, D bit 1, … H bit 5; A and B have none.
        m.index().checked_sub(2).map(|b| 1 << b)
    }

    fn executor(&'static self, timing: Timing) -> Box<dyn Executor> {
        Box::new(Mark3Executor::new(self, timing))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motor(c: char) -> Motor {
        Motor::from_letter(c).unwrap()
    }

    #[test]
    fn bytes_as_the_protocol_notes_give_them() {
        assert_eq!(MARK3.step_and_query(motor('F'), -12), b"F-12\rF?");
        assert_eq!(MARK3.step_text(motor('E'), 40), "E+40");
        assert_eq!(MARK3.step_chars(-12), 5);
        assert_eq!(MARK3.step_chars(7), 4);
        assert_eq!(MARK3.remaining(b"*"), Some(10));
        assert_eq!(MARK3.remaining(&[0x15]), None);
        assert_eq!(MARK3.switches(&[32 + 0b100]), Some(0b100));
    }

    #[test]
    fn switch_bits_follow_the_protocol_notes() {
        let bit = |c| MARK3.switch_bit(motor(c));
        assert_eq!((bit('A'), bit('B')), (None, None));
        assert_eq!((bit('C'), bit('D'), bit('E'), bit('F'), bit('H')), (Some(1), Some(2), Some(4), Some(8), Some(32)));
    }
}
