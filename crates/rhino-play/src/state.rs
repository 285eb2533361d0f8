//! Where the arm on each port is, between runs, and which arm it is: a
//! small file per port under `$XDG_STATE_HOME/rhino/arms/` (default
//! `~/.local/state`), written atomically before the action it records.
//!
//! ```text
//! rhino-play arm 2
//! port /dev/ttyUSB0
//! profile 5c0f…e1 0478723201…             the arm's robot profile, as homed
//! counts A0 B618 C0 D1000 E476 F350      the arm's counts, known exactly
//! journal /home/op/cell/pins.rhd.journal  a run under way: its journal says
//! ```
//!
//! `profile` gives the SHA-256 of the robot profile the arm was homed
//! with ([`rhino_drive::profile_sha256`]) and that profile's encoding in
//! hex ([`rhino_drive::profile_encoding`], as a drive file holds it): the
//! arm's limits are that profile's, and a drive file compiled for any
//! other is refused with the fields that differ named. Homing writes it,
//! from the file being played, or afresh where the operator states it
//! (`--arm-profile`). A state file of version 1 has none: its arm must be
//! homed again.
//!
//! With `counts` and no `journal`, the arm is there and idle. With a
//! `journal` and no `counts`, a run was under way when the player stopped
//! without knowing where the arm came to rest (killed, or a command it
//! could not settle): that journal says. With both, a run stopped cleanly
//! at `counts` and can be resumed. With neither (or no file), nothing is
//! known: the arm must be homed. Every count is checked against the
//! limits of the arm's profile as it is read.

use std::path::{Path, PathBuf};

use rhino_drive::{self as drive, MOTORS, Motor, Profile};

/// Every motor's count, A..F.
pub type Counts = [i64; MOTORS];

#[derive(Clone, Debug, Default, PartialEq)]
pub struct ArmState {
    pub counts: Option<Counts>,
    pub journal: Option<PathBuf>,
    /// The robot profile the arm was homed with.
    pub profile: Option<Profile>,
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
    #[error("the arm's state file `{path}` is damaged (line {line}: `{text}`{why})")]
    Damaged { path: PathBuf, line: usize, text: String, why: String },
    #[error(
        "the arm's state file `{path}` line {line}: motor {motor} at {counts} counts is outside the limits of the arm's profile `{}`, {min} to {max}: the arm cannot be there; home it with --home", .arm.name
    )]
    Outside { path: PathBuf, line: usize, motor: Motor, counts: i64, arm: Box<Profile>, min: i32, max: i32 },
    #[error("cannot write the arm's state file `{path}`: {error}")]
    Write { path: PathBuf, error: std::io::Error },
    #[error("no directory for the arm's state: set XDG_STATE_HOME or HOME")]
    NoHome,
}

/// A state file longer than this is not one the player wrote.
const MAX_BYTES: u64 = 64 << 10;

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

/// The first motor whose counts are outside `limits`, with them.
pub fn outside(counts: &Counts, limits: &[drive::Limit; MOTORS]) -> Option<(Motor, i64, drive::Limit)> {
    (0..MOTORS).find(|&m| !limits[m].contains(counts[m])).map(|m| (Motor::ALL[m], counts[m], limits[m]))
}

fn unhex(text: &str) -> Option<Vec<u8>> {
    if !text.len().is_multiple_of(2) || !text.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    (0..text.len()).step_by(2).map(|i| u8::from_str_radix(&text[i..i + 2], 16).ok()).collect()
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
        Ok(Store::under(&dir, port))
    }

    /// The store of `port` under the state directory `state_home` (what
    /// `$XDG_STATE_HOME` names).
    pub fn under(state_home: &Path, port: &str) -> Store {
        let port = port.to_string();
        let key: String =
            port.chars().map(|c| if c.is_ascii_alphanumeric() || c == '.' || c == '-' { c } else { '_' }).collect();
        Store { path: state_home.join("rhino").join("arms").join(key), port }
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn load(&self) -> Result<ArmState, StateError> {
        let bytes = match drive::read_regular(&self.path, MAX_BYTES) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(ArmState::default()),
            Err(error) => return Err(StateError::Read { path: self.path.clone(), error }),
        };
        let damaged = |line: usize, text: &str, why: &str| StateError::Damaged {
            path: self.path.clone(),
            line,
            text: text.chars().take(80).collect(),
            why: if why.is_empty() { String::new() } else { format!(": {why}") },
        };
        let text = String::from_utf8(bytes).map_err(|_| damaged(1, "", "not text"))?;
        let mut lines = text.lines().enumerate();
        match lines.next() {
            Some((_, "rhino-play arm 1" | "rhino-play arm 2")) => {}
            other => return Err(damaged(1, other.map_or("", |(_, l)| l), "")),
        }
        let mut state = ArmState::default();
        let mut counts_line = 0;
        for (n, line) in lines {
            let words: Vec<&str> = line.split_whitespace().collect();
            match words.as_slice() {
                ["port", p] if *p == self.port => {}
                ["counts", rest @ ..] => {
                    state.counts = Some(parse_counts(rest).ok_or_else(|| damaged(n + 1, line, ""))?);
                    counts_line = n + 1;
                }
                ["journal", _, ..] => state.journal = Some(PathBuf::from(line["journal ".len()..].trim())),
                ["profile", sha, encoding] => {
                    let bytes = unhex(encoding).ok_or_else(|| damaged(n + 1, line, "the encoding is not hex"))?;
                    let profile = drive::profile_from_encoding(&bytes).map_err(|e| damaged(n + 1, line, &e))?;
                    if drive::hex(&drive::profile_sha256(&profile)) != *sha {
                        return Err(damaged(n + 1, line, "the profile is not the one its SHA-256 names"));
                    }
                    state.profile = Some(profile);
                }
                [] => {}
                _ => return Err(damaged(n + 1, line, "")),
            }
        }
        if let (Some(c), Some(p)) = (&state.counts, &state.profile)
            && let Some((motor, counts, l)) = outside(c, &p.limits())
        {
            return Err(StateError::Outside {
                path: self.path.clone(),
                line: counts_line,
                motor,
                counts,
                arm: Box::new(p.clone()),
                min: l.min,
                max: l.max,
            });
        }
        Ok(state)
    }

    /// Replaces the state, durably: a reader sees the old state or this.
    pub fn save(&self, state: &ArmState) -> Result<(), StateError> {
        let err = |error| StateError::Write { path: self.path.clone(), error };
        let dir = self.path.parent().expect("the state file is in a directory");
        std::fs::create_dir_all(dir).map_err(err)?;
        let mut text = format!("rhino-play arm 2\nport {}\n", self.port);
        if let Some(p) = &state.profile {
            let (sha, encoding) = (drive::profile_sha256(p), drive::profile_encoding(p));
            text.push_str(&format!("profile {} {}\n", drive::hex(&sha), drive::hex(&encoding)));
        }
        if let Some(c) = &state.counts {
            text.push_str(&format!("counts {}\n", counts_text(c)));
        }
        if let Some(j) = &state.journal {
            text.push_str(&format!("journal {}\n", j.display()));
        }
        rhino_drive::write_atomically(&self.path, text.as_bytes()).map_err(err)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn store() -> (tempfile::TempDir, Store) {
        let dir = tempfile::tempdir().unwrap();
        let store = Store::under(dir.path(), "/dev/ttyUSB0");
        (dir, store)
    }

    #[test]
    fn the_state_reads_back_with_the_arms_profile() {
        let (_dir, store) = store();
        let state = ArmState {
            counts: Some([0, 1, 2, 3, 4, -964]),
            journal: Some("/tmp/x.journal".into()),
            profile: Some(drive::xr2()),
        };
        store.save(&state).unwrap();
        assert_eq!(store.load().unwrap(), state);
    }

    #[test]
    fn counts_outside_the_arms_limits_are_refused_naming_the_file_and_line() {
        let (_dir, store) = store();
        store.save(&ArmState { counts: Some([0; MOTORS]), journal: None, profile: Some(drive::xr2()) }).unwrap();
        let text = std::fs::read_to_string(store.path()).unwrap();
        for (f, says) in [("F9223372036854775807", "motor F at 9223372036854775807 counts"), ("F965", "F at 965")] {
            std::fs::write(store.path(), text.replace("F0", f)).unwrap();
            let e = store.load().unwrap_err().to_string();
            assert!(e.contains(says) && e.contains("line 4") && e.contains(&store.path().display().to_string()), "{e}");
            assert!(e.contains("-964 to 964"), "{e}");
        }
        std::fs::write(store.path(), text.replace("F0", "F9223372036854775808")).unwrap();
        assert!(store.load().unwrap_err().to_string().contains("damaged (line 4"));
    }

    #[test]
    fn a_profile_that_is_not_the_one_its_hash_names_is_damage() {
        let (_dir, store) = store();
        store.save(&ArmState { counts: None, journal: None, profile: Some(drive::xr2()) }).unwrap();
        let text = std::fs::read_to_string(store.path()).unwrap();
        let line = text.lines().nth(2).unwrap();
        // Another sound profile under the built-in's hash.
        let mut other = drive::xr2();
        other.controller.baud = 19200;
        let sha = line.split(' ').nth(1).unwrap();
        let changed = format!("profile {sha} {}", drive::hex(&drive::profile_encoding(&other)));
        std::fs::write(store.path(), text.replace(line, &changed)).unwrap();
        let e = store.load().unwrap_err().to_string();
        assert!(e.contains("damaged (line 3") && e.contains("SHA-256"), "{e}");
        std::fs::write(store.path(), text.replace(line, "profile ab zz")).unwrap();
        assert!(store.load().unwrap_err().to_string().contains("not hex"));
    }
}
