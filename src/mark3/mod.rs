//! A virtual Mark III controller on a pseudo-terminal, to the letter of
//! the protocol notes: `X±n` CR moves motor X by n counts (n must fit the
//! signed byte, -128..127); `X?` answers one byte, remaining counts + 32;
//! `I` answers the limit-switch byte. A move must carry its sign: a lost
//! `-` is a protocol error, never a move the other way. Motors move concurrently at a set
//! speed; the line rate can be enforced. Faults can be injected for tests.
//! Entry: [`run`].

mod protocol;

use std::io::{Read, Write};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

pub use protocol::{Event, Parser};

/// Motors A..H.
pub const MOTORS: usize = 8;
pub const LETTERS: [char; MOTORS] = ['A', 'B', 'C', 'D', 'E', 'F', 'G', 'H'];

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
    pub faults: Faults,
}

struct Motor {
    pos: f64,
    target: i64,
    stall_at: Option<i64>,
}

impl Motor {
    fn remaining(&self) -> i64 {
        (self.target - self.pos.round() as i64).abs()
    }

    /// Moves up to `counts` toward the target, but never past a stall
    /// point that lies on the way (a target exactly at it is reached).
    fn advance(&mut self, counts: f64) {
        let mut goal = self.target as f64;
        if let Some(s) = self.stall_at.map(|s| s as f64)
            && (s - self.pos) * (goal - s) >= 0.0
            && goal != s
        {
            goal = s;
        }
        let d = goal - self.pos;
        self.pos = if d.abs() <= counts { goal } else { self.pos + counts * d.signum() };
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
                // Bit i is motor C+i's switch: set when it is not closed,
                // and a switch is closed at the reference position.
                let bits = (0..6).fold(0u8, |b, i| b | (u8::from(self.motors[2 + i].pos.round() as i64 != 0) << i));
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
            .map(|i| Motor { pos: config.start[i] as f64, target: config.start[i], stall_at: stall_at(i) })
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
    Report { final_counts: std::array::from_fn(|i| c.motors[i].pos.round() as i64) }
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
