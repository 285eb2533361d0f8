//! Compile throughput: the paper's pins task inside `REPEAT 10000`, from
//! source text to drive-file bytes, in the world's frames alone; and a
//! round trip in the world with its objects (each pass carries pin 1 into
//! hole 1 and back, the cell check following it). Throughput is in
//! executed MOVE and MOVES statements (12 and 11 a pass).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::path::Path;

use rhino::pipeline::{self, Options, Source};

const PASSES: usize = 10_000;

/// The pins program's body (its lines without numbers and END) in a loop.
pub fn big_program() -> String {
    let pins = include_str!("../examples/pins.rpl");
    let body: Vec<&str> =
        pins.lines().filter_map(|l| l.split_once(' ').map(|(_, s)| s)).filter(|s| *s != "END").collect();
    format!("REPEAT {PASSES}\n  {}\nAGAIN\nEND\n", body.join("\n  "))
}

/// Each pass takes pin 1 into hole 1 and back by lines, in the pins
/// world with its objects: a pass leaves the cell as it found it.
pub fn round_trip() -> String {
    let body = "MOVE PIN1 APPROACH\nMOVES PIN1 GRASP\nCLOSE 30\nMOVES PIN1 DEPART\nMOVE HOLE1 APPROACH\n\
        MOVES HOLE1 INSERT\nOPEN\nMOVES HOLE1 DEPART\nMOVES HOLE1 INSERT\nCLOSE 30\nMOVES HOLE1 DEPART\n\
        MOVE PIN1 APPROACH\nMOVES PIN1 GRASP\nOPEN\nMOVES PIN1 DEPART";
    format!("REPEAT {PASSES}\n{body}\nAGAIN\nEND\n")
}

fn compiled(program: &str, world: &[u8]) -> Vec<u8> {
    let opts = Options { encode: true, ..Options::default() };
    let mut files = |_: &Path| Ok(world.to_vec());
    let source = Source { path: "big.rpl".into(), bytes: program.as_bytes().to_vec() };
    let outcome = pipeline::run(source, &mut files, &opts).expect("the world is in memory");
    outcome.encoded.as_ref().expect("compiles").to_bytes()
}

fn moves(program: &str) -> u64 {
    (program.lines().filter(|l| l.trim_start().starts_with("MOVE")).count() * PASSES) as u64
}

fn bench(c: &mut Criterion) {
    let program = big_program();
    // The frames alone: the pins body run again and again is the compiler's
    // load, not a program for the modelled cell (after the first pass its
    // pins are in their holes; `benches/cell.rs` measures the cell's check).
    let mut world: toml_edit::DocumentMut =
        include_str!("../examples/pins.world.toml").parse().expect("the example world is TOML");
    world.remove("objects");
    let world = world.to_string().into_bytes();
    let mut group = c.benchmark_group("compile");
    group.sample_size(10).throughput(Throughput::Elements(moves(&program)));
    group.bench_function("pins_x10000", |b| b.iter(|| compiled(&program, &world)));
    let trip = round_trip();
    let cell = include_bytes!("../examples/pins_straight.world.toml");
    group.throughput(Throughput::Elements(moves(&trip)));
    group.bench_function("round_trip_with_objects_x10000", |b| b.iter(|| compiled(&trip, cell)));
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
