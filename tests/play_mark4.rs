//! `rhino-play` on a Mark IV: the XR-4's pins against the virtual Mark IV
//! on a pseudo-terminal, as an operator runs it. A run completes with the
//! controller's motors exactly at the file's counts, having executed
//! exactly the dumped commands; faults on the line cost retries, never a
//! wrong move; a run killed anywhere resumes from the positions the
//! controller reads back and ends exactly.

mod rig;

use std::time::Duration;

use rig::{Rig, moves, serial, text};

/// Motors B..F of a `final`/`end` counts line (the Mark IV does not
/// position the gripper, A).
fn joints(counts: &str) -> Vec<String> {
    counts.split(' ').filter(|w| !w.starts_with('A')).map(String::from).collect()
}

/// The commands `rhino dump` lists for the rig's file, in sending order,
/// and the file's final counts.
fn dump(rig: &Rig) -> (Vec<String>, String) {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_rhino")).arg("dump").arg(&rig.file).output().unwrap();
    let dump = String::from_utf8(o.stdout).unwrap();
    let commands =
        dump.lines().filter(|l| !l.starts_with('#') && !l.is_empty()).flat_map(|l| l.split(' ')).map(String::from);
    let last = dump.lines().rfind(|l| l.starts_with("# end ")).unwrap()["# end ".len()..].to_string();
    (commands.collect(), last)
}

/// The destinations each `MC` of `commands` moved to (as `PD` set them
/// before it), as `m` and count, sorted.
fn moves_of(commands: Vec<String>) -> Vec<Vec<String>> {
    let mut dest = std::collections::BTreeMap::new();
    let mut out = Vec::new();
    for c in commands {
        if let Some(rest) = c.strip_prefix("PD,") {
            let (m, n) = rest.split_once(',').unwrap();
            dest.insert(m.to_string(), n.to_string());
        } else if c == "MC" {
            out.push(dest.iter().map(|(m, n)| format!("{m}{n}")).collect());
        }
    }
    out
}

/// The commands of a controller's log that set or moved something, their
/// times left out.
fn executed(log: &std::path::Path) -> Vec<String> {
    moves(log).into_iter().map(|l| l.split(' ').next().unwrap_or("").to_string()).collect()
}

#[test]
fn pins_for_the_xr4_plays_from_homing_to_the_files_counts_with_the_dumped_commands() {
    let _serial = serial();
    let mut rig = Rig::mark4("m4-home", "pins_xr4", 3000.0);
    let vc = rig.controller(&["--start", "F-300,E100,D-80"]);
    let o = rig.play(&["--reply-limit", "200"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("is not known") && text(&o).contains("--home"), "{}", text(&o));
    let o = rig.play(&["--reply-limit", "200", "--home"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let (commands, last) = dump(&rig);
    let log = executed(&vc.log);
    // Homing, then the file's commands exactly, one sample after another.
    assert_eq!(&log[..2], ["HH", "GO"], "{log:?}");
    assert_eq!(&log[2..], &commands[..], "the executed commands are the dumped ones");
    assert_eq!(joints(&vc.finish()), joints(&last));
    assert!(!rig.journal_path().exists(), "a finished run leaves no journal");
    // The state says where the arm is: a second run asks for the start.
    let o = rig.play(&["--reply-limit", "200"]);
    assert!(text(&o).contains("not at the file's start"), "{}", text(&o));
}

#[test]
fn bytes_lost_garbled_or_late_on_the_line_cost_retries_and_never_a_wrong_move() {
    let _serial = serial();
    let mut rig = Rig::mark4("m4-faults", "pins_xr4", 3000.0);
    let drops = ["--drop-byte", "40", "--drop-byte", "301", "--drop-byte", "777", "--drop-byte", "1500"];
    let vc =
        rig.controller(&[&drops[..], &["--garbage-every", "13", "--late-every", "17", "--late-ms", "40"]].concat());
    let o = rig.play(&["--reply-limit", "200", "--home", "-v"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let (commands, last) = dump(&rig);
    let log = std::fs::read_to_string(&vc.log).unwrap();
    assert!(log.matches("# dropped").count() == 4 && log.contains("garbled") && log.contains("held back"), "{log}");
    // Whatever was sent again, the motors moved only by the file's `MC`s:
    // each destination the last one set before it is the dumped one.
    let mut moved = moves_of(executed(&vc.log));
    let want = moves_of(commands);
    // An `MC` lost on the line is sent again: the same move, once made.
    moved.dedup();
    assert_eq!(moved, want);
    assert_eq!(joints(&vc.finish()), joints(&last));
}

#[test]
fn a_run_killed_anywhere_resumes_from_the_positions_read_back_and_ends_exactly() {
    let _serial = serial();
    let mut rig = Rig::mark4("m4-kill", "pins_xr4", 3000.0);
    let vc = rig.controller(&[]);
    let o = rig.play(&["--reply-limit", "200", "--home"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let o = rig.play(&["--reply-limit", "200", "--go-to-start"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    // Killed at times that fall before, inside and after moves.
    let mut resumed = Vec::new();
    for (i, ms) in [150u64, 420, 777, 1300].into_iter().enumerate() {
        let mut child = rig
            .command(&rig.file, &["--reply-limit", "200", "--go-to-start"])
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(ms));
        child.kill().unwrap();
        child.wait().unwrap();
        let journal = std::fs::read_to_string(rig.journal_path()).unwrap_or_default();
        let cut = journal.lines().last().is_some_and(|l| l.starts_with("move "));
        let o = rig.play(&["--reply-limit", "200", "--resume"]);
        let t = text(&o);
        if t.contains("there is no run of") {
            // Killed before its journal: start it as the message says.
            let o = rig.play(&["--reply-limit", "200", "--go-to-start"]);
            assert_eq!(o.status.code(), Some(0), "kill {i}: {}", text(&o));
        } else {
            assert_eq!(o.status.code(), Some(0), "kill {i} at {ms} ms: {t}");
            resumed.push(cut);
        }
    }
    let (_, last) = dump(&rig);
    assert_eq!(joints(&vc.finish()), joints(&last));
    // Most kills fall inside a sample's move: those resumes finished it.
    assert!(resumed.len() >= 3 && resumed.iter().filter(|&&c| c).count() >= 2, "{resumed:?}");
}

#[test]
fn a_stalled_motor_stops_the_run_saying_where_the_arm_may_be_and_nothing_moves_after() {
    let _serial = serial();
    let mut rig = Rig::mark4("m4-stall", "pins_xr4", 3000.0);
    // F (the waist) goes about -19 a sample on line 1: it stalls in sample 3.
    let vc = rig.controller(&["--stall", "F:-50"]);
    let o = rig.play(&["--reply-limit", "200", "--home"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let msg = text(&o);
    assert!(msg.contains("motor F stalled") && msg.contains("in sample 3 of 78"), "{msg}");
    assert!(msg.contains("on the straight line from there to") && msg.contains("clear what blocks motor F"), "{msg}");
    let log = executed(&vc.log);
    assert_eq!(log.iter().filter(|c| *c == "MC").count(), 3, "no move after the stall: {log:?}");
    assert_eq!(log.last().map(String::as_str), Some("MA"), "the stalled move is stopped: {log:?}");
    let end = vc.finish();
    assert!(end.ends_with(" F-50"), "the waist where it stalled: {end}");
}
