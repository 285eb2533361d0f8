//! Inputs that once took time or memory growing faster than their size:
//! each is checked from source text to rendered diagnostics (the first
//! hundred, as `rhino check` prints them). Every one stays linear, so each
//! takes well under a second.

use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use rhino::pipeline::{self, Options, Source};
use rhino::render::{self, Format};

const WORLD: &str = "[frames.pin1]\nposition = [300, 0, 100]\nrpy = [180, 0, 0]\n";

fn nested(depth: usize, count: u32, body: &str) -> String {
    format!("MOVE pin1\n{}{body}\n{}END\n", format!("REPEAT {count}\n").repeat(depth), "AGAIN\n".repeat(depth))
}

/// (name, program, diagnostics as JSON): the inputs of the hardening list.
pub fn inputs() -> Vec<(&'static str, String, bool)> {
    vec![
        ("bad_lines_50k_json", "@\n".repeat(50_000), true),
        ("bad_line_40kb", "@ ".repeat(20_000), false),
        ("compose_20k_on_one_line", format!("MOVE {}\nEND\n", "pin1 ".repeat(20_000)), false),
        ("unknown_frames_50k", (0..50_000).map(|i| format!("MOVE nowhere{i}\n")).collect(), false),
        ("repeat_2_nested_300", nested(300, 2, "CLOSE 10"), false),
        ("repeat_1_nested_10000", nested(10_000, 1, "CLOSE 10"), false),
        ("jump_in_300_loops", nested(300, 2, "JUMP L\nL: CLOSE 10"), false),
    ]
}

fn check(program: &str, json: bool) -> usize {
    let mut files = |_: &Path| Ok(WORLD.as_bytes().to_vec());
    let source = Source { path: "big.rpl".into(), bytes: program.as_bytes().to_vec() };
    let outcome = pipeline::run(source, &mut files, &Options::default()).expect("the world is in memory");
    let format = if json { Format::Json } else { Format::Human { color: false, ascii: true } };
    let (shown, _) = render::cap(&outcome.diags);
    let mut out = Vec::new();
    render::render(&mut out, &outcome.map, shown, format).unwrap();
    out.len()
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("adversarial");
    group.sample_size(10);
    for (name, program, json) in inputs() {
        group.bench_function(name, |b| b.iter(|| check(&program, json)));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
