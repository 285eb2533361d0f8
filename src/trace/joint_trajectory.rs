//! The trace as a ROS `trajectory_msgs/JointTrajectory`, in JSON (as
//! rosbridge and `ros2 topic pub` read it): the joints of `rhino robot
//! urdf` (the five links, then the leading finger; its mimic follows it),
//! positions in radians and metres, `time_from_start` on the trace's
//! playback clock.
//!
//! A trajectory's times must increase strictly: a sample that takes no
//! time (nothing to send) replaces the point before it rather than
//! repeating its time.

use serde::Serialize;

use super::{ExecutedPoint, Trace};
use crate::urdf;
use rhino_drive::JOINTS;

#[derive(Serialize)]
pub struct JointTrajectory {
    pub header: Header,
    pub joint_names: Vec<String>,
    pub points: Vec<Point>,
}

#[derive(Serialize)]
pub struct Header {
    pub stamp: Time,
    pub frame_id: String,
}

#[derive(Serialize)]
pub struct Point {
    pub positions: Vec<f64>,
    pub velocities: Vec<f64>,
    pub accelerations: Vec<f64>,
    pub effort: Vec<f64>,
    pub time_from_start: Time,
}

/// `builtin_interfaces/Duration` (and `Time`): whole seconds and the
/// nanoseconds beyond them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub struct Time {
    pub sec: i32,
    pub nanosec: u32,
}

impl Time {
    fn from_seconds(t: f64) -> Time {
        // Clamped: a trace of 68 years does not exist, a NaN must not panic.
        let ns = (t.max(0.0) * 1e9).round().min(f64::from(i32::MAX) * 1e9) as i64;
        Time { sec: (ns / 1_000_000_000) as i32, nanosec: (ns % 1_000_000_000) as u32 }
    }
}

/// The trajectory through the trace's samples, or through `executed`'s
/// points of its executed path where given.
pub fn joint_trajectory(t: &Trace, executed: Option<&[ExecutedPoint]>) -> JointTrajectory {
    let g = t.robot.gripper.motor.index();
    let at: Vec<([f64; JOINTS], i64, f64)> = match executed {
        Some(points) => points.iter().map(|p| (p.links_deg, p.counts[g].round() as i64, p.t)).collect(),
        None => t.samples.iter().map(|s| (s.links_deg, s.gripper, s.t)).collect(),
    };
    let mut points: Vec<Point> = Vec::with_capacity(at.len());
    for (links_deg, gripper, seconds) in at {
        let mut positions: Vec<f64> = links_deg.iter().map(|d| d.to_radians()).collect();
        positions.push(urdf::finger_position(&t.robot, &t.fingers, gripper));
        let time_from_start = Time::from_seconds(seconds);
        let point = Point { positions, velocities: vec![], accelerations: vec![], effort: vec![], time_from_start };
        match points.last_mut() {
            Some(last) if last.time_from_start >= time_from_start => *last = point,
            _ => points.push(point),
        }
    }
    JointTrajectory {
        header: Header { stamp: Time { sec: 0, nanosec: 0 }, frame_id: String::new() },
        joint_names: urdf::joint_names(&t.robot),
        points,
    }
}
