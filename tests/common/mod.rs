//! Expected-output files shared by the snapshot tests: compare, or rewrite
//! under `RHINO_BLESS=1`.

pub mod mark3;

use std::path::{Path, PathBuf};

use rhino::pipeline::{self, Options, Source};
use rhino_drive as drive;

#[allow(dead_code)]
pub fn blessing() -> bool {
    std::env::var_os("RHINO_BLESS").is_some_and(|v| v != "0")
}

/// `None` when `actual` matches the file (or was blessed into it), else a
/// readable report of the first differing lines.
#[allow(dead_code)]
pub fn compare(expected_path: &Path, actual: &str) -> Option<String> {
    if blessing() {
        std::fs::write(expected_path, actual).unwrap();
        return None;
    }
    let expected = std::fs::read_to_string(expected_path).unwrap_or_default();
    if expected == actual {
        return None;
    }
    let mut report = format!("--- {} (expected)\n+++ actual\n", expected_path.display());
    let (e, a): (Vec<&str>, Vec<&str>) = (expected.lines().collect(), actual.lines().collect());
    let mut shown = 0;
    for i in 0..e.len().max(a.len()) {
        let (el, al) = (e.get(i), a.get(i));
        if el != al && shown < 12 {
            shown += 1;
            if let Some(l) = el {
                report.push_str(&format!("{:>4} - {l}\n", i + 1));
            }
            if let Some(l) = al {
                report.push_str(&format!("{:>4} + {l}\n", i + 1));
            }
        }
    }
    if expected.is_empty() {
        report.push_str("(no expected file: run with RHINO_BLESS=1 to create it)\n");
    }
    Some(report)
}

/// A reader of files held in memory, as the pipeline is handed one: each
/// `(path, bytes)`, any other path not found.
#[allow(dead_code)]
pub fn in_memory(files: Vec<(&str, Vec<u8>)>) -> impl FnMut(&Path) -> std::io::Result<Vec<u8>> {
    let files: Vec<(PathBuf, Vec<u8>)> = files.into_iter().map(|(p, b)| (PathBuf::from(p), b)).collect();
    move |path: &Path| {
        files.iter().find(|(p, _)| p == path).map(|(_, b)| b.clone()).ok_or_else(|| std::io::ErrorKind::NotFound.into())
    }
}

/// `examples/NAME.rpl` with its world, compiled to a drive file, both
/// held in memory.
#[allow(dead_code)]
pub fn compile_example(name: &str) -> drive::DriveFile {
    let root = env!("CARGO_MANIFEST_DIR");
    let program = std::fs::read(format!("{root}/examples/{name}.rpl")).unwrap();
    let world = std::fs::read(format!("{root}/examples/{name}.world.toml")).unwrap();
    let opts = Options { drive: true, ..Options::default() };
    let world_path = format!("examples/{name}.world.toml");
    let mut files = in_memory(vec![(&world_path, world)]);
    let source = Source { path: format!("examples/{name}.rpl").into(), bytes: program };
    let outcome = pipeline::run(source, &mut files, &opts).unwrap();
    assert_eq!(outcome.errors(), 0, "{name}: {:?}", outcome.diags);
    outcome.drive.unwrap()
}

/// Runs the `rhino` binary in the package root, without colour.
#[allow(dead_code)]
pub fn rhino(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_rhino"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .env("NO_COLOR", "1")
        .output()
        .unwrap()
}

/// `rhino ARGS` in `dir` with `input` on its standard input.
#[allow(dead_code)]
pub fn rhino_with_stdin(dir: &Path, args: &[&str], input: &[u8]) -> std::process::Output {
    use std::io::Write;
    use std::process::Stdio;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_rhino"))
        .current_dir(dir)
        .args(args)
        .env("NO_COLOR", "1")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(input).unwrap();
    child.wait_with_output().unwrap()
}

/// Link angles (radians) within the XR-2's link ranges; the wrist roll
/// within ±`roll_deg`.
#[allow(dead_code)]
pub fn links_within_limits(roll_deg: f64) -> impl proptest::strategy::Strategy<Value = rhino::kin::Links> {
    use proptest::strategy::Strategy;
    let d = f64::to_radians;
    (-135.0..135.0f64, -45.0..135.0f64, -135.0..135.0f64, -135.0..135.0f64, -roll_deg..roll_deg)
        .prop_map(move |(a, b, c, e, f)| [d(a), d(b), d(c), d(e), d(f)])
}

/// A world file without its `[objects]`: its frames alone. The pins body
/// run again and again is not a program for a modelled cell (after the
/// first pass its pins are in their holes), but it is the compiler's load.
#[allow(dead_code)]
pub fn frames_only(world: &[u8]) -> Vec<u8> {
    let mut doc: toml_edit::DocumentMut = std::str::from_utf8(world).unwrap().parse().unwrap();
    doc.remove("objects");
    doc.to_string().into_bytes()
}

/// `rhino ros ARGS < script` in `dir`, its recovery files and the arm's
/// state under `dir/state`: everything it printed, and its status.
#[allow(dead_code)]
pub fn ros(dir: &Path, args: &[&str], script: &str) -> (String, i32) {
    use std::io::Write;
    use std::process::Stdio;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_rhino"))
        .current_dir(dir)
        .arg("ros")
        .args(args)
        .env("NO_COLOR", "1")
        .env("XDG_STATE_HOME", dir.join("state"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Written from a thread: a long script fills the pipe while the
    // monitor's answers fill the other.
    let mut stdin = child.stdin.take().unwrap();
    let script = script.to_string();
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(script.as_bytes());
    });
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    let mut text = String::from_utf8_lossy(&out.stdout).into_owned();
    if !out.stderr.is_empty() {
        text.push_str("--- stderr\n");
        text.push_str(&String::from_utf8_lossy(&out.stderr));
    }
    (text, out.status.code().unwrap_or(-1))
}

/// `dir/long.rpl`, the pins task's statements in `REPEAT passes`, beside
/// `dir/long.world.toml`, the pins world's frames alone (after its first
/// pass the loop's pins would be in their holes): the program's path.
#[allow(dead_code)]
pub fn long_pins(dir: &Path, passes: usize) -> std::path::PathBuf {
    let root = env!("CARGO_MANIFEST_DIR");
    let pins = std::fs::read_to_string(format!("{root}/examples/pins.rpl")).unwrap();
    let body: Vec<&str> = pins
        .lines()
        .map(|l| l.trim_start_matches(|c: char| c.is_ascii_digit()).trim())
        .filter(|l| *l != "END")
        .collect();
    let program = dir.join("long.rpl");
    std::fs::write(&program, format!("REPEAT {passes}\n{}\nAGAIN\nEND\n", body.join("\n"))).unwrap();
    let world = std::fs::read(format!("{root}/examples/pins.world.toml")).unwrap();
    std::fs::write(dir.join("long.world.toml"), frames_only(&world)).unwrap();
    program
}
