//! The player's command line as an operator meets it: every option
//! explained, every bad input a one-line error and a non-zero status, never
//! a panic and never a port opened for a file that is refused.
//!
//! Also the reason this crate has an integration test at all: `cargo test`
//! at the top builds `target/debug/rhino-play` only for a crate with
//! integration tests, and the workspace's playback tests drive that binary.

use std::process::{Command, Output};

fn play(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rhino-play")).args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn every_option_has_a_description() {
    let o = play(&["--help"]);
    assert!(o.status.success());
    let help = String::from_utf8(o.stdout).unwrap();
    let options: Vec<&str> = help.lines().filter(|l| l.trim_start().starts_with('-')).collect();
    assert!(options.len() >= 15, "{help}");
    for line in options {
        // `--name <VALUE>  Description`: the description follows two spaces.
        let words = line.trim();
        assert!(words.contains("  "), "option without a description: {line:?}");
    }
}

#[test]
fn no_file_is_a_usage_error() {
    let o = play(&[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no drive file given"), "{}", stderr(&o));
}

#[test]
fn numbers_out_of_range_are_refused_before_anything_runs() {
    for (flag, value) in [("--baud", "0"), ("--cycles", "0"), ("--reply-timeout", "0"), ("--reply-limit", "x")] {
        let o = play(&[flag, value, "file.rhd"]);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}");
        assert!(stderr(&o).contains(flag), "{flag}: {}", stderr(&o));
    }
}

#[test]
fn a_missing_or_foreign_file_is_refused_before_the_port_is_opened() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.rhd");
    let o = play(&["--dry-run", missing.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("cannot read"), "{}", stderr(&o));

    let foreign = dir.path().join("notes.rhd");
    std::fs::write(&foreign, "not a drive file\n").unwrap();
    // The port does not exist: the refusal must come from the file, first.
    let o = play(&[foreign.to_str().unwrap(), "--port", "/dev/rhino-no-such-port", "--yes"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(err.contains("not a rhino drive file"), "{err}");
    assert!(!err.contains("no-such-port"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn completions_generate_for_every_shell() {
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let o = play(&["--completions", shell]);
        assert!(o.status.success(), "{shell}: {}", stderr(&o));
        let script = String::from_utf8_lossy(&o.stdout);
        assert!(script.contains("rhino-play") && script.contains("dry-run"), "{shell}:\n{script}");
    }
    assert_eq!(play(&["--completions", "tcsh"]).status.code(), Some(2));
}
