//! The monitor's check of an entered line: the paper's Table 3 in memory,
//! with its objects (two pins and the block), one line replaced and
//! checked in context (syntax, frames, reach and limits, the work cell).
//! The program runs straight through, so a line is checked with the lines
//! before it: line 5 costs five lines' check, line 16 (the last MOVE) the
//! whole program's, and a line with a loop in the program the whole
//! program's too. Target: under 2 ms each.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use rhino::monitor::{Config, Disk, Monitor};

struct Examples;

impl Disk for Examples {
    fn read(&mut self, path: &Path) -> std::io::Result<Vec<u8>> {
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("examples").join(path))
    }
    fn write(&mut self, _: &Path, _: &[u8]) -> std::io::Result<()> {
        Err(std::io::ErrorKind::PermissionDenied.into())
    }
    fn exists(&mut self, path: &Path) -> bool {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples").join(path).exists()
    }
    fn list(&mut self, _: &Path) -> std::io::Result<Vec<String>> {
        Ok(Vec::new())
    }
}

/// Table 3 in EDIT mode, with `extra` lines entered first (a REPEAT is
/// in error until its AGAIN comes).
fn table3(extra: &[&str]) -> Monitor {
    let mut m = Monitor::new(Config::default(), Box::new(Examples));
    assert!(m.open(Path::new("pins"), None).ok);
    assert!(m.execute("EDIT").ok);
    for line in extra {
        m.execute(line);
    }
    assert!(m.execute("RUN").ok && m.execute("CHECK").ok && m.execute("EDIT").ok, "{extra:?}");
    m
}

/// Line `n` entered again and again, as `a` and as `b` in turn.
fn bench_line(c: &mut Criterion, name: &str, m: &mut Monitor, a: &str, b: &str) {
    let mut flip = false;
    c.bench_function(name, |bench| {
        bench.iter(|| {
            flip = !flip;
            let reply = m.execute(black_box(if flip { a } else { b }));
            assert!(reply.ok, "{}", reply.text);
        })
    });
}

fn recheck(c: &mut Criterion) {
    let mut m = table3(&[]);
    bench_line(
        c,
        "monitor: Table 3, line 5 edited and rechecked",
        &mut m,
        "5 MOVE HOLE1 APPROACH",
        "5 MOVE HOLE1 DEPART",
    );
    bench_line(
        c,
        "monitor: Table 3, line 16 (the last MOVE) edited and rechecked",
        &mut m,
        "16 MOVE HOLE2 DEPART",
        "16 MOVE HOLE2 APPROACH",
    );
    // A loop anywhere: every line is checked with the whole program.
    let mut looped = table3(&["16 REPEAT 2", "17 MOVE HOLE2 DEPART", "18 AGAIN", "19 END"]);
    bench_line(
        c,
        "monitor: Table 3 in a REPEAT, line 5 edited and rechecked",
        &mut looped,
        "5 MOVE HOLE1 APPROACH",
        "5 MOVE HOLE1 DEPART",
    );
}

criterion_group!(benches, recheck);
criterion_main!(benches);
