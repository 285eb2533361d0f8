//! The work cell's share of `rhino check`, as a user runs the command: the
//! pins program in its world with its objects and with its frames alone,
//! the two runs interleaved (the machine's load changes from second to
//! second, so runs taken one after the other compare badly), medians
//! printed. A benchmark: run with `cargo test --release --test cell_share
//! -- --ignored --nocapture`; `RHINO_CELL_SHARE_RUNS` sets the pairs
//! (default 400). No time is asserted.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn run(program: &Path, world: &Path) -> Duration {
    let t = Instant::now();
    let status = Command::new(env!("CARGO_BIN_EXE_rhino"))
        .arg("check")
        .arg(program)
        .arg("--world")
        .arg(world)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .expect("rhino runs");
    assert!(status.success());
    t.elapsed()
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

#[test]
#[ignore]
fn the_cells_share_of_rhino_check() {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let (program, world) = (examples.join("pins.rpl"), examples.join("pins.world.toml"));
    let dir = tempfile::tempdir().unwrap();
    let frames = dir.path().join("frames.world.toml");
    let full = std::fs::read(&world).unwrap();
    let bare = common::frames_only(&full);
    assert!(bare.len() < full.len(), "the pins world has objects");
    std::fs::write(&frames, bare).unwrap();
    let pairs = std::env::var("RHINO_CELL_SHARE_RUNS").ok().and_then(|s| s.parse().ok()).unwrap_or(400);
    let (mut bare, mut full) = (Vec::new(), Vec::new());
    for _ in 0..pairs {
        bare.push(run(&program, &frames));
        full.push(run(&program, &world));
    }
    let (b, f) = (median(bare), median(full));
    eprintln!(
        "rhino check pins: {:.2} ms with its frames alone, {:.2} ms with its objects (medians of {pairs} interleaved runs): +{:.1}%",
        b.as_secs_f64() * 1e3,
        f.as_secs_f64() * 1e3,
        (f.as_secs_f64() / b.as_secs_f64() - 1.0) * 100.0
    );
}
