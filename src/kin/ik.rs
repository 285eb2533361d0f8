//! Closed-form inverse kinematics: every solution, then the limits, then
//! the one nearest the previous joint state.
//!
//! The wrist roll axis is the approach vector a, and it is offset from the
//! pitch axis by a4 along x4 = a × z1 (z1: the horizontal axis of shoulder,
//! elbow and pitch). So the pitch axis is W = p − d5·a − a4·(a × z1), and W
//! lies in the vertical plane of the waist angle, where shoulder and elbow
//! form a planar two-link chain.

use nalgebra::{Isometry3, Unit, UnitQuaternion, Vector3};

use super::{Arm, Links, wrap};
use crate::robot::JOINTS;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution {
    pub links: Links,
    /// The elbow above the line from shoulder to wrist.
    pub elbow_up: bool,
    /// The waist turned half a turn from facing the wrist: the arm reaches
    /// back over itself.
    pub flipped: bool,
}

/// Up to four solutions (two waist angles × two elbows), on the stack.
#[derive(Clone, Copy, Debug)]
pub struct Solutions {
    buf: [Solution; 4],
    len: usize,
    /// The wrist point was on the base axis: the waist angle was taken from
    /// the previous state, not from the pose.
    pub singular: bool,
}

impl Solutions {
    pub fn as_slice(&self) -> &[Solution] {
        &self.buf[..self.len]
    }

    fn push(&mut self, s: Solution) {
        self.buf[self.len] = s;
        self.len += 1;
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum IkError {
    /// The wrist point is `by_mm` beyond the reach of upper arm + forearm.
    OutOfReach { by_mm: f64 },
    /// The approach vector is `deviation_deg` out of every vertical plane
    /// the arm can take; `nearest` is the closest pose it can reach.
    Orientation { deviation_deg: f64, nearest: Isometry3<f64> },
}

/// Tolerance on the approach vector's deviation from the arm's plane.
pub const ORIENTATION_TOL_DEG: f64 = 0.1;

/// Below this horizontal distance (mm) the wrist is on the base axis.
const SINGULAR_MM: f64 = 1e-6;

impl Arm {
    /// Every solution for the tip pose `t`. `prev` is the previous joint
    /// state, used only when the waist angle is undefined.
    pub fn ik(&self, t: &Isometry3<f64>, prev: &Links) -> Result<Solutions, IkError> {
        let flange = t * self.tool_inv;
        let r = flange.rotation.to_rotation_matrix();
        let (n, a) = (r.matrix().column(0).into_owned(), r.matrix().column(2).into_owned());
        let p = flange.translation.vector - a * self.d[4];
        let horizontal = p.x.hypot(p.y);
        let singular = horizontal < SINGULAR_MM;
        let theta1 = if singular { prev[0] + self.offset[0] } else { p.y.atan2(p.x) };

        let (s1, c1) = theta1.sin_cos();
        let z1 = Vector3::new(-s1, c1, 0.0);
        // Out of the plane: the same for the flipped waist (z1 negated).
        let dev = a.dot(&z1);
        let deviation_deg = dev.clamp(-1.0, 1.0).asin().to_degrees().abs();
        if deviation_deg > ORIENTATION_TOL_DEG {
            return Err(IkError::Orientation { deviation_deg, nearest: nearest_in_plane(t, &a, &z1, dev) });
        }
        let a = (a - z1 * dev).normalize();

        let mut out = Solutions { buf: [Solution { links: [0.0; JOINTS], elbow_up: false, flipped: false }; 4], len: 0, singular };
        let (a2, a3) = (self.a[1], self.a[2]);
        let mut worst_reach = f64::INFINITY;
        for flipped in [false, true] {
            let sign = if flipped { -1.0 } else { 1.0 };
            let (x1, z1) = (Vector3::new(c1, s1, 0.0) * sign, z1 * sign);
            let x4 = a.cross(&z1);
            let w = p - x4 * self.a[3];
            // Planar coordinates in frame 1, whose y axis points down.
            let (u, v) = (w.x * x1.x + w.y * x1.y, self.d[0] - w.z);
            let dist2 = u * u + v * v;
            let cos3 = (dist2 - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
            if cos3.abs() > 1.0 + 1e-12 {
                let dist = dist2.sqrt();
                worst_reach = worst_reach.min((dist - (a2 + a3)).max((a2 - a3).abs() - dist));
                continue;
            }
            let t3 = cos3.clamp(-1.0, 1.0).acos();
            let phi = {
                let y1 = Vector3::new(0.0, 0.0, -1.0);
                x4.dot(&y1).atan2(x4.dot(&x1))
            };
            let y4 = a.cross(&x4);
            let theta5 = n.dot(&y4).atan2(n.dot(&x4));
            let base = v.atan2(u);
            for theta3 in [t3, -t3] {
                let (s3, c3) = theta3.sin_cos();
                let theta2 = base - (a3 * s3).atan2(a2 + a3 * c3);
                let theta4 = phi - theta2 - theta3;
                let dh = [theta1 + if flipped { std::f64::consts::PI } else { 0.0 }, theta2, theta3, theta4, theta5];
                let links: Links = std::array::from_fn(|i| wrap(dh[i] - self.offset[i]));
                // Elbow above the shoulder–wrist line, in the world's up
                // sense: frame 1's y points down, so theta3 > 0 bends the elbow up.
                out.push(Solution { links, elbow_up: (theta3 > 0.0) != flipped, flipped });
            }
        }
        if out.len == 0 {
            return Err(IkError::OutOfReach { by_mm: worst_reach });
        }
        Ok(out)
    }

    /// The solution within every limit nearest `prev` (least squared link
    /// distance), if any.
    pub fn nearest(&self, solutions: &Solutions, prev: &Links) -> Option<Solution> {
        solutions
            .as_slice()
            .iter()
            .filter(|s| self.link_violation(&s.links).is_none() && self.motor_violation(&s.links).is_none())
            .min_by(|x, y| distance2(&x.links, prev).total_cmp(&distance2(&y.links, prev)))
            .copied()
    }
}

pub fn distance2(a: &Links, b: &Links) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// `t` turned by the least rotation that brings its approach vector into
/// the vertical plane normal to `z1`.
fn nearest_in_plane(t: &Isometry3<f64>, a: &Vector3<f64>, z1: &Vector3<f64>, dev: f64) -> Isometry3<f64> {
    let target = a - z1 * dev;
    let fix = match Unit::try_new(target, 1e-12) {
        Some(target) => UnitQuaternion::rotation_between_axis(&Unit::new_normalize(*a), &target).unwrap_or_default(),
        None => UnitQuaternion::identity(),
    };
    Isometry3::from_parts(t.translation, fix * t.rotation)
}
