//! Where the arm on each port is, between runs: a small file per port
//! under `$XDG_STATE_HOME/rhino/arms/` (default `~/.local/state`),
//! written atomically before the action it records.
//!
//! ```text
//! rhino-play arm 1
//! port /dev/ttyUSB0
//! counts A0 B618 C0 D1000 E476 F350      the arm's counts, known exactly
//! journal /home/op/cell/pins.rhd.journal  a run under way: its journal says
//! ```
//!
//! With `counts` and no `journal`, the arm is there and idle. With a
//! `journal` and no `counts`, a run was under way when the player stopped
//! without knowing where the arm came to rest (killed, or a command it
//! could not settle): that journal says. With both, a run stopped cleanly
//! at `counts` and can be resumed. With neither (or no file), nothing is
//! known: the arm must be homed.

use std::path::{Path, PathBuf};

use super::plan::Counts;
use rhino_drive::{MOTORS, Motor};

#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ArmState {
    pub counts: Option<Counts>,
    pub journal: Option<PathBuf>,
}

/// The store for one port.
pub struct Store {
    port: String,
    path: PathBuf,
}

#[derive(Debug, thiserror::Error)]
pub enum StateError {
    #[error("cannot read the arm's state file `{path}`: {error}")]
    Read { path: PathBuf, error: std::io::Error },
    #[error("the arm's state file `{path}` is damaged (line {line}: `{text}`); home the arm with --home")]
    Damaged { path: PathBuf, line: usize, text: String },
    #[error("cannot write the arm's state file `{path}`: {error}")]
    Write { path: PathBuf, error: std::io::Error },
    #[error("no directory for the arm's state: set XDG_STATE_HOME or HOME")]
    NoHome,
}

pub fn counts_text(c: &Counts) -> String {
    (0..MOTORS).map(|m| format!("{}{}", Motor::ALL[m], c[m])).collect::<Vec<_>>().join(" ")
}

pub fn parse_counts(words: &[&str]) -> Option<Counts> {
    if words.len() != MOTORS {
        return None;
    }
    let mut c = [0i64; MOTORS];
    for (m, w) in words.iter().enumerate() {
        let rest = w.strip_prefix(Motor::ALL[m].letter())?;
        c[m] = rest.parse().ok()?;
    }
    Some(c)
}

impl Store {
    /// The store of `port`, by the name it is given: a name that stays
    /// with the arm (`/dev/serial/by-id/…`) is best, since `/dev/ttyUSB0`
    /// may name another adapter after a replug.
    pub fn for_port(port: &str) -> Result<Store, StateError> {
        let dir = match std::env::var_os("XDG_STATE_HOME").filter(|d| !d.is_empty()) {
            Some(d) => PathBuf::from(d),
            None => PathBuf::from(std::env::var_os("HOME").filter(|d| !d.is_empty()).ok_or(StateError::NoHome)?)
                .join(".local/state"),
        };
        let port = port.to_string();
        let key: String =
            port.chars().map(|c| if c.is_ascii_alphanumeric() || c == '.' || c == '-' { c } else { '_' }).collect();
        Ok(Store { path: dir.join("rhino").join("arms").join(key), port })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn load(&self) -> Result<ArmState, StateError> {
        let text = match std::fs::read_to_string(&self.path) {
            Ok(t) => t,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(ArmState::default()),
            Err(error) => return Err(StateError::Read { path: self.path.clone(), error }),
        };
        let damaged =
            |line: usize, text: &str| StateError::Damaged { path: self.path.clone(), line, text: text.into() };
        let mut lines = text.lines().enumerate();
        match lines.next() {
            Some((_, "rhino-play arm 1")) => {}
            other => return Err(damaged(1, other.map_or("", |(_, l)| l))),
        }
        let mut state = ArmState::default();
        for (n, line) in lines {
            let words: Vec<&str> = line.split_whitespace().collect();
            match words.as_slice() {
                ["port", p] if *p == self.port => {}
                ["counts", rest @ ..] => state.counts = Some(parse_counts(rest).ok_or_else(|| damaged(n + 1, line))?),
                ["journal", _, ..] => state.journal = Some(PathBuf::from(line["journal ".len()..].trim())),
                [] => {}
                _ => return Err(damaged(n + 1, line)),
            }
        }
        Ok(state)
    }

    /// Replaces the state, durably: a reader sees the old state or this.
    pub fn save(&self, state: &ArmState) -> Result<(), StateError> {
        let err = |error| StateError::Write { path: self.path.clone(), error };
        let dir = self.path.parent().expect("the state file is in a directory");
        std::fs::create_dir_all(dir).map_err(err)?;
        let mut text = format!("rhino-play arm 1\nport {}\n", self.port);
        if let Some(c) = &state.counts {
            text.push_str(&format!("counts {}\n", counts_text(c)));
        }
        if let Some(j) = &state.journal {
            text.push_str(&format!("journal {}\n", j.display()));
        }
        rhino_drive::write_atomically(&self.path, text.as_bytes()).map_err(err)
    }
}
