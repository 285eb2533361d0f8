//! A virtual Mark III controller on a pseudo-terminal, to the letter of
//! the protocol notes. Entry: [`run`], which serves until its `stop` flag is
//! set (`rhino virtual-mark3` sets it on SIGINT or SIGTERM, or with
//! `--exit-on-eof` when its standard input ends).
//!
//! **Commands.** `X±n` CR moves motor X (A..H) by n counts, relative; n
//! must fit the signed byte, -128..127, or the command is refused (logged,
//! not executed). A move must carry its sign: a lost `-` is a protocol
//! error, never a move the other way. `X?` answers one byte, 32 + the
//! motor's remaining counts, capped at 95. `I` answers one byte, 32 + the
//! limit-switch bits. Nothing else is answered, and nothing is echoed. A
//! malformed command is logged and dropped, and the byte that broke it
//! starts afresh.
//!
//! **Motors** move concurrently, each at `speed` counts a second toward its
//! target. Their counts are read as an encoder reads them: a count is done
//! only once travelled in full, so the remaining count is
//! `ceil(|target - pos| - 1e-9)` and the encoder's position is
//! `target ∓ remaining` (for a move away from the reference, count 0, the
//! position truncated toward the reference). A reply's value is taken at
//! the moment its command's last byte (`?`, `I`) has arrived.
//!
//! **Limit switches.** A motor's switch sits at a nonzero count S near one
//! end of its travel and is closed from there on: at encoder positions
//! `p <= S` for S < 0, `p >= S` for S > 0. In the `I` byte bit0 is motor C,
//! bit1 D, and so on to bit5 H; a set bit means that switch is *not* closed
//! (a motor without a switch always has its bit set). Motors A and B have no
//! bit. The default, [`DEFAULT_SWITCHES`], puts C, D, E and F at -50 (the
//! XR-2 profile's estimate) and G, H without one.
//!
//! **The line.** Received bytes arrive one character time apart and reply
//! bytes leave in order, one character time each, when a line rate is set
//! (11 bits a character, 7E2); otherwise both are immediate. Replies go
//! through a FIFO: one held back delays those behind it, while the
//! controller goes on reading, executing and moving its motors.
//!
//! **Faults** for tests, counted from 1 over the bytes received or the
//! reply bytes sent (`X?` and `I` answers alike): drop chosen received
//! bytes; stall a motor at a count (it stops there and its remaining count
//! never reaches 0); replace every Nth reply by the byte 0x15; hold every
//! Nth reply back T ms; hang up after N received bytes, once the next `X?`
//! has been answered (the line stays down, the motors finish their moves).
//!
//! The log gets one line per executed move (`F-12`) and a `#` line for each
//! protocol error, dropped byte, garbage or late reply and the hang-up,
//! flushed line by line. With [`Config::log_times`], a move's line also
//! says when its motor started and when it stops, in seconds from the
//! controller's start, to the microsecond: `F-12 start=0.004583
//! stop=0.084583`. The start is the moment the command's carriage return
//! arrived (at the line rate, when one is set); the stop, the moment the
//! motor's count is done at `speed`, with no ramp, reaching the target of
//! every command received so far (a later command to a motor still under
//! way moves its stop, and its own line gives the new one); `stop=never`
//! for a motor that stalls on the way.

mod line;
pub mod mark4;
mod motor;
mod protocol;

use std::fmt::Write as _;
use std::io::{Read, Write};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use line::{Rx, Tx};
pub use motor::{Axis, limit_bits};
pub use protocol::{Event, Parser};
use rhino_drive::{Motor, PORTS};

/// Where the limit switches are without other word: C, D, E and F at -50
/// counts, matching the XR-2 profile; A, B (no bit in `I`), G and H none.
pub const DEFAULT_SWITCHES: [Option<i64>; PORTS] = [None, None, Some(-50), Some(-50), Some(-50), Some(-50), None, None];

/// The byte that replaces a garbled reply.
pub const GARBAGE: u8 = 0x15;

/// The longest the loop waits for input before it looks at `stop` again.
const IDLE: Duration = Duration::from_millis(5);

/// Every `every`th reply is held back `hold` before it is sent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Late {
    pub every: u64,
    pub hold: Duration,
}

#[derive(Clone, Debug, Default)]
pub struct Faults {
    /// 1-based indices of received bytes to drop, as a noisy line would.
    pub drop_bytes: Vec<u64>,
    /// A motor and the count at which it stalls: it stops there and its
    /// remaining count never reaches 0.
    pub stall: Vec<(Motor, i64)>,
    /// Every Nth reply is the byte [`GARBAGE`] instead.
    pub garbage_every: Option<u64>,
    /// Every Nth reply is late.
    pub late: Option<Late>,
    /// After this many received bytes, hang up at the next answered `X?`.
    pub hangup_after: Option<u64>,
    /// A move broken before its carriage return is held until one comes,
    /// and nothing is answered meanwhile (see [`Parser`]).
    pub hold_partial: bool,
}

impl Faults {
    /// Whether reply `n` (counted from 1) is garbled.
    fn garbles(&self, n: u64) -> bool {
        self.garbage_every.is_some_and(|every| n.is_multiple_of(every))
    }

    /// How long reply `n` is held back (zero: not).
    fn held(&self, n: u64) -> Duration {
        match self.late {
            Some(late) if n.is_multiple_of(late.every) => late.hold,
            _ => Duration::ZERO,
        }
    }
}

#[derive(Clone, Debug)]
pub struct Config {
    /// Counts a second, every motor.
    pub speed: f64,
    /// Enforce this line rate (bits a second, 11 bits a character: 7E2).
    pub line_rate: Option<u32>,
    /// Absolute counts at power-on.
    pub start: [i64; PORTS],
    /// Each motor's limit switch (see the module doc); A and B are ignored.
    pub switches: [Option<i64>; PORTS],
    pub faults: Faults,
    /// Each move's log line with its motor's start and stop times (see the
    /// module doc).
    pub log_times: bool,
}

impl Default for Config {
    fn default() -> Config {
        Config {
            speed: 150.0,
            line_rate: None,
            start: [0; PORTS],
            switches: DEFAULT_SWITCHES,
            faults: Faults::default(),
            log_times: false,
        }
    }
}

/// What happened, for the caller to print.
pub struct Report {
    pub final_counts: [i64; PORTS],
}

/// The controller's state between bytes.
struct Controller<'a> {
    config: &'a Config,
    /// The controller's start: the log's times count from here.
    start: Instant,
    motors: Vec<Axis>,
    /// The time the motors' positions are for.
    last: Instant,
    parser: Parser,
    received: u64,
    replies: u64,
    /// The controller hangs up once its last replies are out.
    closing: bool,
    log: &'a mut dyn Write,
}

impl Controller<'_> {
    /// One line of the log, flushed at once so that it can be read live.
    fn note(&mut self, line: String) {
        let _ = writeln!(self.log, "{line}");
        let _ = self.log.flush();
    }

    /// Moves every motor on to time `at`.
    fn tick(&mut self, at: Instant) {
        if at <= self.last {
            return;
        }
        let counts = self.config.speed * at.duration_since(self.last).as_secs_f64();
        self.last = at;
        for m in self.motors.iter_mut() {
            m.advance(counts);
        }
    }

    /// A byte that arrived at `at`.
    fn receive(&mut self, at: Instant, byte: u8, tx: &mut Tx) {
        self.received += 1;
        if self.config.faults.drop_bytes.contains(&self.received) {
            self.note(format!("# dropped received byte {} ({:?})", self.received, byte as char));
            return;
        }
        self.tick(at);
        for event in self.parser.feed(byte) {
            if !self.closing {
                self.event(at, event, tx);
            }
        }
    }

    fn reply(&mut self, at: Instant, byte: u8, tx: &mut Tx) {
        self.replies += 1;
        let n = self.replies;
        let config = self.config;
        let faults = &config.faults;
        let byte = if faults.garbles(n) {
            self.note(format!("# reply {n} (0x{byte:02x}) replaced by garbage 0x{GARBAGE:02x}"));
            GARBAGE
        } else {
            byte
        };
        let hold = faults.held(n);
        if !hold.is_zero() {
            self.note(format!("# reply {n} (0x{byte:02x}) held back {} ms", hold.as_millis()));
        }
        tx.send(at, hold, byte);
    }

    fn event(&mut self, at: Instant, event: Event, tx: &mut Tx) {
        match event {
            Event::Move { motor, counts } if !(-128..=127).contains(&counts) => {
                self.note(format!("# protocol error: {motor}{counts:+} does not fit a signed byte; ignored"));
            }
            Event::Move { motor, counts } => {
                let axis = &mut self.motors[motor.index()];
                axis.target += counts;
                let mut line = format!("{motor}{counts:+}");
                if self.config.log_times {
                    // The motors are at `at` (its byte ticked them there).
                    let start = at.duration_since(self.start).as_secs_f64();
                    let _ = write!(line, " start={start:.6}");
                    match axis.seconds_to_target(self.config.speed) {
                        Some(run) => write!(line, " stop={:.6}", start + run),
                        None => write!(line, " stop=never"),
                    }
                    .expect("writing to a string");
                }
                self.note(line);
            }
            Event::Query { motor } => {
                let remaining = self.motors[motor.index()].remaining().min(95) as u8;
                self.reply(at, 32 + remaining, tx);
                if self.config.faults.hangup_after.is_some_and(|n| self.received >= n) {
                    self.note(format!("# hung up after {} bytes", self.received));
                    self.closing = true;
                }
            }
            Event::Limits => {
                let bits = limit_bits(&self.motors);
                self.reply(at, 32 + bits, tx);
            }
            Event::Error(msg) => self.note(format!("# protocol error: {msg}")),
        }
    }
}

/// Serves the controller on `port` until `stop` is set. `log` gets each
/// executed move command and each fault and protocol error, one a line.
pub fn run(config: &Config, mut port: Box<dyn Port>, stop: Arc<AtomicBool>, log: &mut dyn Write) -> Report {
    let stall_at = |i: usize| config.faults.stall.iter().find(|(m, _)| m.index() == i).map(|(_, c)| *c);
    let start = Instant::now();
    let mut c = Controller {
        config,
        start,
        motors: (0..PORTS)
            .map(|i| Axis { stall_at: stall_at(i), switch_at: config.switches[i], ..Axis::at(config.start[i]) })
            .collect(),
        last: start,
        parser: Parser::new(config.faults.hold_partial),
        received: 0,
        replies: 0,
        closing: false,
        log,
    };
    serve(config, port.as_mut(), &stop, &mut c);
    let _ = c.log.flush();
    // Moves under way finish: the counts are where the motors come to rest.
    for m in c.motors.iter_mut() {
        m.advance(f64::INFINITY);
    }
    Report { final_counts: std::array::from_fn(|i| c.motors[i].encoder()) }
}

/// What a virtual controller does with the bytes the host sends: its
/// replies go to `tx`, on the line's timing.
trait Side {
    /// A byte that arrived at `at`.
    fn receive(&mut self, at: Instant, byte: u8, tx: &mut Tx);
    /// It hangs up once its replies are out (a fault): nothing more is
    /// read, and the line stays down.
    fn closing(&self) -> bool;
}

impl Side for Controller<'_> {
    fn receive(&mut self, at: Instant, byte: u8, tx: &mut Tx) {
        Controller::receive(self, at, byte, tx)
    }

    fn closing(&self) -> bool {
        self.closing
    }
}

/// Carries bytes between `port` and the controller `side` on the line's
/// timing (when `config` sets a rate) until `stop` is set.
fn serve(config: &Config, port: &mut dyn Port, stop: &AtomicBool, side: &mut dyn Side) {
    let char_time = config.line_rate.map(line::char_time);
    let (mut rx, mut tx) = (Rx::new(char_time), Tx::new(char_time));
    let mut down = false;
    let mut buf = [0u8; 64];
    while !stop.load(Ordering::SeqCst) {
        let now = Instant::now();
        while !down
            && !side.closing()
            && let Some((at, byte)) = rx.arrived(now)
        {
            side.receive(at, byte, &mut tx);
        }
        while let Some(byte) = tx.due(now) {
            port.write_byte(byte);
        }
        if side.closing() && !down && tx.is_empty() {
            rx.clear();
            port.hang_up();
            down = true;
        }
        let next = [rx.next_arrival(), tx.next_due()].into_iter().flatten().min();
        let wait = next.map_or(IDLE, |t| t.saturating_duration_since(Instant::now()).min(IDLE));
        if down || side.closing() {
            std::thread::sleep(wait);
        } else {
            let n = port.read_some(&mut buf, wait);
            rx.push(Instant::now(), &buf[..n]);
        }
    }
}

/// The controller's side of the line.
pub trait Port {
    /// Reads what has arrived, waiting up to `wait`; 0 when nothing did.
    fn read_some(&mut self, buf: &mut [u8], wait: Duration) -> usize;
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
    fn read_some(&mut self, buf: &mut [u8], wait: Duration) -> usize {
        use serialport::SerialPort;
        let Some(m) = self.master.as_mut() else {
            std::thread::sleep(wait);
            return 0;
        };
        let _ = m.set_timeout(wait);
        match m.read(buf) {
            Ok(n) => n,
            // A timeout is "nothing arrived".
            Err(e) if e.kind() == std::io::ErrorKind::TimedOut => 0,
            // So is any other failure, which the host notices by the
            // missing replies; waiting keeps it from spinning.
            Err(_) => {
                std::thread::sleep(wait);
                0
            }
        }
    }

    fn write_byte(&mut self, byte: u8) {
        use serialport::SerialPort;
        if let Some(m) = self.master.as_mut() {
            let _ = m.set_timeout(IDLE);
            let _ = m.write_all(&[byte]);
        }
    }

    fn hang_up(&mut self) {
        self.master = None;
        self.slave = None;
    }
}

pub fn counts_line(counts: &[i64; PORTS]) -> String {
    let parts: Vec<String> = Motor::ALL.iter().map(|m| format!("{m}{}", counts[m.index()])).collect();
    format!("final {}", parts.join(" "))
}

/// A fresh pseudo-terminal for the controller, and the device path a host
/// opens to reach it.
pub fn pty() -> Result<(PtyPort, String), serialport::Error> {
    use serialport::SerialPort;
    let (master, slave) = serialport::TTYPort::pair()?;
    let name = slave.name().unwrap_or_default();
    Ok((PtyPort { master: Some(master), slave: Some(slave) }, name))
}

/// A flag that SIGINT or SIGTERM sets: the controller's end.
pub fn stop_on_signal() -> Result<Arc<AtomicBool>, String> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst)).map_err(|e| e.to_string())?;
    Ok(stop)
}
