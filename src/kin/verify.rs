//! The check of every inverse-kinematics solution against its pose, by
//! forward kinematics (as rs-opw-kinematics does): its tolerances, the form
//! the solver runs on every solve, and the plain form ([`Arm::miss`]).
//!
//! What reaching a pose means. The solver puts the wrist point (the origin
//! of frame 4, d5 back from the flange along the approach vector) where the
//! pose asks, and turns an approach vector that is a little out of the
//! arm's plane into it, about that point. So a solution reaches its pose
//! when its wrist point is within [`POSITION_TOL_MM`] of the pose's and its
//! approach vector a and normal n are each within [`ORIENTATION_TOL_DEG`]
//! of the pose's. The flange (the tip, when the tool is the identity) is
//! then within `POSITION_TOL_MM + d5 · 2 sin(tol / 2)` of the pose's
//! (0.29 mm on the XR-2; 1e-5 mm when the approach vector is in the plane).
//!
//! The solver's form. Forward kinematics of four solutions costs twenty
//! sines and cosines, as much as the solve. But the solver takes every
//! angle from a sine–cosine pair (`atan2`, `acos`: exact to an ulp for
//! finite numbers): θ1 from the waist pair x1 = (c1, s1); θ3 from
//! (cos3, sin3); γ from g = (a2 + a3 cos3, a3 sin3); the base angle from
//! the wrist's planar coordinates (u, v); φ = θ2 + θ3 + θ4 from the pitch
//! pair (x4 · x1, -x4 · z); θ5 from the roll pair (n · x4, n · y4); and
//! θ2 = base ∓ γ, θ4 = φ − θ2 − θ3. Put into the forward kinematics, these
//! give, for either elbow, the planar wrist a2 e^iθ2 + a3 e^i(θ2+θ3) =
//! (|g| / |(u, v)|) (u, v), so the wrist point misses the pose's by exactly
//! √((|g| − |(u, v)|)² + off²), off its distance from the arm's plane; a is
//! the pose's approach vector turned into the plane (by at most the
//! tolerance: the solver refuses more); and n the pose's normal projected
//! onto the plane normal to a, so within the tolerance of it exactly when
//! the roll pair is at least cos(tol) long. That holds when the waist and
//! pitch pairs are unit vectors (u, v and g need not be: atan2 normalises).
//! So the check is those four conditions, a few multiplications; the tests
//! hold every solution to [`Arm::miss`] as well.

use nalgebra::{Isometry3, Vector3};

use super::{Arm, Links, ORIENTATION_TOL_DEG};

/// How far a solution's wrist point may be from its pose's. It must exceed
/// what the solver knowingly leaves (on the base axis the waist is kept
/// from the previous state, which misses a wrist up to 1e-6 mm off the
/// axis; with the elbow stretched straight or folded, where its cosine
/// rounds or is clamped to ±1, a few 1e-6 mm at most) and the rounding of
/// the arithmetic (1e-12 mm across the workspace); and it must be far below
/// anything the arm can resolve (a motor count turns its link by 0.08° or
/// more: 0.3 mm at the end of a forearm).
pub const POSITION_TOL_MM: f64 = 1e-5;

/// The orientation tolerance as checked: a millionth more than the
/// solver's, so rounding (1e-13 rad at 0.1°) cannot refuse a pose the
/// solver accepted right at its limit.
const ORIENTATION_CHECK_DEG: f64 = ORIENTATION_TOL_DEG * (1.0 + 1e-6);

/// How far a sine–cosine pair may be from a unit vector; each is one by
/// construction, to a few ulps, unless the arithmetic degenerated (the
/// waist pair of a wrist 1e300 mm away is (0, 0)). A pair off by this much
/// moves a point 500 mm out by 5e-10 mm, far inside the position tolerance.
const UNIT_TOL: f64 = 1e-12;

/// The orientation tolerances in the forms the solver compares with.
#[derive(Clone, Copy, Debug)]
pub(super) struct Tolerances {
    /// sin of the solver's tolerance: its bound on a · z1.
    pub sin: f64,
    /// cos² of the checked angle.
    cos2: f64,
}

impl Tolerances {
    pub(super) fn new() -> Self {
        let check = ORIENTATION_CHECK_DEG.to_radians();
        Tolerances { sin: ORIENTATION_TOL_DEG.to_radians().sin(), cos2: check.cos() * check.cos() }
    }
}

/// How far link angles put the arm from a pose, in the terms of the check.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Miss {
    pub wrist_mm: f64,
    pub approach_deg: f64,
    pub normal_deg: f64,
}

impl Miss {
    /// Within the tolerances (false for anything NaN).
    pub fn within_tolerance(&self) -> bool {
        self.wrist_mm <= POSITION_TOL_MM
            && self.approach_deg <= ORIENTATION_CHECK_DEG
            && self.normal_deg <= ORIENTATION_CHECK_DEG
    }
}

impl Arm {
    /// The check, by [`Arm::fk`] of the link angles: what the solver's own
    /// check computes more cheaply, for tests and for anyone with angles.
    pub fn miss(&self, q: &Links, t: &Isometry3<f64>) -> Miss {
        let flange = |x: Isometry3<f64>| if self.tool_is_identity { x } else { x * self.tool_inv };
        let (f, g) = (flange(self.fk(q)), flange(*t));
        let wrist = |x: &Isometry3<f64>| x.translation.vector - x.rotation * Vector3::z() * self.d[4];
        // atan2 of |u × v| and u · v: exact for small angles, where acos is not.
        let angle = |u: Vector3<f64>, v: Vector3<f64>| u.cross(&v).norm().atan2(u.dot(&v)).to_degrees();
        Miss {
            wrist_mm: (wrist(&f) - wrist(&g)).norm(),
            approach_deg: angle(f.rotation * Vector3::z(), g.rotation * Vector3::z()),
            normal_deg: angle(f.rotation * Vector3::x(), g.rotation * Vector3::x()),
        }
    }

    /// Whether link angles `q` reach pose `t` within the tolerances.
    pub fn reaches(&self, q: &Links, t: &Isometry3<f64>) -> bool {
        self.miss(q, t).within_tolerance()
    }

    /// The solver's check, the part one solve shares (see the module
    /// comment): the waist pair x1 and the pitch pair are unit vectors, the
    /// roll pair is at least cos(tol) long, and the wrist point `p` is off
    /// the arm's plane by less than the tolerance. `Some` holds how much
    /// squared miss is left for the planar triangle; `None` refuses all.
    #[inline]
    pub(super) fn pose_check(
        &self,
        (c1, s1): (f64, f64),
        (cphi, sphi): (f64, f64),
        (c5, s5): (f64, f64),
        p: &Vector3<f64>,
    ) -> Option<f64> {
        let unit = |c: f64, s: f64| (c * c + s * s - 1.0).abs() <= UNIT_TOL;
        // z1 = (-s1, c1, 0): the same plane for the flipped waist.
        let off = p.y * c1 - p.x * s1;
        let room = POSITION_TOL_MM * POSITION_TOL_MM - off * off;
        let ok = unit(c1, s1) && unit(cphi, sphi) && c5 * c5 + s5 * s5 >= self.tol.cos2 && room >= 0.0;
        ok.then_some(room)
    }

    /// The solver's check of one waist's triangle: |g| within the `room`
    /// left of |(u, v)| (`dist2` = |(u, v)|², `g2` = |g|²). Tested as
    /// (|g|² − |(u, v)|²)² ≤ room · |(u, v)|², which implies it (|g| +
    /// |(u, v)| ≥ |(u, v)|) with neither a square root nor a division.
    /// `Err` holds the miss in the plane, | |g| − |(u, v)| |.
    #[inline]
    pub(super) fn triangle_check(room: f64, dist2: f64, g2: f64) -> Result<(), f64> {
        let d = g2 - dist2;
        if d * d <= room * dist2 && dist2 < f64::INFINITY {
            return Ok(());
        }
        Err((g2.sqrt() - dist2.sqrt()).abs())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot;

    fn xr2() -> Arm {
        Arm::new(&robot::load_builtin("xr2").unwrap())
    }

    #[test]
    fn the_overflowed_waist_of_a_far_pose_is_refused() {
        // A wrist 1e300 mm out: x² overflows, and the waist pair (x, y) / ∞
        // is (0, 0).
        let arm = xr2();
        let p = Vector3::new(1e300, 0.0, 0.0);
        assert_eq!(arm.pose_check((0.0, 0.0), (1.0, 0.0), (1.0, 0.0), &p), None);
        assert_eq!(arm.pose_check((f64::NAN, 0.0), (1.0, 0.0), (1.0, 0.0), &p), None);
        assert!(arm.pose_check((1.0, 0.0), (1.0, 0.0), (1.0, 0.0), &p).is_some());
        // Facing +x, a wrist 1e-4 mm off the plane, a vanishing roll pair,
        // a pitch pair of length 2.
        let off = Vector3::new(300.0, 1e-4, 0.0);
        assert_eq!(arm.pose_check((1.0, 0.0), (1.0, 0.0), (1.0, 0.0), &off), None);
        let on = Vector3::new(300.0, 0.0, 0.0);
        assert_eq!(arm.pose_check((1.0, 0.0), (1.0, 0.0), (0.0, 0.0), &on), None);
        assert_eq!(arm.pose_check((1.0, 0.0), (2.0, 0.0), (1.0, 0.0), &on), None);
        assert_eq!(arm.pose_check((1.0, 0.0), (1.0, 0.0), (0.6, 0.8), &on), Some(POSITION_TOL_MM * POSITION_TOL_MM));
    }

    #[test]
    fn a_triangle_that_does_not_close_is_refused_by_its_miss() {
        let room = POSITION_TOL_MM * POSITION_TOL_MM;
        // |(u, v)| = 300 mm, |g| = 300.001 mm: 1e-3 mm short.
        let miss = Arm::triangle_check(room, 300.0 * 300.0, 300.001 * 300.001).unwrap_err();
        assert!((miss - 1e-3).abs() < 1e-8, "{miss}");
        assert_eq!(Arm::triangle_check(room, 300.0 * 300.0, 300.000_001 * 300.000_001), Ok(()));
        // The wrist at the shoulder, the elbow folded: g = 0.
        assert_eq!(Arm::triangle_check(room, 0.0, 0.0), Ok(()));
        assert!(Arm::triangle_check(room, 1e-6, 0.0).is_err());
        assert!(Arm::triangle_check(room, f64::INFINITY, 1.0).is_err());
        assert!(Arm::triangle_check(room, f64::NAN, 1.0).is_err());
    }
}
