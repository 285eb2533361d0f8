//! World mode: frames made, adjusted, composed, shown and removed in the
//! world file held in memory. A change that would add an error to the
//! world file is refused, with the world parser's diagnostic; the world
//! in memory is then as it was.

use std::collections::BTreeSet;
use std::path::Path;

use logos::Logos;
use nalgebra::{Isometry3, Matrix3, Rotation3};
use toml_edit::{InlineTable, Value};

use crate::name::key;
use crate::render;
use crate::syntax::token::{Token, is_keyword, is_name};
use crate::text::fixed;

use super::check::Stop;
use super::doc::{WorldDoc, parse_form};
use super::{Checked, Effect, Monitor, Reply};

/// A number as a person writes it: at most three decimals, no `-0`.
pub(crate) fn num(x: f64) -> String {
    let r = (x * 1000.0).round() / 1000.0;
    if r == 0.0 { "0".into() } else { format!("{r}") }
}

fn triple(v: [f64; 3]) -> String {
    format!("[{}, {}, {}]", num(v[0]), num(v[1]), num(v[2]))
}

/// Position (mm) and roll, pitch, yaw (degrees; R = Rz·Ry·Rx, as the
/// world file's `rpy`).
pub(crate) fn position_rpy(t: &Isometry3<f64>) -> ([f64; 3], [f64; 3]) {
    let p = t.translation.vector;
    let (r, pi, y) = t.rotation.euler_angles();
    ([p.x, p.y, p.z], [r.to_degrees(), pi.to_degrees(), y.to_degrees()])
}

fn describe(t: &Isometry3<f64>) -> String {
    let (p, rpy) = position_rpy(t);
    format!("position {} mm, rpy {}°", triple(p), triple(rpy))
}

fn matrix(t: &Isometry3<f64>) -> String {
    let m = t.to_homogeneous();
    (0..4)
        .map(|r| format!("  {}\n", (0..4).map(|c| format!("{:>9}", fixed(m[(r, c)], 3))).collect::<String>()))
        .collect()
}

fn check_name(name: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err("a frame name is needed".into());
    }
    if is_keyword(name) {
        return Err(format!("`{name}` is a keyword of the task language and cannot name a frame"));
    }
    if !is_name(name) {
        return Err(format!(
            "`{name}` cannot name a frame: a name is letters, digits and `_`, not starting with a digit"
        ));
    }
    Ok(())
}

impl Monitor {
    /// A frame's transform, if the world resolves it.
    pub(crate) fn transform(&self, name: &str) -> Option<Isometry3<f64>> {
        let (_, world, _) = self.world.load();
        world?.get(name).map(|f| f.transform)
    }

    /// The world's errors, rendered.
    fn world_errors(&self, doc: &WorldDoc) -> (usize, Vec<(String, String)>) {
        let (map, _, diags) = doc.load();
        let errors: Vec<(String, String)> = diags
            .iter()
            .filter(|d| d.is_error())
            .map(|d| {
                let mut out = Vec::new();
                let _ = render::render(&mut out, &map, std::slice::from_ref(d), self.config.format);
                (d.message.clone(), String::from_utf8_lossy(&out).into_owned())
            })
            .collect();
        (errors.len(), errors)
    }

    /// Takes `next` as the world unless it has errors the world in memory
    /// does not have.
    fn change_world(&mut self, next: WorldDoc, done: String) -> Reply {
        let (before, old) = self.world_errors(&self.world);
        let (after, new) = self.world_errors(&next);
        if after > before {
            let mut text: String =
                new.iter().filter(|(m, _)| !old.iter().any(|(o, _)| o == m)).map(|(_, r)| r.clone()).collect();
            text.push_str("error: not changed: the world file would not check\n");
            return Reply { text, ok: false, effect: Effect::None };
        }
        self.world = next;
        let warning = self.changed().unwrap_or_default();
        Reply::ok(done + &warning)
    }

    pub(crate) fn new_frame(&mut self, rest: &str) -> Reply {
        let (name, form) = rest.split_once(char::is_whitespace).unwrap_or((rest, ""));
        if let Err(e) = check_name(name) {
            return Reply::fail(format!("{e}: NEW name FORM"));
        }
        if let Some(old) = self.world.find(name) {
            return Reply::fail(format!("frame `{old}` exists: ADJUST it, or DELETE it first"));
        }
        let form = form.trim();
        if form.is_empty() {
            if self.config.interactive {
                return Reply::ok("").with(Effect::AskFrame { name: name.to_string() });
            }
            return Reply::fail(format!(
                "NEW {name} needs its form here (only a terminal is asked for N, O, A and P): NEW {name} position = [x, y, z], rpy = [r, p, y]"
            ));
        }
        let t = match parse_form(form) {
            Ok(t) => t,
            Err(e) => return Reply::fail(e),
        };
        let mut next = self.world.clone();
        next.insert(name, &t);
        let mut reply = self.change_world(next, String::new());
        if reply.ok {
            reply.text = match self.transform(name) {
                Some(t) => format!("new frame {name}: {}\n", describe(&t)),
                None => format!("new frame {name}\n"),
            };
        }
        reply
    }

    pub(crate) fn adjust(&mut self, rest: &str) -> Reply {
        let (name, form) = rest.split_once(char::is_whitespace).unwrap_or((rest, ""));
        let Some(name) = self.world.find(name) else {
            return Reply::fail(format!("there is no frame `{name}`; FRAMES lists them: ADJUST name FORM"));
        };
        let t = match parse_form(form.trim()) {
            Ok(t) => t,
            Err(e) => return Reply::fail(e),
        };
        let before_t = self.transform(&name);
        let before = match self.check_lines() {
            Ok(c) => Some(c),
            Err(Stop::Cancelled) => {
                return Reply::fail(format!("ADJUST {name} stopped (Ctrl-C): the world is as it was"));
            }
            Err(Stop::Failed(_)) => None,
        };
        let mut next = self.world.clone();
        next.adjust(&name, &t);
        let reply = self.change_world(next, String::new());
        if !reply.ok {
            return reply;
        }
        let mut out = reply.text;
        for (when, t) in [("before", before_t), ("after", self.transform(&name))] {
            match t {
                Some(t) => out.push_str(&format!("{name} {when}: {}\n{}", describe(&t), matrix(&t))),
                None => out.push_str(&format!("{name} {when}: not resolved (the world has errors)\n")),
            }
        }
        out.push_str(&self.moves_changed(&name, before.as_ref()));
        Reply::ok(out)
    }

    /// For each MOVE that uses `frame`: what its check says now, beside
    /// what it said before.
    fn moves_changed(&mut self, frame: &str, before: Option<&Checked>) -> String {
        let lines = self.lines_using(frame);
        if lines.is_empty() {
            return format!("no MOVE uses {frame}\n");
        }
        let after = match self.check_lines() {
            Ok(c) => c,
            Err(e) => return format!("the MOVEs could not be checked: {e}\n"),
        };
        let status =
            |c: Option<&Checked>, n: u32| c.and_then(|c| c.on_line(n).find(|f| f.error).map(|f| f.message.clone()));
        let mut out = format!("MOVEs that use {frame}:\n");
        for n in lines {
            let text = self.program.get(n).unwrap_or_default();
            let verdict = match (status(before, n), status(Some(&after), n)) {
                (None, None) => "fine, as before".to_string(),
                (Some(was), None) => format!("now fine (was: {was})"),
                (None, Some(now)) => format!("now fails: {now}"),
                (Some(was), Some(now)) if was == now => format!("still fails: {now}"),
                (Some(was), Some(now)) => format!("now fails: {now} (was: {was})"),
            };
            out.push_str(&format!("  {n:>4} {text}: {verdict}\n"));
        }
        out
    }

    /// The frames whose transform depends on `frame`: itself and every
    /// frame defined from one of them.
    fn dependents(&self, frame: &str) -> BTreeSet<String> {
        let mut set = BTreeSet::from([key(frame)]);
        loop {
            let more: Vec<String> = self
                .world
                .names()
                .into_iter()
                .filter(|n| !set.contains(&key(n)) && self.world.define_of(n).iter().any(|d| set.contains(&key(d))))
                .map(|n| key(&n))
                .collect();
            if more.is_empty() {
                return set;
            }
            set.extend(more);
        }
    }

    /// The MOVE lines whose pose depends on `frame`.
    pub(crate) fn lines_using(&self, frame: &str) -> Vec<u32> {
        let deps = self.dependents(frame);
        self.program
            .lines()
            .filter(|(_, text)| {
                let tokens: Vec<Token<'_>> = Token::lexer(text).filter_map(Result::ok).collect();
                tokens.contains(&Token::Move)
                    && tokens.iter().any(|t| matches!(t, Token::Ident(s) if deps.contains(&key(s))))
            })
            .map(|(n, _)| n)
            .collect()
    }

    pub(crate) fn define(&mut self, rest: &str) -> Reply {
        let usage = "DEFINE name = A B ... (or A MID B)";
        let Some((name, parts)) = rest.split_once('=') else { return Reply::fail(format!("{usage}: `=` is missing")) };
        let name = name.trim();
        if let Err(e) = check_name(name) {
            return Reply::fail(format!("{e}: {usage}"));
        }
        if let Some(old) = self.world.find(name) {
            return Reply::fail(format!("frame `{old}` exists: ADJUST {old} define = \"...\", or DELETE it first"));
        }
        let words: Vec<&str> = parts.split_whitespace().collect();
        if words.is_empty() {
            return Reply::fail(format!("{usage}: name the frames to compose"));
        }
        let mut t = InlineTable::new();
        t.insert("define", Value::from(words.join(" ")));
        let mut next = self.world.clone();
        next.insert(name, &t);
        let mut reply = self.change_world(next, String::new());
        if reply.ok {
            reply.text = self
                .transform(name)
                .map_or(String::new(), |t| format!("{name} = {}: {}\n", words.join(" "), describe(&t)));
        }
        reply
    }

    pub(crate) fn delete_frame(&mut self, rest: &str) -> Reply {
        let Some(name) = self.world.find(rest.trim()) else {
            return Reply::fail(format!("there is no frame `{}`; FRAMES lists them", rest.trim()));
        };
        let users: Vec<String> = self
            .world
            .names()
            .into_iter()
            .filter(|n| self.world.define_of(n).iter().any(|d| key(d) == key(&name)))
            .collect();
        if !users.is_empty() {
            return Reply::fail(format!(
                "{} defined from {name}: delete or redefine them first",
                users.join(", ") + if users.len() == 1 { " is" } else { " are" }
            ));
        }
        let lines = self.lines_using(&name);
        let mut next = self.world.clone();
        next.remove(&name);
        let note = match lines.len() {
            0 => String::new(),
            _ => format!(
                "; lines {} name it and no longer check",
                lines.iter().map(u32::to_string).collect::<Vec<_>>().join(", ")
            ),
        };
        self.change_world(next, format!("deleted frame {name}{note}\n"))
    }

    pub(crate) fn show(&mut self, rest: &str) -> Reply {
        let Some(name) = self.world.find(rest.trim()) else {
            return Reply::fail(format!("there is no frame `{}`; FRAMES lists them", rest.trim()));
        };
        let form = self.world.form_text(&name).unwrap_or_default();
        match self.transform(&name) {
            Some(t) => Reply::ok(format!("{name}: {form}\n{}{}\n", matrix(&t), describe(&t))),
            None => {
                let (_, errors) = self.world_errors(&self.world);
                let mut text: String = errors.into_iter().map(|(_, r)| r).collect();
                text.push_str(&format!("error: {name} does not resolve while the world has errors\n"));
                Reply { text, ok: false, effect: Effect::None }
            }
        }
    }

    pub(crate) fn frames(&mut self) -> Reply {
        let names = self.world.names();
        if names.is_empty() {
            return Reply::ok("no frames yet: NEW name FORM makes one\n");
        }
        let width = names.iter().map(String::len).max().unwrap_or(0);
        let mut out = String::new();
        for n in &names {
            let mut used: Vec<String> = Vec::new();
            let lines: Vec<String> = self.lines_using(n).iter().map(u32::to_string).collect();
            if !lines.is_empty() {
                used.push(format!("lines {}", lines.join(", ")));
            }
            let frames: Vec<String> =
                names.iter().filter(|m| self.world.define_of(m).iter().any(|d| key(d) == key(n))).cloned().collect();
            if !frames.is_empty() {
                used.push(format!("frames {}", frames.join(", ")));
            }
            let used = if used.is_empty() { "unused".to_string() } else { format!("used by {}", used.join("; ")) };
            out.push_str(&format!("  {n:<width$}  {}  ({used})\n", self.world.form_text(n).unwrap_or_default()));
        }
        Reply::ok(out)
    }

    /// A world file read from the disk; its errors (if it parses as TOML)
    /// are the user's to fix in the monitor.
    pub(crate) fn read_doc(&mut self, path: &Path) -> Result<WorldDoc, String> {
        let bytes =
            self.disk().read(path).map_err(|e| format!("cannot read the world file `{}`: {e}", path.display()))?;
        let text = String::from_utf8(bytes).map_err(|_| format!("{} is not UTF-8 text", path.display()))?;
        WorldDoc::parse(path.to_path_buf(), &text)
    }

    pub(crate) fn read_world(&mut self, rest: &str) -> Reply {
        if rest.is_empty() {
            return Reply::fail("READ needs a world file: READ cell.world.toml");
        }
        let doc = match self.read_doc(Path::new(rest)) {
            Ok(d) => d,
            Err(e) => return Reply::fail(format!("{e}; the world in memory is kept")),
        };
        let (errors, rendered) = self.world_errors(&doc);
        let frames = doc.names().len();
        self.world = doc;
        let mut text: String = rendered.into_iter().map(|(_, r)| r).collect();
        text.push_str(&self.changed().unwrap_or_default());
        text.push_str(&format!("read {rest}: {}", rhino_drive::counted(frames as u64, "frame")));
        if errors > 0 {
            text.push_str(&format!(
                ", {}: fix them here with ADJUST and DELETE",
                rhino_drive::counted(errors as u64, "error")
            ));
        }
        text.push('\n');
        Reply::ok(text)
    }

    pub(crate) fn store(&mut self, arg: Option<&str>) -> Reply {
        let path = arg.map_or_else(|| self.world.path.clone(), Into::into);
        match self.disk().write(&path, self.world.text().as_bytes()) {
            Ok(()) => Reply::ok(format!(
                "stored {} in {}\n",
                rhino_drive::counted(self.world.names().len() as u64, "frame"),
                path.display()
            )),
            Err(e) => Reply::fail(format!("cannot write `{}`: {e}; nothing was changed", path.display())),
        }
    }

    pub(crate) fn here(&mut self, rest: &str) -> Reply {
        if self.connected() {
            return self.here_at_arm(rest);
        }
        let name = rest.trim();
        if let Err(e) = check_name(name) {
            return Reply::fail(format!("{e}: HERE name"));
        }
        let checked = match self.check_whole(false, true) {
            Ok(c) => c,
            Err(e) => return Reply::fail(e.to_string()),
        };
        let Some(last) = checked.outcome.trace.as_ref().and_then(|t| t.samples.last().cloned()) else {
            return Reply::fail("HERE needs a program whose motion can be planned: CHECK shows what stops it");
        };
        let m = last.tip;
        let rot = Rotation3::from_matrix(&Matrix3::from_fn(|r, c| m[r][c]));
        let t = Isometry3::from_parts(nalgebra::Translation3::new(m[0][3], m[1][3], m[2][3]), rot.into());
        let (p, rpy) = position_rpy(&t);
        let form = format!("position = {}, rpy = {}", triple(p), triple(rpy));
        let mut reply = self.new_frame(&format!("{name} {form}"));
        reply.text = format!(
            "not connected to a controller: HERE takes the tip where the program in memory leaves the arm\n{}",
            reply.text
        );
        reply
    }
}
