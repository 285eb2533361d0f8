//! Planning throughput of straight lines (MOVES) beside joint-interpolated
//! moves (MOVE) between the same 200 pairs of poses, gripper down, across
//! the workspace: samples planned per second. A MOVES solves the line at
//! every tolerance's length and checks each step's midpoint; a MOVE solves
//! its target once and interpolates.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

use rhino::kin::{Arm, Config, Links};
use rhino::motion::interp;
use rhino::motion::line::{self, Line};
use rhino::robot;
use rhino_drive::{MOTORS, Motor};

fn down(r: f64, th: f64, z: f64, yaw: f64) -> Isometry3<f64> {
    let rot = UnitQuaternion::from_euler_angles(0.0, 0.0, yaw)
        * UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0);
    Isometry3::from_parts(Translation3::new(r * th.cos(), r * th.sin(), z), rot)
}

struct Case {
    start: Links,
    config: Config,
    counts: [i64; MOTORS],
    from: Isometry3<f64>,
    to: Isometry3<f64>,
}

fn cases(arm: &Arm, motors: &[Motor; 5]) -> Vec<Case> {
    let mut out = Vec::new();
    let mut k = 0u32;
    while out.len() < 200 {
        k += 1;
        let f = |a: u32, m: f64| ((k * a) % 1000) as f64 / 1000.0 * m;
        let from = down(160.0 + f(37, 250.0), f(53, 3.0) - 1.5, 30.0 + f(71, 200.0), f(13, 1.0));
        let to = down(160.0 + f(89, 250.0), f(97, 3.0) - 1.5, 30.0 + f(29, 200.0), f(41, 1.0));
        let Ok(sols) = arm.ik(&from, &[0.0; 5]) else { continue };
        let Ok(s) = arm.nearest(&sols, &[0.0; 5]) else { continue };
        let c = arm.motor_counts(&s.links);
        let mut counts = [0; MOTORS];
        for i in 0..5 {
            counts[motors[i].index()] = c[i].round() as i64;
        }
        let case = Case { start: s.links, config: s.config(), counts, from: arm.fk(&s.links), to };
        if moves(arm, motors, &case).is_some() && arm.ik(&to, &s.links).is_ok() {
            out.push(case);
        }
    }
    out
}

fn moves(arm: &Arm, motors: &[Motor; 5], c: &Case) -> Option<usize> {
    static PATH: std::sync::OnceLock<rhino::motion::executed::StepPath> = std::sync::OnceLock::new();
    let path =
        PATH.get_or_init(|| rhino::motion::executed::StepPath::new(&robot::load_builtin("xr2").unwrap()).unwrap());
    let setup = line::Setup { arm, motors, max_step: 50, tolerance_mm: 1.0, path, start: c.counts };
    let l = Line::new(&c.from, &c.to)?;
    line::plan(&setup, &l, &c.start, c.config).ok().map(|p| p.counts.len())
}

fn joint(arm: &Arm, motors: &[Motor; 5], c: &Case) -> usize {
    let sols = arm.ik(&c.to, &c.start).expect("reachable");
    let best = arm.nearest(&sols, &c.start).expect("within the limits");
    interp::arm(arm, motors, &c.start, &best.links, &c.counts, 50).len()
}

fn bench(cr: &mut Criterion) {
    let profile = robot::load_builtin("xr2").unwrap();
    let arm = Arm::new(&profile);
    let motors: [Motor; 5] = std::array::from_fn(|i| profile.drive.motors[i].motor);
    let cases = cases(&arm, &motors);
    let line_samples: usize = cases.iter().map(|c| moves(&arm, &motors, c).unwrap()).sum();
    let joint_samples: usize = cases.iter().map(|c| joint(&arm, &motors, c)).sum();
    let mut group = cr.benchmark_group("lines");
    group.sample_size(10);
    group.throughput(Throughput::Elements(line_samples as u64));
    group.bench_function("moves_200_lines", |b| {
        b.iter(|| cases.iter().map(|c| moves(&arm, &motors, c).unwrap()).sum::<usize>())
    });
    group.throughput(Throughput::Elements(joint_samples as u64));
    group.bench_function("move_200_joint", |b| b.iter(|| cases.iter().map(|c| joint(&arm, &motors, c)).sum::<usize>()));
    group.finish();
    eprintln!("samples: MOVES {line_samples}, MOVE {joint_samples} (200 pairs)");
}

criterion_group!(benches, bench);
criterion_main!(benches);
