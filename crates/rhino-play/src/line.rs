//! Replies matched to questions. A Mark III reply is one bare byte: it
//! says nothing of the query it answers. So every query is counted, and a
//! reply that did not come in time is owed until it comes or can no longer
//! come: a new *question* (a query whose answer would mean something else,
//! such as another motor's count, or the same motor's after a new command)
//! is asked only once nothing is owed. Asking the same question again is
//! safe while replies are owed: whichever reply comes answers it.
//!
//! Two assumptions, stated in the README: a reply comes within the reply
//! limit of its query or never, and the line loses or garbles bytes but
//! does not invent them.

use std::collections::VecDeque;
use std::io;
use std::time::{Duration, Instant};

use super::link::{Link, SendError};
use super::log::Log;
use rhino_drive::controller::Frame;

pub struct Line<'a> {
    link: &'a mut dyn Link,
    /// The longest a reply may take; later than this, it never comes.
    limit: Duration,
    /// When each query whose reply has not come was sent, oldest first:
    /// replies come in order, so the next one answers the oldest (or, if
    /// that one's reply was lost, a later one).
    owed: VecDeque<Instant>,
    /// Replies to an earlier process's queries may still come.
    inherited: bool,
    /// Bytes that came while those were waited out, before this process
    /// asked anything: they answer no question of this run.
    strays: Vec<u8>,
    /// Queries sent in all.
    queries: u64,
    last_query: Instant,
    /// How a reply is delimited: a byte, or a line ending in CR.
    frame: Frame,
}

/// What one query brought back: a reply, framed as the controller frames
/// them (for the Mark III, one byte), or nothing within the wait. A reply
/// tells of the controller no earlier than `asked`: when the oldest query
/// it can answer was sent.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Reply {
    Got { bytes: Vec<u8>, asked: Instant },
    Silent,
}

impl<'a> Line<'a> {
    /// A line on which replies to earlier queries, from an earlier process,
    /// may still be under way, how many not known: the first question
    /// waits out the whole reply limit.
    pub fn new(link: &'a mut dyn Link, limit: Duration) -> Self {
        Line {
            link,
            limit,
            owed: VecDeque::new(),
            inherited: true,
            strays: Vec::new(),
            queries: 0,
            last_query: Instant::now(),
            frame: Frame::Byte,
        }
    }

    /// Replies framed as `frame` says (one byte a reply unless told).
    pub fn framed(mut self, frame: Frame) -> Self {
        self.frame = frame;
        self
    }

    /// The line is known to owe nothing: this process settled it last (a
    /// teach pendant's next operation on a port it keeps open).
    pub fn nothing_owed(&mut self) {
        self.inherited = false;
    }

    /// Sends `bytes` (ending in one query) and waits up to `wait` for a
    /// reply. With `again`, this asks the question of the previous call
    /// once more, and a late reply to that one answers this one too;
    /// otherwise every owed reply is waited out first.
    pub fn ask(&mut self, bytes: &[u8], again: bool, wait: Duration, log: &mut Log) -> Result<Reply, LineError> {
        if !again {
            self.settle(log)?;
        }
        self.link.send(bytes).map_err(LineError::Send)?;
        self.last_query = Instant::now();
        self.owed.push_back(self.last_query);
        self.queries += 1;
        self.take(wait)
    }

    /// Waits up to `wait` for one more reply to what has been asked.
    pub fn take(&mut self, wait: Duration) -> Result<Reply, LineError> {
        match self.reply(wait)? {
            None => Ok(Reply::Silent),
            Some(bytes) => {
                let asked = self.owed.pop_front().unwrap_or(self.last_query);
                Ok(Reply::Got { bytes, asked })
            }
        }
    }

    /// One reply as the controller frames it, its first byte within
    /// `wait`: a byte; or a line, up to its CR, each byte within `wait` of
    /// the one before (a reply cut short comes without its CR, and
    /// decodes as garbled).
    fn reply(&mut self, wait: Duration) -> Result<Option<Vec<u8>>, LineError> {
        let Some(first) = self.link.recv(wait).map_err(LineError::Recv)? else { return Ok(None) };
        let mut bytes = vec![first];
        if self.frame == Frame::Line {
            while bytes.last() != Some(&b'\r') && bytes.len() < MAX_LINE {
                match self.link.recv(wait).map_err(LineError::Recv)? {
                    Some(b) => bytes.push(b),
                    None => break,
                }
            }
        }
        Ok(Some(bytes))
    }

    /// Waits until no reply is owed: each owed one has come (and is
    /// dropped), or the limit since the last query has passed.
    pub fn settle(&mut self, log: &mut Log) -> Result<(), LineError> {
        while self.inherited || !self.owed.is_empty() {
            let left = (self.last_query + self.limit).saturating_duration_since(Instant::now());
            if left.is_zero() {
                break;
            }
            match self.reply(left)? {
                Some(bytes) if self.owed.is_empty() => {
                    log.info(format_args!("  {} came before any question of this run: kept as evidence", hex(&bytes)));
                    self.strays.extend(bytes);
                }
                Some(bytes) => {
                    self.owed.pop_front();
                    log.detail(format_args!("  late reply {} dropped", hex(&bytes)));
                }
                None => break,
            }
        }
        self.owed.clear();
        self.inherited = false;
        // A byte that arrived unasked cannot answer anything.
        self.link.discard_input();
        Ok(())
    }

    /// The bytes that came before this process asked anything, while the
    /// replies to an earlier process's queries were waited out: a reply
    /// to one of those (to a command the earlier process was killed
    /// sending, perhaps), or noise; in either case no answer of this run.
    pub fn strays(&self) -> &[u8] {
        &self.strays
    }

    /// Replies owed: queries whose reply has not come.
    pub fn owed(&self) -> usize {
        self.owed.len()
    }

    /// Queries sent so far.
    pub fn queries(&self) -> u64 {
        self.queries
    }

    /// The longest a reply may take.
    pub fn limit(&self) -> Duration {
        self.limit
    }

    /// Sends bytes that ask nothing (a move command on its own).
    pub fn send(&mut self, bytes: &[u8]) -> Result<(), LineError> {
        self.link.send(bytes).map_err(LineError::Send)
    }
}

/// The longest line a reply may be: longer, it is cut there (garbled).
const MAX_LINE: usize = 16;

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("0x{b:02x}")).collect::<Vec<_>>().join(" ")
}

#[derive(Debug)]
pub enum LineError {
    Send(SendError),
    Recv(io::Error),
}

impl LineError {
    /// Bytes of the failed write that the port took: 0 for a read error
    /// or a write that took none (nothing of it reached the line).
    pub fn accepted(&self) -> usize {
        match self {
            LineError::Send(e) => e.accepted,
            LineError::Recv(_) => 0,
        }
    }

    /// Whether a command sent in the same write may have reached the line.
    pub fn may_have_sent(&self) -> bool {
        match self {
            LineError::Send(e) => e.accepted > 0,
            LineError::Recv(_) => true,
        }
    }
}

impl std::fmt::Display for LineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LineError::Send(e) => write!(f, "{}", e.error),
            LineError::Recv(e) => write!(f, "{e}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::VecDeque;

    /// A scripted line: each query gets the reply the script says, after
    /// the delay it says; time is real but short.
    struct Scripted {
        replies: VecDeque<(u8, Duration)>,
        in_flight: VecDeque<(u8, Instant)>,
    }

    impl Link for Scripted {
        fn send(&mut self, _: &[u8]) -> Result<(), SendError> {
            if let Some((b, d)) = self.replies.pop_front() {
                let at = self.in_flight.back().map_or(Instant::now() + d, |(_, t)| (*t).max(Instant::now() + d));
                self.in_flight.push_back((b, at));
            }
            Ok(())
        }
        fn recv(&mut self, timeout: Duration) -> io::Result<Option<u8>> {
            let deadline = Instant::now() + timeout;
            match self.in_flight.front() {
                Some(&(b, at)) if at <= deadline => {
                    std::thread::sleep(at.saturating_duration_since(Instant::now()));
                    self.in_flight.pop_front();
                    Ok(Some(b))
                }
                _ => {
                    std::thread::sleep(timeout);
                    Ok(None)
                }
            }
        }
        fn discard_input(&mut self) {
            let now = Instant::now();
            self.in_flight.retain(|(_, at)| *at > now);
        }
    }

    #[test]
    fn a_byte_before_the_first_question_is_kept_as_evidence_not_taken_as_an_answer() {
        let ms = Duration::from_millis;
        // A reply to an earlier process's query, 20 ms into the wait; then
        // this run's `I` is answered 0x3f.
        let mut link = Scripted {
            replies: VecDeque::from([(0x3f, ms(0))]),
            in_flight: VecDeque::from([(0x50, Instant::now() + ms(20))]),
        };
        let mut log = Log::silent();
        let mut line = Line::new(&mut link, ms(100));
        match line.ask(b"I", false, ms(50), &mut log).unwrap() {
            Reply::Got { bytes, .. } => assert_eq!(bytes, vec![0x3f]),
            other => panic!("{other:?}"),
        }
        assert_eq!(line.strays(), [0x50]);
    }

    #[test]
    fn a_late_reply_never_answers_the_next_question() {
        let ms = Duration::from_millis;
        // Motor F's query is answered 0 (done) but late; the retry is
        // answered 0 at once; then motor E's query is answered 40.
        let mut link =
            Scripted { replies: VecDeque::from([(32, ms(60)), (32, ms(0)), (72, ms(0))]), in_flight: VecDeque::new() };
        let mut log = Log::silent();
        let mut line = Line {
            link: &mut link,
            limit: ms(200),
            owed: VecDeque::new(),
            inherited: false,
            strays: Vec::new(),
            queries: 0,
            last_query: Instant::now(),
            frame: Frame::Byte,
        };
        let bytes = |r: Reply| match r {
            Reply::Got { bytes, .. } => bytes,
            Reply::Silent => vec![],
        };
        let first = Instant::now();
        assert_eq!(line.ask(b"F?", false, ms(20), &mut log).unwrap(), Reply::Silent);
        // The late reply answers the retry, and says it was asked first.
        match line.ask(b"F?", true, ms(100), &mut log).unwrap() {
            Reply::Got { bytes, asked } => assert!(bytes == vec![32] && asked < first + ms(10)),
            other => panic!("{other:?}"),
        }
        // The retry's own 0 is still owed: E's question waits it out and
        // gets E's answer, not F's.
        assert_eq!(bytes(line.ask(b"E?", false, ms(100), &mut log).unwrap()), vec![72]);
    }
}
