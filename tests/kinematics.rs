//! Forward and inverse kinematics of the built-in XR-2 profile.

use nalgebra::{Isometry3, Point3, Quaternion, Translation3, Unit, UnitQuaternion, Vector3};
use proptest::prelude::*;
use rhino::kin::{Arm, IkError, Links};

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

#[test]
fn poses_far_beyond_the_arm_are_out_of_reach_by_a_finite_distance() {
    let arm = xr2();
    let down = UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0);
    for x in [1e5, 1e13, 1.5e154, 1e300, -1e200, f64::MAX] {
        let t = Isometry3::from_parts(Translation3::new(x, 0.0, 40.0), down);
        match arm.ik(&t, &[0.0; 5]) {
            Err(IkError::OutOfReach { by_mm }) => {
                assert!(by_mm.is_finite() && (by_mm - x.abs()).abs() <= 1e-9 * x.abs() + 500.0, "{x}: {by_mm}")
            }
            other => panic!("{x}: {other:?}"),
        }
    }
    // What the bug report saw: 1e300 mm out, pointing sideways, "solved".
    let t = Isometry3::new(Vector3::new(1e300, 0.0, 40.0), Vector3::x() * std::f64::consts::FRAC_PI_2);
    assert!(matches!(arm.ik(&t, &[0.0; 5]), Err(IkError::OutOfReach { .. })));
}

#[test]
fn any_angle_wraps_into_one_turn() {
    use std::f64::consts::PI;
    for x in [0.0, PI, -PI, 3.0 * PI, 100.0, -1e10, 1e300, -f64::MAX] {
        let w = rhino::kin::wrap(x);
        assert!(w > -PI && w <= PI, "{x}: {w}");
    }
    assert!(rhino::kin::wrap(f64::NAN).is_nan());
    assert_eq!(rhino::kin::wrap(f64::INFINITY), f64::INFINITY);
    assert_eq!(rhino::kin::wrap(f64::NEG_INFINITY), f64::NEG_INFINITY);
}

#[test]
fn poses_with_nan_or_infinity_are_refused() {
    let arm = xr2();
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let t = Isometry3::new(Vector3::new(x, 0.0, 40.0), Vector3::zeros());
        assert_eq!(arm.ik(&t, &[0.0; 5]).unwrap_err(), IkError::InvalidPose, "{x}");
    }
    let not_a_rotation = UnitQuaternion::new_unchecked(Quaternion::new(2.0, 0.0, 0.0, 0.0));
    let t = Isometry3::from_parts(Translation3::new(300.0, 0.0, 40.0), not_a_rotation);
    assert_eq!(arm.ik(&t, &[0.0; 5]).unwrap_err(), IkError::InvalidPose);
    // On the base axis the waist comes from the previous state.
    let overhead = arm.fk(&[0.0, 0.0, 0.0, -std::f64::consts::FRAC_PI_2, 0.0]);
    let on_axis = Isometry3::from_parts(Translation3::new(168.3, 0.0, 600.0), overhead.rotation);
    assert!(arm.ik(&on_axis, &[0.0; 5]).is_ok());
    assert_eq!(arm.ik(&on_axis, &[f64::NAN; 5]).unwrap_err(), IkError::InvalidPose);
    assert_eq!(arm.ik(&on_axis, &[f64::INFINITY; 5]).unwrap_err(), IkError::InvalidPose);
    // Pointing down, on the axis, any waist angle reaches; a huge previous
    // one is an angle still: wrapped, it reaches too.
    let down = Isometry3::new(Vector3::new(0.0, 0.0, 300.0), Vector3::x() * std::f64::consts::PI);
    let sols = arm.ik(&down, &[1e300; 5]).unwrap();
    assert!(sols.singular && sols.as_slice().iter().all(|s| arm.reaches(&s.links, &down)));
}

/// A coordinate: ordinary, huge, tiny, zero, NaN or ±infinity.
fn coordinate() -> impl Strategy<Value = f64> {
    let sign = prop_oneof![Just(1.0), Just(-1.0)];
    prop_oneof![
        4 => -1000.0..1000.0f64,
        2 => (sign.clone(), 150.0..308.0f64).prop_map(|(s, e)| s * 10f64.powf(e)),
        1 => (sign, 1.0..10.0f64).prop_map(|(s, m)| s * m * 1e-300),
        1 => Just(0.0),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(f64::MAX),
    ]
}

/// A rotation from three such numbers as roll, pitch, yaw (radians), or
/// as a raw quaternion that need not be of unit length.
fn rotation() -> impl Strategy<Value = UnitQuaternion<f64>> {
    prop_oneof![
        (coordinate(), coordinate(), coordinate()).prop_map(|(r, p, y)| UnitQuaternion::from_euler_angles(r, p, y)),
        (-4.0..4.0f64, -4.0..4.0f64, -4.0..4.0f64).prop_map(|(r, p, y)| UnitQuaternion::from_euler_angles(r, p, y)),
        (coordinate(), coordinate(), coordinate(), coordinate())
            .prop_map(|(w, i, j, k)| UnitQuaternion::new_unchecked(Quaternion::new(w, i, j, k))),
    ]
}

/// A pose of those numbers; or one the arm reaches, with each coordinate
/// kept, nudged (by 1e-300 up to a millimetre) or replaced by such a number.
fn pose() -> impl Strategy<Value = Isometry3<f64>> {
    let nudge: BoxedStrategy<f64> = prop_oneof![
        3 => Just(0.0),
        1 => Just(1e-300),
        1 => Just(-1e-7),
        1 => Just(1e-3),
        1 => Just(1.0),
        1 => coordinate().prop_map(|x| x * 1e300), // replaced, in effect
        1 => coordinate(),
    ]
    .boxed();
    let reachable = (common::links_within_limits(180.0), prop::array::uniform3(nudge.clone())).prop_map(|(q, d)| {
        let t = xr2().fk(&q);
        let p = t.translation.vector + Vector3::from(d);
        Isometry3::from_parts(p.into(), t.rotation)
    });
    let anywhere = (coordinate(), coordinate(), coordinate(), rotation())
        .prop_map(|(x, y, z, r)| Isometry3::from_parts(Translation3::new(x, y, z), r));
    // The wrist on the base axis, the gripper pointing down or up: every
    // waist angle reaches it, and the solver keeps the previous one.
    let on_axis = (0.0..900.0f64, any::<bool>(), -4.0..4.0f64, nudge.clone()).prop_map(|(h, up, roll, d)| {
        let (pitch, dz) = if up { (0.0, 168.3) } else { (std::f64::consts::PI, -168.3) };
        let r = UnitQuaternion::from_euler_angles(pitch, 0.0, roll);
        Isometry3::from_parts(Translation3::new(d, 0.0, h + dz), r)
    });
    prop_oneof![anywhere, reachable, on_axis]
}

fn links_of_any_kind() -> impl Strategy<Value = Links> {
    prop_oneof![common::links_within_limits(180.0), prop::array::uniform5(coordinate())]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4000, ..ProptestConfig::default() })]

    #[test]
    fn whatever_the_numbers_every_solution_reaches_its_pose(t in pose(), prev in links_of_any_kind()) {
        let arm = xr2();
        match arm.ik(&t, &prev) {
            Ok(sols) => {
                prop_assert!(!sols.as_slice().is_empty());
                for s in sols.as_slice() {
                    prop_assert!(s.links.iter().all(|q| q.is_finite()), "{s:?}");
                    let miss = arm.miss(&s.links, &t);
                    prop_assert!(miss.within_tolerance(), "{t:?}: {s:?} misses by {miss:?}");
                }
                let _ = arm.nearest(&sols, &prev);
            }
            Err(IkError::OutOfReach { by_mm }) => prop_assert!(!by_mm.is_nan() && by_mm > -1e-6, "{by_mm}"),
            Err(IkError::Orientation { deviation_deg, .. }) => {
                prop_assert!(deviation_deg > rhino::kin::ORIENTATION_TOL_DEG && deviation_deg <= 90.0)
            }
            Err(IkError::InvalidPose) => {}
        }
    }

    #[test]
    fn every_reachable_pose_is_solved_with_its_own_angles(q in common::links_within_limits(180.0)) {
        // The check must not refuse a good solution: the angles a pose was
        // made from are among those found, on the base axis too (there the
        // waist comes from the previous state, here the original).
        let arm = xr2();
        let t = arm.fk(&q);
        let sols = arm.ik(&t, &q).unwrap();
        let found = sols.as_slice().iter().any(|s| {
            let far = s.links.iter().zip(&q).map(|(a, b)| rhino::kin::wrap(a - b).abs()).fold(0.0, f64::max);
            far < 1e-6
        });
        prop_assert!(found, "{q:?} not among {:?}", sols.as_slice());
        for s in sols.as_slice() {
            prop_assert!(arm.reaches(&s.links, &t), "{s:?}: {:?}", arm.miss(&s.links, &t));
        }
        prop_assert!(arm.nearest(&sols, &q).is_ok());
    }

    #[test]
    fn an_approach_vector_just_inside_the_tolerance_is_still_solved(
        q in common::links_within_limits(180.0), tilt_deg in -0.0999..0.0999f64,
    ) {
        // Tilted out of the arm's plane about x4, keeping the wrist point:
        // the solver turns it back into the plane, to the original angles.
        let arm = xr2();
        let pw = arm.points(&q).wrist;
        prop_assume!(pw.x.hypot(pw.y) > 1e-3);
        let t = arm.fk(&q);
        let a = t.rotation * Vector3::z();
        let wrist = t.translation.vector - a * 168.3;
        let x4 = Unit::new_normalize(a.cross(&Vector3::new(-q[0].sin(), q[0].cos(), 0.0)));
        let r = UnitQuaternion::from_axis_angle(&x4, tilt_deg.to_radians()) * t.rotation;
        let tilted = Isometry3::from_parts((wrist + r * Vector3::z() * 168.3).into(), r);
        let sols = arm.ik(&tilted, &q).unwrap();
        let found = sols.as_slice().iter().any(|s| {
            let far = s.links.iter().zip(&q).map(|(a, b)| rhino::kin::wrap(a - b).abs()).fold(0.0, f64::max);
            far < 1e-6
        });
        prop_assert!(found, "{q:?} not among {:?}", sols.as_slice());
        for s in sols.as_slice() {
            prop_assert!(arm.reaches(&s.links, &tilted), "{s:?}: {:?}", arm.miss(&s.links, &tilted));
        }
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
            // A micrometre's thousandth: far below a count (about 0.1 mm at
            // the tip) and above the rounding of a few hundred flops.
            prop_assert!(dp < 1e-6 && dr < 1e-9, "solution {s:?}: {dp} mm, {dr} rad");
            let far = s.links.iter().zip(&q).map(|(a, b)| rhino::kin::wrap(a - b).abs()).fold(0.0, f64::max);
            found |= far < 1e-7;
        }
        prop_assert!(found, "{q:?} not among {:?}", sols.as_slice());
    }
}
