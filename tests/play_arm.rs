//! Whose limits `rhino-play` keeps: the arm's. A drive file's profile that
//! calls itself by a built-in name must be that built-in; it must be the
//! profile the arm was homed with; and every count read back from the
//! arm's state or a journal is within the arm's limits, or refused naming
//! the file and the line, before the port is opened.

mod rig;

use std::path::{Path, PathBuf};
use std::process::Command;

use rhino_drive::DriveFile;
use rhino_play::journal::{Journal, Record};
use rhino_play::state::ArmState;
use rig::{Rig, moves, serial, text};

fn read(path: &Path) -> DriveFile {
    rhino_drive::read(&std::fs::read(path).unwrap()).unwrap()
}

/// `f`, CRC and all, as `NAME.rhd` beside the rig's file.
fn write(rig: &Rig, name: &str, f: &DriveFile) -> PathBuf {
    let path = rig.dir.join(format!("{name}.rhd"));
    std::fs::write(&path, rhino_drive::encode(f)).unwrap();
    path
}

/// Plays `file` on the rig's port, which has no controller behind it:
/// the refusal must come before the port is opened, and say `says`.
fn refused_before_the_port(rig: &Rig, file: &Path, args: &[&str], says: &[&str]) -> String {
    let o = rig.play_file(file, args);
    let msg = text(&o);
    assert_eq!(o.status.code(), Some(1), "{msg}");
    assert!(!msg.contains("cannot open") && !msg.contains("panicked"), "{msg}");
    for s in says {
        assert!(msg.contains(s), "{s:?}: {msg}");
    }
    msg
}

/// A CRC-valid file whose profile still calls itself `xr2`, widened (the
/// waist ±720°, motor F ±100000 counts), that drives the waist to F4175:
/// four times past the XR-2's 964.
fn widened_xr2(rig: &Rig) -> PathBuf {
    let mut f = read(&rig::compile(&rig.dir, "pins", None));
    assert_eq!(f.header.profile, rhino_drive::xr2());
    let p = &mut f.header.profile;
    p.joints[0].min_deg = -720.0;
    p.joints[0].max_deg = 720.0;
    p.motors[0].min_counts = Some(-100_000);
    p.motors[0].max_counts = Some(100_000);
    let f_motor = p.motors[0].motor.index();
    let mut seg = f.segments[0].clone();
    seg.steps = vec![[0; 6]; 84];
    for (k, s) in seg.steps.iter_mut().enumerate() {
        s[f_motor] = if k < 83 { 50 } else { 25 };
    }
    seg.end_counts = f.header.start_counts;
    seg.end_counts[f_motor] += 4175;
    f.segments = vec![seg];
    f.header.segment_count = 1;
    f.header.sample_count = 84;
    f.header.cycle_start = None;
    f.ahead = rhino_drive::Ahead::none(84);
    let path = write(rig, "wide", &f);
    read(&path);
    path
}

#[test]
fn a_file_whose_profile_takes_the_xr2s_name_and_not_its_limits_is_refused() {
    let rig = Rig::new("arm-wide", "pins", 1000.0);
    let wide = widened_xr2(&rig);
    rig.at_start();
    for args in [&[][..], &["--home"][..]] {
        let msg = refused_before_the_port(
            &rig,
            &wide,
            args,
            &[
                "calls itself `xr2`",
                "motor F's count limits -5141 to 5141 (-964 to 964)",
                "joint `waist`'s range (deg) -720 to 720 (-135 to 135)",
                "motor F's min_counts and max_counts -100000 to 100000 (-964 to 964)",
            ],
        );
        assert!(msg.contains(&wide.display().to_string()), "{msg}");
    }
}

/// The rig's file with motor E's switch 10 counts further out: another
/// arm of the same name.
fn other_switch(rig: &Rig) -> PathBuf {
    let mut f = read(&rig.file);
    let e = f.header.profile.motors.iter_mut().find(|m| m.motor.letter() == 'E').unwrap();
    e.switch_counts = Some(-60);
    write(rig, "other", &f)
}

fn short_hash(file: &Path) -> String {
    rhino_drive::hex(&rhino_drive::profile_sha256(&read(file).header.profile))[..16].to_string()
}

#[test]
fn a_file_for_a_profile_other_than_the_arms_is_refused_until_the_operator_states_it_at_home() {
    let _serial = serial();
    let mut rig = Rig::new("arm-other", "pins", 1000.0);
    let other = other_switch(&rig);
    let hash = short_hash(&other);
    rig.at_start();
    let says = ["homed with `xr2-bench`", "motor E's switch (counts) -60 (-50)", "--home --arm-profile"];
    let msg = refused_before_the_port(&rig, &other, &[], &says);
    assert!(msg.contains(&format!("--arm-profile {hash}")), "{msg}");
    // Homing alone does not change which arm it is.
    refused_before_the_port(&rig, &other, &["--home"], &says);
    // Nor a hash that is not the file's.
    let wrong = short_hash(&rig.file);
    refused_before_the_port(&rig, &other, &["--home", "--arm-profile", &wrong], &["is not the robot profile"]);
    refused_before_the_port(&rig, &other, &["--home", "--arm-profile", &hash[..8]], &["16 to 64 hex digits"]);

    // Stated afresh: homed with it, played, and recorded as the arm's.
    let vc = rig.controller(&[]);
    let o = rig.play_file(&other, &["--reply-limit", "200", "--home", "--arm-profile", &hash]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let msg = text(&o);
    assert!(msg.contains(&format!("the arm's robot profile: `xr2-bench`, sha256 {hash}")), "{msg}");
    assert!(msg.contains("in place of `xr2-bench`, sha256") && msg.contains("(-50)"), "{msg}");
    assert_eq!(rig.store().load().unwrap().profile, Some(read(&other).header.profile));
    let played = moves(&vc.log).len();
    // Now the old profile's file is the other arm's.
    let o = rig.play(&["--reply-limit", "200", "--go-to-start"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("motor E's switch (counts) -50 (-60)"), "{}", text(&o));
    assert_eq!(moves(&vc.log).len(), played, "nothing more moved");
    vc.finish();
}

#[test]
fn the_confirmation_names_the_arms_profile_and_its_hash() {
    let _serial = serial();
    let mut rig = Rig::new("arm-confirm", "pins", 1000.0);
    let vc = rig.controller(&[]);
    rig.at_start();
    let o = rig.play(&["--reply-limit", "200"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let hash = short_hash(&rig.file);
    assert!(text(&o).contains(&format!("the arm's robot profile: `xr2-bench`, sha256 {hash}")), "{}", text(&o));
    rig.assert_exact(vec![], vc);
}

#[test]
fn a_state_that_does_not_say_which_arm_is_refused_until_homing_records_it() {
    let rig = Rig::new("arm-old-state", "pins", 1000.0);
    rig.at_start();
    let state = std::fs::read_to_string(rig.store().path()).unwrap();
    let old: String = state
        .lines()
        .filter(|l| !l.starts_with("profile "))
        .map(|l| if l.starts_with("rhino-play arm") { "rhino-play arm 1\n".to_string() } else { format!("{l}\n") })
        .collect();
    std::fs::write(rig.store().path(), old).unwrap();
    refused_before_the_port(&rig, &rig.file, &[], &["does not say which robot profile", "--home"]);
    // Homing records the file's: it goes on to the port.
    assert!(text(&rig.play(&["--home"])).contains("cannot open"));
    // A damaged state says nothing of the arm, its profile included:
    // homing must be told it.
    std::fs::write(rig.store().path(), "rhino-play arm 2\ncounts A0 Fxyz\n").unwrap();
    let hash = short_hash(&rig.file);
    let says = ["is damaged (line 2", "--home --arm-profile"];
    for args in [&[][..], &["--home"][..]] {
        let msg = refused_before_the_port(&rig, &rig.file, args, &says);
        assert!(msg.contains(&format!("--arm-profile {hash}")), "{msg}");
    }
    assert!(text(&rig.play(&["--home", "--arm-profile", &hash])).contains("cannot open"));
}

/// The rig's state file with its counts line replaced by `counts`.
fn state_with_counts(rig: &Rig, counts: &str) {
    rig.at_start();
    let path = rig.store().path().to_path_buf();
    let text = std::fs::read_to_string(&path).unwrap();
    let text: String = text
        .lines()
        .map(|l| if l.starts_with("counts ") { format!("counts {counts}\n") } else { format!("{l}\n") })
        .collect();
    std::fs::write(&path, text).unwrap();
}

#[test]
fn counts_in_the_arms_state_beyond_its_limits_are_refused_naming_the_file_and_line() {
    let rig = Rig::new("arm-state-counts", "pins", 1000.0);
    for f in ["9223372036854775807", "2000000000", "965"] {
        state_with_counts(&rig, &format!("A0 B0 C0 D0 E0 F{f}"));
        for args in [&[][..], &["--go-to-start"][..]] {
            let t = std::time::Instant::now();
            refused_before_the_port(
                &rig,
                &rig.file,
                args,
                &[
                    &format!("`{}` line 4", rig.store().path().display()),
                    &format!(
                        "motor F at {f} counts is outside the limits of the arm's profile `xr2-bench`, -964 to 964"
                    ),
                ],
            );
            assert!(t.elapsed() < std::time::Duration::from_secs(2), "{:?}", t.elapsed());
        }
        // Homing finds the arm wherever it is: the profile recorded stands.
        let o = rig.play(&["--home"]);
        assert!(text(&o).contains("cannot open"), "{}", text(&o));
    }
}

/// A journal of the rig's file, from `base`, with `cycles`, that the
/// arm's state points at: what `--resume` reads.
fn journal_with(rig: &Rig, cycles: Option<u64>, base: [i64; 6]) -> PathBuf {
    rig.at_start();
    let path = rig.journal_path();
    let mut j = Journal::create(&path, &rig.journal_header(cycles, Some(base))).unwrap();
    j.record(Record::Intent { sample: 0, motor: rhino_drive::Motor::from_letter('D').unwrap(), step: 48 }).unwrap();
    let mut state = rig.store().load().unwrap();
    state = ArmState { counts: None, journal: Some(std::fs::canonicalize(&path).unwrap()), ..state };
    rig.store().save(&state).unwrap();
    path
}

#[test]
fn a_journals_base_beyond_the_arms_limits_is_refused_naming_the_file_and_line() {
    let rig = Rig::new("arm-journal-base", "pins", 1000.0);
    for f in [i64::MAX, 2_000_000_000, -965] {
        let journal = journal_with(&rig, None, [0, 0, 0, 0, 0, f]);
        let t = std::time::Instant::now();
        refused_before_the_port(
            &rig,
            &rig.file,
            &["--resume"],
            &[
                &format!("the journal `{}` line 5", journal.display()),
                &format!("`base` puts motor F at {f} counts, outside the limits of the arm's profile `xr2-bench`"),
            ],
        );
        assert!(t.elapsed() < std::time::Duration::from_secs(2), "{:?}", t.elapsed());
    }
}

#[test]
fn cycles_in_a_journal_of_a_file_that_does_not_cycle_are_the_journals_fault() {
    let rig = Rig::new("arm-journal-cycles", "pins", 1000.0);
    for n in [0, 3] {
        let journal = journal_with(&rig, Some(n), [0; 6]);
        let msg = refused_before_the_port(
            &rig,
            &rig.file,
            &["--resume"],
            &[&format!("the journal `{}` line 4: `cycles {n}`", journal.display())],
        );
        assert!(!msg.contains("--cycles is for"), "{msg}");
    }
}

/// Whether the journal's last whole line is an `intent`.
fn ends_with_intent(journal: &Path) -> bool {
    let text = std::fs::read_to_string(journal).unwrap_or_default();
    text.ends_with('\n') && text.lines().last().is_some_and(|l| l.starts_with("intent "))
}

#[test]
fn a_reply_to_no_question_of_the_resume_is_evidence_the_operators_word_must_stand_against() {
    let _serial = serial();
    let mut rig = Rig::new("arm-stray", "pins", 1000.0);
    // Every reply comes 700 ms late: the player is killed with its first
    // command announced, sent and its confirmation still on the way.
    let vc = rig.controller(&["--late-every", "1", "--late-ms", "700"]);
    rig.at_start();
    let journal = rig.file.with_extension("rhd.journal");
    let mut child = rig
        .command(&rig.file, &["--reply-limit", "1500"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t = std::time::Instant::now();
    while !ends_with_intent(&journal) {
        assert!(t.elapsed() < std::time::Duration::from_secs(20) && child.try_wait().unwrap().is_none());
        std::thread::sleep(std::time::Duration::from_micros(200));
    }
    // Sent, and asked again: both replies are on their way.
    std::thread::sleep(std::time::Duration::from_millis(100));
    child.kill().unwrap();
    child.wait().unwrap();
    // At once: the confirmation comes while the resume waits out what the
    // killed player was owed.
    let o = rig.play(&["--reply-limit", "1500", "--resume", "--assume-not-sent"]);
    let msg = text(&o);
    assert_eq!(o.status.code(), Some(1), "{msg}");
    assert!(msg.contains("--assume-not-sent is not taken") && msg.contains("no question of its own"), "{msg}");
    assert!(msg.contains("counts to go: if it is the reply to `D+48`'s query"), "{msg}");
    assert!(msg.contains("--despite-reply"), "{msg}");
    let recorded = std::fs::read_to_string(&journal).unwrap();
    assert!(recorded.lines().any(|l| l.starts_with("stray 0 D+48 ")), "{recorded}");
    let first = moves(&vc.log);
    assert_eq!(first, ["D+48"], "the command reached the arm");
    let at = vc.finish();
    // No reply comes now: the journal still says one came.
    let vc = rig.controller(&["--start", &at.replace(' ', ",")]);
    let o = rig.play(&["--reply-limit", "200", "--resume", "--assume-not-sent"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("is not taken") && text(&o).contains("recorded in the journal"), "{}", text(&o));
    // The operator looks again: D moved.
    let o = rig.play(&["--reply-limit", "200", "--resume", "--assume-sent", "--despite-reply"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(text(&o).contains("taken as the operator said"), "{}", text(&o));
    rig.assert_exact(first, vc);
}

#[test]
fn despite_reply_stands_by_an_assumption() {
    let o =
        Command::new(rig::rhino_play()).args(["x.rhd", "--port", "p", "--resume", "--despite-reply"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("--despite-reply stands by --assume-sent or --assume-not-sent"), "{}", text(&o));
}
