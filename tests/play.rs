//! `rhino-play` against the virtual Mark III on a pseudo-terminal, as an
//! operator runs it: every run either completes with the controller
//! exactly at the file's counts, or stops saying where the arm is and how
//! to go on, and doing as it says finishes the job exactly.

mod rig;

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use rig::{Rig, in_samples, moves, serial, text};

#[test]
fn pins_plays_to_the_end_with_exact_counts_and_the_dumped_commands() {
    let _serial = serial();
    let mut rig = Rig::new("pins", "pins", 1000.0);
    let vc = rig.controller(&[]);
    rig.at_start();
    let o = rig.play(&["--reply-limit", "200"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let (_, last, _) = rig.dump();
    assert!(text(&o).contains(&format!("the arm is at {last}")), "{}", text(&o));
    assert!(!rig.dir.join("pins.rhd.journal").exists(), "a finished run leaves no journal");
    rig.assert_exact(vec![], vc);
}

#[test]
fn a_second_run_is_refused_until_the_arm_goes_back_to_the_start() {
    let _serial = serial();
    let mut rig = Rig::new("twice", "pins", 1000.0);
    let vc = rig.controller(&[]);
    rig.at_start();
    assert_eq!(rig.play(&["--reply-limit", "200"]).status.code(), Some(0));
    // The arm is at the file's end: playing it again would double it.
    let o = rig.play(&["--reply-limit", "200"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("not at the file's start") && text(&o).contains("--go-to-start"), "{}", text(&o));
    let first = moves(&vc.log);
    let o = rig.play(&["--reply-limit", "200", "--go-to-start"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let (commands, last, _) = rig.dump();
    // The move back to the start, then the file again, exactly.
    let all = moves(&vc.log);
    assert_eq!(&all[..first.len()], &first[..]);
    in_samples(&all[all.len() - commands.len()..], &rig.samples(), true).unwrap();
    assert_eq!(vc.finish(), last);
}

#[test]
fn an_arm_whose_position_is_not_known_is_refused_and_homing_finds_it() {
    let _serial = serial();
    let mut rig = Rig::new("home", "pins", 1000.0);
    // Powered on away from the reference: the waist 300 counts round, the
    // shoulder 100 up, the elbow past its switch.
    let vc = rig.controller(&["--start", "F-300,E100,D-80"]);
    let o = rig.play(&["--reply-limit", "200"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("is not known") && text(&o).contains("--home"), "{}", text(&o));
    assert!(moves(&vc.log).is_empty(), "nothing may move: {:?}", moves(&vc.log));
    let o = rig.play(&["--reply-limit", "200", "--home"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let (commands, last, _) = rig.dump();
    let all = moves(&vc.log);
    in_samples(&all[all.len() - commands.len()..], &rig.samples(), true).expect("the file after homing, exactly");
    assert_eq!(vc.finish(), last);
}

#[test]
fn a_switch_that_disagrees_with_the_recorded_position_stops_the_start() {
    let _serial = serial();
    let mut rig = Rig::new("switch", "pins", 1000.0);
    // The record says the reference; the shoulder is past its switch.
    let vc = rig.controller(&["--start", "E-200"]);
    rig.at_start();
    let o = rig.play(&["--reply-limit", "200"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("motor E's limit switch reads closed"), "{}", text(&o));
    assert!(moves(&vc.log).is_empty());
    vc.finish();
}

/// The counts a report says the arm is at: `the arm is at A0 B-105 …`.
fn reported_at(msg: &str) -> String {
    let at = msg.find("the arm is at ").unwrap_or_else(|| panic!("no position in {msg}")) + "the arm is at ".len();
    msg[at..].split([' ', ':', ',', '\n']).filter(|w| !w.is_empty()).take(6).collect::<Vec<_>>().join(" ")
}

/// A stall in sample 5 of pins (`file`, or the rig's own): named with its
/// line, nothing sent past the sample after it, and the arm where the
/// report says, once the motors sent stop.
fn a_stall_stops_playback_where_it_says(rig: &mut Rig, file: &std::path::Path) -> String {
    // F (the waist) goes -12 a sample on line 1: it stalls in sample 5.
    let vc = rig.controller(&["--stall", "F:-50"]);
    rig.at_start();
    let t = Instant::now();
    let o = rig.play_file(file, &["--reply-limit", "200", "-v"]);
    assert!(t.elapsed() < Duration::from_secs(5), "the stall took {:?} to detect", t.elapsed());
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let msg = text(&o);
    assert!(msg.contains("motor F stalled") && msg.contains("line 1: MOVE PIN1 APPROACH"), "{msg}");
    assert!(msg.contains("in sample 5 of 59"), "{msg}");
    assert!(msg.contains(": motor F is 9 counts short of its target, "), "{msg}");
    // Samples 1..=5 whole, then at most the motors that went ahead.
    let samples = rig.samples();
    let m = moves(&vc.log);
    in_samples(&m, &samples, false).unwrap();
    let upto = |k: usize| samples[..k].iter().map(Vec::len).sum::<usize>();
    assert!(m.len() >= upto(5) && m.len() <= upto(6), "{m:?}");
    std::thread::sleep(Duration::from_millis(300));
    assert_eq!(reported_at(&msg), vc.finish(), "{msg}");
    msg
}

#[test]
fn a_stalled_motor_stops_playback_naming_it_and_its_line_and_nothing_follows() {
    let _serial = serial();
    let mut rig = Rig::new("stall", "pins", 1000.0);
    let file = rig.file.clone();
    a_stall_stops_playback_where_it_says(&mut rig, &file);
}

#[test]
fn a_stall_with_motors_ahead_counts_them_where_the_arm_is() {
    let _serial = serial();
    let mut rig = Rig::new("stall-ahead", "pins", 1000.0);
    let file = rig.ahead_file();
    let msg = a_stall_stops_playback_where_it_says(&mut rig, &file);
    // E, D and B finish sample 5 long before F's deadline, and go on.
    assert!(msg.contains("goes ahead into sample 6"), "{msg}");
}

/// Plays pins with `faults` on the controller: it must complete, exactly,
/// as compiled and with every sample letting a motor ahead.
fn completes_exactly_despite(name: &str, faults: &[&str], extra: &[&str]) {
    for ahead in [false, true] {
        let mut rig = Rig::new(&format!("{name}-{ahead}"), "pins", 1000.0);
        if ahead {
            rig.file = rig.ahead_file();
        }
        let vc = rig.controller(faults);
        rig.at_start();
        let o = rig.play(extra);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o));
        rig.assert_exact(vec![], vc);
    }
}

#[test]
fn motors_go_ahead_only_where_the_file_lets_them_and_the_run_stays_exact() {
    let _serial = serial();
    let mut rig = Rig::new("ahead", "pins", 400.0);
    rig.file = rig.ahead_file();
    let vc = rig.controller(&[]);
    rig.at_start();
    let o = rig.play(&["--reply-limit", "200", "-v"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let log = text(&o);
    let ahead: Vec<u64> = log
        .lines()
        .filter_map(|l| l.split("goes ahead into sample ").nth(1))
        .map(|n| n.trim().parse().unwrap())
        .collect();
    assert!(ahead.len() > 20, "{log}");
    // Never into a gripper's step (pins' CLOSE 30 and OPEN) nor out of one.
    let gripper = ["A+30", "A-30"];
    let samples = rig.samples();
    for g in &ahead {
        let (into, from) = (&samples[*g as usize - 1], &samples[*g as usize - 2]);
        assert!(!into.iter().chain(from).any(|c| gripper.contains(&c.as_str())), "sample {g}: {log}");
    }
    rig.assert_exact(vec![], vc);
}

#[test]
fn garbled_replies_are_asked_again_and_the_run_stays_exact() {
    let _serial = serial();
    completes_exactly_despite("garbage", &["--garbage-every", "7"], &["--reply-limit", "200"]);
}

#[test]
fn late_replies_are_waited_out_never_taken_for_the_next_answer() {
    let _serial = serial();
    // Every 9th reply comes 300 ms late: long after the player has asked
    // again, and before its limit of a second.
    completes_exactly_despite("late", &["--late-every", "9", "--late-ms", "300"], &["--reply-timeout", "20"]);
}

#[test]
fn a_dropped_query_byte_is_recovered() {
    let _serial = serial();
    // Byte 1 is the probe `I`; sample 1 (`F-12 E+40 D+48 B-21`) goes out
    // largest step first: 2..6 are `D+48` CR, 7 and 8 `D?`. Drop the `?`,
    // and ask again before the 48 counts (480 ms here) are done.
    let mut rig = Rig::new("drop-query", "pins", 100.0);
    let vc = rig.controller(&["--drop-byte", "8"]);
    rig.at_start();
    let o = rig.play(&["--reply-limit", "200", "--reply-timeout", "10"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    rig.assert_exact(vec![], vc);
}

#[test]
fn a_lost_carriage_return_stops_and_the_operators_word_finishes_exactly() {
    let _serial = serial();
    let mut rig = Rig::new("drop-cr", "pins", 1000.0);
    // Sample 1 goes out `D+48` CR `D?` (bytes 2..8, after the probe `I`),
    // `E+40` CR `E?` (9..15), `B-21` CR `B?` (16..22), `F-12` CR `F?`:
    // byte 27 is the carriage return of `F-12`.
    let vc = rig.controller(&["--drop-byte", "27"]);
    rig.at_start();
    let o = rig.play(&["--reply-limit", "200"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let msg = text(&o);
    assert!(msg.contains("may have executed `F-1` or `F-2` or nothing") || msg.contains("executed nothing"), "{msg}");
    assert_eq!(moves(&vc.log), ["D+48", "E+40", "B-21"], "nothing of `F-12` was executed");
    // Without the operator's word, resume refuses to guess.
    let o = rig.play(&["--reply-limit", "200", "--resume"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("whether motor F moved, and by how much, is not known"), "{}", text(&o));
    // The operator looks: F did not move.
    let o = rig.play(&["--reply-limit", "200", "--resume", "--assume-not-sent"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    rig.assert_exact(vec![], vc);
}

#[test]
fn a_lost_digit_is_caught_and_resume_waits_for_the_operator() {
    let _serial = serial();
    let mut rig = Rig::new("digit", "pins", 150.0);
    // Byte 26 is the `2` of `F-12`, the last command of sample 1 (see
    // above): the controller executes `F-1`.
    let vc = rig.controller(&["--drop-byte", "26"]);
    rig.at_start();
    let o = rig.play(&["--reply-limit", "200"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("`F-12`") && text(&o).contains("home it and start over"), "{}", text(&o));
    assert_eq!(moves(&vc.log), ["D+48", "E+40", "B-21", "F-1"]);
    let o = rig.play(&["--reply-limit", "200", "--resume"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("whether motor F moved, and by how much, is not known"), "{}", text(&o));
    assert_eq!(moves(&vc.log), ["D+48", "E+40", "B-21", "F-1"], "nothing more is sent");
    vc.finish();
}

#[test]
fn a_hang_up_leaves_a_journal_from_which_resume_finishes_exactly() {
    let _serial = serial();
    let mut rig = Rig::new("hangup", "pins", 1000.0);
    let vc = rig.controller(&["--hangup-after", "300"]);
    rig.at_start();
    let o = rig.play(&["--reply-limit", "200"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("--resume"), "{}", text(&o));
    let first = moves(&vc.log);
    let at = vc.finish();
    // The arm stayed where the line dropped: a controller that comes back
    // on the same port finds the motors there.
    let vc2 = rig.controller(&["--start", &at.replace(' ', ",")]);
    let mut o = rig.play(&["--reply-limit", "200", "--resume"]);
    if text(&o).contains("Look at motor") {
        // The reply to the last command went down with the line: the
        // operator looks at the arm, which is where the line dropped.
        let ran = text(&o).contains(&format!("or at {at} if it ran as sent"));
        assert!(ran || text(&o).contains(&format!("the arm is at {at} if ")), "{}", text(&o));
        let answer = if ran { "--assume-sent" } else { "--assume-not-sent" };
        o = rig.play(&["--reply-limit", "200", "--resume", answer]);
    }
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    rig.assert_exact(first, vc2);
}

#[test]
fn ctrl_c_finishes_the_sample_in_flight_and_says_how_to_resume() {
    let _serial = serial();
    ctrl_c_stops_and_resume_finishes_exactly(false);
}

#[test]
fn ctrl_c_with_motors_ahead_names_them_and_resume_finishes_exactly() {
    let _serial = serial();
    ctrl_c_stops_and_resume_finishes_exactly(true);
}

fn ctrl_c_stops_and_resume_finishes_exactly(ahead: bool) {
    let mut rig = Rig::new(&format!("ctrl-c-{ahead}"), "shuttle", 1000.0);
    if ahead {
        rig.file = rig.ahead_file();
    }
    let vc = rig.controller(&[]);
    rig.at_start();
    let child = rig
        .command(&rig.file, &["--reply-limit", "200"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("stopped after sample") && out.contains("the arm is at"), "{out}");
    assert!(out.contains("to resume: rhino-play") && out.contains("--resume"), "{out}");
    // Every motor at rest where it says, those that went ahead counted.
    std::thread::sleep(Duration::from_millis(100));
    let said = reported_at(&out);
    let start = rig.dump().2;
    let mut at: Vec<i64> = start.split(' ').map(|w| w[1..].parse().unwrap()).collect();
    for m in moves(&vc.log) {
        at[usize::from(m.as_bytes()[0] - b'A')] += m[1..].parse::<i64>().unwrap();
    }
    let truth: Vec<String> = at.iter().enumerate().map(|(i, c)| format!("{}{c}", (b'A' + i as u8) as char)).collect();
    assert_eq!(said, truth.join(" "), "{out}");
    let o = rig.play(&["--reply-limit", "200", "--resume"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    rig.assert_exact(vec![], vc);
}

#[test]
fn a_cycling_program_plays_its_cycle_the_given_number_of_times() {
    let _serial = serial();
    let mut rig = Rig::new("cycle", "cell", 1000.0);
    let vc = rig.controller(&[]);
    rig.at_start();
    let o = rig.play(&["--reply-limit", "200", "--cycles", "3"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let (_, last, _) = rig.dump();
    let dump = String::from_utf8(
        Command::new(env!("CARGO_BIN_EXE_rhino")).arg("dump").arg(&rig.file).output().unwrap().stdout,
    )
    .unwrap();
    // The samples before the cycle's first.
    let cycle_at = dump
        .lines()
        .take_while(|l| !l.starts_with("# cycle:"))
        .filter(|l| !l.starts_with('#') && !l.is_empty())
        .count();
    let samples = rig.samples();
    let mut expected = samples.clone();
    for _ in 0..2 {
        expected.extend_from_slice(&samples[cycle_at..]);
    }
    in_samples(&moves(&vc.log), &expected, true).unwrap();
    assert_eq!(vc.finish(), last);
}

#[test]
fn verbose_logging_into_a_closed_pipe_does_not_stop_the_arm() {
    let _serial = serial();
    let mut rig = Rig::new("pipe", "pins", 1000.0);
    let vc = rig.controller(&[]);
    rig.at_start();
    let mut child = rig
        .command(&rig.file, &["--reply-limit", "200", "-vv"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Read three lines of the log, then close the pipe, as `| head -3` does.
    {
        let mut err = std::io::BufReader::new(child.stderr.take().unwrap());
        let mut line = String::new();
        for _ in 0..3 {
            std::io::BufRead::read_line(&mut err, &mut line).unwrap();
        }
    }
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(0));
    rig.assert_exact(vec![], vc);
}

/// Whether the journal holds `record` (`sent 9 E+46`).
fn journal_has(journal: &std::path::Path, record: &str) -> bool {
    let text = std::fs::read_to_string(journal).unwrap_or_default();
    text.lines().any(|l| l.starts_with(&format!("{record} #")))
}

#[test]
fn a_kill_while_a_motor_is_ahead_resumes_exactly_while_it_still_moves() {
    let _serial = serial();
    // Motor E goes ahead from the last sample of line 1 (`E+40`, sample 9
    // counted from 1) into the first of line 2 (`E+46`): killed there and
    // resumed at once, E still has more to go than its step of sample 9.
    let mut rig = Rig::new("kill-ahead", "pins", 100.0);
    rig.file = rig.ahead_file();
    let vc = rig.controller(&[]);
    rig.at_start();
    let journal = rig.file.with_extension("rhd.journal");
    let mut child =
        rig.command(&rig.file, &["--reply-limit", "20"]).stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
    let t = Instant::now();
    while !journal_has(&journal, "sent 9 E+46") {
        assert!(t.elapsed() < Duration::from_secs(30) && child.try_wait().unwrap().is_none(), "E did not go ahead");
        std::thread::sleep(Duration::from_micros(200));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let o = rig.play(&["--reply-limit", "20", "--resume"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    rig.assert_exact(vec![], vc);
}
