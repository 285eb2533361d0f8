//! A test bench for playback: a scratch directory with its own arm-state
//! directory, a drive file compiled for a fast test profile, and the
//! virtual Mark III on a pseudo-terminal behind a stable port name (a
//! symlink, so that a controller started again answers on the same name).
#![allow(dead_code)]

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};

pub const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// One playback at a time: the tests share two cores, and timing matters.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

pub fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

/// The test profile: the XR-2's, with the motors at `speed` counts/s and
/// the line at 115200 baud (so the player's confirmation covers that
/// speed), written into `dir`. Not the XR-2's, so not under its name: the
/// player refuses a profile that calls itself `xr2` and is not the
/// built-in.
pub fn profile(dir: &Path, speed: f64, edit: &dyn Fn(String) -> String) -> PathBuf {
    builtin_profile(dir, "xr2", speed, edit)
}

/// [`profile`] of the built-in `robot` (`xr2`, `xr4`), named `ROBOT-bench`.
pub fn builtin_profile(dir: &Path, robot: &str, speed: f64, edit: &dyn Fn(String) -> String) -> PathBuf {
    let o = Command::new(env!("CARGO_BIN_EXE_rhino")).args(["robot", "show", "--robot", robot]).output().unwrap();
    let text = String::from_utf8(o.stdout).unwrap();
    let name = format!("name = \"{robot}\"");
    let text = text
        .lines()
        .map(|l| {
            if l == name {
                format!("name = \"{robot}-bench\"")
            } else if l.starts_with("baud = ") {
                "baud = 115200".to_string()
            } else if l.starts_with("counts_per_second = ") {
                format!("counts_per_second = {speed:?}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let path = dir.join("test-robot.toml");
    std::fs::write(&path, edit(text)).unwrap();
    path
}

/// The player's binary: built beside `rhino` by `cargo test` at the top,
/// which covers every crate of the workspace (cargo builds a crate's binary
/// for its own integration tests: `crates/rhino-play/tests/cli.rs`).
pub fn rhino_play() -> PathBuf {
    let path = Path::new(env!("CARGO_BIN_EXE_rhino")).with_file_name("rhino-play");
    assert!(
        path.exists(),
        "{} is not built: run `cargo test` at the top, or `cargo build -p rhino-play`",
        path.display()
    );
    path
}

pub struct Vc {
    child: Option<Child>,
    out: BufReader<std::process::ChildStdout>,
    pub log: PathBuf,
}

impl Vc {
    /// The counts the controller's motors come to rest at, A..F, as
    /// `A0 B-189 …`, once it is stopped (SIGTERM).
    pub fn finish(mut self) -> String {
        let mut child = self.child.take().expect("running");
        Command::new("kill").args(["-TERM", &child.id().to_string()]).status().unwrap();
        let mut rest = String::new();
        self.out.read_to_string(&mut rest).unwrap();
        child.wait().unwrap();
        let line =
            rest.lines().find(|l| l.starts_with("final ")).unwrap_or_else(|| panic!("no final line in {rest:?}"));
        line["final ".len()..].split(' ').take(6).collect::<Vec<_>>().join(" ")
    }
}

/// A controller a failed test leaves is not left running.
impl Drop for Vc {
    fn drop(&mut self) {
        if let Some(mut child) = self.child.take() {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

/// The moves a controller's log records as executed, in order.
pub fn moves(log: &Path) -> Vec<String> {
    std::fs::read_to_string(log).unwrap_or_default().lines().filter(|l| !l.starts_with('#')).map(String::from).collect()
}

pub struct Rig {
    pub dir: PathBuf,
    pub file: PathBuf,
    pub port: String,
    pub speed: f64,
    /// The line rate the controller enforces.
    pub line_rate: u32,
    vcs: usize,
    /// `virtual-mark3` or `virtual-mark4`.
    controller: &'static str,
}

/// `examples/EXAMPLE.rpl` compiled into `dir` (for `robot`, or the XR-2).
pub fn compile(dir: &Path, example: &str, robot: Option<&Path>) -> PathBuf {
    let file = dir.join(format!("{example}.rhd"));
    let mut c = Command::new(env!("CARGO_BIN_EXE_rhino"));
    c.current_dir(ROOT).args(["compile", &format!("examples/{example}.rpl"), "-o", file.to_str().unwrap()]);
    if let Some(r) = robot {
        c.args(["--robot", r.to_str().unwrap()]);
    }
    let o = c.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    file
}

pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rhino-play-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

impl Rig {
    /// `examples/EXAMPLE.rpl` compiled for the test profile at `speed`.
    pub fn new(name: &str, example: &str, speed: f64) -> Rig {
        Rig::with_profile(name, example, speed, &|t| t)
    }

    pub fn with_profile(name: &str, example: &str, speed: f64, edit: &dyn Fn(String) -> String) -> Rig {
        let dir = scratch(name);
        let robot = profile(&dir, speed, edit);
        let file = compile(&dir, example, Some(&robot));
        let port = dir.join("port").display().to_string();
        Rig { dir, file, port, speed, line_rate: 115_200, vcs: 0, controller: "virtual-mark3" }
    }

    /// `examples/EXAMPLE.rpl` compiled for the XR-4 test profile (a Mark
    /// IV) at `speed`, played on the virtual Mark IV.
    pub fn mark4(name: &str, example: &str, speed: f64) -> Rig {
        let dir = scratch(name);
        let robot = builtin_profile(&dir, "xr4", speed, &|t| t);
        let file = compile(&dir, example, Some(&robot));
        let port = dir.join("port").display().to_string();
        Rig { dir, file, port, speed, line_rate: 115_200, vcs: 0, controller: "virtual-mark4" }
    }

    /// Starts a virtual controller (at the rig's speed and line rate)
    /// behind the rig's port name.
    pub fn controller(&mut self, args: &[&str]) -> Vc {
        self.vcs += 1;
        let log = self.dir.join(format!("vc{}.log", self.vcs));
        let (speed, rate) = (self.speed.to_string(), self.line_rate.to_string());
        let mut child = Command::new(env!("CARGO_BIN_EXE_rhino"))
            .arg(self.controller)
            .args(["--log", log.to_str().unwrap(), "--speed", &speed, "--line-rate", &rate])
            .args(args)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .unwrap();
        let mut out = BufReader::new(child.stdout.take().unwrap());
        let mut pty = String::new();
        out.read_line(&mut pty).unwrap();
        let _ = std::fs::remove_file(&self.port);
        std::os::unix::fs::symlink(pty.trim(), &self.port).unwrap();
        Vc { child: Some(child), out, log }
    }

    /// `rhino-play FILE --port PORT --yes --quiet` and `args`, with the
    /// rig's own arm-state directory.
    pub fn play(&self, args: &[&str]) -> Output {
        self.play_file(&self.file, args)
    }

    pub fn play_file(&self, file: &Path, args: &[&str]) -> Output {
        self.command(file, args).output().unwrap()
    }

    pub fn command(&self, file: &Path, args: &[&str]) -> Command {
        let mut c = Command::new(rhino_play());
        c.arg(file)
            .args(["--port", &self.port, "--yes", "--quiet"])
            .args(args)
            .env("XDG_STATE_HOME", self.dir.join("state"));
        c
    }

    /// Records the arm as at the file's start, homed with the file's
    /// profile, as a finished run would.
    pub fn at_start(&self) {
        let f = rhino_drive::read(&std::fs::read(&self.file).unwrap()).unwrap();
        let state = rhino_play::state::ArmState {
            counts: Some(f.header.start_counts.map(i64::from)),
            journal: None,
            profile: Some(f.header.profile),
        };
        self.store().save(&state).unwrap();
    }

    /// The journal the rig's runs keep, beside its file.
    pub fn journal_path(&self) -> PathBuf {
        self.file.with_extension("rhd.journal")
    }

    /// A journal header for the rig's file, from `base` (else the file's
    /// start), with `cycles`.
    pub fn journal_header(&self, cycles: Option<u64>, base: Option<[i64; 6]>) -> rhino_play::journal::Header {
        let bytes = std::fs::read(&self.file).unwrap();
        let f = rhino_drive::read(&bytes).unwrap();
        rhino_play::journal::Header {
            file_sha256: rhino_drive::hex(&rhino_drive::sha256(&bytes)),
            drive_path: self.file.display().to_string(),
            cycles,
            base: base.unwrap_or(f.header.start_counts.map(i64::from)),
        }
    }

    /// The arm-state store of the rig's port.
    pub fn store(&self) -> rhino_play::state::Store {
        rhino_play::state::Store::under(&self.dir.join("state"), &self.port)
    }

    /// The commands `rhino dump` lists, each sample's in the order the
    /// player sends them, the file's final counts and its start counts.
    pub fn dump(&self) -> (Vec<String>, String, String) {
        let o = Command::new(env!("CARGO_BIN_EXE_rhino")).arg("dump").arg(&self.file).output().unwrap();
        let dump = String::from_utf8(o.stdout).unwrap();
        let commands = dump.lines().filter(|l| !l.starts_with('#') && !l.is_empty()).flat_map(sent_order).collect();
        let last = dump.lines().rfind(|l| l.starts_with("# end ")).unwrap()["# end ".len()..].to_string();
        let start = dump.lines().find(|l| l.starts_with("# start ")).unwrap()["# start ".len()..].trim().to_string();
        (commands, last, start)
    }

    /// The commands `rhino dump` lists, a sample at a time, each sample's
    /// in the order the player sends them.
    pub fn samples(&self) -> Vec<Vec<String>> {
        let o = Command::new(env!("CARGO_BIN_EXE_rhino")).arg("dump").arg(&self.file).output().unwrap();
        String::from_utf8(o.stdout)
            .unwrap()
            .lines()
            .filter(|l| !l.starts_with('#') && !l.is_empty())
            .map(sent_order)
            .collect()
    }

    /// What a user relies on after a complete run: the controller executed
    /// exactly the dumped commands (with `before` them, from an earlier
    /// run, the first ones), sample after sample, and its motors rest at
    /// the file's end.
    pub fn assert_exact(&self, before: Vec<String>, vc: Vc) {
        let mut all = before;
        all.extend(moves(&vc.log));
        if let Err(e) = in_samples(&all, &self.samples(), true) {
            panic!("every command exactly once, sample after sample: {e}");
        }
        assert_eq!(vc.finish(), self.dump().1);
    }

    /// This rig's file with every sample that the reader lets a motor go
    /// ahead from letting it, as `NAME-ahead.rhd`: the player takes the
    /// file's word for where the box between samples is clear.
    pub fn ahead_file(&self) -> PathBuf {
        let mut f = rhino_drive::read(&std::fs::read(&self.file).unwrap()).unwrap();
        f.ahead = rhino_drive::verify::ahead_allowed(&f);
        let path = self.file.with_extension("ahead.rhd");
        std::fs::write(&path, rhino_drive::encode(&f)).unwrap();
        path
    }
}

/// Whether `log` holds `samples`' commands a sample after another, each
/// sample's in any order (a motor may go ahead of the others), every one
/// once: all of them (`whole`), or the first ones, the last sample in part.
pub fn in_samples(log: &[String], samples: &[Vec<String>], whole: bool) -> Result<(), String> {
    let mut rest = log;
    for (k, sample) in samples.iter().enumerate() {
        if rest.is_empty() && !whole {
            return Ok(());
        }
        let n = sample.len().min(rest.len());
        let (mut got, mut want) = (rest[..n].to_vec(), sample.clone());
        got.sort();
        want.sort();
        let partial = n < sample.len() && !whole && got.iter().all(|c| want.contains(c));
        if got != want && !partial {
            return Err(format!(
                "sample {}: the controller executed {:?}, the file has {:?}",
                k + 1,
                &rest[..n],
                sample
            ));
        }
        rest = &rest[n..];
    }
    if rest.is_empty() { Ok(()) } else { Err(format!("{} commands past the file's last: {rest:?}", rest.len())) }
}

/// A dumped sample's commands (`F-12 E+40 D+48 B-21`) in the order the
/// player sends them (`D+48 E+40 B-21 F-12`).
pub fn sent_order(line: &str) -> Vec<String> {
    let mut steps = [0i8; rhino_drive::MOTORS];
    // A sample whose steps are all 0 (a test's own file, clamped at a
    // limit) is an empty line, or ` >` alone.
    for c in line.split(' ').filter(|c| !c.is_empty() && *c != ">") {
        let m = rhino_drive::Motor::from_letter(c.chars().next().unwrap()).unwrap();
        steps[m.index()] = c[1..].parse().unwrap();
    }
    rhino_play::schedule::order(&steps).into_iter().map(|m| rhino_drive::command(m, steps[m.index()])).collect()
}

pub fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

/// Every motor's total travel in a list of moves (`F-12` …), A..F.
pub fn travel(moves: &[String]) -> [i64; 6] {
    let mut t = [0i64; 6];
    for m in moves {
        let letter = m.as_bytes()[0];
        if (b'A'..=b'F').contains(&letter) {
            t[usize::from(letter - b'A')] += m[1..].parse::<i64>().unwrap().abs();
        }
    }
    t
}

/// A seeded xorshift: a campaign's trials, drawn again from its seed.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    pub fn below(&mut self, n: u64) -> u64 {
        self.next() % n.max(1)
    }
}

/// `A0 B-105 …`: six motors' counts, as the player writes them.
pub fn counts_of(text: &str) -> Option<[i64; 6]> {
    let words: Vec<&str> = text.split_whitespace().take(6).collect();
    let mut c = [0i64; 6];
    for (i, w) in words.iter().enumerate() {
        c[i] = w.strip_prefix((b'A' + i as u8) as char)?.trim_end_matches([',', ':', ';']).parse().ok()?;
    }
    (words.len() == 6).then_some(c)
}

/// The arguments of `rhino-play FILE --port PORT …` in an advice line.
pub fn advice_args(line: &str) -> Option<Vec<String>> {
    let at = line.find("rhino-play ")?;
    let rest = &line[at + "rhino-play ".len()..];
    let end = rest.find(". ").unwrap_or(rest.len());
    let words: Vec<String> = rest[..end].trim_end_matches('.').split_whitespace().map(String::from).collect();
    // FILE --port PORT are the rig's own; keep what follows.
    Some(words.into_iter().skip(3).collect())
}

/// `cmd`'s output; with `kill_after_ms`, killed (SIGKILL) that long after
/// it starts, as an operator's machine might be.
pub fn output_or_kill(cmd: &mut Command, kill_after_ms: Option<u64>) -> Output {
    match kill_after_ms {
        Some(ms) => {
            let child = cmd.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
            std::thread::sleep(std::time::Duration::from_millis(ms));
            Command::new("kill").args(["-KILL", &child.id().to_string()]).status().unwrap();
            child.wait_with_output().unwrap()
        }
        None => cmd.output().unwrap(),
    }
}
