//! The recovery file: the program and the world in memory, written ahead
//! of every change's reply, so that a crash, a `kill -9` or a closed
//! terminal loses nothing that was acknowledged. One file per program
//! name under the recovery folder (`$XDG_STATE_HOME/rhino/recovery/` for
//! `rhino ros`), written atomically through the [`Disk`](super::Disk); a
//! SAVE, a QUIT with nothing unsaved and DISCARD remove it. A monitor that
//! opens a program with one says what it holds and offers RECOVER (the
//! difference shown, then the program and world taken) or DISCARD; until
//! then nothing that would change the program or the world is taken, so
//! the file is never written over.

use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};

use super::doc::WorldDoc;
use super::program::Program;
use super::{Monitor, Reply};

/// The format's version, the file's first key.
const VERSION: u32 = 1;

/// What a recovery file holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(crate) struct Snapshot {
    pub rhino_recovery: u32,
    /// The program's name as the monitor had it (`pins`, `cell/pins`);
    /// none for a program not named yet.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Where the program is, absolute: what the file is kept by.
    pub program_path: String,
    /// When it was written, in seconds since 1970 (UTC).
    pub written: u64,
    /// The process that wrote it.
    pub pid: u32,
    pub world_path: String,
    /// The program as SAVE writes it: `n STATEMENT` a line.
    pub program: String,
    /// The world file's text, as STORE writes it.
    pub world: String,
}

/// A recovery file found when a program was opened, not yet taken or
/// dropped.
#[derive(Clone, Debug)]
pub(crate) struct Pending {
    pub path: PathBuf,
    pub snapshot: Snapshot,
}

/// `a` and `b` as lines: how many `b` has that `a` has not, and the
/// other way round.
fn line_changes(a: &str, b: &str) -> (usize, usize) {
    let diff = similar::TextDiff::from_lines(a, b);
    let (mut added, mut removed) = (0, 0);
    for change in diff.iter_all_changes() {
        match change.tag() {
            similar::ChangeTag::Insert => added += 1,
            similar::ChangeTag::Delete => removed += 1,
            similar::ChangeTag::Equal => {}
        }
    }
    (added, removed)
}

fn changes_text((added, removed): (usize, usize)) -> String {
    match (added, removed) {
        (0, 0) => "no line changed".into(),
        (a, 0) => format!("{} added", rhino_drive::counted(a as u64, "line")),
        (0, r) => format!("{} removed", rhino_drive::counted(r as u64, "line")),
        (a, r) => format!("{} added and {r} removed", rhino_drive::counted(a as u64, "line")),
    }
}

/// `old` → `new` as a unified diff under `name`, or a line saying none.
fn diff(name: &str, old: &str, new: &str) -> String {
    if old == new {
        return format!("{name}: no change\n");
    }
    let diff = similar::TextDiff::from_lines(old, new);
    let mut out = diff
        .unified_diff()
        .context_radius(2)
        .header(&format!("{name} (on disk)"), &format!("{name} (recovered)"))
        .to_string();
    if !out.ends_with('\n') {
        out.push('\n');
    }
    out
}

/// Seconds since 1970 as `2025-06-01 10:20:30 UTC` (the civil calendar
/// from the day count, Howard Hinnant's algorithm).
pub(crate) fn utc(seconds: u64) -> String {
    let days = (seconds / 86_400) as i64;
    let rest = seconds % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02} {:02}:{:02}:{:02} UTC", rest / 3600, rest / 60 % 60, rest % 60)
}

fn now() -> u64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs())
}

/// `5 minutes ago`, `just now`.
fn ago(then: u64) -> String {
    let s = now().saturating_sub(then);
    match s {
        0..60 => "just now".into(),
        60..7200 => format!("{} ago", rhino_drive::counted(s / 60, "minute")),
        7200..172_800 => format!("{} ago", rhino_drive::counted(s / 3600, "hour")),
        _ => format!("{} ago", rhino_drive::counted(s / 86_400, "day")),
    }
}

/// The file name a program's recovery is kept under: its file name, for
/// people, and a hash of its absolute path, so that two folders' `pins`
/// are two files.
fn file_name(program_path: &Path) -> String {
    let stem = program_path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let stem: String = stem
        .chars()
        .take(60)
        .map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' })
        .collect();
    let hash = rhino_drive::sha256(program_path.as_os_str().as_encoded_bytes());
    let hex: String = hash[..8].iter().map(|b| format!("{b:02x}")).collect();
    format!("{stem}-{hex}.toml")
}

impl Monitor {
    /// The program's path, absolute (as written, links not followed).
    fn absolute_program_path(&self) -> PathBuf {
        let path = self.program_path();
        std::path::absolute(&path).unwrap_or(path)
    }

    /// Where the program in memory is kept between changes and SAVE:
    /// `None` without a recovery folder (tests, benchmarks).
    pub fn recovery_path(&self) -> Option<PathBuf> {
        let dir = self.config.recovery_dir.as_ref()?;
        Some(dir.join(file_name(&self.absolute_program_path())))
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            rhino_recovery: VERSION,
            name: self.name.as_ref().map(|n| n.display().to_string()),
            program_path: self.absolute_program_path().display().to_string(),
            written: now(),
            pid: std::process::id(),
            world_path: self.world.path.display().to_string(),
            program: self.program.text(),
            world: self.world.text(),
        }
    }

    /// A change was made to the program or the world: marks it unsaved and
    /// writes the recovery file, before the change is acknowledged. A
    /// warning to show when the file could not be written (the change is
    /// kept in memory all the same).
    pub(crate) fn changed(&mut self) -> Option<String> {
        self.dirty = true;
        let path = self.recovery_path()?;
        let text = match toml::to_string(&self.snapshot()) {
            Ok(t) => t,
            Err(e) => return Some(format!("warning: the recovery file could not be made: {e}; SAVE soon\n")),
        };
        let mut disk = self.disk();
        let written = match path.parent() {
            Some(dir) => disk.make_dir(dir).and_then(|()| disk.write(&path, text.as_bytes())),
            None => disk.write(&path, text.as_bytes()),
        };
        written.err().map(|e| format!("warning: cannot write the recovery file `{}`: {e}; SAVE soon\n", path.display()))
    }

    /// The program and world are saved (or were never changed): the
    /// recovery file goes.
    pub(crate) fn forget_recovery(&mut self) {
        if let Some(path) = self.recovery_path() {
            let mut disk = self.disk();
            if disk.exists(&path) {
                let _ = disk.remove(&path);
            }
        }
    }

    /// After a program is opened: a recovery file of it that holds
    /// something else than what was read is offered; one that holds the
    /// same is removed. What to tell the user, if anything.
    pub(crate) fn find_recovery(&mut self) -> Option<String> {
        self.pending = None;
        let path = self.recovery_path()?;
        let bytes = {
            let mut disk = self.disk();
            if !disk.exists(&path) {
                return None;
            }
            disk.read(&path)
        };
        let unreadable = |why: String| {
            Some(format!(
                "warning: the recovery file `{}` cannot be read ({why}); it is left as it is\n",
                path.display()
            ))
        };
        let text = match bytes.map(String::from_utf8) {
            Ok(Ok(t)) => t,
            Ok(Err(_)) => return unreadable("it is not UTF-8 text".into()),
            Err(e) => return unreadable(e.to_string()),
        };
        let snapshot: Snapshot = match toml::from_str(&text) {
            Ok(s) => s,
            Err(e) => return unreadable(e.message().to_string()),
        };
        if snapshot.rhino_recovery != VERSION {
            return unreadable(format!("format {}, not {VERSION}", snapshot.rhino_recovery));
        }
        let (program, world) = (self.program.text(), self.world.text());
        if snapshot.program == program && snapshot.world == world && Path::new(&snapshot.world_path) == self.world.path
        {
            let _ = self.disk().remove(&path);
            return None;
        }
        let rpl = self.program_path().display().to_string();
        let world_name = self.world.path.display().to_string();
        let text = format!(
            "found unsaved changes to {rpl} in {}, written {} ({}) by process {}: the program has {} against {rpl}, the world {} against {world_name}\n\
             RECOVER shows the difference and takes them; DISCARD drops them (until one or the other, nothing that changes the program or the world is taken)\n",
            path.display(),
            utc(snapshot.written),
            ago(snapshot.written),
            snapshot.pid,
            changes_text(line_changes(&program, &snapshot.program)),
            changes_text(line_changes(&world, &snapshot.world)),
        );
        self.pending = Some(Pending { path, snapshot });
        Some(text)
    }

    /// A change refused while a recovery file waits to be taken or dropped.
    pub(crate) fn blocked_by_recovery(&self) -> Option<Reply> {
        let pending = self.pending.as_ref()?;
        Some(Reply::fail(format!(
            "unsaved changes from an earlier session wait in {}: RECOVER takes them, DISCARD drops them; nothing that changes the program or the world is taken until then",
            pending.path.display()
        )))
    }

    pub(crate) fn recover(&mut self) -> Reply {
        let Some(pending) = self.pending.clone() else {
            return Reply::fail("there is nothing to recover: no recovery file was found for this program");
        };
        let s = &pending.snapshot;
        let Some(program) = Program::from_text(&s.program) else {
            return Reply::fail(format!(
                "the recovery file `{}` holds no program the monitor can read; it is left as it is",
                pending.path.display()
            ));
        };
        let world = match WorldDoc::parse(PathBuf::from(&s.world_path), &s.world) {
            Ok(w) => w,
            Err(e) => return Reply::fail(format!("the recovery file's world: {e}; it is left as it is")),
        };
        let mut out = diff(&self.program_path().display().to_string(), &self.program.text(), &s.program);
        out.push_str(&diff(&s.world_path, &self.world.text(), &s.world));
        self.program = program;
        self.world = world;
        self.pending = None;
        if let Some(w) = self.changed() {
            out.push_str(&w);
        }
        out.push_str(&format!(
            "recovered {} and the world ({}): SAVE writes them\n",
            rhino_drive::counted(self.program.len() as u64, "line"),
            rhino_drive::counted(self.world.names().len() as u64, "frame")
        ));
        Reply::ok(out)
    }

    pub(crate) fn discard(&mut self) -> Reply {
        let Some(pending) = self.pending.take() else {
            return Reply::fail("there is nothing to discard: no recovery file was found for this program");
        };
        let removed = self.disk().remove(&pending.path);
        if let Err(e) = removed {
            self.pending = Some(pending.clone());
            return Reply::fail(format!("cannot remove `{}`: {e}", pending.path.display()));
        }
        Reply::ok(format!("dropped the unsaved changes of {}\n", pending.path.display()))
    }

    /// Where unsaved changes are kept, for leaving by a signal (empty when
    /// nothing is unsaved).
    pub fn unsaved_note(&self) -> String {
        self.kept_note()
    }

    /// What QUIT says of unsaved changes it leaves: where they are kept.
    pub(crate) fn kept_note(&self) -> String {
        match self.recovery_path() {
            Some(path) if self.dirty => format!(
                "the unsaved changes are kept in {}: `rhino ros {}` offers them back\n",
                path.display(),
                self.name.as_ref().map_or(String::new(), |n| n.display().to_string())
            ),
            _ => String::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utc_is_the_civil_date() {
        assert_eq!(utc(0), "1970-01-01 00:00:00 UTC");
        assert_eq!(utc(951_782_400), "2000-02-29 00:00:00 UTC");
        assert_eq!(utc(1_748_773_230), "2025-06-01 10:20:30 UTC");
    }

    #[test]
    fn two_folders_programs_are_two_files() {
        let a = file_name(Path::new("/a/pins.rpl"));
        let b = file_name(Path::new("/b/pins.rpl"));
        assert!(a.starts_with("pins-") && b.starts_with("pins-") && a != b, "{a} {b}");
    }

    #[test]
    fn line_changes_count_each_side() {
        assert_eq!(line_changes("1 A\n2 B\n", "1 A\n2 C\n3 D\n"), (2, 1));
        assert_eq!(line_changes("x\n", "x\n"), (0, 0));
    }
}
