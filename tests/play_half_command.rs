//! A command cut short on the line. A controller that holds half a
//! command (the virtual Mark III's `--hold-partial`: its carriage return
//! lost, every byte after it taken as its own) answers nothing until it
//! is ended. A resume ends it without running it and goes on; and a
//! controller that answers nothing at all is reported with where the arm
//! is and the ways on from there.

mod rig;

use rhino_play::journal::{Journal, Record};
use rhino_play::state::ArmState;
use rig::{Rig, moves, serial, text};

/// The line of `out` that contains `what`, with the `rhino-play …` command
/// in it up to `flag`, as arguments after `FILE --port PORT`.
fn advice(out: &str, what: &str, flag: &str) -> Vec<String> {
    let line = out.lines().find(|l| l.contains(what)).unwrap_or_else(|| panic!("{what:?} in:\n{out}"));
    let at = line.find(flag).unwrap_or_else(|| panic!("{flag} in {line}"));
    let cmd = &line[..at + flag.len()];
    let cmd = &cmd[cmd.rfind("rhino-play ").unwrap()..];
    cmd.split_whitespace().skip(4).map(String::from).collect()
}

#[test]
fn a_resume_ends_a_half_command_the_controller_holds_and_goes_on() {
    let _serial = serial();
    let mut rig = Rig::new("half-command", "pins", 1000.0);
    let (commands, last, _) = rig.dump();
    // The probe `I`, then the first command and its query in one write:
    // its carriage return is the byte after the command's text.
    let cr = 1 + commands[0].len() + 1;
    let vc = rig.controller(&["--hold-partial", "--drop-byte", &cr.to_string()]);
    rig.at_start();
    let o = rig.play(&["--reply-limit", "300"]);
    let out = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    let log = std::fs::read_to_string(&vc.log).unwrap();
    assert!(log.contains(&format!("# dropped received byte {cr} ('\\r')")), "{log}");
    assert!(moves(&vc.log).is_empty(), "{log}");
    // Resumed as told: the cancel lets the controller answer, and the
    // command it never ran is asked about; the arm has not moved.
    let o = rig.play(&["--resume", "--reply-limit", "300"]);
    let out = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(!out.contains("no reply on"), "{out}");
    let next = advice(&out, "Look at motor", "--assume-not-sent");
    let o = rig.play(&next.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", text(&o));
    let log = std::fs::read_to_string(&vc.log).unwrap();
    assert!(log.contains("held to its carriage return"), "{log}");
    rig.assert_exact(Vec::new(), vc);
    assert_eq!(rig.dump().1, last);
}

/// A pseudo-terminal with nothing answering on the other side, behind
/// the rig's port; kept open while the returned value lives.
fn silent(rig: &Rig) -> (serialport::TTYPort, serialport::TTYPort) {
    let (master, slave) = serialport::TTYPort::pair().unwrap();
    let name = serialport::SerialPort::name(&slave).unwrap();
    let _ = std::fs::remove_file(&rig.port);
    std::os::unix::fs::symlink(&name, &rig.port).unwrap();
    (master, slave)
}

#[test]
fn no_reply_says_where_the_arm_is_and_the_ways_on() {
    let _serial = serial();
    let rig = Rig::new("silent-where", "pins", 1000.0);
    let _line = silent(&rig);
    let cmd = format!("rhino-play {} --port {} --reply-limit 100", rig.file.display(), rig.port);
    rig.at_start();
    let (_, _, start) = rig.dump();
    let o = rig.play(&["--reply-limit", "100"]);
    let out = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    for says in [
        format!("The arm is at {start}, at rest"),
        "Switching the controller off and on loses where the arm is".to_string(),
        format!("home it: {cmd} --home"),
        format!("once it answers: {cmd}\n"),
    ] {
        assert!(format!("{out}\n").contains(&says), "{says:?} in:\n{out}");
    }

    // A run that stopped with a command unsettled: the two places.
    let journal = rig.journal_path();
    let mut j = Journal::create(&journal, &rig.journal_header(None, None)).unwrap();
    let (commands, _, _) = rig.dump();
    let first = &commands[0];
    let motor = rhino_drive::Motor::from_letter(first.chars().next().unwrap()).unwrap();
    let step: i8 = first[1..].parse().unwrap();
    j.record(Record::Intent { sample: 0, motor, step }).unwrap();
    let state = rig.store().load().unwrap();
    let key = std::fs::canonicalize(&journal).unwrap();
    rig.store().save(&ArmState { counts: None, journal: Some(key), ..state }).unwrap();
    let o = rig.play(&["--resume", "--reply-limit", "100"]);
    let out = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    for says in [
        format!("The arm is at {start} if `{first}` did not run, or at "),
        format!("home it: {cmd} --home"),
        format!("once it answers: {cmd} --resume"),
    ] {
        assert!(out.contains(&says), "{says:?} in:\n{out}");
    }
}
