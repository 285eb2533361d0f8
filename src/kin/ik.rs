//! Closed-form inverse kinematics: every solution, then the limits, then
//! the one nearest the previous joint state.
//!
//! The wrist roll axis is the approach vector a, and it is offset from the
//! pitch axis by a4 along x4 = a × z1 (z1: the horizontal axis of shoulder,
//! elbow and pitch). So the pitch axis is W = p − d5·a − a4·(a × z1), and W
//! lies in the vertical plane of the waist angle, where shoulder and elbow
//! form a planar two-link chain.

use nalgebra::{Isometry3, Unit, UnitQuaternion, Vector3};

use super::{Arm, Links, POSITION_TOL_MM, Violation, atan2, wrap};
use crate::robot::JOINTS;

/// Which of a pose's solutions an arm is in: the elbow up or down, the
/// waist facing the wrist or turned half a turn from it. A straight line
/// keeps one; a MOVE that changes it is warned of.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Config {
    pub elbow_up: bool,
    pub flipped: bool,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution {
    pub links: Links,
    /// The elbow above the line from shoulder to wrist.
    pub elbow_up: bool,
    /// The waist turned half a turn from facing the wrist: the arm reaches
    /// back over itself.
    pub flipped: bool,
}

impl Solution {
    pub fn config(&self) -> Config {
        Config { elbow_up: self.elbow_up, flipped: self.flipped }
    }
}

/// Why no solution of a pose is within the limits: the one nearest the
/// previous state, and the first limit it breaks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Refused {
    pub nearest: Solution,
    pub violation: Violation,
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
    /// The wrist point is `by_mm` beyond the reach of upper arm + forearm
    /// (or, for a pose beyond [`FAR_MM`], the point d5 back from the tip
    /// is: a4 from the wrist point, a difference 1e-11 of the distance).
    OutOfReach { by_mm: f64 },
    /// The approach vector is `deviation_deg` out of every vertical plane
    /// the arm can take; `nearest` is the closest pose it can reach.
    Orientation { deviation_deg: f64, nearest: Isometry3<f64> },
    /// The pose has a NaN or an infinity in it, or a rotation that is not
    /// one (a quaternion not of unit length); or, on the base axis, the
    /// previous waist angle is not finite. The world file and the resolver
    /// keep such poses from the planner.
    InvalidPose,
}

/// Tolerance on the approach vector's deviation from the arm's plane.
pub const ORIENTATION_TOL_DEG: f64 = 0.1;

/// Below this horizontal distance (mm) the wrist is on the base axis.
const SINGULAR_MM: f64 = 1e-6;
// The check must let the base-axis approximation through.
const _: () = assert!(POSITION_TOL_MM > 2.0 * SINGULAR_MM);

/// No pose farther than this along an axis (mm; a million kilometres) is
/// solved: it is out of reach of any arm, and answered so before any
/// square in the solver could overflow (at 1.3e154 mm) or lose the waist.
pub const FAR_MM: f64 = 1e12;

impl Arm {
    /// Every solution for the tip pose `t`, each checked by forward
    /// kinematics to reach it (see `verify`). `prev` is the previous joint
    /// state, used only when the waist angle is undefined.
    pub fn ik(&self, t: &Isometry3<f64>, prev: &Links) -> Result<Solutions, IkError> {
        // A unit quaternion, and a position whose squares cannot overflow;
        // NaN fails both comparisons.
        let (q, v) = (t.rotation.coords, t.translation.vector);
        let unit = (q.norm_squared() - 1.0).abs() <= 1e-9;
        if !unit {
            return Err(IkError::InvalidPose);
        }
        if !(v.x.abs() <= FAR_MM && v.y.abs() <= FAR_MM && v.z.abs() <= FAR_MM) {
            return Err(self.far_or_invalid(t));
        }
        let flange = if self.tool_is_identity { *t } else { t * self.tool_inv };
        let r = flange.rotation.to_rotation_matrix();
        let (n, a) = (r.matrix().column(0).into_owned(), r.matrix().column(2).into_owned());
        let p = flange.translation.vector - a * self.d[4];
        let horizontal = (p.x * p.x + p.y * p.y).sqrt();
        let singular = horizontal < SINGULAR_MM;
        let (theta1, s1, c1) = if singular {
            // Wrapped, so the waist returned is the angle of this pair.
            let theta1 = wrap(prev[0]) + self.offset[0];
            let (s1, c1) = theta1.sin_cos();
            (theta1, s1, c1)
        } else {
            (atan2(p.y, p.x), p.y / horizontal, p.x / horizontal)
        };
        let z1 = Vector3::new(-s1, c1, 0.0);
        // Out of the plane: the same for the flipped waist (z1 negated).
        let dev = a.dot(&z1);
        if dev.abs() > self.tol.sin {
            let deviation_deg = dev.clamp(-1.0, 1.0).asin().to_degrees().abs();
            return Err(IkError::Orientation { deviation_deg, nearest: nearest_in_plane(t, &a, &z1, dev) });
        }
        let a = (a - z1 * dev).normalize();

        let (a2, a3) = (self.a[1], self.a[2]);
        let mut worst_reach = f64::INFINITY;
        // Wrist pitch and roll of the flipped waist follow from the other's:
        // x4 and y4 change sign, so φ' = −φ and θ5' = θ5 + π.
        let x4 = a.cross(&z1);
        // x1 = (c1, s1, 0) and y1 = (0, 0, -1): the first frame's axes.
        let (cphi, sphi) = (x4.x * c1 + x4.y * s1, -x4.z);
        let (c5, s5) = (n.dot(&x4), n.dot(&a.cross(&x4)));
        let Some(room) = self.pose_check((c1, s1), (cphi, sphi), (c5, s5), &p) else {
            return Err(IkError::InvalidPose);
        };
        let phi = atan2(sphi, cphi);
        let theta5 = atan2(s5, c5);
        let mut out = Solutions {
            buf: [Solution { links: [0.0; JOINTS], elbow_up: false, flipped: false }; 4],
            len: 0,
            singular,
        };
        for flipped in [false, true] {
            let (sign, pi) = if flipped { (-1.0, std::f64::consts::PI) } else { (1.0, 0.0) };
            let w = p - x4 * (self.a[3] * sign);
            // Planar coordinates in frame 1, whose y axis points down.
            let (u, v) = (sign * (w.x * c1 + w.y * s1), self.d[0] - w.z);
            let dist2 = u * u + v * v;
            let cos3 = (dist2 - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
            if cos3.abs() > 1.0 + 1e-12 {
                let dist = dist2.sqrt();
                worst_reach = worst_reach.min((dist - (a2 + a3)).max((a2 - a3).abs() - dist));
                continue;
            }
            let cos3 = cos3.clamp(-1.0, 1.0);
            let t3 = cos3.acos();
            let sin3 = (1.0 - cos3 * cos3).sqrt();
            let (gx, gy) = (a2 + a3 * cos3, a3 * sin3);
            let gamma = atan2(gy, gx);
            let base = atan2(v, u);
            let (phi, theta5) = (sign * phi, theta5 + pi);
            if let Err(miss) = Arm::triangle_check(room, dist2, gx * gx + gy * gy) {
                worst_reach = worst_reach.min(miss);
                continue;
            }
            for (theta3, theta2) in [(t3, base - gamma), (-t3, base + gamma)] {
                let dh = [theta1 + pi, theta2, theta3, phi - theta2 - theta3, theta5];
                let links: Links = std::array::from_fn(|i| wrap(dh[i] - self.offset[i]));
                // Elbow above the shoulder–wrist line, in the world's up
                // sense: frame 1's y points down, so theta3 > 0 bends it up.
                out.push(Solution { links, elbow_up: (theta3 > 0.0) != flipped, flipped });
            }
        }
        if out.len == 0 {
            // Every candidate was refused, none with a finite miss: nothing
            // about this pose could be computed.
            if !worst_reach.is_finite() {
                return Err(IkError::InvalidPose);
            }
            return Err(IkError::OutOfReach { by_mm: worst_reach });
        }
        Ok(out)
    }

    /// Why a pose with a coordinate beyond [`FAR_MM`] (or NaN) is not
    /// solved: not finite, or out of reach by how far its wrist point is
    /// from the shoulder less the arm's reach, computed without squaring
    /// coordinates (scaled by the largest). Infinite only for a pose so near
    /// f64::MAX that its wrist point overflows.
    #[cold]
    fn far_or_invalid(&self, t: &Isometry3<f64>) -> IkError {
        if !t.translation.vector.iter().all(|x| x.is_finite()) {
            return IkError::InvalidPose;
        }
        let flange = if self.tool_is_identity { *t } else { t * self.tool_inv };
        let p = flange.translation.vector - flange.rotation * Vector3::z() * self.d[4];
        let from_shoulder = p - Vector3::new(0.0, 0.0, self.d[0]);
        let far = from_shoulder.amax();
        let by_mm = if far.is_finite() { far * (from_shoulder / far).norm() - (self.a[1] + self.a[2]) } else { far };
        IkError::OutOfReach { by_mm }
    }

    /// The solution within every limit nearest `prev` (least squared link
    /// distance); when there is none, the nearest of all and the first
    /// limit it breaks.
    pub fn nearest(&self, solutions: &Solutions, prev: &Links) -> Result<Solution, Refused> {
        let mut best: Option<(f64, &Solution)> = None;
        let mut refused: Option<(f64, Refused)> = None;
        for s in solutions.as_slice() {
            let d = distance2(&s.links, prev);
            match self.violation(&s.links) {
                None if best.is_none_or(|(bd, _)| d < bd) => best = Some((d, s)),
                None => {}
                Some(violation) if refused.is_none_or(|(rd, _)| d.total_cmp(&rd).is_lt()) => {
                    refused = Some((d, Refused { nearest: *s, violation }))
                }
                Some(_) => {}
            }
        }
        match (best, refused) {
            (Some((_, s)), _) => Ok(*s),
            (None, Some((_, r))) => Err(r),
            (None, None) => unreachable!("`ik` returns at least one solution"),
        }
    }
}

pub(crate) fn distance2(a: &Links, b: &Links) -> f64 {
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
