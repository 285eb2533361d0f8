//! A virtual Mark III controller on a pseudo-terminal, to the letter of
//! the protocol notes: `X±n` CR moves motor X by n counts (n must fit the
//! signed byte, -128..127); `X?` answers one byte, remaining counts + 32;
//! `I` answers the limit-switch byte. A move must carry its sign: a lost
//! `-` is a protocol error, never a move the other way. Motors move concurrently at a set
//! speed; the line rate can be enforced. Faults can be injected for tests.
//!
//! Counts are read as an encoder reads them: a count is done only once
//! travelled in full, so the remaining count is `ceil(|target - pos| - 1e-9)`.
//! A motor's limit switch sits at a nonzero count S and is closed from
//! there on, away from the reference (`p <= S` for S < 0, `p >= S` for
//! S > 0); in the `I` byte bit0 is motor C .. bit5 H, set while that switch
//! is not closed. By default C, D, E and F have one at -50.
//! Entry: [`run`].

mod motor;
mod protocol;

use std::io::{Read, Write};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

pub use motor::{Motor, limit_bits};
pub use protocol::{Event, Parser};

/// Motors A..H.
pub const MOTORS: usize = 8;
pub const LETTERS: [char; MOTORS] = ['A', 'B', 'C', 'D', 'E', 'F', 'G', 'H'];

/// Where the limit switches are without other word: C, D, E and F at -50
/// counts, matching the XR-2 profile; A, B (no bit in `I`), G and H none.
pub const DEFAULT_SWITCHES: [Option<i64>; MOTORS] =
    [None, None, Some(-50), Some(-50), Some(-50), Some(-50), None, None];

#[derive(Clone, Debug, Default)]
pub struct Faults {
    /// 1-based indices of received bytes to drop, as a noisy line would.
    pub drop_bytes: Vec<u64>,
    /// Motor index and the count at which it stalls: it stops there and its
    /// remaining count never reaches 0.
    pub stall: Vec<(usize, i64)>,
    /// Every Nth reply is a garbage byte instead (a control character).
    pub garbage_every: Option<u64>,
    /// After this many received bytes, hang up at the next answered query.
    pub hangup_after: Option<u64>,
}

#[derive(Clone, Debug)]
pub struct Config {
    /// Counts a second, every motor.
    pub speed: f64,
    /// Enforce this line rate (bits a second, 11 bits a character: 7E2).
    pub line_rate: Option<u32>,
    /// Absolute counts at power-on.
    pub start: [i64; MOTORS],
    /// Each motor's limit switch (see the module doc); A and B are ignored.
    pub switches: [Option<i64>; MOTORS],
    pub faults: Faults,
}

impl Default for Config {
    fn default() -> Config {
        Config {
            speed: 150.0,
            line_rate: None,
            start: [0; MOTORS],
            switches: DEFAULT_SWITCHES,
            faults: Faults::default(),
        }
    }
}

/// Paces bytes at the line rate: each direction of the line is busy for one
/// character time per byte.
struct Wire {
    char_time: Option<Duration>,
    free_at: Instant,
}

impl Wire {
    fn pass(&mut self) {
        let Some(t) = self.char_time else { return };
        let now = Instant::now();
        self.free_at = self.free_at.max(now) + t;
        if self.free_at > now {
            std::thread::sleep(self.free_at - now);
        }
    }
}

/// What happened, for the caller to print.
pub struct Report {
    pub final_counts: [i64; MOTORS],
}

/// The controller's state between bytes.
struct Controller<'a> {
    config: &'a Config,
    motors: Vec<Motor>,
    last: Instant,
    tx: Wire,
    received: u64,
    replies: u64,
    hung_up: bool,
}

impl Controller<'_> {
    /// Moves every motor on by the time since the last tick.
    fn tick(&mut self) {
        let now = Instant::now();
        let counts = self.config.speed * now.duration_since(self.last).as_secs_f64();
        self.last = now;
        for m in self.motors.iter_mut() {
            m.advance(counts);
        }
    }

    fn reply(&mut self, port: &mut dyn Port, byte: u8) {
        self.tx.pass();
        port.write_byte(byte);
    }

    fn event(&mut self, event: Event, port: &mut dyn Port, log: &mut dyn Write) {
        match event {
            Event::Move { motor, counts } if !(-128..=127).contains(&counts) => {
                let _ =
                    writeln!(log, "# protocol error: {}{counts:+} does not fit a signed byte; ignored", LETTERS[motor]);
            }
            Event::Move { motor, counts } => {
                self.motors[motor].target += counts;
                let _ = writeln!(log, "{}{counts:+}", LETTERS[motor]);
            }
            Event::Query { motor } => {
                self.replies += 1;
                let garbage = self.config.faults.garbage_every.is_some_and(|n| n > 0 && self.replies.is_multiple_of(n));
                let byte = if garbage { 0x15 } else { 32 + self.motors[motor].remaining().min(95) as u8 };
                self.reply(port, byte);
                if self.config.faults.hangup_after.is_some_and(|n| self.received >= n) {
                    let _ = writeln!(log, "# hung up after {} bytes", self.received);
                    port.hang_up();
                    self.hung_up = true;
                }
            }
            Event::Limits => {
                let bits = limit_bits(&self.motors);
                self.reply(port, 32 + bits);
            }
            Event::Error(msg) => {
                let _ = writeln!(log, "# protocol error: {msg}");
            }
        }
    }
}

/// Serves the controller on `port` until `stop` is set. `log` gets each
/// executed move command and each protocol error, one a line.
pub fn run(config: &Config, mut port: Box<dyn Port>, stop: Arc<AtomicBool>, log: &mut dyn Write) -> Report {
    let stall_at = |i: usize| config.faults.stall.iter().find(|(m, _)| *m == i).map(|(_, c)| *c);
    let char_time = config.line_rate.map(|baud| Duration::from_secs_f64(11.0 / f64::from(baud)));
    let mut c = Controller {
        config,
        motors: (0..MOTORS)
            .map(|i| Motor { stall_at: stall_at(i), switch_at: config.switches[i], ..Motor::at(config.start[i]) })
            .collect(),
        last: Instant::now(),
        tx: Wire { char_time, free_at: Instant::now() },
        received: 0,
        replies: 0,
        hung_up: false,
    };
    let mut rx = Wire { char_time, free_at: Instant::now() };
    let mut parser = Parser::default();
    let mut buf = [0u8; 64];
    while !stop.load(Ordering::SeqCst) {
        if c.hung_up {
            std::thread::sleep(Duration::from_millis(5));
            c.tick();
            continue;
        }
        let n = port.read_some(&mut buf);
        for &byte in &buf[..n] {
            c.received += 1;
            rx.pass();
            if config.faults.drop_bytes.contains(&c.received) {
                let _ = writeln!(log, "# dropped received byte {} ({:?})", c.received, byte as char);
                continue;
            }
            c.tick();
            for event in parser.feed(byte) {
                c.event(event, port.as_mut(), log);
            }
            if c.hung_up {
                break;
            }
        }
        c.tick();
    }
    // Moves under way finish: the counts are where the motors come to rest.
    for m in c.motors.iter_mut() {
        m.advance(f64::INFINITY);
    }
    Report { final_counts: std::array::from_fn(|i| c.motors[i].encoder()) }
}

/// The controller's side of the line.
pub trait Port {
    /// Reads what has arrived, waiting a little; 0 when nothing did.
    fn read_some(&mut self, buf: &mut [u8]) -> usize;
    fn write_byte(&mut self, byte: u8);
    /// Drops the line: the host sees a hang-up.
    fn hang_up(&mut self);
}

/// The master side of a pseudo-terminal pair. The slave is kept open too,
/// so that the line stays up between the host's opens and closes.
pub struct PtyPort {
    pub master: Option<serialport::TTYPort>,
    pub slave: Option<serialport::TTYPort>,
}

impl Port for PtyPort {
    fn read_some(&mut self, buf: &mut [u8]) -> usize {
        let Some(m) = self.master.as_mut() else { return 0 };
        // A timeout is "nothing arrived"; so is any other read failure,
        // which the host notices by the missing replies.
        m.read(buf).unwrap_or_default()
    }

    fn write_byte(&mut self, byte: u8) {
        if let Some(m) = self.master.as_mut() {
            let _ = m.write_all(&[byte]);
        }
    }

    fn hang_up(&mut self) {
        self.master = None;
        self.slave = None;
    }
}

pub fn counts_line(counts: &[i64; MOTORS]) -> String {
    let parts: Vec<String> = (0..MOTORS).map(|i| format!("{}{}", LETTERS[i], counts[i])).collect();
    format!("final {}", parts.join(" "))
}
