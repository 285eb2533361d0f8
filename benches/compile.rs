//! Compile throughput: the paper's pins task inside `REPEAT 10000`, from
//! source text to drive-file bytes. Throughput is in executed MOVE
//! statements (12 a pass: 120,000).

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

fn bench(c: &mut Criterion) {
    let program = big_program();
    // The frames alone: the pins body run again and again is the compiler's
    // load, not a program for the modelled cell (after the first pass its
    // pins are in their holes; `benches/cell.rs` measures the cell's check).
    let mut world: toml_edit::DocumentMut =
        include_str!("../examples/pins.world.toml").parse().expect("the example world is TOML");
    world.remove("objects");
    let world = world.to_string().into_bytes();
    let moves = program.lines().filter(|l| l.trim_start().starts_with("MOVE")).count() * PASSES;
    let mut group = c.benchmark_group("compile");
    group.sample_size(10).throughput(Throughput::Elements(moves as u64));
    group.bench_function("pins_x10000", |b| {
        b.iter(|| {
            let opts = Options { encode: true, ..Options::default() };
            let mut files = |_: &Path| Ok(world.to_vec());
            let source = Source { path: "big.rpl".into(), bytes: program.clone().into_bytes() };
            let outcome = pipeline::run(source, &mut files, &opts).expect("the world is in memory");
            outcome.encoded.as_ref().expect("compiles").to_bytes()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
