//! `rhino robot urdf` and `rhino trace --format joint-trajectory`: the
//! arm and its motion as ROS reads them. The URDF is read back by an
//! independent reader (urdf-rs) and its chain multiplied out here, which
//! must agree with `kin::Arm::fk`; `check_urdf` (urdfdom's own checker)
//! runs when it is on the PATH (skipped with a line saying so otherwise,
//! except under `CI=true`, where it must be there).

mod common;

use std::path::PathBuf;
use std::process::Command;

use common::rhino;
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use rhino::kin::{Arm, Links};
use serde_json::Value;

fn urdf_text(args: &[&str]) -> String {
    let mut all = vec!["robot", "urdf"];
    all.extend_from_slice(args);
    let out = rhino(&all);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

fn xr2() -> urdf_rs::Robot {
    urdf_rs::read_from_string(&urdf_text(&[])).expect("urdf-rs reads it")
}

fn origin(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    let (x, r) = (pose.xyz.0, pose.rpy.0);
    Isometry3::from_parts(Translation3::new(x[0], x[1], x[2]), UnitQuaternion::from_euler_angles(r[0], r[1], r[2]))
}

/// The joints from `base_link` to `link`, in order.
fn chain<'a>(robot: &'a urdf_rs::Robot, link: &str) -> Vec<&'a urdf_rs::Joint> {
    let mut out = Vec::new();
    let mut at = link.to_string();
    while at != "base_link" {
        let j = robot.joints.iter().find(|j| j.child.link == at).unwrap_or_else(|| panic!("no joint makes {at}"));
        out.push(j);
        at = j.parent.link.clone();
    }
    out.reverse();
    out
}

/// The pose of `tool0` at link angles `q` (the revolute joints in chain
/// order), in mm: the URDF's own product of origins and axis rotations.
fn urdf_fk(joints: &[&urdf_rs::Joint], q: &Links) -> Isometry3<f64> {
    let mut t = Isometry3::identity();
    let mut k = 0;
    for j in joints {
        t *= origin(&j.origin);
        if j.joint_type == urdf_rs::JointType::Revolute {
            let a = j.axis.xyz.0;
            let axis = Unit::new_normalize(Vector3::new(a[0], a[1], a[2]));
            t *= UnitQuaternion::from_axis_angle(&axis, q[k]);
            k += 1;
        }
    }
    assert_eq!(k, q.len());
    Isometry3::from_parts(Translation3::from(t.translation.vector * 1000.0), t.rotation)
}

/// Seeded, so a failure is the same on every run.
fn random_links(seed: &mut u64) -> Links {
    std::array::from_fn(|_| {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * std::f64::consts::PI
    })
}

#[test]
fn the_urdfs_forward_kinematics_is_rhinos_on_200_random_joint_vectors() {
    let robot = xr2();
    let joints = chain(&robot, "tool0");
    let names: Vec<&str> = joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["waist", "shoulder", "elbow", "wrist_pitch", "wrist_roll", "tool0_joint"]);
    let arm = Arm::new(&rhino::robot::load_builtin("xr2").unwrap());
    let mut seed = 7;
    for _ in 0..200 {
        let q = random_links(&mut seed);
        let (ours, theirs) = (arm.fk(&q), urdf_fk(&joints, &q));
        let dp = (ours.translation.vector - theirs.translation.vector).norm();
        assert!(dp < 1e-6, "{q:?}: positions differ by {dp} mm");
        // Orientation: 1e-9 rad at 600 mm is well inside 1e-6 mm.
        let da = ours.rotation.angle_to(&theirs.rotation);
        assert!(da < 1e-9, "{q:?}: orientations differ by {da} rad");
    }
    // The reference position, as the profile documents it.
    let tip = urdf_fk(&joints, &[0.0; 5]).translation.vector;
    assert!((tip - Vector3::new(238.1, 0.0, 320.7)).norm() < 1e-9, "{tip}");
}

#[test]
fn the_joints_have_the_profiles_limits_and_the_fingers_mimic() {
    let robot = xr2();
    let profile = rhino::robot::load_builtin("xr2").unwrap();
    for j in &profile.drive.joints {
        let u = robot.joints.iter().find(|u| u.name == j.name).unwrap();
        assert_eq!(u.joint_type, urdf_rs::JointType::Revolute);
        assert!((u.limit.lower - j.min_deg.to_radians()).abs() < 1e-12, "{}", j.name);
        assert!((u.limit.upper - j.max_deg.to_radians()).abs() < 1e-12, "{}", j.name);
        assert!(u.limit.velocity > 0.0);
    }
    let fingers: Vec<_> = robot.joints.iter().filter(|j| j.joint_type == urdf_rs::JointType::Prismatic).collect();
    assert_eq!(fingers.len(), 2);
    let mimic = fingers.iter().find_map(|j| j.mimic.as_ref()).expect("one finger mimics");
    assert!(fingers.iter().any(|j| j.name == mimic.joint && j.mimic.is_none()));
    // Every link but the tool frame has a shape to see and to collide.
    for link in robot.links.iter().filter(|l| l.name != "tool0") {
        assert!(!link.visual.is_empty() && !link.collision.is_empty(), "{}", link.name);
    }
}

#[test]
fn a_built_in_name_and_the_profiles_file_give_the_same_urdf() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("arm.toml");
    std::fs::write(&file, rhino::robot::builtin("xr2").unwrap()).unwrap();
    assert_eq!(urdf_text(&["--robot", "xr2"]), urdf_text(&["--robot", file.to_str().unwrap()]));
    let out = dir.path().join("xr2.urdf");
    urdf_text(&["-o", out.to_str().unwrap()]);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), urdf_text(&[]));
}

fn check_urdf() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    let found = std::env::split_paths(&path).map(|d| d.join("check_urdf")).find(|p| p.is_file());
    if found.is_none() {
        assert!(
            std::env::var("CI").ok().as_deref() != Some("true"),
            "check_urdf is not on the PATH, and CI=true: the URDF must be checked (apt-get install -y liburdfdom-tools)"
        );
        eprintln!("skipped: checking the URDF needs `check_urdf` on the PATH (apt-get install -y liburdfdom-tools)");
    }
    found
}

#[test]
fn check_urdf_accepts_it() {
    let Some(check) = check_urdf() else { return };
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("xr2.urdf");
    std::fs::write(&file, urdf_text(&[])).unwrap();
    let o = Command::new(check).arg(&file).output().unwrap();
    let text = format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success(), "{text}");
    assert!(text.contains("Successfully Parsed XML"), "{text}");
    assert!(text.contains("root Link: base_link"), "{text}");
}

#[test]
fn the_joint_trajectory_names_the_urdfs_joints_and_its_times_increase() {
    let out = rhino(&["trace", "examples/pins.rpl", "--format", "joint-trajectory"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let traj: Value = serde_json::from_slice(&out.stdout).unwrap();
    let names: Vec<&str> = traj["joint_names"].as_array().unwrap().iter().map(|n| n.as_str().unwrap()).collect();
    // The URDF's moving joints, less the one that mimics another.
    let robot = xr2();
    let commanded: Vec<&str> = robot
        .joints
        .iter()
        .filter(|j| j.joint_type != urdf_rs::JointType::Fixed && j.mimic.is_none())
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(names, commanded);
    let points = traj["points"].as_array().unwrap();
    assert!(points.len() > 10, "{}", points.len());
    let time = |p: &Value| {
        let t = &p["time_from_start"];
        (t["sec"].as_i64().unwrap(), t["nanosec"].as_i64().unwrap())
    };
    assert_eq!(time(&points[0]), (0, 0));
    for w in points.windows(2) {
        assert!(time(&w[0]) < time(&w[1]), "{:?} then {:?}", time(&w[0]), time(&w[1]));
        assert!(time(&w[1]).1 < 1_000_000_000);
    }
    // Positions in radians: the trace's last sample, in degrees there.
    let trace: Value = serde_json::from_slice(&rhino(&["trace", "examples/pins.rpl"]).stdout).unwrap();
    let last = trace["samples"].as_array().unwrap().last().unwrap();
    let end = points.last().unwrap()["positions"].as_array().unwrap();
    for (k, deg) in last["links_deg"].as_array().unwrap().iter().enumerate() {
        assert!((end[k].as_f64().unwrap() - deg.as_f64().unwrap().to_radians()).abs() < 1e-12);
    }
    assert_eq!(end.len(), names.len());
}
