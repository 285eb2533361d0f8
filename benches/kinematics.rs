//! `ik` and `fk` on the built-in XR-2: one solve, as the motion planner
//! calls it (all solutions, filtered by the limits, the nearest chosen).

use criterion::{Criterion, criterion_group, criterion_main};
use rhino::kin::{Arm, Links};
use rhino::robot;
use std::hint::black_box;

fn arm() -> Arm {
    Arm::new(&robot::load_builtin("xr2").unwrap())
}

fn bench(c: &mut Criterion) {
    let arm = arm();
    let d = f64::to_radians;
    let q: Links = [d(-14.9), d(39.7), d(7.6), d(-47.3), d(-14.9)];
    let target = arm.fk(&q);
    let prev: Links = [0.0; 5];
    c.bench_function("fk", |b| b.iter(|| arm.fk(black_box(&q))));
    c.bench_function("ik", |b| {
        b.iter(|| {
            let sols = arm.ik(black_box(&target), black_box(&prev)).unwrap();
            arm.nearest(&sols, &prev)
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
