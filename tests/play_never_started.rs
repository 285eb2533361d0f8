//! `--resume` after a kill that left no run to resume: every state a kill
//! can leave before the first command (no journal, an empty one, one torn
//! in its header, one with nothing sent, a homing cut short) is named for
//! what it is, with where the arm is and the command that goes on; and
//! that command plays the file.

mod rig;

use rhino_play::journal::Journal;
use rhino_play::state::ArmState;
use rig::{Rig, serial, text};

/// `rhino-play --resume`, refused before the port is opened, saying `says`.
fn resume_refused(rig: &Rig, says: &[&str]) -> String {
    let o = rig.play(&["--resume"]);
    let msg = text(&o);
    assert_eq!(o.status.code(), Some(1), "{msg}");
    assert!(!msg.contains("cannot open") && !msg.contains("No such file"), "{msg}");
    for s in says {
        assert!(msg.contains(s), "{s:?} in: {msg}");
    }
    msg
}

#[test]
fn a_resume_with_no_run_begun_says_so_where_the_arm_is_and_how_to_start() {
    let rig = Rig::new("never-started", "pins", 1000.0);
    let journal = rig.journal_path();
    let start_cmd = format!("Start the run with: rhino-play {} --port {}", rig.file.display(), rig.port);
    let kinds: [(&str, &dyn Fn()); 4] = [
        ("there is no journal", &|| {
            let _ = std::fs::remove_file(&journal);
        }),
        ("cut short as it was created", &|| std::fs::write(&journal, b"").unwrap()),
        ("cut short as it was created", &|| {
            Journal::create(&journal, &rig.journal_header(None, None)).unwrap();
            let bytes = std::fs::read(&journal).unwrap();
            std::fs::write(&journal, &bytes[..bytes.iter().position(|&b| b == b'\n').unwrap() / 2]).unwrap();
        }),
        ("records nothing sent", &|| {
            Journal::create(&journal, &rig.journal_header(None, None)).unwrap();
        }),
    ];
    for (what, make) in kinds {
        // The kill came before the state pointed at the journal: the
        // counts the state holds stand.
        rig.at_start();
        make();
        let msg = resume_refused(&rig, &[what, "The arm is at", "at rest", &start_cmd]);
        assert!(!msg.contains("--go-to-start"), "{msg}");
        // Only a journal says nothing was sent: none, and a run that
        // ended looks the same.
        assert_eq!(msg.contains("Nothing of it was sent"), what != "there is no journal", "{msg}");
    }
    // Elsewhere than the file's start: the command says to go there.
    let mut state = rig.store().load().unwrap();
    state.counts.as_mut().unwrap()[0] += 5;
    rig.store().save(&state).unwrap();
    let _ = std::fs::remove_file(&journal);
    resume_refused(&rig, &[&format!("{start_cmd} --go-to-start")]);
}

#[test]
fn a_resume_after_a_homing_cut_short_says_to_home() {
    let rig = Rig::new("never-started-homing", "pins", 1000.0);
    rig.at_start();
    let state = rig.store().load().unwrap();
    rig.store().save(&ArmState { counts: None, journal: None, ..state }).unwrap();
    resume_refused(&rig, &["there is no journal", "where the arm is, is not known", "being homed", "--home"]);
    std::fs::remove_file(rig.store().path()).unwrap();
    resume_refused(&rig, &["where the arm is, is not known", "no run on this port has been recorded", "--home"]);
}

#[test]
fn a_journal_the_state_points_at_that_is_gone_says_to_home() {
    let rig = Rig::new("never-started-gone", "pins", 1000.0);
    rig.at_start();
    let journal = rig.journal_path();
    Journal::create(&journal, &rig.journal_header(None, None)).unwrap();
    let state = rig.store().load().unwrap();
    let key = std::fs::canonicalize(&journal).unwrap();
    rig.store().save(&ArmState { counts: None, journal: Some(key), ..state }).unwrap();
    std::fs::write(&journal, b"").unwrap();
    resume_refused(&rig, &["says only it knows where the arm", "is not known. Home it", "--home"]);
}

#[test]
fn the_command_given_plays_the_file() {
    let _serial = serial();
    let mut rig = Rig::new("never-started-plays", "pins", 1000.0);
    rig.at_start();
    let msg = resume_refused(&rig, &["there is no journal"]);
    let cmd = msg.split("Start the run with: ").nth(1).unwrap().trim();
    let args: Vec<&str> = cmd.split_whitespace().collect();
    assert_eq!(&args[..4], &["rhino-play", rig.file.to_str().unwrap(), "--port", rig.port.as_str()]);
    let vc = rig.controller(&[]);
    let o = rig.play(&args[4..]);
    assert!(o.status.success(), "{}", text(&o));
    drop(vc);
}
