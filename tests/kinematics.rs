//! Forward and inverse kinematics of the built-in XR-2 profile.

use nalgebra::{Isometry3, Point3, Vector3};
use proptest::prelude::*;
use rhino::kin::{Arm, IkError};

mod common;
use rhino::robot;

fn xr2() -> Arm {
    Arm::new(&robot::load_builtin("xr2").unwrap())
}

fn pose_close(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    ((a.translation.vector - b.translation.vector).norm(), a.rotation.angle_to(&b.rotation))
}

#[test]
fn the_reference_position_is_the_documented_pose() {
    let arm = xr2();
    let t = arm.fk(&[0.0; 5]);
    // xr2.toml: tip at (238.1, 0, 320.7), pointing down, rpy [180, 0, 0].
    assert!((t.translation.vector - Vector3::new(238.1, 0.0, 320.7)).norm() < 1e-9, "{t}");
    let r = t.rotation * Vector3::z();
    assert!((r - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-12);
    assert!((t.rotation * Vector3::x() - Vector3::x()).norm() < 1e-12);
    let p = arm.points(&[0.0; 5]);
    assert!((p.elbow - Point3::new(0.0, 0.0, 260.4 + 228.6)).norm() < 1e-9);
    assert!((p.wrist - Point3::new(228.6, 0.0, 260.4 + 228.6)).norm() < 1e-9);
}

#[test]
fn hand_computed_poses() {
    let arm = xr2();
    let d = f64::to_radians;
    // Waist 90°: the reference pose turned to face +y.
    let t = arm.fk(&[d(90.0), 0.0, 0.0, 0.0, 0.0]);
    assert!((t.translation.vector - Vector3::new(0.0, 238.1, 320.7)).norm() < 1e-9, "{t}");
    // Shoulder 90° forward: upper arm horizontal, forearm pointing down,
    // gripper pointing back toward the base.
    let t = arm.fk(&[0.0, d(90.0), 0.0, 0.0, 0.0]);
    let expect = Vector3::new(228.6 - 168.3, 0.0, 260.4 - 228.6 - 9.5);
    assert!((t.translation.vector - expect).norm() < 1e-9, "{t}");
    // Wrist pitch -90°: gripper pointing forward, in line with the forearm.
    let t = arm.fk(&[0.0, 0.0, 0.0, d(-90.0), 0.0]);
    let expect = Vector3::new(228.6 + 168.3, 0.0, 260.4 + 228.6 + 9.5);
    assert!((t.translation.vector - expect).norm() < 1e-9, "{t}");
}

#[test]
fn the_reference_pose_solves_to_zero_elbow_up() {
    let arm = xr2();
    let t = arm.fk(&[0.0; 5]);
    let sols = arm.ik(&t, &[0.0; 5]).unwrap();
    let best = arm.nearest(&sols, &[0.0; 5]).unwrap();
    assert!(best.links.iter().all(|x| x.abs() < 1e-9), "{best:?}");
    assert!(best.elbow_up && !best.flipped);
}

#[test]
fn a_tilted_approach_vector_is_refused_by_its_deviation() {
    let arm = xr2();
    // Down, but tilted 5° sideways out of the arm's plane (about x).
    let t = Isometry3::new(Vector3::new(300.0, 0.0, 50.0), Vector3::x() * 175f64.to_radians());
    match arm.ik(&t, &[0.0; 5]) {
        Err(IkError::Orientation { deviation_deg, nearest }) => {
            // A little under 5°: tilting the gripper also moves the wrist
            // sideways, which turns the arm's plane slightly toward it.
            assert!((deviation_deg - 5.0).abs() < 0.01, "{deviation_deg}");
            assert!(arm.ik(&nearest, &[0.0; 5]).is_ok());
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_far_point_is_out_of_reach_by_its_distance() {
    let arm = xr2();
    let t = Isometry3::new(Vector3::new(900.0, 0.0, 260.4 - 168.3), Vector3::x() * std::f64::consts::PI);
    match arm.ik(&t, &[0.0; 5]) {
        Err(IkError::OutOfReach { by_mm }) => {
            // Wrist pitch axis at 900 - 9.5 forward, level with the shoulder.
            assert!((by_mm - (900.0 - 9.5 - 457.2)).abs() < 1e-6, "{by_mm}");
        }
        other => panic!("{other:?}"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn fk_ik_fk_is_the_identity_and_finds_the_original_angles(q in common::links_within_limits(179.0)) {
        let arm = xr2();
        let t = arm.fk(&q);
        let pw = arm.points(&q).wrist;
        // The waist is undefined on the base axis; leave that to its own test.
        prop_assume!(pw.x.hypot(pw.y) > 1e-3);
        let sols = arm.ik(&t, &q).unwrap();
        let mut found = false;
        for s in sols.as_slice() {
            let (dp, dr) = pose_close(&arm.fk(&s.links), &t);
            prop_assert!(dp < 1e-9 && dr < 1e-9, "solution {s:?}: {dp} mm, {dr} rad");
            let far = s.links.iter().zip(&q).map(|(a, b)| rhino::kin::wrap(a - b).abs()).fold(0.0, f64::max);
            found |= far < 1e-7;
        }
        prop_assert!(found, "{q:?} not among {:?}", sols.as_slice());
    }
}
