//! The playback journal: a write-ahead log. Each line is written whole (one
//! `write`) with a CRC-32 of its text and flushed to disk *before* the
//! action it announces: an `intent` before a command's bytes go to the
//! port, its `sent` (or `unsent`) once the controller's reply settles it,
//! `done` once every motor of the sample reports 0 (in the same write as the
//! next sample's first `intent`: [`Journal::defer`]).
//!
//! ```text
//! rhino-play journal 2 #…
//! file 5c0f…e1 #…                  SHA-256 of the drive file
//! path examples/pins.rhd #…        where it was, for messages
//! cycles 3 #…                      passes through the cycle (or `forever`)
//! base A0 B0 C0 D0 E0 F0 #…        the arm's counts when the run began
//! intent 17 F-12 #…                about to send this command of sample 17
//! sent 17 F-12 #…                  the controller executed it as sent
//! unsent 17 F-12 #…                it executed nothing: to be sent again
//! uncertain 17 F-12 #…             its reply did not settle it (a note)
//! stray 17 F-12 2c #…              a later run, resuming, got this byte
//!                                  while it waited out replies to this
//!                                  run's queries: evidence (a note)
//! move 17 #…                       a coordinated move of every motor of
//!                                  sample 17 (a Mark IV's `MC`), its
//!                                  destinations read back, is about
//!                                  to start
//! done 17 #…                       sample 17 finished
//! end #…                           the run completed
//! ```
//!
//! An `intent` with no `sent` or `unsent` after it is a command that may
//! or may not have reached the arm. Since nothing is done before its line
//! is on disk, a last line that is cut short or fails its CRC announced
//! nothing that happened, and is dropped; a damaged line before the last
//! is a damaged journal, refused.
//!
//! The header is checked against the drive file before anything is made
//! of it ([`plan`]): the base within the arm's limits, the cycles a count
//! the player writes, and only for a file that cycles.

use std::fs::{File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use super::plan::{Counts, MAX_CYCLES, Plan};
use super::state::{counts_text, outside, parse_counts};
use rhino_drive::{DriveFile, MOTORS, Motor, command};

mod standing;

pub use standing::{Pending, Standing, standing};

const MAGIC: &str = "rhino-play journal 2";
/// A journal longer than this is not one the player wrote.
const MAX_BYTES: u64 = 256 << 20;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Header {
    pub file_sha256: String,
    pub drive_path: String,
    /// Passes through a cycling file's cycle; `None`: until stopped.
    pub cycles: Option<u64>,
    pub base: Counts,
}

/// One record after the header.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Record {
    Intent {
        sample: u64,
        motor: Motor,
        step: i8,
    },
    Sent {
        sample: u64,
        motor: Motor,
        step: i8,
    },
    Unsent {
        sample: u64,
        motor: Motor,
        step: i8,
    },
    Uncertain {
        sample: u64,
        motor: Motor,
        step: i8,
    },
    /// A byte that came while a resume waited out the replies still owed
    /// to this run, `sample`'s command to `motor` unsettled: it answered
    /// no question of the resuming run.
    Stray {
        sample: u64,
        motor: Motor,
        step: i8,
        byte: u8,
    },
    /// A coordinated move of every motor of `sample` (a Mark IV's `MC`)
    /// is about to start, its destinations read back as the plan's: the
    /// arm is at the sample's start, on the straight line to its end, or
    /// at its end, which only the controller's positions tell.
    Move {
        sample: u64,
    },
    Done {
        sample: u64,
    },
    End,
}

impl Record {
    fn text(&self) -> String {
        let cmd = |m: &Motor, s: &i8| command(*m, *s);
        match self {
            Record::Intent { sample, motor, step } => format!("intent {sample} {}", cmd(motor, step)),
            Record::Sent { sample, motor, step } => format!("sent {sample} {}", cmd(motor, step)),
            Record::Unsent { sample, motor, step } => format!("unsent {sample} {}", cmd(motor, step)),
            Record::Uncertain { sample, motor, step } => format!("uncertain {sample} {}", cmd(motor, step)),
            Record::Stray { sample, motor, step, byte } => format!("stray {sample} {} {byte:02x}", cmd(motor, step)),
            Record::Move { sample } => format!("move {sample}"),
            Record::Done { sample } => format!("done {sample}"),
            Record::End => "end".into(),
        }
    }
}

fn sealed(text: &str) -> String {
    format!("{text} #{:08x}\n", crc32fast::hash(text.as_bytes()))
}

/// The text of a line whose CRC holds.
fn unseal(line: &str) -> Option<&str> {
    let (text, crc) = line.rsplit_once(" #")?;
    (crc.len() == 8 && u32::from_str_radix(crc, 16).ok()? == crc32fast::hash(text.as_bytes())).then_some(text)
}

pub struct Journal {
    file: File,
    pub path: PathBuf,
    /// Sealed lines of records that announce nothing, written with the
    /// next record (see [`Journal::defer`]).
    deferred: String,
}

impl Journal {
    /// Starts a fresh journal, durably (its directory entry too).
    pub fn create(path: &Path, header: &Header) -> io::Result<Journal> {
        let mut file = OpenOptions::new().write(true).create(true).truncate(true).open(path)?;
        let cycles = header.cycles.map_or("forever".to_string(), |n| n.to_string());
        let text = [
            sealed(MAGIC),
            sealed(&format!("file {}", header.file_sha256)),
            sealed(&format!("path {}", header.drive_path)),
            sealed(&format!("cycles {cycles}")),
            sealed(&format!("base {}", counts_text(&header.base))),
        ]
        .concat();
        file.write_all(text.as_bytes())?;
        file.sync_all()?;
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            File::open(dir)?.sync_all()?;
        }
        Ok(Journal { file, path: path.to_path_buf(), deferred: String::new() })
    }

    /// Continues a journal after its last whole line (`valid_len`, from
    /// [`load`]), dropping a cut-short last line.
    pub fn append(path: &Path, valid_len: u64) -> io::Result<Journal> {
        let file = OpenOptions::new().write(true).open(path)?;
        file.set_len(valid_len)?;
        file.sync_all()?;
        let mut file = OpenOptions::new().append(true).open(path)?;
        file.flush()?;
        Ok(Journal { file, path: path.to_path_buf(), deferred: String::new() })
    }

    /// Writes one record whole, after any deferred ones, and waits until
    /// it is on disk.
    pub fn record(&mut self, r: Record) -> io::Result<()> {
        let mut text = std::mem::take(&mut self.deferred);
        text.push_str(&sealed(&r.text()));
        self.write_synced(&text)
    }

    /// Keeps a record of something already done (a sample's `done`) to be
    /// written with the next one: the next sample's first `intent`, which
    /// must be on disk before its command goes out anyway, so one sync
    /// does for both. Nothing waits on a deferred record: a run that
    /// stops before writing it leaves a journal that says the sample's
    /// commands were sent and not that it was done, which resume settles
    /// by asking the motors, as after a kill between the two.
    pub fn defer(&mut self, r: Record) {
        self.deferred.push_str(&sealed(&r.text()));
    }

    /// Writes the deferred records, if any. Each is tried once: a failed
    /// write is not repeated, so no record is ever written twice.
    pub fn flush(&mut self) -> io::Result<()> {
        let text = std::mem::take(&mut self.deferred);
        if text.is_empty() { Ok(()) } else { self.write_synced(&text) }
    }

    /// One write of whole lines, then a sync.
    fn write_synced(&mut self, text: &str) -> io::Result<()> {
        let n = self.file.write(text.as_bytes())?;
        if n != text.len() {
            return Err(io::Error::new(io::ErrorKind::WriteZero, format!("only {n} of {} bytes written", text.len())));
        }
        self.file.sync_data()
    }
}

/// A journal as read: its header and records, not yet checked against the
/// drive file.
#[derive(Debug)]
pub struct Loaded {
    pub header: Header,
    pub records: Vec<(usize, Record)>,
    /// Bytes up to the end of the last whole line.
    pub valid_len: u64,
    /// The last line was cut short or damaged, and dropped.
    pub torn_tail: bool,
}

#[derive(Debug, thiserror::Error)]
pub enum JournalError {
    #[error("cannot read the journal `{path}`: {error}")]
    Read { path: PathBuf, error: io::Error },
    #[error("`{path}` is not a rhino-play journal (version 2)")]
    NotAJournal { path: PathBuf },
    #[error("the journal `{path}` is damaged at line {line}: `{text}`")]
    Damaged { path: PathBuf, line: usize, text: String },
    #[error("the journal `{path}` belongs to another drive file")]
    OtherFile { path: PathBuf },
    #[error("the journal `{path}` line {line}: {what}")]
    Inconsistent { path: PathBuf, line: usize, what: String },
}

/// Reads a journal; every line but a cut-short last one must be whole.
pub fn load(path: &Path) -> Result<Loaded, JournalError> {
    let read_err = |error| JournalError::Read { path: path.to_path_buf(), error };
    let meta = std::fs::metadata(path).map_err(read_err)?;
    if !meta.is_file() || meta.len() > MAX_BYTES {
        return Err(JournalError::NotAJournal { path: path.to_path_buf() });
    }
    let bytes = std::fs::read(path).map_err(read_err)?;
    let first = bytes.split(|&b| b == b'\n').next().and_then(|l| std::str::from_utf8(l).ok());
    if first.and_then(unseal) != Some(MAGIC) {
        return Err(JournalError::NotAJournal { path: path.to_path_buf() });
    }
    let damaged = |line: usize, text: &str| JournalError::Damaged {
        path: path.to_path_buf(),
        line,
        text: text.chars().take(80).collect(),
    };
    let mut texts = Vec::new();
    let mut valid_len = 0u64;
    let mut torn_tail = false;
    let mut rest = &bytes[..];
    while !rest.is_empty() {
        let (line, next, whole) = match rest.iter().position(|&b| b == b'\n') {
            Some(i) => (&rest[..i], &rest[i + 1..], true),
            None => (rest, &rest[rest.len()..], false),
        };
        let text = std::str::from_utf8(line).ok().filter(|_| whole).and_then(unseal);
        match text {
            Some(t) => {
                texts.push(t.to_string());
                valid_len += line.len() as u64 + 1;
            }
            // Written last and not whole: nothing it announced was done.
            None if next.is_empty() => torn_tail = true,
            None => return Err(damaged(texts.len() + 1, &String::from_utf8_lossy(line))),
        }
        rest = next;
    }
    let not_a_journal = || JournalError::NotAJournal { path: path.to_path_buf() };
    if texts.len() < 5 {
        return Err(not_a_journal());
    }
    let field = |i: usize, key: &str| texts[i].strip_prefix(key).ok_or_else(|| damaged(i + 1, &texts[i]));
    let file_sha256 = field(1, "file ")?.to_string();
    let drive_path = field(2, "path ")?.to_string();
    let cycles = match field(3, "cycles ")? {
        "forever" => None,
        n => Some(n.parse().map_err(|_| damaged(4, &texts[3]))?),
    };
    let words: Vec<&str> = field(4, "base ")?.split(' ').collect();
    let base = parse_counts(&words).ok_or_else(|| damaged(5, &texts[4]))?;
    let mut records = Vec::new();
    for (i, t) in texts.iter().enumerate().skip(5) {
        records.push((i + 1, parse_record(t).ok_or_else(|| damaged(i + 1, t))?));
    }
    Ok(Loaded { header: Header { file_sha256, drive_path, cycles, base }, records, valid_len, torn_tail })
}

/// The run a journal's header describes, checked against the drive file
/// it belongs to (its SHA-256 already compared) before anything is made of
/// it: `cycles` a count the player writes (1 to [`MAX_CYCLES`]), and one
/// only for a file that cycles; every motor of `base` within the limits
/// of the file's profile, the arm's (a count beyond them would start the
/// run with a move no arm can make). Each refusal names the line.
pub fn plan<'f>(path: &Path, loaded: &Loaded, file: &'f DriveFile) -> Result<Plan<'f>, JournalError> {
    let h = &loaded.header;
    let bad = |line: usize, what: String| JournalError::Inconsistent { path: path.to_path_buf(), line, what };
    if let Some(n) = h.cycles {
        if !(1..=MAX_CYCLES).contains(&n) {
            return Err(bad(4, format!("`cycles {n}`: a run passes through its cycle 1 to {MAX_CYCLES} times")));
        }
        if file.header.cycle_start.is_none() {
            return Err(bad(
                4,
                format!(
                    "`cycles {n}`, but the drive file does not cycle: a journal of it says `cycles forever` (one pass)"
                ),
            ));
        }
    }
    if let Some((m, c, l)) = outside(&h.base, &file.limits()) {
        return Err(bad(
            5,
            format!(
                "`base` puts motor {m} at {c} counts, outside the limits of the arm's profile `{}`, {} to {}",
                file.header.profile.name, l.min, l.max
            ),
        ));
    }
    Plan::new(file, h.base, h.cycles).map_err(|e| bad(4, e.to_string()))
}

fn parse_record(t: &str) -> Option<Record> {
    let words: Vec<&str> = t.split(' ').collect();
    let cmd = |w: &str| -> Option<(Motor, i8)> {
        let mut chars = w.chars();
        let motor = Motor::from_letter(chars.next()?).filter(|m| m.index() < MOTORS)?;
        let rest = chars.as_str();
        // Always signed, as written: `F-12`, `E+40`.
        (rest.starts_with('+') || rest.starts_with('-')).then_some(())?;
        Some((motor, rest.parse().ok()?))
    };
    let sample = |w: &str| -> Option<u64> { w.bytes().all(|b| b.is_ascii_digit()).then(|| w.parse().ok())? };
    Some(match words.as_slice() {
        [kind, k, c] => {
            let (sample, (motor, step)) = (sample(k)?, cmd(c)?);
            match *kind {
                "intent" => Record::Intent { sample, motor, step },
                "sent" => Record::Sent { sample, motor, step },
                "unsent" => Record::Unsent { sample, motor, step },
                "uncertain" => Record::Uncertain { sample, motor, step },
                _ => return None,
            }
        }
        ["stray", k, c, b] if b.len() == 2 => {
            let (sample, (motor, step)) = (sample(k)?, cmd(c)?);
            Record::Stray { sample, motor, step, byte: u8::from_str_radix(b, 16).ok()? }
        }
        ["move", k] => Record::Move { sample: sample(k)? },
        ["done", k] => Record::Done { sample: sample(k)? },
        ["end"] => Record::End,
        _ => return None,
    })
}
