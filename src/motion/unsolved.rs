//! The diagnostic for a MOVE whose pose the inverse kinematics does not
//! solve at all (limits come after: see `Planner::limit_error`).

use nalgebra::Isometry3;

use crate::diag::{Diagnostic, codes};
use crate::kin::IkError;
use crate::span::Span;

/// Why no link angles reach `target`, the pose of the MOVE at `span`.
pub(super) fn diagnostic(e: IkError, span: Span, target: &Isometry3<f64>) -> Diagnostic {
    match e {
        IkError::OutOfReach { by_mm } => {
            Diagnostic::error(codes::OUT_OF_REACH, format!("this pose is {} mm out of the arm's reach", fmt_mm(by_mm)))
                .with_label(span, "the wrist cannot get there")
                .with_note(format!("the pose's position is {}", fmt_p(target)))
        }
        // The resolver keeps such poses from the planner; this is for
        // poses given to it some other way.
        IkError::InvalidPose => Diagnostic::error(
            codes::POSE_BOUND,
            "this pose is not a rigid transform of finite numbers: the inverse kinematics cannot solve it",
        )
        .with_label(span, "no link angles reach this pose"),
        IkError::Orientation { deviation_deg, nearest } => {
            let a = nearest.rotation * nalgebra::Vector3::z();
            let (r, p, y) = nearest.rotation.euler_angles();
            Diagnostic::error(codes::ORIENTATION, format!("the five-axis arm cannot take this orientation: the approach vector is {deviation_deg:.2}° out of the arm's vertical plane"))
                .with_label(span, format!("{deviation_deg:.2}° off; the limit is {}°", crate::kin::ORIENTATION_TOL_DEG))
                .with_note(format!(
                    "the nearest reachable orientation has approach vector [{:.4}, {:.4}, {:.4}], rpy [{:.2}, {:.2}, {:.2}]",
                    a.x, a.y, a.z, r.to_degrees(), p.to_degrees(), y.to_degrees()
                ))
                .with_help("the gripper can only tilt within the vertical plane through the base axis and the wrist")
        }
    }
}

fn fmt_p(t: &Isometry3<f64>) -> String {
    crate::world::bound::position_text(t)
}

/// Millimetres to a tenth; past 1e9 (which the world's bound keeps from
/// here) in exponent form, never hundreds of digits.
fn fmt_mm(x: f64) -> String {
    if x.abs() < 1e9 { format!("{x:.1}") } else { format!("{x:.3e}") }
}
