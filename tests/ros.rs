//! `rhino ros`, the monitor. Transcripts: every `tests/ros/NAME.ros` is
//! fed to the binary on standard input (not a terminal: echoed, nothing
//! asked) in a fresh folder holding copies of four of `examples/`, and what it
//! prints, with its exit status, is compared with `NAME.out` beside it
//! (`RHINO_BLESS=1` rewrites them). A first line `# args: ...` gives the
//! arguments after `ros`. The monitor without a terminal (its questions as
//! effects), and the binary on a pseudo-terminal (`ros/terminal.rs`).

mod common;
#[path = "ros/terminal.rs"]
mod terminal;
#[path = "ros/tmux.rs"]
mod tmux;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use common::ros;
use rhino::monitor::{Config, Disk, Effect, Monitor};

/// A folder with some of the examples in it, as a user's working folder:
/// a fixed set, so that a new example does not change every `LIST FILES`.
fn workdir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    for name in ["cell", "pins", "pins_mid", "shuttle"] {
        for ext in ["rpl", "world.toml"] {
            let file = format!("{name}.{ext}");
            std::fs::copy(examples.join(&file), dir.path().join(&file)).unwrap();
        }
    }
    dir
}

/// A transcript without the places that differ from run to run: the
/// folder it ran in, and a recovery file's hash of it.
fn placeless(text: &str, dir: &Path) -> String {
    let text = text.replace(&dir.display().to_string(), "$DIR");
    let mut out = String::new();
    let mut rest = text.as_str();
    while let Some(at) = rest.find(".toml") {
        let (head, tail) = rest.split_at(at);
        let hex = head.len() - head.trim_end_matches(|c: char| c.is_ascii_hexdigit()).len();
        if hex == 16 && head[..head.len() - hex].ends_with('-') {
            out.push_str(&head[..head.len() - hex]);
            out.push_str("HASH");
        } else {
            out.push_str(head);
        }
        out.push_str(".toml");
        rest = &tail[".toml".len()..];
    }
    out.push_str(rest);
    out
}

#[test]
fn transcripts() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut scripts: Vec<PathBuf> = std::fs::read_dir(root.join("tests/ros"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ros"))
        .collect();
    scripts.sort();
    assert!(scripts.len() >= 6, "expected the transcripts, found {}", scripts.len());
    let mut failures = Vec::new();
    for script in &scripts {
        let text = std::fs::read_to_string(script).unwrap();
        let args: Vec<&str> = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# args:"))
            .map(|a| a.split_whitespace().collect())
            .unwrap_or_default();
        let dir = workdir();
        let (out, code) = ros(dir.path(), &args, &text);
        let actual = format!("{}--- exit {code}\n", placeless(&out, dir.path()));
        if let Some(f) = common::compare(&script.with_extension("out"), &actual) {
            failures.push(f);
        }
    }
    assert!(failures.is_empty(), "{} transcript(s) differ:\n\n{}", failures.len(), failures.join("\n"));
}

/// The paper's Table 3 typed in line by line, its frames made with NEW,
/// then SAVE: the files compile to the drive file `examples/pins.rpl` does.
#[test]
fn table3_typed_in_compiles_to_the_examples_drive_file() {
    let dir = workdir();
    let script = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/ros/table3.ros")).unwrap();
    let (out, code) = ros(dir.path(), &[], &script);
    assert_eq!(code, 0, "{out}");
    let saved = std::fs::read_to_string(dir.path().join("table3.rpl")).unwrap();
    let example = std::fs::read_to_string(dir.path().join("pins.rpl")).unwrap();
    assert_eq!(saved, example, "numbered as the paper's Table 3");
    let rhino =
        |args: &[&str]| Command::new(env!("CARGO_BIN_EXE_rhino")).current_dir(dir.path()).args(args).output().unwrap();
    for (program, drive) in [("table3.rpl", "table3.rhd"), ("pins.rpl", "pins.rhd")] {
        let o = rhino(&["compile", program, "-o", drive]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let diff = rhino(&["diff", "pins.rhd", "table3.rhd"]);
    assert_eq!(diff.status.code(), Some(0), "{}", String::from_utf8_lossy(&diff.stdout));
}

/// `--script FILE` reads the file as a pipe is read; a failing command
/// stops it with status 1 unless `--keep-going`.
#[test]
fn script_flag_stops_at_the_first_failure_unless_keep_going() {
    let dir = workdir();
    std::fs::write(dir.path().join("s.ros"), "WORLD\nSHOW nothing\nFRAMES\n").unwrap();
    let (out, code) = ros(dir.path(), &["pins", "--script", "s.ros"], "");
    assert_eq!(code, 1, "{out}");
    assert!(!out.contains("WORLD> FRAMES"), "stopped at the failure:\n{out}");
    let (out, code) = ros(dir.path(), &["pins", "--script", "s.ros", "--keep-going"], "");
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("WORLD> FRAMES") && out.contains("pin1"), "{out}");
    let (out, code) = ros(dir.path(), &["--script", "missing.ros"], "");
    assert_eq!(code, 2, "{out}");
}

/// Files in memory, for the monitor without a terminal.
#[derive(Default)]
struct Memory(std::collections::BTreeMap<PathBuf, Vec<u8>>);

impl Disk for Memory {
    fn read(&mut self, path: &Path) -> std::io::Result<Vec<u8>> {
        self.0.get(path).cloned().ok_or_else(|| std::io::ErrorKind::NotFound.into())
    }
    fn write(&mut self, path: &Path, bytes: &[u8]) -> std::io::Result<()> {
        self.0.insert(path.to_path_buf(), bytes.to_vec());
        Ok(())
    }
    fn exists(&mut self, path: &Path) -> bool {
        self.0.contains_key(path)
    }
    fn list(&mut self, _: &Path) -> std::io::Result<Vec<String>> {
        Ok(self.0.keys().map(|p| p.display().to_string()).collect())
    }
    fn remove(&mut self, path: &Path) -> std::io::Result<()> {
        self.0.remove(path).map(drop).ok_or_else(|| std::io::ErrorKind::NotFound.into())
    }
}

fn pins_monitor(interactive: bool) -> Monitor {
    let mut disk = Memory::default();
    for name in ["pins.rpl", "pins.world.toml"] {
        let bytes = std::fs::read(format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap();
        disk.0.insert(name.into(), bytes);
    }
    let mut m = Monitor::new(Config { interactive, ..Config::default() }, Box::new(disk));
    assert!(m.open(Path::new("pins"), None).ok);
    m
}

/// A SAVE names a file, never a folder: `.`, `sub/`, `/` and a bare
/// `.rpl` are refused with what a name must be, and nothing is written.
#[test]
fn a_save_name_is_a_file_name() {
    let mut m = pins_monitor(false);
    for bad in ["SAVE .", "SAVE ..", "SAVE sub/", "SAVE /", "SAVE .rpl", "SAVE cell/."] {
        let r = m.execute(bad);
        assert!(!r.ok, "{bad}: {}", r.text);
        assert!(r.text.contains("a program is saved under a file name"), "{bad}: {}", r.text);
    }
    let r = m.execute("SAVE cell/pins2");
    assert!(r.ok, "{}", r.text);
    assert!(r.text.contains("cell/pins2.rpl") && r.text.contains("cell/pins2.world.toml"), "{}", r.text);
}

/// At a terminal, what needs the person comes back as an effect: the
/// question before destroying work, the line to edit in place, the frame
/// to ask for; the state is unchanged until the answer.
#[test]
fn questions_are_effects_and_change_nothing_until_answered() {
    let mut m = pins_monitor(true);
    assert!(m.execute("EDIT").ok);
    let r = m.execute("MODIFY 3");
    assert!(matches!(&r.effect, Effect::EditLine { n: 3, text } if text == "CLOSE 30"));
    let r = m.execute("CLEAR");
    let Effect::Confirm { then, .. } = r.effect else { panic!("CLEAR asks first") };
    assert_eq!(m.program().len(), 17, "nothing erased before the answer");
    assert!(m.execute_confirmed(&then).ok);
    assert!(m.program().is_empty());
    assert!(matches!(m.execute("QUIT").effect, Effect::Confirm { .. }), "unsaved changes: asks");
    assert!(matches!(m.execute("WORLD NEW spot").effect, Effect::AskFrame { .. }));
    // Off a terminal the same commands act, or fail, without asking.
    let mut m = pins_monitor(false);
    assert!(!m.execute("WORLD NEW spot").ok);
    assert!(m.execute("EDIT CLEAR").ok);
    assert!(matches!(m.execute("QUIT").effect, Effect::Quit));
}

/// No line panics the monitor or loses the program: every prefix of a
/// set of commands, and bytes that mean nothing.
#[test]
fn no_input_panics_or_loses_the_program() {
    let mut m = pins_monitor(false);
    let lines = [
        "NEW",
        "NEW x = ",
        "NEW x {",
        "NEW x position = [1e400, 0, 0], rpy = [0,0,0]",
        "ADJUST pin1 position = \"a\"",
        "DEFINE = ",
        "DEFINE x = a mid",
        "DELETE",
        "DELETE 5-",
        "DELETE 9-1",
        "RENUMBER 4294967295 2",
        "RENUMBER 1 0",
        "LIST 99999999999",
        "MODIFY",
        "MODIFY x",
        "99999999999 MOVE",
        "READ",
        "READ /",
        "STORE /",
        "SAVE /",
        "LOAD /",
        "HERE",
        "SHOW",
        "\u{0}",
        "é",
        "HELP xyz",
        "COMPILE /",
    ];
    for mode in ["WORLD", "EDIT", "RUN", "MONITOR"] {
        m.execute(mode);
        for line in lines {
            m.execute(line);
        }
    }
    assert_eq!(m.program().len(), 17, "{}", m.program().text());
}

/// The prompt names the mode; Tab completes a command, then a frame.
#[test]
fn at_a_terminal_tab_completes_commands_and_frames() {
    let dir = workdir();
    let mut t = terminal::Session::start(dir.path(), &["pins"]);
    t.expect("ROS> ");
    t.send("wo\t\r");
    t.expect("WORLD> ");
    t.send("SH\tpin\t\t");
    // Two frames start so: both listed, the line kept for more.
    let listed = t.expect("pin2");
    assert!(listed.contains("pin1"), "{listed}");
    t.send("1\r");
    t.expect("position [300, -80, 40] mm, rpy [180, 0, 0]°");
    t.send("QUIT\r");
    assert_eq!(t.finish(), Some(0));
    let history = std::fs::read_to_string(dir.path().join("data/rhino/history")).unwrap();
    assert!(history.contains("SHOW pin1"), "{history}");
}

/// MODIFY n puts line n into the editor, to be changed in place.
#[test]
fn at_a_terminal_modify_prefills_the_line() {
    let dir = workdir();
    let mut t = terminal::Session::start(dir.path(), &["pins"]);
    t.expect("ROS> ");
    t.send("EDIT\r");
    t.expect("EDIT> ");
    t.send("MODIFY 3\r");
    t.expect("   3 CLOSE 30");
    // Two backspaces take off `30`.
    t.send("\x7f\x7f25\r");
    t.expect("replaced line 3 (was: CLOSE 30)");
    t.send("LIST 3\r");
    t.expect("   3 CLOSE 25");
    // Unsaved: QUIT asks; no keeps the monitor, Ctrl-D asks again, yes leaves.
    t.send("QUIT\r");
    t.expect("quit anyway? [y/N] ");
    t.send("n\r");
    t.expect("not done");
    t.expect("EDIT> ");
    std::thread::sleep(std::time::Duration::from_millis(300));
    t.send("\x04");
    t.expect("quit anyway? [y/N] ");
    t.send("y\r");
    assert_eq!(t.finish(), Some(0));
}

/// Ctrl-C drops the line being typed; NEW without a form asks for N, O, A, P.
#[test]
fn at_a_terminal_ctrl_c_drops_the_line_and_new_asks_for_the_vectors() {
    let dir = workdir();
    let mut t = terminal::Session::start(dir.path(), &[]);
    t.expect("ROS> ");
    // The prompt can be on the screen a moment before the line editor
    // takes the terminal raw; a Ctrl-C in that moment is the kernel's
    // SIGINT, not a key. A person cannot type that fast; the test waits.
    std::thread::sleep(std::time::Duration::from_millis(300));
    t.send("WORLD\x03");
    t.expect("ROS> ");
    t.send("HELP\r");
    t.expect("ROS mode commands");
    t.send("WORLD\r");
    t.expect("WORLD> ");
    t.send("NEW hole9\r");
    t.expect("N = ");
    t.send("1, 0, 0\r");
    t.expect("O = ");
    t.send("[0, -1, 0]\r");
    t.expect("A = ");
    t.send("0 , 0, -1\r");
    t.expect("P = ");
    t.send("220, 100, 30\r");
    t.expect("new frame hole9: position [220, 100, 30] mm, rpy [180, 0, 0]°");
    // As for the Ctrl-C above: a key sent before the line editor has the
    // terminal raw again is flushed when it takes it.
    t.expect("WORLD> ");
    std::thread::sleep(std::time::Duration::from_millis(300));
    t.send("\x04");
    t.expect("quit anyway? [y/N] ");
    t.send("yes\r");
    assert_eq!(t.finish(), Some(0));
}

/// ROBOT compiles to NAME.rhd and plays it with the player's library, in
/// the monitor's own process (no `rhino-play` binary needed): the player's
/// own checks refuse a port that is not there.
#[test]
fn robot_plays_in_process_and_fails_with_the_players_checks() {
    let dir = workdir();
    let (out, code) = ros(dir.path(), &["pins"], "RUN\nROBOT --port /nonexistent/tty --yes\n");
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("compiled pins.rpl -> pins.rhd"), "{out}");
    // The player's own refusal: the cause, not a status.
    assert!(out.contains("error: where the arm on /nonexistent/tty is, is not known"), "{out}");
    assert!(out.contains("--port /nonexistent/tty --home"), "{out}");
    assert!(out.contains("error: the player ended with status 1"), "{out}");
    assert!(dir.path().join("pins.rhd").exists());
    // The player's own usage check, as rhino-play's.
    let (out, code) = ros(dir.path(), &["pins"], "RUN\nROBOT --port /nonexistent/tty --no-such-flag\n");
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("--no-such-flag"), "{out}");
}

/// `long.rpl`: the pins task 50,000 times over, whose check takes minutes
/// (every pass planned and the cell walked), in the pins world.
fn long_program(dir: &Path) {
    let pins = std::fs::read_to_string(dir.join("pins.rpl")).unwrap();
    let body: Vec<&str> =
        pins.lines().filter_map(|l| l.split_once(' ').map(|(_, s)| s)).filter(|s| *s != "END").collect();
    std::fs::write(dir.join("long.rpl"), format!("REPEAT 50000\n{}\nAGAIN\nEND\n", body.join("\n"))).unwrap();
    std::fs::copy(dir.join("pins.world.toml"), dir.join("long.world.toml")).unwrap();
}

/// A person waits for the command to be under way before pressing Ctrl-C
/// (sent sooner, it would be a key the line editor reads).
fn under_way() {
    std::thread::sleep(Duration::from_millis(800));
}

/// The recovery files under `dir/state`.
fn recovery_files(dir: &Path) -> Vec<PathBuf> {
    match std::fs::read_dir(dir.join("state/rhino/recovery")) {
        Ok(entries) => entries.map(|e| e.unwrap().path()).collect(),
        Err(_) => Vec::new(),
    }
}

/// Ctrl-C while a check runs (the first one, an edited line's, CHECK,
/// COMPILE) stops it and gives the prompt back, the program as it was
/// with the edit in it; keys typed meanwhile are the next command. At the
/// prompt Ctrl-C clears the line, and at an empty one says how to leave.
#[test]
fn at_a_terminal_ctrl_c_stops_a_long_check_and_keeps_the_program() {
    let dir = workdir();
    long_program(dir.path());
    let mut t = terminal::Session::start(dir.path(), &["long"]);
    under_way();
    t.send("\x03");
    t.expect("could not be checked: the check was stopped (Ctrl-C)");
    t.expect("ROS> ");
    under_way();
    t.send("EDIT\r");
    t.expect("EDIT> ");
    t.send("3 CLOSE 25\r");
    under_way();
    t.send("\x03");
    t.expect("line 3 is kept, not checked: its check was stopped (Ctrl-C)");
    t.expect("EDIT> ");
    t.send("RUN\r");
    t.expect("RUN> ");
    t.send("CHECK\r");
    under_way();
    // Typed while CHECK runs: LIST runs once it is stopped, and `FRA`
    // waits on the next line.
    t.send("LIST 3\rFRA");
    std::thread::sleep(Duration::from_millis(200));
    t.send("\x03");
    t.expect("error: the check was stopped (Ctrl-C)");
    t.expect("RUN> LIST 3");
    t.expect("   3 CLOSE 25");
    t.expect("RUN> FRA");
    // Ctrl-C clears the line; a second, at the empty prompt, says how to leave.
    std::thread::sleep(Duration::from_millis(300));
    t.send("\x03");
    t.expect("RUN> ");
    std::thread::sleep(Duration::from_millis(300));
    t.send("\x03");
    t.expect("QUIT or Ctrl-D leaves the monitor");
    t.send("COMPILE\r");
    under_way();
    t.send("\x03");
    t.expect("error: the check was stopped (Ctrl-C)");
    t.expect("RUN> ");
    assert!(!dir.path().join("long.rhd").exists(), "a stopped COMPILE writes nothing");
    t.send("LIST 1-3\r");
    t.expect("   1 REPEAT 50000");
    t.expect("   3 CLOSE 25");
    t.send("QUIT\r");
    t.expect("quit anyway? [y/N] ");
    t.send("y\r");
    t.expect("the unsaved changes are kept in");
    assert_eq!(t.finish(), Some(0));
    let kept = recovery_files(dir.path());
    assert_eq!(kept.len(), 1, "{kept:?}");
    assert!(std::fs::read_to_string(&kept[0]).unwrap().contains("\n3 CLOSE 25\n"));
}

/// SIGTERM and SIGHUP at the prompt (the line editor's raw mode on) put
/// the terminal back as it was, say where the unsaved changes are, and
/// leave with 128 + the signal; the recovery file holds the change.
#[test]
fn sigterm_and_sighup_at_the_prompt_put_the_terminal_back_and_keep_the_changes() {
    if !tmux::available() {
        eprintln!("skipped: tmux is not installed");
        return;
    }
    for (signal, status, said) in [("TERM", 143, "terminated"), ("HUP", 129, "the terminal hung up")] {
        let dir = workdir();
        let t = tmux::Tmux::start(dir.path(), &["pins"]);
        t.wait_for("ROS> ");
        t.type_line("EDIT");
        t.wait_for("EDIT> ");
        t.type_line("3 CLOSE 25");
        t.wait_for("replaced line 3");
        std::thread::sleep(Duration::from_millis(500));
        let raw = Command::new("stty").arg("-a").stdin(tty_of(&t)).output().unwrap();
        let raw = String::from_utf8_lossy(&raw.stdout).into_owned();
        assert!(raw.split_whitespace().any(|w| w == "-icanon"), "the line editor has the terminal raw:\n{raw}");
        let killed = Command::new("kill").arg(format!("-{signal}")).arg(t.monitor_pid().to_string()).status().unwrap();
        assert!(killed.success());
        let (code, stty) = t.after();
        assert_eq!(code, status, "{}", t.screen());
        let words: Vec<&str> = stty.split_whitespace().collect();
        for mode in ["icanon", "echo", "isig", "icrnl"] {
            assert!(words.contains(&mode), "SIG{signal}: `{mode}` after the monitor:\n{stty}");
        }
        let screen = t.screen();
        assert!(screen.contains(&format!("rhino ros: {said}")), "{screen}");
        assert!(screen.contains("the unsaved changes are kept in"), "{screen}");
        let kept = recovery_files(dir.path());
        assert_eq!(kept.len(), 1, "{kept:?}");
        assert!(std::fs::read_to_string(&kept[0]).unwrap().contains("\n3 CLOSE 25\n"));
    }
}

/// The terminal tmux runs the monitor on, for `stty` to look at.
fn tty_of(t: &tmux::Tmux) -> std::fs::File {
    std::fs::File::open(t.pane_tty()).unwrap()
}

/// Edits, then `kill -9`: the next `rhino ros` says what it found and
/// RECOVER takes it; SAVE then writes the program and world byte for byte
/// as the monitor had them, and the recovery file is gone.
#[test]
fn after_kill_9_recover_gives_back_the_edited_program_byte_for_byte() {
    let edits = ["EDIT", "3 CLOSE 25", "DELETE 8", "MOVES PIN1 APPROACH", "WORLD", "NEW spot translate = [0, 0, 5]"];
    let mut expected = pins_monitor(false);
    for line in edits {
        expected.execute(line);
    }
    let dir = workdir();
    let mut t = terminal::Session::start(dir.path(), &["pins"]);
    t.expect("ROS> ");
    for (line, answer) in
        edits.iter().zip(["EDIT> ", "replaced line 3", "deleted 1 line", "18 MOVES", "WORLD> ", "new frame spot"])
    {
        t.send(&format!("{line}\r"));
        t.expect(answer);
    }
    t.expect("WORLD> ");
    t.kill();
    let mut t = terminal::Session::start(dir.path(), &["pins"]);
    t.expect("found unsaved changes to pins.rpl");
    t.expect("the program has 2 lines added and 2 removed against pins.rpl");
    t.expect("RECOVER shows the difference and takes them; DISCARD drops them");
    t.expect("ROS> ");
    // Until RECOVER or DISCARD, nothing changes the program.
    t.send("EDIT 5 OPEN\r");
    t.expect("RECOVER takes them, DISCARD drops them");
    t.send("RECOVER\r");
    t.expect("-3 CLOSE 30");
    t.expect("+3 CLOSE 25");
    t.expect("+[frames.spot]");
    t.expect("recovered 17 lines and the world (11 frames): SAVE writes them");
    t.send("SAVE\r");
    t.expect("saved pins.rpl (17 lines)");
    t.send("QUIT\r");
    assert_eq!(t.finish(), Some(0));
    assert_eq!(std::fs::read_to_string(dir.path().join("pins.rpl")).unwrap(), expected.program().text());
    assert_eq!(std::fs::read_to_string(dir.path().join("pins.world.toml")).unwrap(), expected.world().text());
    assert!(recovery_files(dir.path()).is_empty());
}

/// Files in memory that two monitors share, one after the other, as two
/// runs of `rhino ros` share the disk.
#[derive(Clone, Default)]
struct Shared(Arc<Mutex<std::collections::BTreeMap<PathBuf, Vec<u8>>>>);

impl Disk for Shared {
    fn read(&mut self, path: &Path) -> std::io::Result<Vec<u8>> {
        self.0.lock().unwrap().get(path).cloned().ok_or_else(|| std::io::ErrorKind::NotFound.into())
    }
    fn write(&mut self, path: &Path, bytes: &[u8]) -> std::io::Result<()> {
        self.0.lock().unwrap().insert(path.to_path_buf(), bytes.to_vec());
        Ok(())
    }
    fn exists(&mut self, path: &Path) -> bool {
        self.0.lock().unwrap().contains_key(path)
    }
    fn list(&mut self, _: &Path) -> std::io::Result<Vec<String>> {
        Ok(Vec::new())
    }
    fn remove(&mut self, path: &Path) -> std::io::Result<()> {
        self.0.lock().unwrap().remove(path).map(drop).ok_or_else(|| std::io::ErrorKind::NotFound.into())
    }
}

impl Shared {
    fn pins() -> Shared {
        let disk = Shared::default();
        for name in ["pins.rpl", "pins.world.toml"] {
            let bytes = std::fs::read(format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap();
            disk.0.lock().unwrap().insert(name.into(), bytes);
        }
        disk
    }

    fn monitor(&self) -> (Monitor, String) {
        let config = Config { recovery_dir: Some("/state/recovery".into()), ..Config::default() };
        let mut m = Monitor::new(config, Box::new(self.clone()));
        let r = m.open(Path::new("pins"), None);
        assert!(r.ok, "{}", r.text);
        (m, r.text)
    }

    fn recovery(&self) -> Vec<String> {
        let files = self.0.lock().unwrap();
        files
            .iter()
            .filter(|(p, _)| p.starts_with("/state/recovery"))
            .map(|(_, b)| String::from_utf8_lossy(b).into_owned())
            .collect()
    }
}

/// Every change is in the recovery file before its reply; SAVE and a QUIT
/// with nothing unsaved remove it; a QUIT that leaves changes keeps it.
#[test]
fn every_change_is_written_ahead_and_saving_removes_it() {
    let disk = Shared::pins();
    let (mut m, _) = disk.monitor();
    assert!(disk.recovery().is_empty(), "nothing changed yet");
    let changes = [
        ("EDIT 3 CLOSE 25", "\n3 CLOSE 25\n"),
        ("DELETE 8", "\n7 OPEN\n9 MOVE"),
        ("RENUMBER 10 10", "\n10 MOVE PIN1 APPROACH\n"),
        ("WORLD NEW spot translate = [0, 0, 5]", "[frames.spot]"),
        ("ADJUST spot translate = [0, 0, 6]", "translate = [0, 0, 6]"),
        ("DEFINE above = spot spot", "[frames.above]"),
        ("DELETE above", "translate = [0, 0, 6]"),
    ];
    for (line, held) in changes {
        assert!(m.execute(line).ok, "{line}");
        let kept = disk.recovery();
        assert_eq!(kept.len(), 1);
        assert!(kept[0].contains(held), "{line}: {held:?} in\n{}", kept[0]);
    }
    assert!(!disk.recovery()[0].contains("[frames.above]"));
    let r = m.execute("SAVE");
    assert!(r.ok, "{}", r.text);
    assert!(disk.recovery().is_empty(), "saved: no recovery file");
    // An unsaved change, then QUIT: kept, and said so.
    m.execute("EDIT 200 OPEN");
    let r = m.execute("QUIT");
    assert!(matches!(r.effect, Effect::Quit));
    assert!(r.text.contains("the unsaved changes are kept in /state/recovery/pins-"), "{}", r.text);
    assert_eq!(disk.recovery().len(), 1);
    // The next monitor finds it; DISCARD drops it, and then changes are taken.
    let (mut m, said) = disk.monitor();
    assert!(said.contains("found unsaved changes to pins.rpl"), "{said}");
    assert!(said.contains("the program has 1 line added against pins.rpl"), "{said}");
    assert!(!m.execute("EDIT 201 OPEN").ok, "refused until RECOVER or DISCARD");
    assert!(!m.execute("SAVE").ok, "SAVE would write over what the recovery file is held against");
    assert!(m.execute("LIST").ok, "looking is fine");
    assert!(!m.execute("DIS").ok, "DISCARD is typed in full");
    assert!(m.execute("DISCARD").ok);
    assert!(disk.recovery().is_empty());
    assert!(m.execute("201 OPEN").ok);
    // A QUIT with nothing unsaved leaves no recovery file behind.
    assert!(m.execute("SAVE").ok);
    assert!(m.execute("QUIT").ok);
    assert!(disk.recovery().is_empty());
}

/// RECOVER takes the program and the world exactly as they were written
/// ahead, comments and layout of the world included.
#[test]
fn recover_takes_the_program_and_world_as_written() {
    let disk = Shared::pins();
    let (mut m, _) = disk.monitor();
    for line in ["EDIT 3 CLOSE 25 ; tighter", "0 top: OPEN", "WORLD ADJUST pin1 position = [301, -80, 40]"] {
        assert!(m.execute(line).ok, "{line}");
    }
    let (program, world) = (m.program().text(), m.world().text());
    drop(m);
    let (mut m, said) = disk.monitor();
    assert!(said.contains("RECOVER shows the difference"), "{said}");
    let r = m.execute("RECOVER");
    assert!(r.ok, "{}", r.text);
    assert!(r.text.contains("+0 top: OPEN") && r.text.contains("-position = [300, -80, 40]"), "{}", r.text);
    assert_eq!(m.program().text(), program);
    assert_eq!(m.world().text(), world);
    assert!(m.unsaved());
    assert!(!m.execute("RECOVER").ok, "once");
}

/// `MOVES a b` without a number is a program line in EDIT mode, as every
/// statement keyword of the lexer is; LIST takes `4 6` as `4-6`.
#[test]
fn every_statement_keyword_is_a_program_line_and_list_takes_two_numbers() {
    let mut m = pins_monitor(false);
    assert!(m.execute("EDIT").ok);
    let r = m.execute("MOVES PIN1 APPROACH");
    assert!(r.text.starts_with("  18 MOVES PIN1 APPROACH\n"), "{}", r.text);
    assert_eq!(m.program().get(18), Some("MOVES PIN1 APPROACH"));
    for word in rhino::syntax::token::STATEMENT_KEYWORDS {
        let before = m.program().len();
        m.execute(&format!("{} x", word.to_ascii_lowercase()));
        assert_eq!(m.program().len(), before + 1, "{word} is a statement");
    }
    let r = m.execute("LIST 4 6");
    assert_eq!(r.text, m.execute("LIST 4-6").text);
    assert_eq!(r.text.lines().count(), 3, "{}", r.text);
}

/// The pins monitor with its program cleared, in EDIT mode.
fn empty_pins_editor() -> Monitor {
    let mut m = pins_monitor(false);
    assert!(m.execute("EDIT CLEAR").ok);
    m
}

/// Lines appended together get, each, the reply they get one at a time:
/// clean ones, warnings, errors of every stage, lines after END, loops
/// (entered one at a time), and a stop at the first failure that leaves
/// the lines after it out of the program.
#[test]
fn lines_appended_together_get_the_replies_they_get_one_by_one() {
    let table3: Vec<&str> = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/pins.rpl"))
        .unwrap()
        .leak()
        .lines()
        .filter_map(|l| l.split_once(' ').map(|(_, s)| s))
        .collect();
    let mixed = [
        "MOVE PIN1 APPROACH",
        "MOVE PIN1 GRASP",
        "CLOSE 30",
        "MOVE PIN1 DEPART",
        "MOVES HOLE1 APPROACH",
        "MOVE HOLE1 INSERT",
        "OPEN",
        "CLOSE 20",
        "MOVE PIN1 APROACH",
        "OPEN",
        "place: MOVE HOLE2 APPROACH",
        "12 CLOSE 300",
        "MOVE PIN2 APPROACH",
        "RESET",
        "END",
        "MOVE PIN2 GRASP",
    ];
    let far = ["MOVE PIN1 APPROACH", "MOVE HOLE1 DEPART", "20 MOVE PIN1 DEPART", "30 OPEN", "OPEN"];
    let looped = ["MOVE PIN1 APPROACH", "REPEAT 2", "MOVE HOLE1 APPROACH", "OPEN", "AGAIN", "MOVE PIN1 DEPART"];
    let scripts: [&[&str]; 4] = [&table3, &mixed, &far, &looped];
    for (i, script) in scripts.iter().enumerate() {
        let lines: Vec<String> = script.iter().map(|l| l.to_string()).collect();
        for stop in [false, true] {
            let mut alone = empty_pins_editor();
            let mut expected = Vec::new();
            for line in &lines {
                let r = alone.execute(line);
                expected.push((r.text, r.ok));
                if stop && !expected.last().unwrap().1 {
                    break;
                }
            }
            let mut together = empty_pins_editor();
            assert_eq!(together.appends(&lines), lines.len(), "script {i}");
            let got: Vec<(String, bool)> =
                together.execute_appends(&lines, stop).into_iter().map(|r| (r.text, r.ok)).collect();
            assert_eq!(got.len(), expected.len(), "script {i}, stop {stop}");
            for (k, (g, e)) in got.iter().zip(&expected).enumerate() {
                assert_eq!(g, e, "script {i}, stop {stop}, line {k}: {}", lines[k]);
            }
            assert_eq!(together.program().text(), alone.program().text(), "script {i}, stop {stop}");
        }
    }
    // What is not an append ends the run.
    let mut m = empty_pins_editor();
    let lines: Vec<String> = ["OPEN", "5 OPEN", "LIST", "OPEN"].iter().map(|l| l.to_string()).collect();
    assert_eq!(m.appends(&lines), 2);
    let lines: Vec<String> = ["OPEN", "1 OPEN"].iter().map(|l| l.to_string()).collect();
    assert_eq!(m.appends(&lines), 1, "line 1 again replaces it");
    assert!(m.execute("RUN").ok);
    assert_eq!(m.appends(&lines), 0, "not in EDIT mode");
}

/// A monitor in the world of `tests/ui/cell_grasp_push`, whose last
/// approach presses 8 mm into the pin, with the cell allowing 10 mm: the
/// touch is the CLOSE's grasp, and a collision without it.
fn grasp_push_editor() -> Monitor {
    let mut disk = Memory::default();
    let ui = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/ui/cell_grasp_push.world.toml");
    let mut world = std::fs::read_to_string(ui).unwrap();
    world.push_str("\n[cell]\ngrasp_contact_mm = 10\n");
    disk.0.insert("push.world.toml".into(), world.into_bytes());
    disk.0.insert("push.rpl".into(), Vec::new());
    let mut m = Monitor::new(Config::default(), Box::new(disk));
    assert!(m.open(Path::new("push"), None).ok);
    assert!(m.execute("EDIT").ok);
    m
}

/// What is found at a motion can depend on the line after it: the touch
/// of a CLOSE's last approach. Typed one by one, the approach is a
/// collision until the CLOSE comes; typed together, each line is still
/// told what it was told alone; and the approach entered again once the
/// CLOSE follows it is checked with the CLOSE (not only up to itself).
#[test]
fn a_close_after_its_approach_is_checked_with_it() {
    let lines: Vec<String> =
        ["MOVE PIN1 HIGH_SIDE", "MOVE PIN1 SIDE", "MOVE PIN1 GRASP", "CLOSE 30", "MOVE PIN1 HIGH_SIDE"]
            .iter()
            .map(|l| l.to_string())
            .collect();
    let mut alone = grasp_push_editor();
    let expected: Vec<(String, bool)> = lines
        .iter()
        .map(|l| {
            let r = alone.execute(l);
            (r.text, r.ok)
        })
        .collect();
    assert!(!expected[2].1 && expected[2].0.contains("E0613"), "{:?}", expected[2]);
    assert!(expected[3].1, "{:?}", expected[3]);
    let mut together = grasp_push_editor();
    let got: Vec<(String, bool)> =
        together.execute_appends(&lines, false).into_iter().map(|r| (r.text, r.ok)).collect();
    assert_eq!(got, expected);
    // Line 3 again, with the CLOSE after it: its touch is the grasp.
    let again = alone.execute("3 MOVE PIN1 GRASP");
    assert!(again.ok, "{}", again.text);
    assert!(!again.text.contains("E0613"), "{}", again.text);
    assert!(alone.execute("RUN").ok);
    let check = alone.execute("CHECK");
    assert!(check.ok, "{}", check.text);
}

/// The script's program lines, `n` of them, cycling through the pins
/// world's moves.
fn typed(n: usize) -> Vec<String> {
    let moves = ["MOVE PIN1 APPROACH", "MOVE HOLE1 DEPART", "MOVES PIN2 APPROACH", "MOVE HOLE2 APPROACH", "OPEN"];
    (0..n).map(|i| moves[i % moves.len()].to_string()).collect()
}

/// Lines appended together cost the checks a few passes over the program,
/// not one each: 1,000 lines run through at most twice as many lines
/// checked, and each is told what it is told alone (compared on the first
/// 60, one by one). (10,000, timed: `ten_thousand_lines_typed_into_a_script`.)
#[test]
fn appending_many_lines_checks_each_a_bounded_number_of_times() {
    let mut alone = empty_pins_editor();
    let few = typed(60);
    let expected: Vec<String> = few.iter().map(|l| alone.execute(l).text).collect();
    let mut together = empty_pins_editor();
    let got: Vec<String> = together.execute_appends(&few, true).into_iter().map(|r| r.text).collect();
    assert_eq!(got, expected);

    let mut m = empty_pins_editor();
    let lines = typed(1_000);
    let before = m.lines_checked();
    let replies = m.execute_appends(&lines, true);
    assert_eq!(replies.len(), lines.len());
    assert!(replies.iter().all(|r| r.ok));
    let work = m.lines_checked() - before;
    assert!(work <= 2 * lines.len() as u64, "{work} lines checked for {} appended", lines.len());
    assert_eq!(m.program().lines().count(), lines.len());
}

/// An edit in the middle of a program that runs straight through checks
/// the lines up to it, not the rest.
#[test]
fn an_edited_line_is_checked_up_to_itself() {
    let mut m = pins_monitor(false);
    assert!(m.execute("EDIT").ok);
    let before = m.lines_checked();
    let r = m.execute("5 MOVE HOLE1 DEPART");
    assert!(r.ok, "{}", r.text);
    assert_eq!(m.lines_checked() - before, 5);
}

/// 10,000 program lines typed into a script (piped in, as `rhino ros <
/// session.ros`) in the pins world with its objects, checked as they
/// come, and the whole checked at the end; prints the time it took. Not
/// run by default: `cargo test --release --test ros -- --ignored
/// --nocapture ten_thousand`.
#[test]
#[ignore]
fn ten_thousand_lines_typed_into_a_script() {
    let dir = workdir();
    let mut script = String::from("EDIT\nCLEAR\n");
    for line in typed(10_000) {
        script.push_str(&line);
        script.push('\n');
    }
    script.push_str("END\nRUN\nCHECK\n");
    let start = std::time::Instant::now();
    let (out, code) = ros(dir.path(), &["pins"], &script);
    let took = start.elapsed();
    assert_eq!(code, 0, "{}", &out[out.len().saturating_sub(3000)..]);
    assert!(out.contains("10000 OPEN"), "every line entered");
    println!("10,000 lines typed into a script: {:.2} s", took.as_secs_f64());
}
