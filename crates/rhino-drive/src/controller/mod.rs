//! The controller seam: what differs from one controller to another, for
//! the drive file (the largest step, how a step is written and how long it
//! takes on the line) and for the player (the bytes of a step and of a
//! query, how a reply reads, the probe, the limit switches). One
//! [`ControllerKind`] arm and one module per controller; everything else
//! (the line's framing and character time, the verified reader, the
//! player's journal and verdicts) is shared.

pub mod execution;
mod mark3;
mod mark3_execution;
pub mod mark4;
mod mark4_execution;
mod mark4_line;

use crate::Motor;
pub use crate::profile::ControllerKind;

/// How a controller's replies are delimited on the line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Frame {
    /// One byte a reply (the Mark III's).
    Byte,
    /// A line a reply: decimal digits, then a carriage return (the Mark IV's).
    Line,
}

/// One controller's protocol, as the host speaks it.
pub trait Protocol: Sync {
    /// The controller's name, for messages: `Mark III`.
    fn name(&self) -> &'static str;

    /// The most counts one step of one motor may carry.
    fn largest_step(&self) -> u8;

    /// Why: a note for the profile's diagnostic.
    fn largest_step_why(&self) -> &'static str;

    /// What steps are known to work: the diagnostic's help.
    fn step_advice(&self) -> &'static str;

    /// A relative step of motor `m` as the dumps write it: `F-12`.
    fn step_text(&self, m: Motor, step: i8) -> String;

    /// The bytes of a relative step of `m`, then of a query of the motor's
    /// counts still to go, in one write: its reply confirms the step.
    fn step_and_query(&self, m: Motor, step: i8) -> Vec<u8>;

    /// The bytes of a query of `m`'s counts still to go.
    fn query(&self, m: Motor) -> Vec<u8>;

    /// Characters a step takes on the line, and a query with its reply.
    fn step_chars(&self, step: i8) -> usize;
    fn query_chars(&self) -> usize;

    /// Characters of the query that follow a step's last byte, before the
    /// controller can answer: the least time a motor runs unobserved.
    fn query_tail_chars(&self) -> usize;

    fn frame(&self) -> Frame;

    /// The counts to go that a reply carries; `None` for a reply that is
    /// no valid answer (garbled on the line).
    fn remaining(&self, reply: &[u8]) -> Option<u8>;

    /// The bytes that ask for the limit switches (the probe, too).
    fn switch_query(&self) -> &'static [u8];

    /// Bytes that end a command the controller may hold half of (its
    /// terminator lost on the line, or the host stopped mid-write)
    /// without running it: made malformed, then terminated. Sent before
    /// a resume's probe.
    fn cancel_partial(&self) -> &'static [u8];

    /// The switch bits a reply carries (a set bit: that switch open).
    fn switches(&self, reply: &[u8]) -> Option<u8>;

    /// Motor `m`'s bit in those, if the controller reports its switch.
    fn switch_bit(&self, m: Motor) -> Option<u8>;

    /// The motor the controller itself drives as the gripper, if it has
    /// one of its own (the profile's gripper must then be it).
    fn gripper(&self) -> Option<Motor> {
        None
    }

    /// The farthest from 0 a motor's counts may be, if the controller
    /// bounds its positions (the profile's limits must lie within).
    fn position_limit(&self) -> Option<i32> {
        None
    }

    /// Whether a sample's time depends on where its motors start (its
    /// commands carry absolute positions, of as many digits as they
    /// have): the model is then run over every sample in turn, from the
    /// start counts, not timed once per distinct step.
    fn timed_by_position(&self) -> bool {
        false
    }

    /// Whether a motor done with a sample may start the next while others
    /// finish (a file's ahead bits): the compiler sets none otherwise.
    fn goes_ahead(&self) -> bool {
        true
    }

    /// The commands of one sample whose motors stand at `at` (absolute
    /// counts, A..F), as the dumps write them, in sending order. The
    /// default: each motor's relative step, [`crate::dump::SEND_ORDER`].
    fn sample_text(&self, at: &[i32; crate::MOTORS], steps: &[i8; crate::MOTORS]) -> Vec<String> {
        let _ = at;
        crate::dump::SEND_ORDER
            .iter()
            .filter(|&&m| steps[m] != 0)
            .map(|&m| self.step_text(Motor::ALL[m], steps[m]))
            .collect()
    }

    /// How this controller executes samples as the player drives it: when
    /// each motor starts and stops (see [`execution`]).
    fn executor(&'static self, timing: execution::Timing) -> Box<dyn execution::Executor>;
}

impl ControllerKind {
    /// The protocol of this kind of controller.
    pub fn protocol(self) -> &'static dyn Protocol {
        match self {
            ControllerKind::Mark3 => &mark3::MARK3,
            ControllerKind::Mark4 => &mark4::MARK4,
        }
    }
}
