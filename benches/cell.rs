//! The work cell's share of `rhino check`, in memory: the pins program (12
//! MOVEs) checked in full, in its world with its objects (two pins, the
//! block, and the table) and in the same world with its frames alone; and
//! a loop of 100 passes down to a pin and up, clean (the fingers open) and
//! with a contact every pass (closed, they run into it each way). The
//! command a user runs (the process, start to exit), against the target of
//! under 20%, is timed by `tests/cell_share.rs`, its runs interleaved.

use std::hint::black_box;
use std::io;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use rhino::pipeline::{self, Options, Source, Status};

fn examples(name: &str) -> Vec<u8> {
    std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("examples").join(name)).expect("an example")
}

/// The world file without its objects: its frames alone.
fn frames_only(world: &[u8]) -> Vec<u8> {
    let mut doc: toml_edit::DocumentMut = std::str::from_utf8(world).expect("UTF-8").parse().expect("TOML");
    doc.remove("objects");
    doc.to_string().into_bytes()
}

fn check(program: &[u8], world: &[u8]) -> pipeline::Outcome {
    let world = world.to_vec();
    let mut files = |_: &Path| -> io::Result<Vec<u8>> { Ok(world.clone()) };
    let opts = Options { world: Some("pins.world.toml".into()), ..Options::default() };
    let src = Source { path: "pins.rpl".into(), bytes: program.to_vec() };
    pipeline::run(src, &mut files, &opts).expect("reads from memory")
}

fn cell(c: &mut Criterion) {
    let program = examples("pins.rpl");
    let world = examples("pins.world.toml");
    let bare = frames_only(&world);
    assert!(bare.len() < world.len(), "the pins world has objects");
    for (name, w) in [("check pins: frames only", &bare), ("check pins: with its objects", &world)] {
        let out = check(&program, w);
        assert_eq!(out.status, Status::Clean, "{name}");
        c.bench_function(name, |b| b.iter(|| check(black_box(&program), black_box(w))));
    }
}

fn contact_every_pass(c: &mut Criterion) {
    let world = examples("pins.world.toml");
    let pass = "REPEAT 100\nMOVE PIN1 GRASP\nMOVE PIN1 APPROACH\nAGAIN\nEND\n";
    for (name, program, status) in [
        ("check 100 passes: clean", pass.to_string(), Status::Clean),
        ("check 100 passes: a contact every pass", format!("CLOSE 40\n{pass}"), Status::Errors),
    ] {
        let program = program.into_bytes();
        assert_eq!(check(&program, &world).status, status, "{name}");
        c.bench_function(name, |b| b.iter(|| check(black_box(&program), black_box(&world))));
    }
}

criterion_group!(benches, cell, contact_every_pass);
criterion_main!(benches);
