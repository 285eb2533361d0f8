//! A virtual Mark IV on a pseudo-terminal, to the letter of its host
//! command set as DRIVE_FORMAT.md ("The Mark IV") gives it. Entry: [`run`],
//! with the Mark III's [`Config`] (its `switches` unused) and faults.
//!
//! **Commands**: two letters (either case), each argument after a comma,
//! a carriage return. `PD,m,n` sets motor m's destination (absolute,
//! -32767..32767), `PR,m,n` adds to it; `PW,m` answers the destination,
//! `PA,m` the actual position; `MC` starts every motor whose destination
//! differs from its position, all ending together (a coordinated move:
//! the straight line in counts), `MI` each at its own speed; `MA` stops
//! every motor where it is; `SA` answers the motors moving (bit 0 motor
//! A); `SS` the status (bit 7 a motor moving, bit 3 no pendant); `SE` the
//! error stack (0); `RL` the limit switches (a set bit: open; a motor's
//! switch is closed within [`SWITCH_HALF`] counts of 0, its centre); `HH`
//! homes every motor to 0 at its speed; `GC`/`GO` close or open the
//! gripper, `GS` answers 1 closed; `TH` gives the host control. Until
//! `TH`, `PD`, `PR`, `MC`, `MI`, `HH`, `GC` and `GO` are refused (the
//! controller starts under its teach pendant); a destination is refused
//! while its motor moves, `MC`, `MI` and `HH` while any does. Replies are
//! a decimal number and a carriage return; a refused, unknown or
//! malformed command (a byte outside letters, digits, `,` and `-`) is
//! answered by nothing and logged. Nothing is echoed.
//!
//! **Motors**: a count is done only once travelled in full (`PA` reads
//! the position truncated toward where the move began).
//!
//! **Faults** as the Mark III's, counted over the bytes received and over
//! replies (a whole reply: a garbled one has its first byte replaced by
//! [`GARBAGE`], a late one is held back whole; a hang-up comes after the
//! next reply).
//!
//! The log: each executed command that moves or sets something (`PD,E,140`,
//! `MC`), with `start=… stop=…` (seconds from the start, the motors'
//! common end) for `MC` under [`Config::log_times`]; a `#` line for each
//! refusal, protocol error and fault.

use std::io::Write;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use super::line::Tx;
use super::{Config, GARBAGE, Port, Report};
use rhino_drive::PORTS;

/// A motor's switch is closed this near its centre, count 0.
pub const SWITCH_HALF: i64 = 20;

/// The longest command taken: longer, it is malformed.
const MAX_COMMAND: usize = 32;

/// One motor: a move from `from` to `to` over `start..end`, along the line.
#[derive(Clone, Copy, Debug)]
struct Motor4 {
    from: i64,
    to: i64,
    start: Instant,
    end: Instant,
    destination: i64,
    stall_at: Option<i64>,
}

impl Motor4 {
    fn at(count: i64, now: Instant) -> Motor4 {
        Motor4 { from: count, to: count, start: now, end: now, destination: count, stall_at: None }
    }

    /// The position travelled by `now` (fractional), a stall point held.
    fn travelled(&self, now: Instant) -> f64 {
        let span = self.end.saturating_duration_since(self.start).as_secs_f64();
        let frac = if span == 0.0 || now >= self.end {
            1.0
        } else {
            now.saturating_duration_since(self.start).as_secs_f64() / span
        };
        let p = self.from as f64 + (self.to - self.from) as f64 * frac;
        match self.stall_at {
            // A stall point on the way (not the destination itself) holds it.
            Some(st) if st != self.to && (st - self.from) * (self.to - st) >= 0 => {
                if self.to > self.from {
                    p.min(st as f64)
                } else {
                    p.max(st as f64)
                }
            }
            _ => p,
        }
    }

    /// The encoder's count: the counts fully travelled from `from`.
    fn position(&self, now: Instant) -> i64 {
        let p = self.travelled(now);
        if self.to >= self.from { (p + 1e-9).floor() as i64 } else { (p - 1e-9).ceil() as i64 }
    }

    fn moving(&self, now: Instant) -> bool {
        self.position(now) != self.to
    }

    /// Stops where it is now.
    fn halt(&mut self, now: Instant) {
        let p = self.position(now);
        *self = Motor4 { from: p, to: p, start: now, end: now, destination: p, ..*self };
    }
}

struct Controller<'a> {
    config: &'a Config,
    start: Instant,
    motors: Vec<Motor4>,
    host: bool,
    gripper_closed: bool,
    command: Vec<u8>,
    broken: bool,
    received: u64,
    replies: u64,
    closing: bool,
    log: &'a mut dyn Write,
}

impl Controller<'_> {
    fn note(&mut self, line: String) {
        let _ = writeln!(self.log, "{line}");
        let _ = self.log.flush();
    }

    fn receive(&mut self, at: Instant, byte: u8, tx: &mut Tx) {
        self.received += 1;
        if self.config.faults.drop_bytes.contains(&self.received) {
            self.note(format!("# dropped received byte {} ({:?})", self.received, byte as char));
            return;
        }
        if byte == b'\r' {
            let text = String::from_utf8_lossy(&self.command).into_owned();
            let broken = std::mem::replace(&mut self.broken, false);
            self.command.clear();
            if broken {
                self.note(format!("# protocol error: {text:?} is malformed; ignored"));
            } else if !text.is_empty() {
                self.execute(at, &text, tx);
            }
            return;
        }
        let token = byte.is_ascii_alphanumeric() || byte == b',' || byte == b'-';
        if !token || self.command.len() >= MAX_COMMAND {
            self.broken = true;
        }
        if self.command.len() < MAX_COMMAND {
            self.command.push(byte);
        }
    }

    fn reply(&mut self, at: Instant, value: i64, tx: &mut Tx) {
        self.replies += 1;
        let n = self.replies;
        let faults = &self.config.faults;
        let mut bytes = format!("{value}\r").into_bytes();
        if faults.garbles(n) {
            self.note(format!("# reply {n} ({value}) garbled"));
            bytes[0] = GARBAGE;
        }
        let mut hold = faults.held(n);
        if !hold.is_zero() {
            self.note(format!("# reply {n} ({value}) held back {} ms", hold.as_millis()));
        }
        for b in bytes {
            tx.send(at, hold, b);
            hold = Duration::ZERO;
        }
        if faults.hangup_after.is_some_and(|after| self.received >= after) && !self.closing {
            self.note(format!("# hung up after {} bytes", self.received));
            self.closing = true;
        }
    }

    fn moving_bits(&self, now: Instant) -> i64 {
        self.motors.iter().enumerate().filter(|(_, m)| m.moving(now)).map(|(i, _)| 1 << i).sum()
    }

    fn execute(&mut self, at: Instant, text: &str, tx: &mut Tx) {
        let upper = text.to_ascii_uppercase();
        let mut parts = upper.split(',');
        let name = parts.next().unwrap_or("");
        let args: Vec<&str> = parts.collect();
        let motor = |s: &str| match s.as_bytes() {
            [c @ b'A'..=b'H'] => Some(usize::from(c - b'A')),
            _ => None,
        };
        let number = |s: &str| s.parse::<i64>().ok().filter(|n| (-32767..=32767).contains(n));
        let moving = self.moving_bits(at);
        let refuse = |c: &mut Controller, why: &str| c.note(format!("# {text}: refused, {why}"));
        let needs_host = matches!(name, "PD" | "PR" | "MC" | "MI" | "HH" | "GC" | "GO");
        if needs_host && !self.host {
            return refuse(self, "under the teach pendant");
        }
        match (name, args.as_slice()) {
            ("PD" | "PR", [m, n]) => match (motor(m), number(n)) {
                (Some(i), Some(_)) if moving & (1 << i) != 0 => refuse(self, "the motor is moving"),
                (Some(i), Some(n)) => {
                    let d = if name == "PD" { n } else { self.motors[i].destination + n };
                    if !(-32767..=32767).contains(&d) {
                        return refuse(self, "out of range");
                    }
                    self.motors[i].destination = d;
                    self.note(text.to_string());
                }
                _ => refuse(self, "bad arguments"),
            },
            ("PW" | "PA", [m]) => match motor(m) {
                Some(i) => {
                    let v = if name == "PW" { self.motors[i].destination } else { self.motors[i].position(at) };
                    self.reply(at, v, tx);
                }
                None => refuse(self, "no such motor"),
            },
            ("MC" | "MI" | "HH", []) if moving != 0 => refuse(self, "a motor is moving"),
            ("MC" | "MI", []) => self.start_move(at, name == "MC", text),
            ("HH", []) => {
                for m in self.motors.iter_mut() {
                    m.destination = 0;
                }
                self.start_move(at, false, text);
            }
            ("MA", []) => {
                for m in self.motors.iter_mut() {
                    m.halt(at);
                }
                self.note(text.to_string());
            }
            ("SA", []) => self.reply(at, moving, tx),
            ("SS", []) => self.reply(at, if moving != 0 { 0x88 } else { 0x08 }, tx),
            ("SE", []) => self.reply(at, 0, tx),
            ("RL", []) => {
                let open: i64 =
                    (0..PORTS).filter(|&i| self.motors[i].position(at).abs() > SWITCH_HALF).map(|i| 1 << i).sum();
                self.reply(at, open, tx)
            }
            ("GC" | "GO", []) => {
                self.gripper_closed = name == "GC";
                self.note(text.to_string());
            }
            ("GS", []) => self.reply(at, i64::from(self.gripper_closed), tx),
            ("TH", []) => self.host = true,
            ("TX", []) => self.host = false,
            _ => refuse(self, "not a command"),
        }
    }

    /// Every motor whose destination differs from its position starts now:
    /// together, ending together (`coordinated`), or each at its speed.
    fn start_move(&mut self, at: Instant, coordinated: bool, text: &str) {
        let speed = self.config.speed;
        let seconds = |d: i64| d.unsigned_abs() as f64 / speed;
        let longest = self.motors.iter().map(|m| seconds(m.destination - m.position(at))).fold(0.0, f64::max);
        for m in self.motors.iter_mut() {
            let from = m.position(at);
            let run = if coordinated { longest } else { seconds(m.destination - from) };
            if m.destination != from {
                *m = Motor4 { from, to: m.destination, start: at, end: at + Duration::from_secs_f64(run), ..*m };
            }
        }
        let mut line = text.to_string();
        if self.config.log_times {
            let t = at.duration_since(self.start).as_secs_f64();
            line.push_str(&format!(" start={t:.6} stop={:.6}", t + longest));
        }
        self.note(line);
    }
}

impl super::Side for Controller<'_> {
    fn receive(&mut self, at: Instant, byte: u8, tx: &mut Tx) {
        Controller::receive(self, at, byte, tx)
    }

    fn closing(&self) -> bool {
        self.closing
    }
}

/// Serves the controller on `port` until `stop` is set.
pub fn run(config: &Config, mut port: Box<dyn Port>, stop: Arc<AtomicBool>, log: &mut dyn Write) -> Report {
    let start = Instant::now();
    let stall_at = |i: usize| config.faults.stall.iter().find(|(m, _)| m.index() == i).map(|(_, c)| *c);
    let mut c = Controller {
        config,
        start,
        motors: (0..PORTS).map(|i| Motor4 { stall_at: stall_at(i), ..Motor4::at(config.start[i], start) }).collect(),
        host: false,
        gripper_closed: false,
        command: Vec::new(),
        broken: false,
        received: 0,
        replies: 0,
        closing: false,
        log,
    };
    super::serve(config, port.as_mut(), &stop, &mut c);
    let _ = c.log.flush();
    let end = Instant::now() + Duration::from_secs(3600);
    Report { final_counts: std::array::from_fn(|i| c.motors[i].position(end)) }
}
