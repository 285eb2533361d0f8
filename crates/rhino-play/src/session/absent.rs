//! `--resume` where the arm's state names no run of this journal under
//! way: what the journal holds says what happened, and the state's counts
//! say where the arm is.
//!
//! A run writes its journal first and only then points the state at it,
//! and sends nothing before both; so a state that does not point at the
//! journal either never started under it, or was replaced since (homed,
//! or another run). Either way the state's counts stand where it has them.

use std::path::Path;

use super::{Options, Refused, command_line};
use crate::journal::{self, JournalError};
use crate::state::{ArmState, Store, counts_text};
use rhino_drive::DriveFile;

/// What the journal holds, as far as `--resume` needs to know.
enum Held {
    /// No file at its path.
    Absent,
    /// A file, but no journal's whole header: cut short as it was created.
    NoHeader,
    /// A journal of this drive file, with nothing recorded sent.
    NothingSent,
    /// A journal of this drive file, with commands recorded.
    Sent,
    /// A journal of another drive file.
    Other,
}

fn held(path: &Path, sha: &str) -> Held {
    match journal::load(path) {
        Ok(l) if l.header.file_sha256 != sha => Held::Other,
        Ok(l) if l.records.is_empty() => Held::NothingSent,
        Ok(_) => Held::Sent,
        Err(JournalError::Read { error, .. }) if error.kind() == std::io::ErrorKind::NotFound => Held::Absent,
        Err(_) => Held::NoHeader,
    }
}

/// The refusal of a `--resume` whose journal the arm's state does not
/// point at, saying what happened and the command that goes on.
pub(super) fn refusal(opts: &Options, file: &DriveFile, store: &Store, state: &ArmState, sha: &str) -> Refused {
    let (name, port, journal) = (opts.drive_path.display(), &opts.port, opts.journal.display());
    let cmd = command_line(&opts.drive_path, port, &opts.repeat);
    let held = held(&opts.journal, sha);
    let what = match held {
        Held::Other => return JournalError::OtherFile { path: opts.journal.clone() }.into(),
        Held::Sent => {
            let why = match &state.journal {
                Some(j) => format!("a later run's journal, `{}`, does", j.display()),
                None => "the arm has been moved or homed since".to_string(),
            };
            return Refused::Position(format!(
                "the journal `{journal}` no longer says where the arm on {port} is: {why}. Start the file again (see --go-to-start and --home)"
            ));
        }
        Held::Absent => format!(
            "there is no journal `{journal}`: a run stopped before it sent anything leaves none, and a run that ended removes its own"
        ),
        Held::NoHeader => {
            format!("the journal `{journal}` was cut short as it was created, before anything was sent under it")
        }
        Held::NothingSent => format!("the journal `{journal}` records nothing sent: the run stopped before it began"),
    };
    let state_path = store.path().display();
    match state.counts {
        Some(c) => {
            let start = file.header.start_counts.map(i64::from);
            let go = if c == start { "" } else { " --go-to-start" };
            // Without a journal, a run that never began and one that
            // ended look alike: only the state's word is said.
            let sent = if matches!(held, Held::Absent) { "" } else { "Nothing of it was sent: " };
            Refused::Position(format!(
                "there is no run of {name} to resume on {port}: {what}. {sent}The arm is at {}, at rest, as `{state_path}` records. Start the run with: {cmd}{go}",
                counts_text(&c)
            ))
        }
        None => {
            let why = if state.profile.is_some() {
                format!("`{state_path}` records no counts: it was being homed when the player stopped")
            } else {
                format!("no run on this port has been recorded, in `{state_path}`")
            };
            Refused::Position(format!(
                "there is no run of {name} to resume on {port}: {what}; and where the arm is, is not known ({why}). Home it: {cmd} --home"
            ))
        }
    }
}
