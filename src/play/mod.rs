//! Playback of a verified drive file over a serial line, the grbl way:
//! send, then wait for the controller's answer, never ahead of it. Each
//! command is confirmed by a query right after it (any reply proves the
//! controller read everything before it, and a motor that should still be
//! moving but reports 0 never got its command); each sample ends only when
//! every commanded motor reports 0. Nothing is skipped or sent twice.
//! Entry: [`Player::play`].

pub mod journal;
pub mod link;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use crate::drive::dump::SEND_ORDER;
use crate::drive::{DriveFile, LETTERS, MOTORS, command};
use journal::Journal;
use link::Link;

/// How many times a query is repeated after a garbled or missing reply.
pub const QUERY_RETRIES: u32 = 5;

/// Where a sample number falls in the file.
pub struct Schedule {
    flat: Vec<(u32, u32)>,
    cycle_from: Option<usize>,
}

impl Schedule {
    pub fn new(file: &DriveFile) -> Self {
        let mut flat = Vec::with_capacity(file.header.sample_count as usize);
        let mut cycle_from = None;
        for (si, seg) in file.segments.iter().enumerate() {
            if file.header.cycle_start == Some(si as u32) {
                cycle_from = Some(flat.len());
            }
            flat.extend((0..seg.steps.len() as u32).map(|k| (si as u32, k)));
        }
        Schedule { flat, cycle_from }
    }

    pub fn len_once(&self) -> u64 {
        self.flat.len() as u64
    }

    /// Samples in `cycles` passes (the first pass includes what precedes
    /// the cycle); `None` for a cycling program played until stopped.
    pub fn total(&self, cycles: Option<u64>) -> Option<u64> {
        match (self.cycle_from, cycles) {
            (None, _) => Some(self.len_once()),
            (Some(c), Some(n)) => Some(self.len_once() + (n.max(1) - 1) * (self.flat.len() - c) as u64),
            (Some(_), None) => None,
        }
    }

    /// (segment, sample) of sample number `g` of the run.
    pub fn at(&self, g: u64) -> (usize, usize) {
        let i = match self.cycle_from {
            Some(c) if g >= self.len_once() => c + ((g - self.len_once()) % (self.flat.len() - c) as u64) as usize,
            _ => g as usize,
        };
        let (s, k) = self.flat[i];
        (s as usize, k as usize)
    }
}

#[derive(Debug)]
pub enum Failure {
    /// A motor did not finish in time: it is stalled or blocked.
    Stall {
        motor: char,
        sample: u64,
        remaining: u32,
    },
    /// No valid reply after every retry.
    NoReply {
        motor: char,
        sample: u64,
        what: String,
    },
    /// The line went down.
    LinkLost {
        sample: u64,
        error: String,
    },
    /// A motor reported 0 at once, though its move takes longer: the
    /// command did not arrive, and was not executed.
    NotStarted {
        motor: char,
        sample: u64,
        step: i8,
    },
    /// A reply that no correct run can give.
    Inconsistent {
        motor: char,
        sample: u64,
        what: String,
    },
    /// The file would take a motor outside its limits (never sent).
    Limit {
        motor: char,
        sample: u64,
        counts: i64,
    },
    Journal {
        error: String,
    },
}

pub enum Outcome {
    Completed,
    /// Stopped on request after finishing this many samples.
    Stopped {
        next: u64,
    },
}

pub struct Settings {
    /// One character's time on the line.
    pub char_time: Duration,
    /// Print every command and reply to standard error.
    pub verbose: bool,
}

pub struct Player<'a> {
    pub file: &'a DriveFile,
    pub link: &'a mut dyn Link,
    pub journal: &'a mut Journal,
    pub settings: Settings,
    pub stop: Arc<AtomicBool>,
    /// Called after each finished sample, with its number.
    pub progress: &'a mut dyn FnMut(u64),
}

/// Positions of motors A..F after the first `g` samples of the run.
pub fn position_after(file: &DriveFile, schedule: &Schedule, g: u64) -> [i64; MOTORS] {
    let mut pos = file.header.start_counts.map(i64::from);
    for i in 0..g {
        let (s, k) = schedule.at(i);
        for (p, step) in pos.iter_mut().zip(file.segments[s].steps[k]) {
            *p += i64::from(step);
        }
    }
    pos
}

impl Player<'_> {
    fn reply_timeout(&self) -> Duration {
        self.settings.char_time * 8 + Duration::from_millis(40)
    }

    /// Reads the reply to a query of motor `m` just sent: `None` when it is
    /// garbled or missing (ask again), an error when the line is down.
    fn reply(&mut self, m: usize, sample: u64) -> Result<Option<u32>, Failure> {
        match self.link.recv(self.reply_timeout()) {
            Ok(Some(b)) if (32..=127).contains(&b) => {
                if self.settings.verbose {
                    eprintln!("  {}? -> {}", LETTERS[m], b - 32);
                }
                Ok(Some(u32::from(b - 32)))
            }
            Ok(other) => {
                if self.settings.verbose {
                    eprintln!(
                        "  {}? -> {}; asking again",
                        LETTERS[m],
                        other.map_or("no reply".into(), |b| format!("byte 0x{b:02x}"))
                    );
                }
                Ok(None)
            }
            Err(e) => Err(Failure::LinkLost { sample, error: e.to_string() }),
        }
    }

    /// Queries motor `m`: its remaining counts, asking again (a bounded
    /// number of times) after a garbled or missing reply.
    fn query(&mut self, m: usize, sample: u64) -> Result<u32, Failure> {
        for attempt in 0..=QUERY_RETRIES {
            if attempt > 0 {
                self.link.discard_input();
            }
            let q = format!("{}?", LETTERS[m]);
            self.link.send(q.as_bytes()).map_err(|e| Failure::LinkLost { sample, error: e.to_string() })?;
            if let Some(r) = self.reply(m, sample)? {
                return Ok(r);
            }
        }
        Err(Failure::NoReply {
            motor: LETTERS[m],
            sample,
            what: format!("no valid reply to {} queries", QUERY_RETRIES + 1),
        })
    }

    /// Plays sample `g`. `confirmed` lists motors whose command was
    /// confirmed before a restart: they are waited for, not sent again.
    fn sample(&mut self, g: u64, steps: &[i8; MOTORS], confirmed: &[char]) -> Result<(), Failure> {
        let speed = self.file.header.profile.controller.counts_per_second;
        let mut moving: Vec<(usize, Instant)> = Vec::new();
        for &m in SEND_ORDER.iter().filter(|&&m| steps[m] != 0) {
            let (letter, step) = (LETTERS[m], steps[m]);
            let expected = Duration::from_secs_f64(f64::from(step).abs() / speed);
            if confirmed.contains(&letter) {
                moving.push((m, Instant::now() + expected * 2 + Duration::from_millis(500)));
                continue;
            }
            let sent_at_deadline = expected * 2 + Duration::from_millis(500);
            let cmd = command(letter, step);
            if self.settings.verbose {
                eprintln!("  {cmd}");
            }
            // The command and its confirming query in one write: the
            // controller answers the query right after executing the command,
            // before even a one-count move can finish.
            let sent_at = Instant::now();
            let bytes = format!("{cmd}\r{letter}?");
            // A failed write sent nothing: the command is known not sent.
            self.link.send(bytes.as_bytes()).map_err(|e| Failure::LinkLost { sample: g, error: e.to_string() })?;
            let first = self.reply(m, g).and_then(|r| match r {
                Some(r) => Ok(r),
                None => {
                    self.link.discard_input();
                    self.query(m, g)
                }
            });
            let remaining = match first {
                Ok(r) => r,
                Err(f) => {
                    let _ = self.journal.uncertain(g, letter, step);
                    return Err(f);
                }
            };
            // How long the motor can have moved since the command's carriage
            // return arrived, at most: the round trip less the bytes' wire time.
            let wire = self.settings.char_time * (cmd.len() as u32 + 2);
            let window = sent_at.elapsed().saturating_sub(wire).as_secs_f64();
            // Counts it can have moved by then, at twice the profile's speed.
            let could_move = window * speed * 2.0;
            let n = f64::from(step.unsigned_abs());
            let verdict = if f64::from(remaining) > n {
                Err(format!("{remaining} counts remaining right after a command of {n}"))
            } else if remaining > 0 && f64::from(remaining) < n - could_move.ceil() - 1.0 {
                Err(format!(
                    "only {remaining} counts remaining right after `{cmd}`: the command was garbled on the line, and the motor moved by some other amount"
                ))
            } else if remaining == 0 && could_move < 1.0 {
                // Not even one count can have been moved: it never arrived.
                return Err(Failure::NotStarted { motor: letter, sample: g, step });
            } else if remaining == 0 && could_move < n {
                Err(format!(
                    "motor {letter} reports 0 right after `{cmd}`, too soon to have finished it: it may have received a garbled command"
                ))
            } else {
                Ok(())
            };
            if let Err(what) = verdict {
                let _ = self.journal.uncertain(g, letter, step);
                return Err(Failure::Inconsistent { motor: letter, sample: g, what });
            }
            self.journal.sent(g, letter, step).map_err(|e| Failure::Journal { error: e.to_string() })?;
            moving.push((m, sent_at + sent_at_deadline));
        }
        while !moving.is_empty() {
            let mut still = Vec::with_capacity(moving.len());
            for (m, deadline) in moving {
                let remaining = self.query(m, g)?;
                if remaining == 0 {
                    continue;
                }
                if Instant::now() > deadline {
                    return Err(Failure::Stall { motor: LETTERS[m], sample: g, remaining });
                }
                still.push((m, deadline));
            }
            moving = still;
        }
        Ok(())
    }

    /// Plays from sample `from` to `total` (forever if `None`), resuming a
    /// sample whose commands for `confirmed` motors were already sent.
    pub fn play(
        &mut self,
        schedule: &Schedule,
        from: u64,
        total: Option<u64>,
        confirmed: &[char],
    ) -> Result<Outcome, Failure> {
        let limits = self.file.limits();
        let mut pos = position_after(self.file, schedule, from);
        let mut g = from;
        while total.is_none_or(|t| g < t) {
            if self.stop.load(Ordering::SeqCst) {
                return Ok(Outcome::Stopped { next: g });
            }
            let (s, k) = schedule.at(g);
            let steps = self.file.segments[s].steps[k];
            // Whatever the file says, no command leaves the limits.
            for m in 0..MOTORS {
                let next = pos[m] + i64::from(steps[m]);
                if next < i64::from(limits[m].min) || next > i64::from(limits[m].max) {
                    return Err(Failure::Limit { motor: LETTERS[m], sample: g, counts: next });
                }
            }
            self.sample(g, &steps, if g == from { confirmed } else { &[] })?;
            self.journal.done(g).map_err(|e| Failure::Journal { error: e.to_string() })?;
            for m in 0..MOTORS {
                pos[m] += i64::from(steps[m]);
            }
            (self.progress)(g);
            g += 1;
        }
        Ok(Outcome::Completed)
    }
}
