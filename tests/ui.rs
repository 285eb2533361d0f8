//! UI tests: every `tests/ui/*.rpl` is checked by the real `rhino` binary
//! and its rendered output compared with `NAME.out` beside it.
//!
//! The first line may be `; args: ...`: the arguments after `check FILE`.
//! Without it, the arguments are `--world examples/pins.world.toml`, unless
//! `NAME.world.toml` stands beside the program (then it is found as usual).
//! `RHINO_BLESS=1 cargo test` rewrites the `.out` files.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;

fn args_for(program: &Path, text: &str) -> Vec<String> {
    if let Some(args) = text.lines().next().and_then(|l| l.strip_prefix("; args:")) {
        return args.split_whitespace().map(String::from).collect();
    }
    let sibling = program.with_file_name(format!("{}.world.toml", program.file_stem().unwrap().to_string_lossy()));
    if sibling.exists() { vec![] } else { vec!["--world".into(), "examples/pins.world.toml".into()] }
}

fn run(program: &Path) -> String {
    let bytes = std::fs::read(program).unwrap();
    let args = args_for(program, &String::from_utf8_lossy(&bytes));
    let out = Command::new(env!("CARGO_BIN_EXE_rhino"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .arg("check")
        .arg(program)
        .args(&args)
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    let mut s = String::from_utf8_lossy(&out.stderr).into_owned();
    if !out.stdout.is_empty() {
        s.push_str("--- stdout\n");
        s.push_str(&String::from_utf8_lossy(&out.stdout));
    }
    s.push_str(&format!("--- exit {}\n", out.status.code().unwrap_or(-1)));
    s
}

#[test]
fn ui() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::env::set_current_dir(root).unwrap();
    let mut programs: Vec<PathBuf> = std::fs::read_dir("tests/ui")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "rpl"))
        .collect();
    programs.sort();
    assert!(programs.len() >= 25, "expected at least 25 UI cases, found {}", programs.len());
    let mut failures = Vec::new();
    for program in &programs {
        let actual = run(program);
        if let Some(failure) = common::compare(&program.with_extension("out"), &actual) {
            failures.push(failure);
        }
    }
    assert!(failures.is_empty(), "{} UI case(s) differ:\n\n{}", failures.len(), failures.join("\n"));
}
