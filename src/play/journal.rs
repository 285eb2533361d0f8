//! The playback journal: an append-only text file, each line flushed to
//! disk before playback goes on, so that a crash or power loss of the host
//! loses at most the sample in flight, and says what of it was confirmed.
//!
//! ```text
//! rhino-play journal 1
//! file <sha256 of the drive file>
//! sent 17 F-12        the controller confirmed this command of sample 17
//! done 17             sample 17 finished: every motor reported 0
//! uncertain 18 E+40   sent, but the line failed before it was confirmed
//! ```
//!
//! Sample numbers count from 0 across the whole run, cycles included.

use std::fs::{File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

pub struct Journal {
    file: File,
    pub path: PathBuf,
}

/// Where a journal says the run stopped.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct State {
    pub file_sha256: String,
    /// The next sample to play.
    pub next: u64,
    /// Motors of sample `next` whose commands were confirmed.
    pub sent: Vec<char>,
    /// A command of sample `next` that may or may not have reached the arm.
    pub uncertain: Option<(char, i8)>,
}

impl Journal {
    /// Starts a fresh journal for a run of the file with this hash.
    pub fn create(path: &Path, file_sha256: &str) -> io::Result<Journal> {
        let mut file = OpenOptions::new().write(true).create(true).truncate(true).open(path)?;
        writeln!(file, "rhino-play journal 1\nfile {file_sha256}")?;
        file.sync_data()?;
        Ok(Journal { file, path: path.to_path_buf() })
    }

    /// Continues an existing journal.
    pub fn append(path: &Path) -> io::Result<Journal> {
        Ok(Journal { file: OpenOptions::new().append(true).open(path)?, path: path.to_path_buf() })
    }

    fn line(&mut self, text: String) -> io::Result<()> {
        writeln!(self.file, "{text}")?;
        self.file.sync_data()
    }

    pub fn sent(&mut self, sample: u64, letter: char, step: i8) -> io::Result<()> {
        self.line(format!("sent {sample} {letter}{step:+}"))
    }

    pub fn done(&mut self, sample: u64) -> io::Result<()> {
        self.line(format!("done {sample}"))
    }

    pub fn uncertain(&mut self, sample: u64, letter: char, step: i8) -> io::Result<()> {
        self.line(format!("uncertain {sample} {letter}{step:+}"))
    }

    /// An operator's word on an uncertain command, recorded before resuming.
    pub fn resolve(&mut self, sample: u64, letter: char, step: i8, arrived: bool) -> io::Result<()> {
        if arrived { self.sent(sample, letter, step) } else { self.line(format!("unsent {sample} {letter}{step:+}")) }
    }
}

/// Reads a journal; an error names the line that does not parse.
pub fn load(path: &Path) -> Result<State, String> {
    let text =
        std::fs::read_to_string(path).map_err(|e| format!("cannot read the journal `{}`: {e}", path.display()))?;
    let mut lines = text.lines().enumerate();
    if lines.next().map(|(_, l)| l) != Some("rhino-play journal 1") {
        return Err(format!("`{}` is not a rhino-play journal (version 1)", path.display()));
    }
    let mut state = State::default();
    let bad = |n: usize, l: &str| format!("journal `{}` line {}: cannot read `{l}`", path.display(), n + 1);
    for (n, line) in lines {
        let mut words = line.split_whitespace();
        let (kind, arg) = (words.next().unwrap_or(""), words.next().unwrap_or(""));
        let command = |w: Option<&str>| -> Option<(char, i8)> {
            let w = w?;
            let letter = w.chars().next()?;
            Some((letter, w[letter.len_utf8()..].parse().ok()?))
        };
        match kind {
            "file" => state.file_sha256 = arg.to_string(),
            "done" => {
                let k: u64 = arg.parse().map_err(|_| bad(n, line))?;
                state = State { file_sha256: std::mem::take(&mut state.file_sha256), next: k + 1, ..State::default() };
            }
            "sent" | "uncertain" | "unsent" => {
                let k: u64 = arg.parse().map_err(|_| bad(n, line))?;
                let (letter, step) = command(words.next()).ok_or_else(|| bad(n, line))?;
                if k != state.next {
                    return Err(format!(
                        "journal `{}` line {}: sample {k} follows sample {} done",
                        path.display(),
                        n + 1,
                        state.next
                    ));
                }
                match kind {
                    "sent" => {
                        state.sent.push(letter);
                        state.uncertain = state.uncertain.filter(|(l, _)| *l != letter);
                    }
                    "unsent" => state.uncertain = state.uncertain.filter(|(l, _)| *l != letter),
                    _ => state.uncertain = Some((letter, step)),
                }
            }
            "" => {}
            _ => return Err(bad(n, line)),
        }
    }
    Ok(state)
}
