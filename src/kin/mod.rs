//! Forward and inverse kinematics of the XR-2's shape of arm: a waist, a
//! planar shoulder–elbow–wrist-pitch chain, and a wrist roll (five axes).
//! All angles here are radians; link angles are the DH θ minus the
//! profile's offset, so that 0 is the reference position.

mod ik;
mod limits;
mod verify;

pub(crate) use ik::distance2 as ik_distance2;
pub use ik::{Config, FAR_MM, IkError, ORIENTATION_TOL_DEG, Refused, Solution, Solutions};
pub use limits::Violation;
pub use verify::{Miss, POSITION_TOL_MM};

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
    tool: Isometry3<f64>,
    tool_inv: Isometry3<f64>,
    tool_is_identity: bool,
    /// Counts of each joint's motor per radian of each link, coupling
    /// included: counts = counts_per_link · links.
    counts_per_link: [[f64; JOINTS]; JOINTS],
    limits: limits::Limits,
    /// The orientation tolerance in the forms the solver and its check
    /// compare with, computed once (`sin` is not a `const fn`).
    tol: verify::Tolerances,
}

/// The points of the arm that matter for collisions with the table.
#[derive(Clone, Copy, Debug)]
pub struct ArmPoints {
    pub elbow: Point3<f64>,
    pub wrist: Point3<f64>,
    pub tcp: Point3<f64>,
}

impl Arm {
    pub fn new(profile: &Profile) -> Self {
        let p = &profile.drive;
        let rad = |f: &dyn Fn(usize) -> f64| -> Links { std::array::from_fn(|i| f(i).to_radians()) };
        let mut counts_per_link = [[0.0; JOINTS]; JOINTS];
        for (m, row) in p.motors.iter().zip(counts_per_link.iter_mut()) {
            for (c, k) in row.iter_mut().zip(m.coupling) {
                *c = k * m.counts_per_deg * (180.0 / std::f64::consts::PI);
            }
        }
        let min: Links = rad(&|i| p.joints[i].min_deg);
        let max: Links = rad(&|i| p.joints[i].max_deg);
        Arm {
            limits: limits::Limits::new(p, &min, &max),
            d: std::array::from_fn(|i| p.joints[i].d_mm),
            a: std::array::from_fn(|i| p.joints[i].a_mm),
            sin_alpha: std::array::from_fn(|i| p.joints[i].alpha_deg.to_radians().sin()),
            cos_alpha: std::array::from_fn(|i| p.joints[i].alpha_deg.to_radians().cos()),
            offset: rad(&|i| p.joints[i].offset_deg),
            tool: profile.tool,
            tool_inv: profile.tool.inverse(),
            tool_is_identity: profile.tool == Isometry3::identity(),
            counts_per_link,
            tol: verify::Tolerances::new(),
        }
    }

    /// The frame of each DH link, chained: (rotation, origin) after link i.
    /// Written out on plain arrays: T(i) = Rz(θ) Tz(d) Tx(a) Rx(α) has a
    /// fixed sparse form, and the arithmetic is most of what FK costs.
    pub(crate) fn chain(&self, q: &Links) -> [([[f64; 3]; 3], [f64; 3]); JOINTS] {
        let mut r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let mut p = [0.0; 3];
        let mut out = [(r, p); JOINTS];
        for (i, slot) in out.iter_mut().enumerate() {
            let (s, c) = (q[i] + self.offset[i]).sin_cos();
            let (sa, ca) = (self.sin_alpha[i], self.cos_alpha[i]);
            // Columns of Rz(θ)·Rx(α), and the link's own origin.
            let cols = [[c, s, 0.0], [-s * ca, c * ca, sa], [s * sa, -c * sa, ca]];
            let local = [self.a[i] * c, self.a[i] * s, self.d[i]];
            for (k, pk) in p.iter_mut().enumerate() {
                *pk += r[k][0] * local[0] + r[k][1] * local[1] + r[k][2] * local[2];
            }
            let mut next = [[0.0; 3]; 3];
            for (row, next_row) in r.iter().zip(next.iter_mut()) {
                for (j, col) in cols.iter().enumerate() {
                    next_row[j] = row[0] * col[0] + row[1] * col[1] + row[2] * col[2];
                }
            }
            r = next;
            *slot = (r, p);
        }
        out
    }

    /// The shoulder axis's height above the table (the waist's DH `d`).
    pub fn shoulder_height(&self) -> f64 {
        self.d[0]
    }

    /// The gripper tip's pose at link angles `q`.
    pub fn fk(&self, q: &Links) -> Isometry3<f64> {
        let (r, p) = self.chain(q)[JOINTS - 1];
        let m = Matrix3::from_fn(|i, j| r[i][j]);
        let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
        Isometry3::from_parts(Vector3::from(p).into(), rotation) * self.tool
    }

    /// Elbow, wrist (pitch axis) and tip positions at link angles `q`.
    pub fn points(&self, q: &Links) -> ArmPoints {
        let c = self.chain(q);
        let (r, p) = c[JOINTS - 1];
        let t = self.tool.translation.vector;
        let tcp: [f64; 3] = std::array::from_fn(|k| p[k] + r[k][0] * t.x + r[k][1] * t.y + r[k][2] * t.z);
        ArmPoints { elbow: c[1].1.into(), wrist: c[2].1.into(), tcp: tcp.into() }
    }

    /// The point whose direction from the base axis sets the waist angle
    /// (d5 back from the flange along the approach vector), for tip pose `t`.
    pub fn waist_point(&self, t: &Isometry3<f64>) -> Point3<f64> {
        let flange = if self.tool_is_identity { *t } else { t * self.tool_inv };
        (flange.translation.vector - flange.rotation * Vector3::z() * self.d[4]).into()
    }

    /// Joint `joint`'s link range, radians.
    pub fn link_range(&self, joint: usize) -> (f64, f64) {
        self.limits.range(joint)
    }

    /// Real-valued counts of each joint's motor (joint order) at `q`.
    pub fn motor_counts(&self, q: &Links) -> [f64; JOINTS] {
        std::array::from_fn(|m| self.counts_per_link[m].iter().zip(q).map(|(k, x)| k * x).sum())
    }
}

/// atan2 from one `atan` and the octant: as exact (to an ulp of π) and a
/// third faster than `f64::atan2`, which the inverse kinematics calls seven
/// times a solve.
fn atan2(y: f64, x: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, PI};
    if x == 0.0 && y == 0.0 {
        return y.atan2(x);
    }
    if x.abs() >= y.abs() {
        let a = (y / x).atan();
        if x > 0.0 {
            a
        } else if y >= 0.0 {
            a + PI
        } else {
            a - PI
        }
    } else {
        let a = -(x / y).atan();
        if y > 0.0 { a + FRAC_PI_2 } else { a - FRAC_PI_2 }
    }
}

/// Wraps an angle into (-π, π]. Angles here are sums of a few angles
/// within ±π, so subtracting turns beats a division (`rem_euclid`) on the
/// inverse kinematics' hot path; a larger angle (where subtracting a turn
/// can change nothing: 1e300 − 2π is 1e300) is divided first.
pub fn wrap(mut x: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let within_turns = x.abs() <= 4.0 * TAU;
    if !within_turns {
        if !x.is_finite() {
            return x;
        }
        x = turns_off(x);
    }
    while x > PI {
        x -= TAU;
    }
    while x <= -PI {
        x += TAU;
    }
    x
}

/// Finite `x` less whole turns, into [0, 2π). Out of line: LLVM would
/// otherwise compute the remainder (a libm call) on every call of
/// [`wrap`], whether needed or not.
#[cold]
#[inline(never)]
fn turns_off(x: f64) -> f64 {
    x.rem_euclid(std::f64::consts::TAU)
}

/// Link angles from motor counts: motor angle = coupling · links and
/// counts = angle · counts per degree, solved for the links.
#[derive(Clone, Debug)]
pub struct CountsToLinks {
    inverse: nalgebra::Matrix5<f64>,
    /// Per joint: its motor's place in the counts and counts per degree.
    motors: [(usize, f64); JOINTS],
}

impl CountsToLinks {
    /// `None` when the coupling cannot be inverted (no profile the
    /// compiler accepts has such a coupling).
    pub fn new(profile: &Profile) -> Option<CountsToLinks> {
        let d = &profile.drive;
        let coupling = nalgebra::Matrix5::from_fn(|r, c| d.motors[r].coupling[c]);
        let motors = std::array::from_fn(|i| (d.motors[i].motor.index(), d.motors[i].counts_per_deg));
        Some(CountsToLinks { inverse: coupling.try_inverse()?, motors })
    }

    /// Link angles (radians) at `counts` (every motor's, by index; real
    /// valued, for points between samples).
    pub fn links_f(&self, counts: &[f64; rhino_drive::MOTORS]) -> Links {
        let angles = nalgebra::Vector5::from_fn(|i, _| counts[self.motors[i].0] / self.motors[i].1);
        let q = self.inverse * angles;
        std::array::from_fn(|i| q[i].to_radians())
    }

    pub fn links(&self, counts: &[i64; rhino_drive::MOTORS]) -> Links {
        self.links_f(&counts.map(|c| c as f64))
    }

    /// Per motor (by index), the links' turn per count (radians): the map
    /// is linear, so this is all of it.
    pub fn per_count(&self) -> [Links; rhino_drive::MOTORS] {
        std::array::from_fn(|m| {
            let mut unit = [0.0; rhino_drive::MOTORS];
            unit[m] = 1.0;
            self.links_f(&unit)
        })
    }

    /// Each link's range (radians) in `profile`, widened by what rounding
    /// a sample's counts can move it (half a count of every motor): a
    /// target within its range may have its rounded counts that far past.
    pub fn rounded_ranges(&self, profile: &Profile) -> (Links, Links) {
        let per_count = self.per_count();
        let rounding = |j: usize| 0.5 * per_count.iter().map(|c| c[j].abs()).sum::<f64>();
        let joints = &profile.drive.joints;
        (
            std::array::from_fn(|j| joints[j].min_deg.to_radians() - rounding(j)),
            std::array::from_fn(|j| joints[j].max_deg.to_radians() + rounding(j)),
        )
    }
}
