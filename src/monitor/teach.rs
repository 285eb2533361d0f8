//! Teaching from the arm: CONNECT to a controller, HOME, JOG, WHERE,
//! HERE (the arm's pose as a frame), DISCONNECT. The arm is the one
//! device the monitor drives itself, through the player's library
//! (`rhino_play::pendant`): the port opened and probed as the player
//! opens it, the position known (the player's per-port state, or homing),
//! the state written ahead of every motion. Each jog is checked as a MOVE
//! is, against the arm's limits and the world's work cell
//! (`cell::jog`), before a byte is sent; a refused jog sends nothing.

use std::sync::atomic::Ordering;

use nalgebra::Isometry3;
use rhino_play::pendant::Pendant;

use super::jog;
use super::world::position_rpy;
use super::{Effect, Monitor, Reply};
use crate::kin::{Arm, CountsToLinks};
use crate::robot::{self, Profile};
use crate::span::Span;

/// The arm the monitor is connected to, with its profile's kinematics.
pub(crate) struct Connected {
    pendant: Pendant,
    profile: Profile,
    arm: Arm,
}

/// A number for a taught frame, to six decimals (mm, degrees): far finer
/// than a count, so that a MOVE to the frame rounds back to the arm's
/// counts (the world's other numbers are written to three).
fn exact(x: f64) -> String {
    let r = (x * 1e6).round() / 1e6;
    if r == 0.0 { "0".into() } else { format!("{r}") }
}

fn triple(v: [f64; 3], f: fn(f64) -> String) -> String {
    format!("[{}, {}, {}]", f(v[0]), f(v[1]), f(v[2]))
}

fn fixed1(x: f64) -> String {
    let s = format!("{x:.1}");
    if s == "-0.0" { "0.0".into() } else { s }
}

impl Monitor {
    pub(crate) fn connected(&self) -> bool {
        self.arm.is_some()
    }

    pub(crate) fn connected_port(&self) -> Option<String> {
        self.arm.as_ref().map(|c| c.pendant.port().to_string())
    }

    /// The arm's profile: the built-in the world names (else the XR-2).
    /// Only a built-in, for now: a profile file would have to be read
    /// through the [`super::Disk`] and checked as the pipeline checks it.
    fn teach_profile(&self) -> Result<Profile, String> {
        if let Some(r) = &self.config.robot {
            return Err(format!(
                "CONNECT teaches with a built-in robot profile, not `{}` (--robot): start `rhino ros` without it",
                r.display()
            ));
        }
        let (_, world, _) = self.world.load();
        let name = world.and_then(|w| w.robot.map(|(n, _)| n)).unwrap_or_else(|| "xr2".to_string());
        robot::load_builtin(&name).ok_or_else(|| {
            format!("CONNECT teaches with a built-in robot profile; the world names `{name}`, which is not one")
        })
    }

    pub(crate) fn connect(&mut self, rest: &str) -> Reply {
        if let Some(c) = &self.arm {
            return Reply::fail(format!("connected to {} already: DISCONNECT first", c.pendant.port()));
        }
        let port = rest.trim();
        if port.is_empty() || port.contains(char::is_whitespace) {
            return Reply::fail("CONNECT needs the controller's port: CONNECT /dev/ttyUSB0");
        }
        let profile = match self.teach_profile() {
            Ok(p) => p,
            Err(e) => return Reply::fail(e),
        };
        let pendant = match Pendant::connect(port, &profile.drive) {
            Ok(p) => p,
            Err(e) => return Reply::fail(format!("{e}\n  help: CONNECT takes a port the controller answers on")),
        };
        let arm = Arm::new(&profile);
        let known = pendant.counts().is_some();
        let mut text = format!("connected to {port}: the arm's robot profile `{}`\n", profile.name());
        let unknown = pendant.unknown_text();
        self.arm = Some(Connected { pendant, profile, arm });
        if known {
            text.push_str(&self.where_text());
            return Reply::ok(text);
        }
        text.push_str(&format!("{unknown}\n"));
        match self.confirm(false, "home the arm now?".into(), "HOME".into()) {
            Some(ask) => Reply { text, ..ask },
            None => Reply::ok(text),
        }
    }

    /// The connection, or why there is none.
    fn arm(&mut self, what: &str) -> Result<&mut Connected, Reply> {
        self.arm.as_mut().ok_or_else(|| Reply::fail(format!("{what} needs the arm: CONNECT PORT first")))
    }

    pub(crate) fn home_arm(&mut self, confirmed: bool) -> Reply {
        if let Err(r) = self.arm("HOME") {
            return r;
        }
        let question = "The arm will move: each motor C..F to its limit switch. Set the gripper open and the wrist roll at its mark (they have no switch). Home it?";
        if let Some(ask) = self.confirm(confirmed, question.into(), "HOME".into()) {
            return ask;
        }
        let Some(c) = self.arm.as_mut() else { return Reply::fail("HOME needs the arm") };
        match c.pendant.home() {
            Ok(_) => Reply::ok(format!("homed\n{}", self.where_text())),
            Err(e) => Reply::fail(e.to_string()),
        }
    }

    pub(crate) fn jog(&mut self, rest: &str) -> Reply {
        let keys = self.config.interactive;
        let c = match self.arm("JOG") {
            Ok(c) => c,
            Err(r) => return r,
        };
        let Some(from) = c.pendant.counts() else { return Reply::fail(c.pendant.unknown_text()) };
        if rest.is_empty() && keys {
            return Reply::ok("").with(Effect::JogKeys);
        }
        let to = match jog::parse(rest, &c.profile).and_then(|j| jog::target(&j, &c.profile, &c.arm, &from)) {
            Ok(t) => t,
            Err(e) => return Reply::fail(e),
        };
        let samples = crate::cell::jog::samples(&c.profile, &from, &to);
        if samples.is_empty() {
            return Reply::ok(format!("not moved: the jog is less than a count\n{}", self.where_text()));
        }
        let (mut map, world, world_diags) = self.world.load();
        let Some(world) = world.filter(|_| !world_diags.iter().any(|d| d.is_error())) else {
            return Reply::fail(
                "the world file has errors, so the work cell cannot be checked: nothing was sent (CHECK shows them)",
            );
        };
        let line = format!("JOG {rest}");
        let (file, _) = map.add("<typed>", line.clone().into_bytes());
        let span = Span::new(file, 0..line.len());
        let Some(c) = self.arm.as_mut() else { return Reply::fail("JOG needs the arm") };
        let diags = crate::cell::jog::check(&world, &c.profile, &c.arm, &from, &samples, span);
        let mut out = Vec::new();
        let _ = crate::render::render(&mut out, &map, &diags.0, self.config.format);
        let mut text = String::from_utf8_lossy(&out).into_owned();
        if diags.0.iter().any(|d| d.is_error()) {
            text.push_str("error: not moved: the jog was refused before anything was sent\n");
            return Reply { text, ok: false, effect: Effect::None };
        }
        let stop = self.config.arm_stop.clone().unwrap_or_default();
        stop.store(false, Ordering::SeqCst);
        let Some(c) = self.arm.as_mut() else { return Reply::fail("JOG needs the arm") };
        match c.pendant.go(&samples, &stop) {
            Ok(at) if Some(&at) == samples.last() => Reply::ok(text + &self.where_text()),
            Ok(_) => Reply::ok(format!(
                "{text}stopped (Ctrl-C) where a sample ended, short of the jog's end\n{}",
                self.where_text()
            )),
            Err(e) => Reply::fail(format!("{text}{e}")),
        }
    }

    /// Counts, link angles and the tip's pose (FK), or why not known.
    fn where_text(&self) -> String {
        let Some(c) = &self.arm else { return "not connected: CONNECT PORT\n".into() };
        let Some(counts) = c.pendant.counts() else { return format!("{}\n", c.pendant.unknown_text()) };
        let Some(to_links) = CountsToLinks::new(&c.profile) else {
            return "the profile's coupling cannot be inverted\n".into();
        };
        let q = to_links.links(&counts);
        let links: Vec<String> = c
            .profile
            .drive
            .joints
            .iter()
            .zip(&q)
            .map(|(j, x)| format!("{} {}°", j.name, fixed1(x.to_degrees())))
            .collect();
        let (p, rpy) = position_rpy(&c.arm.fk(&q));
        format!(
            "counts {}\nlinks  {}\ntip    position {} mm, rpy {}°\n",
            rhino_play::state::counts_text(&counts),
            links.join(", "),
            triple(p, fixed1),
            triple(rpy, fixed1)
        )
    }

    pub(crate) fn where_command(&mut self) -> Reply {
        match self.arm("WHERE") {
            Ok(_) => Reply::ok(self.where_text()),
            Err(r) => r,
        }
    }

    /// HERE, connected: the arm's tip (FK of its counts) as a frame, of
    /// the base or, with `RELATIVE frame`, of that frame (so that `MOVE
    /// frame name` goes there, and follows the frame when it moves).
    pub(crate) fn here_at_arm(&mut self, rest: &str) -> Reply {
        let usage = "HERE name [RELATIVE frame]";
        let words: Vec<&str> = rest.split_whitespace().collect();
        let (name, base) = match words.as_slice() {
            [name] => (*name, None),
            [name, rel, frame] if rel.eq_ignore_ascii_case("RELATIVE") => (*name, Some(*frame)),
            _ => return Reply::fail(format!("{usage}: e.g. HERE hole3, HERE hole3 RELATIVE block")),
        };
        let Some(c) = &self.arm else { return Reply::fail("HERE needs the arm") };
        let Some(counts) = c.pendant.counts() else { return Reply::fail(c.pendant.unknown_text()) };
        let Some(to_links) = CountsToLinks::new(&c.profile) else {
            return Reply::fail("the profile's coupling cannot be inverted");
        };
        let tip = c.arm.fk(&to_links.links(&counts));
        let t: Isometry3<f64> = match base {
            None => tip,
            Some(f) => match self.transform(f) {
                Some(b) => b.inverse() * tip,
                None => {
                    return Reply::fail(format!(
                        "there is no frame `{f}` (or the world has errors); FRAMES lists them"
                    ));
                }
            },
        };
        let (p, rpy) = position_rpy(&t);
        let form = format!("position = {}, rpy = {}", triple(p, exact), triple(rpy, exact));
        let mut reply = self.new_frame(&format!("{name} {form}"));
        if reply.ok {
            let of = base.map_or(String::new(), |f| format!(", relative to {f} (MOVE {f} {name} goes there)"));
            reply.text = format!("{}the arm at {}{of}\n", reply.text, rhino_play::state::counts_text(&counts));
        }
        reply
    }

    pub(crate) fn disconnect(&mut self) -> Reply {
        let Some(c) = self.arm.take() else { return Reply::fail("not connected: CONNECT PORT first") };
        let port = c.pendant.port().to_string();
        let path = c.pendant.state_path().to_path_buf();
        match c.pendant.disconnect() {
            Ok(Some(counts)) => Reply::ok(format!(
                "disconnected from {port}: the arm's state `{}` records it at {}; rhino-play starts from there\n",
                path.display(),
                rhino_play::state::counts_text(&counts)
            )),
            Ok(None) => Reply::ok(format!(
                "disconnected from {port}: where the arm is, is not known (`{}`): home it before playing\n",
                path.display()
            )),
            Err(e) => Reply::fail(format!("disconnected from {port}, but {e}")),
        }
    }
}
