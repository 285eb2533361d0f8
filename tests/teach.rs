//! Teaching from the arm in `rhino ros`, on `rhino virtual-mark3` with
//! its default switches and speed: a script piped to the monitor homes
//! the arm, jogs it to a pose, stores it with HERE, jogs away, moves to
//! the taught frame in a program and compiles it; `rhino-play` then plays
//! the file from where DISCONNECT left the arm, and the controller ends at
//! the taught counts exactly. A jog past a limit or into an object is
//! refused with its diagnostic, and the controller executes nothing;
//! Ctrl-C stops a jog where a sample ends, and a kill leaves the arm's
//! state saying its position is not known.

mod common;
#[path = "rig/mod.rs"]
mod rig;
#[allow(dead_code)]
#[path = "ros/terminal.rs"]
mod terminal;

use std::io::{BufRead, BufReader, Read, Write};
use std::path::Path;
use std::process::{Child, ChildStdout, Command, Stdio};

use common::ros;

/// The virtual Mark III as it starts by default, logging the moves it
/// executes.
struct Controller {
    child: Child,
    out: BufReader<ChildStdout>,
    port: String,
}

impl Controller {
    fn start(log: &Path) -> Controller {
        let mut child = Command::new(env!("CARGO_BIN_EXE_rhino"))
            .args(["virtual-mark3", "--log", log.to_str().unwrap()])
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .spawn()
            .unwrap();
        let mut out = BufReader::new(child.stdout.take().unwrap());
        let mut port = String::new();
        out.read_line(&mut port).unwrap();
        Controller { child, out, port: port.trim().to_string() }
    }

    /// The counts A..F its motors rest at, once stopped.
    fn finish(mut self) -> String {
        Command::new("kill").args(["-TERM", &self.child.id().to_string()]).status().unwrap();
        let mut rest = String::new();
        self.out.read_to_string(&mut rest).unwrap();
        self.child.wait().unwrap();
        let line = rest.lines().find(|l| l.starts_with("final ")).unwrap_or_else(|| panic!("no final line: {rest}"));
        line["final ".len()..].split(' ').take(6).collect::<Vec<_>>().join(" ")
    }
}

impl Drop for Controller {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn moves(log: &Path) -> Vec<String> {
    rig::moves(log)
}

fn workdir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let world = Path::new(rig::ROOT).join("examples/pins.world.toml");
    std::fs::copy(world, dir.path().join("pins.world.toml")).unwrap();
    dir
}

/// The counts after `the arm at ` in a HERE's reply.
fn taught_counts(out: &str) -> String {
    let line = out.lines().find_map(|l| l.strip_prefix("the arm at ")).unwrap_or_else(|| panic!("no HERE: {out}"));
    line.split(',').next().unwrap().to_string()
}

#[test]
fn a_frame_taught_at_the_arm_is_played_back_to_its_counts_exactly() {
    let dir = workdir();
    let log = dir.path().join("vc.log");
    let vc = Controller::start(&log);
    let script = format!(
        "CONNECT {port}\nHOME\nJOG E +60\nJOG JOINT 3 -20\nJOG TOOL Z -10\nWHERE\nWORLD\nHERE taught\n\
         HERE above_block RELATIVE block\nJOG F +100\nJOG JOINT shoulder -4\nEDIT\nMOVE taught\nMOVE pin1 approach\n\
         MOVE block above_block\nEND\nRUN\nROBOT --port {port}\nCOMPILE\nDISCONNECT\nROBOT --port {port}\n",
        port = vc.port
    );
    let (out, code) = ros(dir.path(), &["teach", "--world", "pins.world.toml", "--keep-going"], &script);
    // ROBOT is refused while the monitor holds the port, and after
    // DISCONNECT the player (in process) refuses to start off the file's
    // start without --go-to-start.
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("(CONNECT): DISCONNECT first, then ROBOT"), "{out}");
    assert!(out.contains("not at the file's start"), "{out}");
    assert!(out.contains("is not known") && out.contains("HOME drives motors C..F"), "{out}");
    assert!(out.contains("homed\ncounts A0 B0 C-49 D-49 E-49 F-49"), "{out}");
    let taught = taught_counts(&out);
    assert!(out.contains("new frame taught: position"), "{out}");
    assert!(out.contains("relative to block (MOVE block above_block goes there)"), "{out}");
    assert!(out.contains("compiled teach.rpl -> teach.rhd"), "{out}");
    assert!(out.contains("rhino-play starts from there"), "{out}");
    // The world in memory got the frame, its layout kept around it.
    let state = std::fs::read_to_string(dir.path().join(format!("state/rhino/arms/{}", vc.port.replace('/', "_"))));
    let away = state.unwrap().lines().find_map(|l| l.strip_prefix("counts ").map(str::to_string)).unwrap();
    assert_ne!(away, taught, "the arm was jogged away from the taught pose");

    let played = Command::new(rig::rhino_play())
        .arg(dir.path().join("teach.rhd"))
        .args(["--port", &vc.port, "--yes", "--quiet", "--go-to-start"])
        .env("XDG_STATE_HOME", dir.path().join("state"))
        .output()
        .unwrap();
    assert!(played.status.success(), "{}", rig::text(&played));
    // Ended at `block above_block`, the same pose as `taught`.
    assert_eq!(vc.finish(), taught, "{out}");
}

/// The arm's state says "not known" while a jog moves it: a monitor
/// killed mid-jog leaves no counts for the player to trust.
#[test]
fn a_monitor_killed_while_jogging_leaves_the_position_unknown() {
    let dir = workdir();
    let vc = Controller::start(&dir.path().join("vc.log"));
    let (out, code) = ros(dir.path(), &["pins"], &format!("CONNECT {}\nHOME\nDISCONNECT\n", vc.port));
    assert_eq!(code, 0, "{out}");
    let state = dir.path().join(format!("state/rhino/arms/{}", vc.port.replace('/', "_")));
    assert!(std::fs::read_to_string(&state).unwrap().contains("\ncounts A0 B0 C-49"));
    // Some 6 s of waist at 150 counts a second.
    let mut child = Command::new(env!("CARGO_BIN_EXE_rhino"))
        .current_dir(dir.path())
        .args(["ros", "pins"])
        .env("XDG_STATE_HOME", dir.path().join("state"))
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    stdin.write_all(format!("CONNECT {}\nJOG F +900\n", vc.port).as_bytes()).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(2500));
    child.kill().unwrap();
    child.wait().unwrap();
    let text = std::fs::read_to_string(&state).unwrap();
    assert!(text.contains("profile ") && !text.contains("counts"), "{text}");
    let (out, code) = ros(dir.path(), &["pins"], &format!("CONNECT {}\nJOG F +1\n", vc.port));
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("is not known") && out.contains("HOME"), "{out}");
    vc.finish();
}

#[test]
fn a_jog_past_a_limit_or_into_an_object_is_refused_and_nothing_is_sent() {
    let dir = workdir();
    let log = dir.path().join("vc.log");
    let vc = Controller::start(&log);
    let script = format!("CONNECT {}\nHOME\nWHERE\n", vc.port);
    let (out, code) = ros(dir.path(), &["pins", "--world", "pins.world.toml"], &script);
    assert_eq!(code, 0, "{out}");
    let homed = moves(&log);
    assert!(!homed.is_empty());
    // Above the block: down 330 mm goes into its top face.
    let script = format!("CONNECT {}\nJOG F +2000\nJOG TOOL Z -330\nJOG JOINT 3 +140\nWHERE\n", vc.port);
    let (out, code) = ros(dir.path(), &["pins", "--world", "pins.world.toml", "--keep-going"], &script);
    assert_eq!(code, 1, "{out}");
    for says in [
        "[E0604] Error: this JOG needs motor F at 1951 counts, outside its range -964 to 964",
        "Help: motor F can go +1013 counts from here",
        "[E0613] Error: the left finger runs into `block` during this motion, 10.0 mm deep",
        "`block` is here in the world file",
        "[E0603] Error: this JOG takes the elbow link to 140.0°, outside its range -135 to 135°",
        "Help: the elbow link can turn +135.0° from here (0.0°)",
        "error: not moved: the jog was refused before anything was sent",
        "counts A0 B0 C-49 D-49 E-49 F-49",
    ] {
        assert!(out.contains(says), "{says}:\n{out}");
    }
    assert_eq!(out.matches("error: not moved").count(), 3, "{out}");
    assert_eq!(moves(&log), homed, "a refused jog sent the controller nothing it executed");
    // Nothing known, nothing moved: a jog before homing is refused too.
    std::fs::remove_dir_all(dir.path().join("state")).unwrap();
    let (out, code) = ros(dir.path(), &["pins"], &format!("CONNECT {}\nJOG E +5\n", vc.port));
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("is not known") && out.contains("HOME"), "{out}");
    assert_eq!(moves(&log), homed);
    // A state that cannot be believed is no position either: HOME is
    // still there to find the arm.
    let state = dir.path().join(format!("state/rhino/arms/{}", vc.port.replace('/', "_")));
    std::fs::create_dir_all(state.parent().unwrap()).unwrap();
    std::fs::write(&state, "rhino-play arm 2\ncounts nonsense\n").unwrap();
    let (out, code) = ros(dir.path(), &["pins"], &format!("CONNECT {}\nJOG E +5\n", vc.port));
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("connected to") && out.contains("is damaged") && out.contains("HOME drives"), "{out}");
    assert_eq!(moves(&log), homed);
    vc.finish();
}

/// The monitor on pins at a terminal in `dir`, connected to `vc`, the
/// arm's state at the reference as a run that ended there leaves it: the
/// session, the state's store, and what CONNECT printed.
fn connected_at_a_terminal(dir: &Path, vc: &Controller) -> (terminal::Session, rhino_play::state::Store, String) {
    let store = rhino_play::state::Store::under(&dir.join("state"), &vc.port);
    let at_rest =
        rhino_play::state::ArmState { counts: Some([0; 6]), journal: None, profile: Some(rhino_drive::xr2()) };
    store.save(&at_rest).unwrap();
    let mut t = terminal::Session::start(dir, &["pins", "--world", "pins.world.toml"]);
    t.expect("ROS> ");
    t.send(&format!("CONNECT {}\r", vc.port));
    let connected = t.expect("ROS> ");
    (t, store, connected)
}

/// Ctrl-C at a terminal during a JOG stops the arm where the sample under
/// way is done: the prompt comes back, and WHERE, the arm's state and the
/// controller agree on where it rests.
#[test]
fn ctrl_c_stops_a_jog_where_a_sample_ends() {
    let dir = workdir();
    let vc = Controller::start(&dir.path().join("vc.log"));
    let (mut t, store, connected) = connected_at_a_terminal(dir.path(), &vc);
    assert!(connected.contains("counts A0 B0 C0 D0 E0 F0"), "{connected}");
    // Some 4 s of waist at 150 counts a second.
    t.send("JOG F +600\r");
    std::thread::sleep(std::time::Duration::from_millis(1500));
    t.send("\x03");
    t.expect("stopped (Ctrl-C) where a sample ended, short of the jog's end");
    let shown = t.expect("ROS> ");
    let counts = shown.lines().find_map(|l| l.strip_prefix("counts ")).unwrap().trim().to_string();
    assert!(!counts.ends_with(" F0") && !counts.ends_with(" F600"), "{shown}");
    t.send("DISCONNECT\r");
    t.expect("rhino-play starts from there");
    t.expect("ROS> ");
    t.send("QUIT\r");
    assert_eq!(t.finish(), Some(0));
    assert_eq!(store.load().unwrap().counts.map(|c| rhino_play::state::counts_text(&c)), Some(counts.clone()));
    assert_eq!(vc.finish(), counts);
}

/// JOG alone at a terminal: the arrow keys jog, each key a JOG line
/// checked and sent as a typed one; `+` a coarser step; `q` back.
#[test]
fn the_arrow_keys_jog_the_arm() {
    let dir = workdir();
    let vc = Controller::start(&dir.path().join("vc.log"));
    let (mut t, _, _) = connected_at_a_terminal(dir.path(), &vc);
    t.send("JOG\r");
    t.expect("jog step 10 counts> ");
    t.send("\x1b[C");
    t.expect("counts A0 B0 C0 D0 E0 F10");
    t.expect("jog step 10 counts> ");
    t.send("+");
    t.expect("jog step 20 counts> ");
    t.send("\x1b[A");
    t.expect("counts A0 B0 C0 D0 E20 F10");
    t.expect("jog step 20 counts> ");
    t.send("q");
    t.expect("ROS> ");
    t.send("DISCONNECT\r");
    t.expect("rhino-play starts from there");
    t.expect("ROS> ");
    t.send("QUIT\r");
    assert_eq!(t.finish(), Some(0));
    assert_eq!(vc.finish(), "A0 B0 C0 D0 E20 F10");
}
