//! The serial line in both directions, with its timing: each direction
//! carries one character at a time, each taking one character time when a
//! line rate is set. Nothing here sleeps: the controller's loop asks what
//! is due and waits for the earliest time either side names.

use std::collections::VecDeque;
use std::time::{Duration, Instant};

/// One character time at `baud` (11 bits a character: 7E2).
pub fn char_time(baud: u32) -> Duration {
    Duration::from_secs_f64(11.0 / f64::from(baud.max(1)))
}

/// The receiving side: bytes the host wrote, each arriving one character
/// time after the one before it.
#[derive(Debug)]
pub struct Rx {
    char_time: Option<Duration>,
    last: Option<Instant>,
    bytes: VecDeque<(Instant, u8)>,
}

impl Rx {
    pub fn new(char_time: Option<Duration>) -> Rx {
        Rx { char_time, last: None, bytes: VecDeque::new() }
    }

    /// Bytes read from the port at `now`; they arrive in turn from then on.
    pub fn push(&mut self, now: Instant, bytes: &[u8]) {
        for &b in bytes {
            let at = match self.char_time {
                Some(t) => self.last.map_or(now, |last| last.max(now)) + t,
                None => now,
            };
            self.last = Some(at);
            self.bytes.push_back((at, b));
        }
    }

    /// The next byte, with the time it arrived, once it has by `now`.
    pub fn arrived(&mut self, now: Instant) -> Option<(Instant, u8)> {
        if self.bytes.front().is_some_and(|(at, _)| *at <= now) { self.bytes.pop_front() } else { None }
    }

    pub fn next_arrival(&self) -> Option<Instant> {
        self.bytes.front().map(|(at, _)| *at)
    }

    /// Forgets what has not arrived yet (the line went down).
    pub fn clear(&mut self) {
        self.bytes.clear();
    }
}

/// The sending side: a FIFO of reply bytes with the time each is fully on
/// the wire. A reply held back delays every reply behind it: a serial line
/// never reorders.
#[derive(Debug)]
pub struct Tx {
    char_time: Duration,
    /// When the last queued byte is fully sent.
    last: Option<Instant>,
    queue: VecDeque<(Instant, u8)>,
}

impl Tx {
    pub fn new(char_time: Option<Duration>) -> Tx {
        Tx { char_time: char_time.unwrap_or_default(), last: None, queue: VecDeque::new() }
    }

    /// Queues `byte`, ready at `at` but held back `hold` more: it starts
    /// once it is ready and the line is free, and is fully sent one
    /// character time later. Returns that time.
    pub fn send(&mut self, at: Instant, hold: Duration, byte: u8) -> Instant {
        let start = self.last.map_or(at, |last| last.max(at)) + hold;
        let done = start + self.char_time;
        self.last = Some(done);
        self.queue.push_back((done, byte));
        done
    }

    /// The next byte once it is fully sent by `now`, in order.
    pub fn due(&mut self, now: Instant) -> Option<u8> {
        if self.queue.front().is_some_and(|(done, _)| *done <= now) {
            self.queue.pop_front().map(|(_, b)| b)
        } else {
            None
        }
    }

    pub fn next_due(&self) -> Option<Instant> {
        self.queue.front().map(|(done, _)| *done)
    }

    pub fn is_empty(&self) -> bool {
        self.queue.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MS: Duration = Duration::from_millis(1);

    #[test]
    fn replies_leave_in_order_one_character_time_each() {
        let t0 = Instant::now();
        let mut tx = Tx::new(Some(char_time(9600)));
        let c = char_time(9600);
        assert_eq!(tx.send(t0, Duration::ZERO, b'a'), t0 + c);
        assert_eq!(tx.send(t0, Duration::ZERO, b'b'), t0 + 2 * c, "queued behind the first");
        assert_eq!(tx.due(t0 + c / 2), None);
        assert_eq!(tx.due(t0 + c), Some(b'a'));
        assert_eq!(tx.due(t0 + c), None);
        assert_eq!(tx.due(t0 + 2 * c), Some(b'b'));
        assert!(tx.is_empty());
        // An idle line sends at once.
        assert_eq!(tx.send(t0 + 100 * MS, Duration::ZERO, b'c'), t0 + 100 * MS + c);
    }

    #[test]
    fn a_late_reply_holds_back_the_ones_after_it() {
        let t0 = Instant::now();
        let mut tx = Tx::new(None);
        tx.send(t0, Duration::ZERO, 1);
        tx.send(t0 + MS, 100 * MS, 2);
        tx.send(t0 + 2 * MS, Duration::ZERO, 3);
        assert_eq!(tx.due(t0 + 2 * MS), Some(1));
        assert_eq!(tx.due(t0 + 50 * MS), None, "2 is held, and 3 waits behind it");
        assert_eq!(tx.next_due(), Some(t0 + 101 * MS));
        assert_eq!(tx.due(t0 + 101 * MS), Some(2));
        assert_eq!(tx.due(t0 + 101 * MS), Some(3));
        assert_eq!(tx.due(t0 + 500 * MS), None);
    }

    #[test]
    fn received_bytes_arrive_one_character_time_apart() {
        let t0 = Instant::now();
        let c = char_time(9600);
        let mut rx = Rx::new(Some(c));
        rx.push(t0, b"F?");
        assert_eq!(rx.arrived(t0), None);
        assert_eq!(rx.arrived(t0 + c), Some((t0 + c, b'F')));
        assert_eq!(rx.next_arrival(), Some(t0 + 2 * c));
        assert_eq!(rx.arrived(t0 + 5 * c), Some((t0 + 2 * c, b'?')));
        let mut free = Rx::new(None);
        free.push(t0, b"I");
        assert_eq!(free.arrived(t0), Some((t0, b'I')));
    }
}
