//! The monitor's check of an entered line: the paper's Table 3 in memory,
//! one line replaced, the whole program checked again in context (syntax,
//! frames, reach and limits of every MOVE). Target: under 5 ms.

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

fn recheck(c: &mut Criterion) {
    let mut m = Monitor::new(Config::default(), Box::new(Examples));
    assert!(m.open(Path::new("pins"), None).ok);
    assert!(m.execute("EDIT").ok);
    let mut flip = false;
    c.bench_function("monitor: Table 3, one line edited and rechecked", |b| {
        b.iter(|| {
            flip = !flip;
            let line = if flip { "5 MOVE HOLE1 APPROACH" } else { "5 MOVE HOLE1 DEPART" };
            let reply = m.execute(black_box(line));
            assert!(reply.ok, "{}", reply.text);
        })
    });
}

criterion_group!(benches, recheck);
criterion_main!(benches);
