//! Memory grows with the program and its IR, not with loop depth × steps:
//! programs that once needed gigabytes are checked under a 512 MiB limit
//! of address space (the time they take is in `benches/adversarial.rs`).

use std::process::Command;

fn check_within_512_mib(program: &str) -> std::process::Output {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("deep.rpl");
    std::fs::write(&path, program).unwrap();
    std::fs::write(dir.path().join("deep.world.toml"), "[frames.a]\nposition = [300, 0, 100]\nrpy = [180, 0, 0]\n")
        .unwrap();
    let script = "ulimit -v 524288 && exec \"$0\" check --max-ops 200000 \"$1\"";
    Command::new("sh").args(["-c", script, env!("CARGO_BIN_EXE_rhino"), path.to_str().unwrap()]).output().unwrap()
}

fn nested(depth: usize, count: u32, body: &str) -> String {
    format!("MOVE a\n{}{body}\n{}END\n", format!("REPEAT {count}\n").repeat(depth), "AGAIN\n".repeat(depth))
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn deep_loops_cost_their_ops_not_their_depth() {
    // 200,000 ops 300 loops deep: a copy of the loop context for each op
    // would be 2.4 GB.
    let o = check_within_512_mib(&nested(300, 2, "CLOSE 10"));
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("the program unrolls to more than 200000 operations"), "{}", stderr(&o));
}

#[test]
fn a_jump_target_deep_in_loops_is_remembered_in_constant_space() {
    let o = check_within_512_mib(&nested(300, 2, "JUMP L\nL: CLOSE 10\nJUMP M\nM: OPEN"));
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("E0209"), "{}", stderr(&o));
}

#[test]
fn ten_thousand_nested_loops_are_ten_thousand_statements() {
    // Each statement once listed every loop around it: 10^4 × 2·10^4.
    let o = check_within_512_mib(&nested(10_000, 1, "CLOSE 10"));
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn a_dump_is_streamed_not_built_whole() {
    let dir = tempfile::tempdir().unwrap();
    let program = dir.path().join("big.rpl");
    std::fs::write(&program, "REPEAT 5000\nMOVE a\nMOVE b\nAGAIN\nEND\n").unwrap();
    std::fs::write(
        dir.path().join("big.world.toml"),
        "[frames.a]\nposition = [300, 0, 100]\nrpy = [180, 0, 0]\n[frames.b]\nposition = [200, 200, 200]\nrpy = [180, 0, 0]\n",
    )
    .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_rhino")).arg("compile").arg(&program).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let file = dir.path().join("big.rhd");
    // A 2.6 MB file whose JSON is 29 MB: as one JSON value in memory it
    // needs over 200 MB; streamed, the file's own size and a little more.
    for format in ["json", "text"] {
        let script = "ulimit -v 102400 && exec \"$0\" dump --format \"$1\" \"$2\"";
        let o = Command::new("sh")
            .args(["-c", script, env!("CARGO_BIN_EXE_rhino"), format, file.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(o.status.success(), "{format}: {}", stderr(&o));
        if format == "json" {
            let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
            assert_eq!(v["segments"].as_array().unwrap().len(), 10_000);
            assert_eq!(v["header"]["sample_count"], 119_997);
        }
    }
}
