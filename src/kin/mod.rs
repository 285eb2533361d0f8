//! Forward and inverse kinematics of the XR-2's shape of arm: a waist, a
//! planar shoulder–elbow–wrist-pitch chain, and a wrist roll (five axes).
//! All angles here are radians; link angles are the DH θ minus the
//! profile's offset, so that 0 is the reference position.

mod ik;

pub use ik::{IkError, ORIENTATION_TOL_DEG, Solution, Solutions, distance2};

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, UnitQuaternion, Vector3};

use crate::robot::{JOINTS, Profile};

/// Link angles in joint order (waist, shoulder, elbow, wrist pitch, wrist
/// roll), radians.
pub type Links = [f64; JOINTS];

/// The arm, with the profile's numbers in the form the solvers use.
#[derive(Clone, Debug)]
pub struct Arm {
    d: [f64; JOINTS],
    a: [f64; JOINTS],
    sin_alpha: [f64; JOINTS],
    cos_alpha: [f64; JOINTS],
    offset: Links,
    pub min: Links,
    pub max: Links,
    tool: Isometry3<f64>,
    tool_inv: Isometry3<f64>,
    /// Counts of each joint's motor per radian of each link, coupling
    /// included: counts = counts_per_link · links.
    counts_per_link: [[f64; JOINTS]; JOINTS],
    pub min_counts: [Option<i64>; JOINTS],
    pub max_counts: [Option<i64>; JOINTS],
}

/// The points of the arm that matter for collisions with the table.
#[derive(Clone, Copy, Debug)]
pub struct ArmPoints {
    pub elbow: Point3<f64>,
    pub wrist: Point3<f64>,
    pub tcp: Point3<f64>,
}

impl Arm {
    pub fn new(p: &Profile) -> Self {
        let rad = |f: &dyn Fn(usize) -> f64| -> Links { std::array::from_fn(|i| f(i).to_radians()) };
        let mut counts_per_link = [[0.0; JOINTS]; JOINTS];
        for (m, row) in p.motors.iter().zip(counts_per_link.iter_mut()) {
            for (c, k) in row.iter_mut().zip(m.coupling) {
                *c = k * m.counts_per_deg * (180.0 / std::f64::consts::PI);
            }
        }
        Arm {
            d: std::array::from_fn(|i| p.joints[i].d_mm),
            a: std::array::from_fn(|i| p.joints[i].a_mm),
            sin_alpha: std::array::from_fn(|i| p.joints[i].alpha_deg.to_radians().sin()),
            cos_alpha: std::array::from_fn(|i| p.joints[i].alpha_deg.to_radians().cos()),
            offset: rad(&|i| p.joints[i].offset_deg),
            min: rad(&|i| p.joints[i].min_deg),
            max: rad(&|i| p.joints[i].max_deg),
            tool: p.tool,
            tool_inv: p.tool.inverse(),
            counts_per_link,
            min_counts: std::array::from_fn(|i| p.motors[i].min_counts),
            max_counts: std::array::from_fn(|i| p.motors[i].max_counts),
        }
    }

    /// The frame of each DH link, chained: (rotation, origin) after link i.
    fn chain(&self, q: &Links) -> [(Matrix3<f64>, Vector3<f64>); JOINTS] {
        let mut r = Matrix3::identity();
        let mut p = Vector3::zeros();
        std::array::from_fn(|i| {
            let (s, c) = (q[i] + self.offset[i]).sin_cos();
            let (sa, ca) = (self.sin_alpha[i], self.cos_alpha[i]);
            let ri = Matrix3::new(c, -s * ca, s * sa, s, c * ca, -c * sa, 0.0, sa, ca);
            p += r * Vector3::new(self.a[i] * c, self.a[i] * s, self.d[i]);
            r *= ri;
            (r, p)
        })
    }

    /// The gripper tip's pose at link angles `q`.
    pub fn fk(&self, q: &Links) -> Isometry3<f64> {
        let (r, p) = self.chain(q)[JOINTS - 1];
        let flange = Isometry3::from_parts(p.into(), UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r)));
        flange * self.tool
    }

    /// Elbow, wrist (pitch axis) and tip positions at link angles `q`.
    pub fn points(&self, q: &Links) -> ArmPoints {
        let c = self.chain(q);
        let (r, p) = c[JOINTS - 1];
        let tcp = p + r * self.tool.translation.vector;
        ArmPoints { elbow: c[1].1.into(), wrist: c[2].1.into(), tcp: tcp.into() }
    }

    /// Real-valued counts of each joint's motor (joint order) at `q`.
    pub fn motor_counts(&self, q: &Links) -> [f64; JOINTS] {
        std::array::from_fn(|m| self.counts_per_link[m].iter().zip(q).map(|(k, x)| k * x).sum())
    }

    /// The first link outside its range, as (joint index, angle).
    pub fn link_violation(&self, q: &Links) -> Option<(usize, f64)> {
        const EPS: f64 = 1e-9;
        (0..JOINTS).find(|&i| q[i] < self.min[i] - EPS || q[i] > self.max[i] + EPS).map(|i| (i, q[i]))
    }

    /// The first motor whose rounded counts leave its range, as (joint
    /// index, counts).
    pub fn motor_violation(&self, q: &Links) -> Option<(usize, i64)> {
        let counts = self.motor_counts(q);
        (0..JOINTS).map(|i| (i, counts[i].round() as i64)).find(|&(i, c)| {
            self.min_counts[i].is_some_and(|lo| c < lo) || self.max_counts[i].is_some_and(|hi| c > hi)
        })
    }
}

/// Wraps an angle into (-π, π].
pub fn wrap(x: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let y = (x + PI).rem_euclid(TAU) - PI;
    if y <= -PI { y + TAU } else { y }
}
