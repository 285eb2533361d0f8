//! An independent oracle for the Mark IV: the host-command interpreter of
//! a Mark IV firmware someone else wrote (rhinochip-os, `gpcore/shell.c`
//! and what it needs, GPL), built on this machine with `cc` over a small
//! shim of our own for its hardware (`tests/peer_mark4/shim.c`: the host
//! line on standard input and output, a model of the motor controller on
//! the other link). The commands our Mark IV protocol sends for the
//! compiled `examples/pins_xr4.rpl` go through it: every one must be parsed
//! and executed (its message to the motor controller seen, its reply
//! given), each destination read back as sent, and the motors end at the
//! file's counts. The peer's code is built here, for this test alone: it
//! is never linked into `rhino` or `rhino-play`.
//!
//! The peer's sources: `RHINO_PEER_FIRMWARE`, else the copy kept
//! unchanged in `tests/peers/rhinochip-os` (see `tests/peers/README.md`).
//! Without them the test says so and passes, unless `CI` is set.

mod common;
#[path = "common/pty.rs"]
mod pty;
mod rig;

use std::io::{BufRead, BufReader, Read, Write};
use std::path::PathBuf;
use std::process::{Command, Stdio};

use rhino_drive::{self as drive, MOTORS, Motor};

fn peer_sources() -> Option<PathBuf> {
    let dir = match std::env::var_os("RHINO_PEER_FIRMWARE") {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/peers/rhinochip-os")),
    };
    dir.join("gpcore/shell.c").is_file().then_some(dir)
}

/// Builds the peer's interpreter over the shim; the executable's path.
fn build(peer: &std::path::Path, out: &std::path::Path) -> PathBuf {
    let shim = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/peer_mark4"));
    let exe = out.join("peer-mark4");
    let status = Command::new(std::env::var_os("CC").unwrap_or_else(|| "cc".into()))
        // The firmware's `inline` functions are defined as GNU C89 has them.
        .args(["-std=gnu99", "-fgnu89-inline", "-w", "-O1"])
        .arg("-I")
        .arg(&shim)
        .arg("-I")
        .arg(peer)
        .arg("-o")
        .arg(&exe)
        .args(
            ["gpcore/shell.c", "gpcore/controller_status.c", "gpcore/mctlcom.c", "gpcore/self_test.c"]
                .map(|f| peer.join(f)),
        )
        .arg(shim.join("shim.c"))
        .status()
        .expect("a C compiler (`cc`, or $CC) runs");
    assert!(status.success(), "the peer firmware's interpreter does not build");
    exe
}

struct Peer {
    stdin: std::process::ChildStdin,
    replies: BufReader<std::process::ChildStdout>,
}

impl Peer {
    fn send(&mut self, command: &str) {
        self.stdin.write_all(format!("{command}\r").as_bytes()).unwrap();
        self.stdin.flush().unwrap();
    }

    /// A reply: a decimal number, then a carriage return.
    fn ask(&mut self, command: &str) -> i64 {
        self.send(command);
        let mut reply = Vec::new();
        self.replies.read_until(b'\r', &mut reply).unwrap();
        let text = String::from_utf8(reply).unwrap();
        let number = text.strip_suffix('\r').unwrap_or_else(|| panic!("{command}: the reply {text:?} has no CR"));
        number.parse().unwrap_or_else(|_| panic!("{command}: the reply {text:?} is not a decimal number"))
    }

    /// Polls `SA` until no motor moves; the polls it took.
    fn settle(&mut self) -> usize {
        for polls in 1..=1000 {
            if self.ask("SA") == 0 {
                return polls;
            }
        }
        panic!("the motors never stopped");
    }
}

#[test]
fn pins_for_the_xr4_runs_on_the_peer_mark4_to_the_files_counts() {
    let Some(peer) = peer_sources() else {
        assert!(std::env::var_os("CI").is_none(), "CI: the peer firmware's sources are missing (RHINO_PEER_FIRMWARE)");
        eprintln!("skipped: no peer firmware sources (set RHINO_PEER_FIRMWARE to a rhinochip-os checkout)");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let exe = build(&peer, dir.path());
    let file = common::compile_example("pins_xr4");
    let file = drive::read(&drive::encode(&file)).unwrap();
    let protocol = file.header.profile.controller.kind.protocol();
    assert_eq!(protocol.name(), "Mark IV");

    let mut child =
        Command::new(&exe).stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let mut peer = Peer { stdin: child.stdin.take().unwrap(), replies: BufReader::new(child.stdout.take().unwrap()) };
    // At power-on it announces itself (the `SV` text, a line).
    let mut banner = String::new();
    peer.replies.read_line(&mut banner).unwrap();
    assert!(banner.contains("V 0.1.0"), "{banner:?}");
    // It starts under the teach pendant, which refuses every move, and
    // says nothing of it: only the read-back shows the destination not
    // taken. The host takes control first.
    peer.send("PD,F,5");
    assert_eq!(peer.ask("PW,F"), 0, "a destination under the teach pendant");
    peer.send("TH");
    assert_eq!(peer.ask("SE"), 0, "the error stack is empty");

    let letter = |m: Motor| m.letter();
    let mut at = file.header.start_counts;
    let (mut moves, mut polls, mut gripper_closed) = (0, 0, None);
    for seg in &file.segments {
        for steps in &seg.steps {
            let commands = protocol.sample_text(&at, steps);
            for a in at.iter_mut().zip(steps) {
                *a.0 += i32::from(*a.1);
            }
            for command in &commands {
                peer.send(command);
                if let Some(rest) = command.strip_prefix("PD,") {
                    // Read back as sent: the destination the peer holds.
                    let (m, n) = rest.split_once(',').unwrap();
                    assert_eq!(peer.ask(&format!("PW,{m}")), n.parse::<i64>().unwrap(), "{command}");
                } else {
                    polls += peer.settle();
                    moves += 1;
                    match command.as_str() {
                        "MC" => {}
                        "GC" => gripper_closed = Some(true),
                        "GO" => gripper_closed = Some(false),
                        other => panic!("an unexpected command {other}"),
                    }
                }
            }
            // Where the sample ends, every motor stands at the file's
            // counts (the gripper is not positioned: its status is checked).
            for m in Motor::driven().filter(|&m| m != drive::controller::mark4::GRIPPER) {
                let i = m.index();
                assert_eq!(peer.ask(&format!("PA,{}", letter(m))), i64::from(at[i]), "motor {m} after {commands:?}");
            }
            if let Some(closed) = gripper_closed.filter(|_| steps[0] != 0) {
                assert_eq!(peer.ask("GS"), i64::from(closed), "the gripper after {commands:?}");
            }
        }
        assert_eq!(at, seg.end_counts, "line {}", seg.line);
    }
    assert!(moves > 50 && polls >= moves, "{moves} moves, {polls} polls");
    drop(peer);
    let mut log = String::new();
    child.stderr.take().unwrap().read_to_string(&mut log).unwrap();
    assert!(child.wait().unwrap().success());
    check_log(&log, &at);
}

/// Every host command the shell took reached the motor controller as the
/// firmware forwards it, and the motors ended at `end`.
fn check_log(log: &str, end: &[i32; MOTORS]) {
    let mut taken: Vec<(&str, Vec<&str>)> = Vec::new();
    let mut last = None;
    for line in log.lines() {
        if let Some(cmd) = line.strip_prefix("> ") {
            taken.push((cmd, Vec::new()));
        } else if let Some(msg) = line.strip_prefix("= ") {
            if let Some((_, msgs)) = taken.last_mut() {
                msgs.push(msg);
            }
        } else if let Some(f) = line.strip_prefix("final ") {
            last = Some(f.to_string());
        }
    }
    assert!(taken.len() > 100, "{} commands", taken.len());
    // The destination sent before `TH` went nowhere.
    assert_eq!(taken[0], ("PD,F,5", vec![]), "refused under the teach pendant");
    for (cmd, msgs) in &taken[1..] {
        let want: Option<String> = match cmd.split(',').collect::<Vec<_>>()[..] {
            ["PD", m, n] => Some(format!("A{m},{n}")),
            ["PW", m] => Some(format!("F{m}")),
            ["PA", m] => Some(format!("R{m}")),
            ["MC"] => Some("MC".into()),
            ["SA"] => Some("XF".into()),
            ["TH"] | ["SE"] | ["GC"] | ["GO"] | ["GS"] => None,
            _ => panic!("a command the host should not have sent: {cmd}"),
        };
        if let Some(w) = want {
            assert!(msgs.contains(&w.as_str()), "{cmd} did not reach the motor controller as {w}: {msgs:?}");
        }
    }
    let last = last.expect("the shim's final line");
    for m in Motor::driven().filter(|&m| m != drive::controller::mark4::GRIPPER) {
        let n = end[m.index()];
        assert!(last.contains(&format!(" {}{n}/{n} ", m.letter())), "motor {m} ends at {n}: {last}");
    }
    assert!(last.ends_with("gripper open"), "{last}");
}

/// `rhino-play` itself on the peer: the player opens a pseudo-terminal
/// whose other side is the peer's interpreter (its standard input and
/// output), homes the arm, and plays pins for the XR-4 (compiled for a
/// fast test profile: the peer's motors take a poll per 100 counts, not
/// time) to the end. The peer takes every command the player sends, and
/// its motors end at the file's counts.
#[test]
fn rhino_play_plays_pins_for_the_xr4_on_the_peer_mark4_to_the_files_counts() {
    use std::os::fd::AsRawFd;
    let Some(peer) = peer_sources() else {
        assert!(std::env::var_os("CI").is_none(), "CI: the peer firmware's sources are missing (RHINO_PEER_FIRMWARE)");
        eprintln!("skipped: no peer firmware sources");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let exe = build(&peer, dir.path());
    let robot = rig::builtin_profile(dir.path(), "xr4", 6000.0, &|t| t);
    let file = rig::compile(dir.path(), "pins_xr4", Some(&robot));
    let (master, slave) = pty::open_pty(80, 24);
    // Raw both ways before the peer's first byte: no CR becomes a newline.
    // SAFETY: termios calls on a descriptor owned here.
    unsafe {
        let mut t: libc::termios = std::mem::zeroed();
        pty::check(libc::tcgetattr(slave.as_raw_fd(), &mut t), "tcgetattr");
        libc::cfmakeraw(&mut t);
        pty::check(libc::tcsetattr(slave.as_raw_fd(), libc::TCSANOW, &t), "tcsetattr");
    }
    let port = std::fs::read_link(format!("/proc/self/fd/{}", slave.as_raw_fd())).unwrap();
    let mut child = Command::new(&exe)
        .stdin(Stdio::from(master.try_clone().unwrap()))
        .stdout(Stdio::from(master))
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let o = Command::new(rig::rhino_play())
        .arg(&file)
        .args(["--port", port.to_str().unwrap(), "--yes", "--quiet", "--home", "--reply-limit", "300"])
        .env("XDG_STATE_HOME", dir.path().join("state"))
        .output()
        .unwrap();
    let said = format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert_eq!(o.status.code(), Some(0), "{said}");
    // The line closed on the host's side: the peer reads its end and
    // writes its final counts.
    drop(slave);
    let mut log = String::new();
    child.stderr.take().unwrap().read_to_string(&mut log).unwrap();
    assert!(child.wait().unwrap().success(), "{log}");
    let f = drive::read(&std::fs::read(&file).unwrap()).unwrap();
    let end = f.segments.last().unwrap().end_counts;
    let taken: Vec<&str> = log.lines().filter_map(|l| l.strip_prefix("> ")).collect();
    // Every command the player sent, the peer took as one it knows.
    for cmd in &taken {
        let name = cmd.split(',').next().unwrap_or("");
        assert!(
            ["TH", "RL", "HH", "SA", "GO", "GC", "GS", "PA", "PD", "PW", "MC"].contains(&name),
            "the peer took a command the player should not send: {cmd:?}"
        );
    }
    let moves = taken.iter().filter(|c| **c == "MC").count();
    let samples: usize =
        f.segments.iter().map(|s| s.steps.iter().filter(|st| st[1..].iter().any(|&x| x != 0)).count()).sum();
    assert_eq!(moves, samples, "one `MC` a sample that moves a joint");
    let last = log.lines().find_map(|l| l.strip_prefix("final ")).expect("the shim's final line");
    for m in Motor::driven().filter(|&m| m != drive::controller::mark4::GRIPPER) {
        let n = end[m.index()];
        assert!(last.contains(&format!(" {}{n}/{n} ", m.letter())), "motor {m} ends at {n}: {last}");
    }
}
