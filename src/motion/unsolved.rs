//! The diagnostics for a MOVE the arm cannot make: a pose the inverse
//! kinematics does not solve at all ([`diagnostic`]), or one whose every
//! solution breaks a limit ([`limit_error`]).

use nalgebra::{Isometry3, Translation3, Vector3};

use super::diagnostics;
use crate::diag::Diagnostic;
use crate::kin::{Arm, IkError, Links, Refused, Violation};
use crate::robot::Profile;
use crate::span::Span;

/// A pose of `target`'s orientation nearer the shoulder, on the line from
/// the shoulder to it, that the arm reaches (from `prev`): how far it was
/// moved, and the pose.
fn nearer(arm: &Arm, target: &Isometry3<f64>, by_mm: f64, prev: &Links) -> Option<(f64, Isometry3<f64>)> {
    let p = target.translation.vector;
    let toward = (p - Vector3::new(0.0, 0.0, arm.shoulder_height())).try_normalize(1e-9)?;
    [1.0, 5.0, 20.0, 50.0].into_iter().find_map(|extra| {
        let shift = by_mm + extra;
        let t = Isometry3::from_parts(Translation3::from(p - toward * shift), target.rotation);
        arm.ik(&t, prev).is_ok().then_some((shift, t))
    })
}

/// Why no link angles reach `target`, the pose of the MOVE at `span`,
/// from link angles `prev`.
pub(super) fn diagnostic(e: IkError, span: Span, target: &Isometry3<f64>, arm: &Arm, prev: &Links) -> Diagnostic {
    match e {
        IkError::OutOfReach { by_mm } => {
            let nearer = by_mm.is_finite().then(|| nearer(arm, target, by_mm, prev)).flatten();
            diagnostics::out_of_reach(by_mm, span, target, nearer)
        }
        IkError::InvalidPose => diagnostics::pose_not_rigid(span),
        IkError::Orientation { deviation_deg, nearest } => diagnostics::orientation(deviation_deg, &nearest, span),
    }
}

/// Why no solution is within the limits: that of the solution nearest
/// the previous state, named as the paper does, by link; `others` is how
/// many other solutions there were.
pub(super) fn limit_error(profile: &Profile, span: Span, refused: &Refused, others: usize) -> Diagnostic {
    let links = &refused.nearest.links;
    let d = match refused.violation {
        Violation::Link { joint, angle } => diagnostics::link_limit(&profile.drive.joints[joint], angle, span),
        Violation::Motor { motor, counts, limit, .. } => diagnostics::motor_limit(motor, counts, limit, span),
    };
    diagnostics::with_solutions(d, &fmt_links(links, profile), others)
}

fn fmt_links(q: &Links, profile: &Profile) -> String {
    let parts: Vec<String> =
        q.iter().zip(&profile.drive.joints).map(|(x, j)| format!("{} {:.1}°", j.name, x.to_degrees())).collect();
    parts.join(", ")
}
