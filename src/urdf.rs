//! The arm as ROS sees it: a URDF of a robot profile, in metres and
//! radians. Entry: [`urdf`]; [`joint_names`] and [`finger_position`] are
//! what a `trajectory_msgs/JointTrajectory` of a trace needs to match it.
//!
//! The chain is the profile's standard DH chain regrouped for URDF, where
//! a joint is an origin and then a rotation about its z axis:
//! Π Rz(q + offset)·Tz(d)·Tx(a)·Rx(α) = Π [A(i-1)·Rz(offset i)]·Rz(q i),
//! with A = Tz(d)·Tx(a)·Rx(α) of the link before (none before the waist).
//! So each joint's origin is the previous link's DH transform with the
//! joint's own offset folded in, and the link angle 0 is the profile's
//! reference position, as in `kin::Arm::fk`. `tool0` is fixed at the last
//! link's end and the profile's tool transform: the gripper tip.

use std::fmt::Write;

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::robot::body::Fingers;
use crate::robot::{JOINTS, Profile};

/// The radius of the cylinders drawn for the links, mm [I]: until link
/// shapes exist, a cylinder of each link's DH length stands for it.
const LINK_RADIUS_MM: f64 = 20.0;

/// Effort limit of every joint, N·m or N. [I] Not known: URDF requires the
/// attribute; planners (MoveIt) use the velocity and the position limits.
const EFFORT: f64 = 10.0;

/// The leading finger's joint: the one a trajectory commands. The other
/// mimics it.
pub const FINGER_JOINT: &str = "gripper_finger_left";
const MIMIC_JOINT: &str = "gripper_finger_right";

/// The joints a trajectory of the arm names, in order: the profile's five
/// links, then the leading finger (the mimicking one follows it).
pub fn joint_names(profile: &rhino_drive::Profile) -> Vec<String> {
    let mut names: Vec<String> = profile.joints.iter().map(|j| j.name.clone()).collect();
    names.push(FINGER_JOINT.to_string());
    names
}

/// The leading finger's position, m, at gripper motor `counts`: 0 open,
/// growing as it closes (CLOSE n is n counts closed from open), to where
/// the fingers meet: the profile's `[fingers]`, as the cell check has them.
pub fn finger_position(profile: &rhino_drive::Profile, fingers: &Fingers, counts: i64) -> f64 {
    let closed = (counts - i64::from(profile.gripper.open_counts)) as f64;
    (fingers.open_gap_mm / 2.0 - fingers.half_gap(closed.abs())) / 1000.0
}

fn link_name(joint: &str) -> String {
    format!("{joint}_link")
}

/// Text as an XML attribute value.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// `xyz` (m) and `rpy` (rad) of a transform given in mm; every digit
/// printed (Rust's shortest round-trip form), so a reader's FK agrees
/// with rhino's to the float.
fn origin(t: &Isometry3<f64>) -> String {
    let p = t.translation.vector / 1000.0;
    let [r, pi, y] = rpy(&t.rotation.to_rotation_matrix());
    // `-0` reads as 0 everywhere, but prints as noise.
    let n = |x: f64| if x == 0.0 { 0.0 } else { x };
    format!(r#"<origin xyz="{} {} {}" rpy="{} {} {}"/>"#, n(p.x), n(p.y), n(p.z), n(r), n(pi), n(y))
}

/// URDF's roll, pitch, yaw (R = Rz(yaw)·Ry(pitch)·Rx(roll)), accurate at
/// and near a pitch of ±90°, which DH links of ±90° meet: nalgebra's
/// `euler_angles` takes the pitch from an `asin`, which loses half the
/// digits there. Here the pitch is an `atan2`, and the roll is taken from
/// what is left once yaw and pitch are undone, so that whatever the yaw
/// (ill-defined near the lock), the three give back the matrix.
pub(crate) fn rpy(m: &Rotation3<f64>) -> [f64; 3] {
    // At the lock itself any yaw will do: 0, for a file people read.
    let locked = m[(0, 0)].hypot(m[(1, 0)]) < f64::EPSILON;
    let yaw = if locked { 0.0 } else { m[(1, 0)].atan2(m[(0, 0)]) };
    let pitch = (-m[(2, 0)]).atan2(m[(0, 0)].hypot(m[(1, 0)]));
    let rest = Rotation3::from_axis_angle(&Vector3::y_axis(), -pitch)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), -yaw)
        * m;
    [rest[(2, 1)].atan2(rest[(1, 1)]), pitch, yaw]
}

/// Tz(d)·Tx(a)·Rx(α): a DH link's transform, less its joint rotation.
fn dh_link(profile: &Profile, i: usize) -> Isometry3<f64> {
    let j = &profile.drive.joints[i];
    Isometry3::from_parts(
        Translation3::new(j.a_mm, 0.0, j.d_mm),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), j.alpha_deg.to_radians()),
    )
}

fn rz(deg: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), deg.to_radians()),
    )
}

/// A cylinder from the origin to `to` (mm), as visual and collision.
fn cylinder(out: &mut String, to: Vector3<f64>, radius_mm: f64) {
    // A link of no length still gets a shape: a cylinder as long as wide.
    let length = if to.norm() > 0.0 { to.norm() } else { 2.0 * radius_mm };
    // URDF's cylinder lies along its z: turn z onto the segment.
    let rotation = if to.norm() > 0.0 {
        UnitQuaternion::rotation_between(&Vector3::z(), &to)
            .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI))
    } else {
        UnitQuaternion::identity()
    };
    let at = Isometry3::from_parts(Translation3::from(to / 2.0), rotation);
    let geometry =
        format!(r#"<geometry><cylinder radius="{}" length="{}"/></geometry>"#, radius_mm / 1000.0, length / 1000.0);
    for part in ["visual", "collision"] {
        let _ = writeln!(out, "    <{part}>{}{geometry}</{part}>", origin(&at));
    }
}

fn link(out: &mut String, name: &str, shape: impl FnOnce(&mut String)) {
    let _ = writeln!(out, r#"  <link name="{}">"#, escape(name));
    shape(out);
    let _ = writeln!(out, "  </link>");
}

/// The URDF of `profile`.
pub fn urdf(profile: &Profile) -> String {
    let d = &profile.drive;
    let mut out = String::new();
    let _ = writeln!(out, r#"<?xml version="1.0"?>"#);
    let _ = writeln!(
        out,
        "<!-- The {} arm, from its rhino robot profile (`rhino robot urdf`): metres and radians.\n     \
         Link angle 0 is the profile's reference position; joint limits are the profile's link limits.\n     \
         Links are cylinders of the DH lengths; the fingers are the profile's boxes ({} mm a gripper count); efforts are estimates. -->",
        escape(&d.name).replace("--", "- -"),
        profile.body.fingers.mm_per_count
    );
    let _ = writeln!(out, r#"<robot name="{}">"#, escape(&d.name));
    // The base: a disc on the table under the waist.
    link(&mut out, "base_link", |o| cylinder(o, Vector3::new(0.0, 0.0, 20.0), 80.0));
    let mut parent = "base_link".to_string();
    let mut before = Isometry3::identity();
    for i in 0..JOINTS {
        let j = &d.joints[i];
        let m = &d.motors[i];
        // The motor's speed over its gearing to this link (the diagonal of
        // the coupling: the link's own share of the motor's angle).
        let per_deg = (m.counts_per_deg * m.coupling[i]).abs();
        let speed = d.controller.motor_counts_per_second[m.motor.index()];
        let velocity = if per_deg > 0.0 { (speed / per_deg).to_radians() } else { 1.0 };
        let child = link_name(&j.name);
        let _ = writeln!(
            out,
            "  <joint name=\"{}\" type=\"revolute\">\n    {}\n    <parent link=\"{}\"/>\n    <child link=\"{}\"/>\n    \
             <axis xyz=\"0 0 1\"/>\n    <limit lower=\"{}\" upper=\"{}\" effort=\"{EFFORT}\" velocity=\"{velocity}\"/>\n  </joint>",
            escape(&j.name),
            origin(&(before * rz(j.offset_deg))),
            escape(&parent),
            escape(&child),
            j.min_deg.to_radians(),
            j.max_deg.to_radians(),
        );
        let to = Vector3::new(j.a_mm, 0.0, j.d_mm);
        link(&mut out, &child, |o| cylinder(o, to, LINK_RADIUS_MM));
        before = dh_link(profile, i);
        parent = child;
    }
    let _ = writeln!(
        out,
        "  <joint name=\"tool0_joint\" type=\"fixed\">\n    {}\n    <parent link=\"{}\"/>\n    <child link=\"tool0\"/>\n  </joint>",
        origin(&(before * profile.tool)),
        escape(&parent)
    );
    let _ = writeln!(out, r#"  <link name="tool0"/>"#);
    fingers(&mut out, profile);
    let _ = writeln!(out, "</robot>");
    out
}

/// The two fingers, on tool0, across the gripper's y axis (across the
/// arm's plane at the reference position): the profile's `[fingers]` boxes,
/// each starting open and closing toward the centre until they meet.
fn fingers(out: &mut String, profile: &Profile) {
    let g = &profile.drive.gripper;
    let f = &profile.body.fingers;
    let [width, thick, length] = f.size_mm;
    let travel = (f64::from(g.max_close_counts - g.open_counts).abs() * f.mm_per_count).min(f.open_gap_mm / 2.0);
    let velocity = profile.drive.controller.motor_counts_per_second[g.motor.index()] * f.mm_per_count / 1000.0;
    for (name, side) in [(FINGER_JOINT, 1.0), (MIMIC_JOINT, -1.0)] {
        let child = format!("{name}_link");
        let at = Isometry3::from_parts(
            Translation3::new(0.0, side * (f.open_gap_mm / 2.0 + thick / 2.0), 0.0),
            UnitQuaternion::identity(),
        );
        let mimic = if name == MIMIC_JOINT {
            format!("\n    <mimic joint=\"{FINGER_JOINT}\" multiplier=\"1\" offset=\"0\"/>")
        } else {
            String::new()
        };
        let _ = writeln!(
            out,
            "  <joint name=\"{name}\" type=\"prismatic\">\n    {}\n    <parent link=\"tool0\"/>\n    <child link=\"{child}\"/>\n    \
             <axis xyz=\"0 {} 0\"/>\n    <limit lower=\"0\" upper=\"{}\" effort=\"{EFFORT}\" velocity=\"{velocity}\"/>{mimic}\n  </joint>",
            origin(&at),
            -side,
            travel / 1000.0,
        );
        // Back from the tip, along the gripper's -z.
        link(out, &child, |o| boxed(o, [width, thick, length], Vector3::new(0.0, 0.0, -length / 2.0)));
    }
}

/// A box of `size` (mm) centred at `at`, as visual and collision.
fn boxed(out: &mut String, size: [f64; 3], at: Vector3<f64>) {
    let at = Isometry3::from_parts(Translation3::from(at), UnitQuaternion::identity());
    let geometry =
        format!(r#"<geometry><box size="{} {} {}"/></geometry>"#, size[0] / 1000.0, size[1] / 1000.0, size[2] / 1000.0);
    for part in ["visual", "collision"] {
        let _ = writeln!(out, "    <{part}>{}{geometry}</{part}>", origin(&at));
    }
}
