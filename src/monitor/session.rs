//! LIST, SAVE and LOAD, and run mode: the program and world in memory
//! checked, simulated, compiled, dry-run and played. A failed SAVE or
//! LOAD changes nothing in memory.

use std::path::{Path, PathBuf};

use rhino_drive as drive;

use super::doc::WorldDoc;
use super::program::{Program, parse_list_range};
use super::{Effect, Monitor, Reply, with_ext};
use crate::render;

/// `pins.rpl` → `pins`: a program is named without its extension.
fn program_name(arg: &str) -> PathBuf {
    PathBuf::from(arg.strip_suffix(".rpl").unwrap_or(arg))
}

/// A SAVE's name: a file's, not a folder's (`sub/`, `.`, `..`, `/`) and
/// not empty once its `.rpl` is taken off (`.rpl`): `NAME.rpl` and
/// `NAME.world.toml` are written beside each other.
fn save_name(arg: &str) -> Result<PathBuf, String> {
    let name = program_name(arg);
    // As written: a path's own parsing drops a last `.` (`cell/.` is `cell`).
    let file = name.to_str().and_then(|n| n.rsplit('/').next()).unwrap_or_default();
    if file.is_empty() || file == "." || file == ".." {
        return Err(format!(
            "SAVE {arg}: a program is saved under a file name (SAVE pins, SAVE cell/pins), not a folder's; it writes NAME.rpl and NAME.world.toml"
        ));
    }
    Ok(name)
}

impl Monitor {
    pub(crate) fn list(&mut self, arg: Option<&str>) -> Reply {
        let (word, rest) = arg.map_or(("", ""), |a| a.split_once(char::is_whitespace).unwrap_or((a, "")));
        let upper = word.to_ascii_uppercase();
        if !upper.is_empty() && "WORLD".starts_with(&upper) {
            let text = self.world.text();
            return Reply::ok(if text.trim().is_empty() { "(the world is empty)\n".to_string() } else { text });
        }
        if !upper.is_empty() && "FILES".starts_with(&upper) {
            return self.list_files(Path::new(if rest.trim().is_empty() { "." } else { rest.trim() }));
        }
        let range = match arg {
            None => 0..=u32::MAX,
            Some(a) => match parse_list_range(a) {
                Ok(r) => r,
                Err(e) => return Reply::fail(format!("{e}; or LIST WORLD, LIST FILES")),
            },
        };
        if self.program.is_empty() {
            return Reply::ok("(no program lines: type them in EDIT mode)\n");
        }
        let listing = self.program.listing(range);
        if listing.is_empty() {
            return Reply::ok(format!("(no lines in {})\n", arg.unwrap_or_default()));
        }
        Reply::ok(listing)
    }

    fn list_files(&mut self, dir: &Path) -> Reply {
        let mut names = match self.disk().list(dir) {
            Ok(n) => n,
            Err(e) => return Reply::fail(format!("cannot list `{}`: {e}", dir.display())),
        };
        names.sort();
        let mut out = String::new();
        for (what, ext) in [("programs", ".rpl"), ("worlds", ".world.toml"), ("drive files", ".rhd")] {
            let of: Vec<&str> = names.iter().filter(|n| n.ends_with(ext)).map(String::as_str).collect();
            let shown = if of.is_empty() { "none".to_string() } else { of.join("  ") };
            out.push_str(&format!("{what:<12} {shown}\n"));
        }
        Reply::ok(out)
    }

    pub(crate) fn save(&mut self, arg: Option<&str>, confirmed: bool) -> Reply {
        let name = match arg.map(save_name) {
            Some(Ok(name)) => Some(name),
            Some(Err(why)) => return Reply::fail(why),
            None => self.name.clone(),
        };
        let Some(name) = name else {
            return Reply::fail("SAVE needs a name the first time: SAVE pins");
        };
        let (rpl, wpath) = (with_ext(&name, "rpl"), with_ext(&name, "world.toml"));
        let ours = self.name.as_deref() == Some(name.as_path());
        let taken = {
            let mut disk = self.disk();
            disk.exists(&rpl) || disk.exists(&wpath)
        };
        if !ours && taken {
            let question = format!("{} or {} exists: overwrite?", rpl.display(), wpath.display());
            if let Some(ask) = self.confirm(confirmed, question, format!("SAVE {}", name.display())) {
                return ask;
            }
        }
        let kept = "the program and world in memory are kept";
        if let Err(e) = self.disk().write(&wpath, self.world.text().as_bytes()) {
            return Reply::fail(format!("cannot write `{}`: {e}; nothing was saved, {kept}", wpath.display()));
        }
        if let Err(e) = self.disk().write(&rpl, self.program.text().as_bytes()) {
            return Reply::fail(format!(
                "cannot write `{}`: {e}; {} was written, {} was not; {kept}",
                rpl.display(),
                wpath.display(),
                rpl.display()
            ));
        }
        // Saved: the recovery file of the old name and of the new go.
        self.forget_recovery();
        self.name = Some(name);
        self.world.path = wpath.clone();
        self.dirty = false;
        self.forget_recovery();
        Reply::ok(format!(
            "saved {} ({}) and {} ({})\n",
            rpl.display(),
            drive::counted(self.program.len() as u64, "line"),
            wpath.display(),
            drive::counted(self.world.names().len() as u64, "frame")
        ))
    }

    pub(crate) fn load(&mut self, arg: Option<&str>, confirmed: bool) -> Reply {
        let Some(arg) = arg else { return Reply::fail("LOAD needs a program's name: LOAD pins") };
        let name = program_name(arg);
        if self.dirty
            && let Some(ask) = self.confirm(
                confirmed,
                "unsaved changes will be lost: load anyway?".into(),
                format!("LOAD {}", name.display()),
            )
        {
            return ask;
        }
        let mut reply = self.load_files(&name, None);
        if reply.ok {
            reply.text.push_str(&self.find_recovery().unwrap_or_default());
        }
        reply
    }

    /// Reads `name.rpl` and its world (`world`, else `name.world.toml`
    /// if there is one); all or nothing.
    pub(crate) fn load_files(&mut self, name: &Path, world: Option<&Path>) -> Reply {
        let rpl = with_ext(name, "rpl");
        let kept = "what was loaded is kept";
        let text = match self.disk().read(&rpl).map(String::from_utf8) {
            Ok(Ok(t)) => t,
            Ok(Err(_)) => return Reply::fail(format!("{} is not UTF-8 text; {kept}", rpl.display())),
            Err(e) => return Reply::fail(format!("cannot read `{}`: {e}; {kept}", rpl.display())),
        };
        let (program, dropped) = match Program::from_rpl(&text) {
            Ok(p) => p,
            Err(e) => return Reply::fail(format!("{}: {e}; {kept}", rpl.display())),
        };
        let wpath = world.map_or_else(|| with_ext(name, "world.toml"), Path::to_path_buf);
        let doc = if world.is_some() || self.disk().exists(&wpath) {
            match self.read_doc(&wpath) {
                Ok(d) => d,
                Err(e) => return Reply::fail(format!("{e}; {kept}")),
            }
        } else {
            WorldDoc::empty(wpath.clone())
        };
        let frames = doc.names().len();
        self.program = program;
        self.world = doc;
        self.name = Some(name.to_path_buf());
        self.dirty = false;
        let mut out = format!(
            "loaded {} ({}) and {} ({})\n",
            rpl.display(),
            drive::counted(self.program.len() as u64, "line"),
            wpath.display(),
            drive::counted(frames as u64, "frame")
        );
        if dropped > 0 {
            out.push_str(&format!(
                "note: {} (comments, blank lines) not kept: the monitor holds one statement a line\n",
                drive::counted(dropped as u64, "line")
            ));
        }
        match self.check_lines() {
            Ok(c) if c.errors() > 0 => {
                out.push_str(&format!("{}: CHECK in RUN mode shows them\n", drive::counted(c.errors() as u64, "error")))
            }
            Ok(_) => {}
            Err(e) => out.push_str(&format!("could not be checked: {e}\n")),
        }
        Reply::ok(out)
    }

    /// Every diagnostic, rendered, with `rhino check`'s cap.
    fn rendered(&self, checked: &super::Checked) -> String {
        let shown = crate::render::SHOWN;
        let mut out: String = checked.findings.iter().take(shown).map(|f| f.rendered.as_str()).collect();
        if checked.findings.len() > shown {
            out.push_str(&format!("... and {} more, not shown\n", checked.findings.len() - shown));
        }
        out
    }

    pub(crate) fn check_command(&mut self) -> Reply {
        let checked = match self.check_whole(false, false) {
            Ok(c) => c,
            Err(e) => return Reply::fail(e.to_string()),
        };
        let mut out = self.rendered(&checked);
        let program = self.program_path().display().to_string();
        match &checked.outcome.summary {
            Some(s) => {
                out.push_str(&render::summary(&program, s));
                Reply::ok(out)
            }
            None => {
                out.push_str(&format!("error: {program}: {}\n", drive::counted(checked.errors() as u64, "error")));
                Reply { text: out, ok: false, effect: Effect::None }
            }
        }
    }

    pub(crate) fn sim(&mut self) -> Reply {
        let checked = match self.check_whole(false, true) {
            Ok(c) => c,
            Err(e) => return Reply::fail(e.to_string()),
        };
        let out = self.rendered(&checked);
        match checked.outcome.trace {
            Some(trace) => Reply::ok(out).with(Effect::Sim(Box::new(trace))),
            None => Reply {
                text: out + "error: the program has errors before its motion can be planned: nothing to simulate yet\n",
                ok: false,
                effect: Effect::None,
            },
        }
    }

    /// The drive file of the program in memory, or why there is none.
    fn drive_file(&mut self) -> Result<drive::DriveFile, Reply> {
        let checked = self.check_whole(true, false).map_err(|e| Reply::fail(e.to_string()))?;
        let out = self.rendered(&checked);
        match checked.outcome.drive {
            Some(file) => Ok(file),
            None => Err(Reply {
                text: format!("{out}error: no drive file: {}\n", drive::counted(checked.errors() as u64, "error")),
                ok: false,
                effect: Effect::None,
            }),
        }
    }

    fn drive_path(&self, arg: Option<&str>, what: &str) -> Result<PathBuf, Reply> {
        match (arg, &self.name) {
            (Some(a), _) => Ok(PathBuf::from(a)),
            (None, Some(n)) => Ok(with_ext(n, "rhd")),
            (None, None) => {
                Err(Reply::fail(format!("{what} needs the program's name for its drive file: SAVE name first")))
            }
        }
    }

    pub(crate) fn compile(&mut self, arg: Option<&str>) -> Reply {
        let path = match self.drive_path(arg, "COMPILE") {
            Ok(p) => p,
            Err(r) => return r,
        };
        let file = match self.drive_file() {
            Ok(f) => f,
            Err(r) => return r,
        };
        if let Err(e) = self.disk().write(&path, &drive::encode(&file)) {
            return Reply::fail(format!("cannot write the drive file `{}`: {e}", path.display()));
        }
        let h = &file.header;
        Reply::ok(format!(
            "compiled {} -> {}: {}, {}, estimated run time {}\n",
            self.program_path().display(),
            path.display(),
            drive::counted(h.segment_count, "segment"),
            drive::counted(h.sample_count, "sample"),
            drive::duration_text(drive::estimate_seconds(&file)),
        ))
    }

    pub(crate) fn dry(&mut self) -> Reply {
        match self.drive_file() {
            Ok(file) => Reply::ok(format!(
                "{}# estimated time: {} a pass\n",
                drive::dump::text(&file),
                drive::duration_text(drive::estimate_seconds(&file))
            )),
            Err(r) => r,
        }
    }

    pub(crate) fn robot(&mut self, rest: &str) -> Reply {
        let args: Vec<String> = rest.split_whitespace().map(str::to_string).collect();
        if !args.iter().any(|a| a == "--port" || a.starts_with("--port=")) {
            return Reply::fail("ROBOT needs the controller's port: ROBOT --port /dev/ttyUSB0");
        }
        if let Some(port) = self.connected_port() {
            // The monitor's own idea of where the arm is would be stale
            // after a run, and two hosts on one line answer each other.
            return Reply::fail(format!("the monitor holds the arm on {port} (CONNECT): DISCONNECT first, then ROBOT"));
        }
        let path = match self.drive_path(None, "ROBOT") {
            Ok(p) => p,
            Err(r) => return r,
        };
        let compiled = self.compile(Some(&path.display().to_string()));
        if !compiled.ok {
            return compiled;
        }
        compiled.with(Effect::Robot { drive: path, args })
    }
}
