//! Joint interpolation and the motion of the shipped examples.

use proptest::prelude::*;
use rhino::kin::{Arm, Links};
use rhino::motion::interp::{self, Counts};
use rhino::robot::{self, Profile};
use rhino::source::SourceMap;
use rhino_drive::{MOTORS, Motor};

mod common;

fn xr2() -> Profile {
    robot::load_builtin("xr2").unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn steps_stay_within_the_chunk_and_sum_exactly_to_every_target(
        targets in prop::collection::vec(common::links_within_limits(180.0), 1..8),
        max_step in prop::sample::select(vec![1i64, 5, 17, 50, 95]),
    ) {
        let profile = xr2();
        let arm = Arm::new(&profile);
        let motors: [Motor; 5] = std::array::from_fn(|i| profile.drive.motors[i].motor);
        let mut at: Links = [0.0; 5];
        let mut counts: Counts = [0; MOTORS];
        let mut running: Counts = [0; MOTORS];
        for t in &targets {
            let samples = interp::arm(&arm, &motors, &at, t, &counts, max_step);
            let mut prev = counts;
            for s in &samples {
                for m in 0..MOTORS {
                    let step = s.counts[m] - prev[m];
                    prop_assert!(step.abs() <= max_step, "motor {m}: step {step} > {max_step}");
                    running[m] += step;
                }
                prev = s.counts;
            }
            let want = arm.motor_counts(t);
            for (i, &m) in motors.iter().enumerate() {
                prop_assert_eq!(running[m.index()], want[i].round() as i64, "motor {} missed its target", m);
            }
            counts = prev;
            at = *t;
        }
    }

    #[test]
    fn gripper_steps_stay_within_the_chunk_and_reach_the_target(from in -500i64..500, to in -500i64..500, max_step in 1i64..96) {
        let mut start: Counts = [0; MOTORS];
        start[0] = from;
        let samples = interp::single(Motor::from_index(0).unwrap(), to, &start, max_step);
        let mut prev = from;
        for s in &samples {
            prop_assert!((s[0] - prev).abs() <= max_step);
            prop_assert!(s[1..].iter().all(|&c| c == 0));
            prev = s[0];
        }
        prop_assert_eq!(prev, to);
        prop_assert_eq!(samples.len() as i64, ((to - from).abs() + max_step - 1) / max_step);
    }
}

#[test]
fn the_profile_shown_is_canonical_and_loads_back_to_the_same() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rhino")).args(["robot", "show"]).output().unwrap();
    assert!(out.status.success());
    let shown = String::from_utf8(out.stdout).unwrap();
    let mut map = SourceMap::new();
    let (file, _) = map.add("shown.toml", shown.clone().into_bytes());
    let (again, diags) = robot::load(&map, file);
    assert!(!diags.has_errors(), "{:?}", diags.0);
    let again = again.unwrap();
    assert_eq!(again.canonical, xr2().canonical);
    assert_eq!(again.drive, xr2().drive);
    assert!(shown.contains("max_counts_per_command = 50"));
}

/// Every MOVE of the paper's program ends exactly at its world pose.
#[test]
fn the_papers_moves_end_at_their_world_poses() {
    use rhino::lower::{self, ir::OpKind};
    use rhino::syntax::{parse, token};
    let mut map = SourceMap::new();
    let program = std::fs::read("examples/pins.rpl").unwrap();
    let world = std::fs::read("examples/pins.world.toml").unwrap();
    let (pf, _) = map.add("pins.rpl", program);
    let (wf, _) = map.add("pins.world.toml", world);
    let text = map.get(pf).text.clone();
    let (ast, d) = parse::parse(pf, &token::lex(pf, &text));
    assert!(!d.has_errors());
    let ir = lower::lower(&ast, 1000).0.unwrap();
    let world = rhino::world::load(&map, wf).0.unwrap();
    let targets = rhino::resolve::resolve(&ir, &world).0.unwrap();
    let profile = xr2();
    let arm = Arm::new(&profile);
    let (motion, d) = rhino::motion::plan(&ir, &targets, &profile, &arm);
    assert!(!d.has_errors() && motion.failures.is_empty(), "{:?}", d.0);
    let mut moves = 0;
    for seg in &motion.segments {
        if let OpKind::Move(pid) = ir.ops[seg.op].kind {
            moves += 1;
            let reached = arm.fk(&seg.end_links);
            let want = targets[pid.0 as usize].transform;
            assert!((reached.translation.vector - want.translation.vector).norm() < 1e-9);
            assert!(reached.rotation.angle_to(&want.rotation) < 1e-9);
            let counts = arm.motor_counts(&seg.end_links);
            for (i, m) in profile.drive.motors.iter().enumerate() {
                assert_eq!(seg.end_counts()[m.motor.index()], counts[i].round() as i64);
            }
        }
    }
    assert_eq!(moves, 12);
}
