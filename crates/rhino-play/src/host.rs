//! The controller as the host drives it, in its own protocol (the seam in
//! `rhino_drive::controller`): a step with its confirming query, a motor's
//! counts to go, the limit switches. Every reply goes through [`Line`], so
//! that it is the answer to the question asked.

use std::time::{Duration, Instant};

use super::line::{Line, LineError, Reply};
use super::log::Log;
use super::mark3::verdict::{Verdict, judge};
use rhino_drive::controller::Protocol;
use rhino_drive::{Controller, Motor, command};

/// How many garbled replies in a row a query may get before the line is
/// given up on. A missing reply is asked for again until the reply limit
/// has passed since the first asking: a reply may be late, not lost.
pub const GARBLED_RETRIES: u32 = 5;

/// The most queries of one question owed at once.
const MAX_OWED: usize = 2;

/// Reads a value out of a reply, in the controller's protocol.
type Decode = fn(&dyn Protocol, &[u8]) -> Option<u8>;

/// A reply's value, and the earliest time it can tell of: a late reply's
/// value is as old as its query.
#[derive(Clone, Copy, Debug)]
pub struct Answer {
    pub value: u8,
    pub asked: Instant,
}

/// The player's checks assume no motor runs faster than this many times
/// the profile's fastest speed (and none slower than its inverse of the
/// slowest).
pub const SPEED_MARGIN: f64 = 2.0;

#[derive(Clone, Copy, Debug)]
pub struct Timing {
    /// One character on the line.
    pub char_time: Duration,
    /// How long to wait for a reply before asking again.
    pub reply_timeout: Duration,
    /// The slowest and the fastest motor's speed (the profile's), counts
    /// a second: what the stall deadline and the verdicts assume.
    pub slowest: f64,
    pub fastest: f64,
    /// The line and the motors as the model of the controller's execution
    /// sees them (the polls are timed by it).
    pub model: rhino_drive::controller::execution::Timing,
}

impl Timing {
    pub fn new(c: &Controller, baud: u32, reply_timeout: Option<Duration>) -> Timing {
        let char_time = Duration::from_secs_f64(c.char_seconds(baud));
        Timing {
            char_time,
            // A reply takes its command's and its own bytes on the wire, and
            // the controller a moment; much later it is late.
            reply_timeout: reply_timeout.unwrap_or(char_time * 12 + Duration::from_millis(30)),
            slowest: c.slowest(),
            fastest: c.fastest(),
            model: rhino_drive::controller::execution::Timing::of(c, baud),
        }
    }

    /// The longest a motor may take for `counts`: at the slowest speed
    /// assumed, and half a second for the line.
    pub fn deadline(&self, counts: u8) -> Duration {
        Duration::from_secs_f64(f64::from(counts) * SPEED_MARGIN / self.slowest) + Duration::from_millis(500)
    }
}

/// What went wrong on the line, for the caller to classify.
#[derive(Debug)]
pub enum HostError {
    Line(LineError),
    /// No valid reply to this many queries of the motor (or of `I`).
    NoReply {
        queries: u32,
    },
}

impl From<LineError> for HostError {
    fn from(e: LineError) -> Self {
        HostError::Line(e)
    }
}

/// What the first reply after a command said of it.
#[derive(Debug)]
pub struct Sent {
    pub verdict: Verdict,
    pub remaining: u8,
    /// When the reply came: a deadline for the move counts from here.
    pub at: Instant,
}

pub struct Host<'a> {
    pub line: Line<'a>,
    pub protocol: &'static dyn Protocol,
    pub timing: Timing,
    pub log: Log,
}

impl Host<'_> {
    /// Asks `query` until a valid reply comes (as `decode` reads it); the
    /// first ask is a new question (owed replies are waited out first)
    /// unless `again`.
    fn ask_until_answered(&mut self, query: &[u8], again: bool, decode: Decode) -> Result<Answer, HostError> {
        let p = self.protocol;
        let (value, asked) = self.ask_value(query, again, |r| decode(p, r))?;
        Ok(Answer { value, asked })
    }

    /// Asks `query` until `decode` reads a value out of a reply (see
    /// [`Host::until_answered`]): the value, and the earliest time it
    /// can tell of.
    pub(crate) fn ask_value<T>(
        &mut self,
        query: &[u8],
        again: bool,
        decode: impl Fn(&[u8]) -> Option<T>,
    ) -> Result<(T, Instant), HostError> {
        let first = self.line.ask(query, again, self.timing.reply_timeout, &mut self.log)?;
        self.until_answered(query, first, decode)
    }

    /// Given the first reply to `query`, asks it again until a valid one
    /// comes: while garbled replies come at most [`GARBLED_RETRIES`] times
    /// in a row, and missing ones until the reply limit has passed.
    fn until_answered<T>(
        &mut self,
        query: &[u8],
        mut reply: Reply,
        decode: impl Fn(&[u8]) -> Option<T>,
    ) -> Result<(T, Instant), HostError> {
        let since = Instant::now();
        let (mut asked, mut garbled) = (1, 0);
        loop {
            match &reply {
                Reply::Got { bytes, asked: at } => match decode(bytes) {
                    Some(value) => return Ok((value, *at)),
                    None => garbled += 1,
                },
                Reply::Silent => garbled = 0,
            }
            if garbled > GARBLED_RETRIES || since.elapsed() > self.line.limit() + self.timing.reply_timeout {
                return Err(HostError::NoReply { queries: asked });
            }
            // The same question: whichever reply comes answers it. A reply
            // that is late, not lost, comes anyway: with one query of it
            // already owed beside the first, wait rather than ask again, so
            // that retries do not pile replies up behind a slow one.
            reply = if self.line.owed() < MAX_OWED {
                self.log.info(format_args!("  {} -> {reply:?}; asking again", String::from_utf8_lossy(query)));
                asked += 1;
                self.line.ask(query, true, self.timing.reply_timeout, &mut self.log)?
            } else {
                self.line.take(self.timing.reply_timeout)?
            };
        }
    }

    /// Queries sent on the line so far.
    pub fn line_queries(&self) -> u64 {
        self.line.queries()
    }

    /// Motor `m`'s counts to go, and the earliest time the answer can
    /// speak of. `again`: the previous question was this motor's, with no
    /// step since.
    pub fn remaining(&mut self, m: Motor, again: bool) -> Result<Answer, HostError> {
        let a = self.ask_until_answered(&self.protocol.query(m), again, |p, r| p.remaining(r))?;
        self.log.detail(format_args!("  {m}? -> {}", a.value));
        Ok(a)
    }

    /// The limit-switch bits (bit set: that switch is not closed).
    pub fn switches(&mut self) -> Result<u8, HostError> {
        let bits = self.ask_until_answered(self.protocol.switch_query(), false, |p, r| p.switches(r))?.value;
        self.log.detail(format_args!("  switches -> {bits:06b}"));
        Ok(bits)
    }

    /// Ends a command the controller may hold half of, without running
    /// it (see `Protocol::cancel_partial`): after the replies owed to an
    /// earlier process are waited out (the strays kept as evidence are
    /// theirs alone), and before anything is asked. Whatever the
    /// controller says to it is waited out and dropped.
    pub fn cancel_partial(&mut self) -> Result<(), HostError> {
        self.line.settle(&mut self.log)?;
        self.log.info(format_args!("  cancel of a half command: {:?}", self.protocol.cancel_partial()));
        self.line.send(self.protocol.cancel_partial())?;
        std::thread::sleep(self.timing.reply_timeout);
        Ok(self.line.settle(&mut self.log)?)
    }

    /// Waits out every reply still owed: before a command, so that its
    /// confirmation is its own.
    pub fn settle(&mut self) -> Result<(), HostError> {
        Ok(self.line.settle(&mut self.log)?)
    }

    /// Sends `step` to motor `m` (which must be idle) with a query of it in
    /// the same write, and judges the first valid reply. Call
    /// [`Host::settle`] first, then announce the command, then this.
    pub fn command(&mut self, m: Motor, step: i8) -> Result<Sent, HostError> {
        self.log.info(format_args!("  {}", command(m, step)));
        let sent_at = Instant::now();
        // Owed replies were waited out before the command was announced.
        let first =
            self.line.ask(&self.protocol.step_and_query(m, step), true, self.timing.reply_timeout, &mut self.log)?;
        let p = self.protocol;
        let remaining = self.until_answered(&p.query(m), first, |r| p.remaining(r))?.0;
        let at = Instant::now();
        // The motor moved, at most, from the write to the reply, at the
        // fastest speed assumed: no wire time is subtracted, so this holds
        // on a line of any speed.
        let moved = (at - sent_at).as_secs_f64() * self.timing.fastest * SPEED_MARGIN;
        let verdict = judge(step.unsigned_abs(), remaining, moved.ceil() as u32);
        self.log.info(format_args!("  {m}? -> {remaining}: {verdict:?}"));
        Ok(Sent { verdict, remaining, at })
    }
}

impl std::fmt::Display for HostError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            HostError::Line(e) => write!(f, "{e}"),
            HostError::NoReply { queries } => write!(f, "no valid reply to {queries} queries"),
        }
    }
}
