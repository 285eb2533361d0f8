//! `rhino compile`, `dump` and `diff` as a user runs them.

use std::path::{Path, PathBuf};

mod common;
use common::rhino;

/// A fresh folder with copies of the pins example in it.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rhino-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for f in ["pins.rpl", "pins.world.toml"] {
        std::fs::copy(root.join("examples").join(f), dir.join(f)).unwrap();
    }
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn compile_writes_beside_the_program_and_the_same_inputs_give_the_same_bytes() {
    let dir = scratch("same");
    let out = rhino(&["compile", s(&dir.join("pins.rpl"))]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let summary = String::from_utf8_lossy(&out.stdout);
    assert!(summary.contains("16 segments, 59 samples, estimated run time"), "{summary}");
    let first = std::fs::read(dir.join("pins.rhd")).unwrap();
    let out = rhino(&["compile", s(&dir.join("pins.rpl")), "-o", s(&dir.join("again.rhd"))]);
    assert!(out.status.success());
    assert_eq!(first, std::fs::read(dir.join("again.rhd")).unwrap());
    // No temporary file is left behind.
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left.len(), 4, "{left:?}");
}

#[test]
fn a_failed_compile_writes_nothing_and_leaves_an_existing_file_untouched() {
    let dir = scratch("failed");
    let program = dir.join("pins.rpl");
    let target = dir.join("pins.rhd");
    let broken = std::fs::read_to_string(&program).unwrap().replace("3 CLOSE 30", "3 CLOSE 300");
    std::fs::write(dir.join("broken.rpl"), &broken).unwrap();
    std::fs::copy(dir.join("pins.world.toml"), dir.join("broken.world.toml")).unwrap();
    let out = rhino(&["compile", s(&dir.join("broken.rpl"))]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("E0606"));
    assert!(!dir.join("broken.rhd").exists());

    std::fs::write(&target, b"the previous drive file").unwrap();
    let out = rhino(&["compile", s(&dir.join("broken.rpl")), "-o", s(&target)]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(std::fs::read(&target).unwrap(), b"the previous drive file");
}

#[test]
fn dump_shows_the_commands_and_refuses_a_damaged_file() {
    let dir = scratch("dump");
    assert!(rhino(&["compile", s(&dir.join("pins.rpl"))]).status.success());
    let out = rhino(&["dump", s(&dir.join("pins.rhd"))]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("# segment 2, line 3: CLOSE 30 (gripper)\nA+30\n# end A30"), "{text}");
    let out = rhino(&["dump", s(&dir.join("pins.rhd")), "--format", "json"]);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let seg = &json["segments"][0];
    assert_eq!(seg["line"], 1);
    assert_eq!(seg["counts"]["F"], -107);
    assert!((seg["tcp"][0][3].as_f64().unwrap() - 300.0).abs() < 1e-6);
    assert!((seg["target"][2][3].as_f64().unwrap() - 100.0).abs() < 1e-9);

    let mut bytes = std::fs::read(dir.join("pins.rhd")).unwrap();
    bytes[200] ^= 0x10;
    std::fs::write(dir.join("bad.rhd"), &bytes).unwrap();
    let out = rhino(&["dump", s(&dir.join("bad.rhd"))]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("checksum mismatch"));
    assert!(out.stdout.is_empty());
}

#[test]
fn diff_reports_a_moved_frame_by_the_source_line_that_uses_it() {
    let dir = scratch("diff");
    assert!(rhino(&["compile", s(&dir.join("pins.rpl")), "-o", s(&dir.join("a.rhd"))]).status.success());
    let out = rhino(&["diff", s(&dir.join("a.rhd")), s(&dir.join("a.rhd"))]);
    assert_eq!(out.status.code(), Some(0));
    // Move the second pin 10 mm along y.
    let world = std::fs::read_to_string(dir.join("pins.world.toml"))
        .unwrap()
        .replace("position = [300, 80, 40]", "position = [300, 90, 40]");
    std::fs::write(dir.join("pins.world.toml"), world).unwrap();
    assert!(rhino(&["compile", s(&dir.join("pins.rpl")), "-o", s(&dir.join("b.rhd"))]).status.success());
    let out = rhino(&["diff", s(&dir.join("a.rhd")), s(&dir.join("b.rhd"))]);
    assert_eq!(out.status.code(), Some(1));
    let report = String::from_utf8(out.stdout).unwrap();
    // The first segment that changes is the first MOVE to pin2: line 9.
    assert!(report.contains("send different motor commands"), "{report}");
    assert!(report.contains("line 9: MOVE PIN2 APPROACH"), "{report}");
    assert!(!report.contains("line 8:"), "segments before the moved pin are the same: {report}");
}

/// One MOVE added is one segment inserted, not every later one differing:
/// segments are lined up by their statements.
#[test]
fn diff_lines_segments_up_by_their_statements() {
    let dir = scratch("diff-insert");
    let (a, b) = (dir.join("a.rhd"), dir.join("b.rhd"));
    assert!(rhino(&["compile", "examples/pins.rpl", "-o", s(&a)]).status.success());
    assert!(rhino(&["compile", "examples/pins_mid.rpl", "-o", s(&b)]).status.success());
    let out = rhino(&["diff", s(&a), s(&b)]);
    assert_eq!(out.status.code(), Some(1));
    let report = String::from_utf8(out.stdout).unwrap();
    assert!(report.contains("1 segment inserted, 0 removed, 1 changed"), "{report}");
    assert!(report.contains("line 9: MOVE PIN1 MID HOLE1 (5 samples): only in"), "{report}");
    // The move after it starts elsewhere, so it sends other samples.
    assert!(report.contains("~ ") && report.contains("line 10: MOVE PIN2 APPROACH"), "{report}");
}
