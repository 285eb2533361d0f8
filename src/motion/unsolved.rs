//! The diagnostics for a MOVE the arm cannot make: a pose the inverse
//! kinematics does not solve at all ([`diagnostic`]), or one whose every
//! solution breaks a limit ([`limit_error`]).

use nalgebra::{Isometry3, Translation3, Vector3};

use crate::diag::{Diagnostic, codes};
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
            let d = Diagnostic::error(
                codes::OUT_OF_REACH,
                format!("this pose is {} mm out of the arm's reach", fmt_mm(by_mm)),
            )
            .with_label(span, format!("the wrist cannot get there: {} mm too far from the shoulder", fmt_mm(by_mm)))
            .with_note(format!("the pose's position is {}", fmt_p(target)));
            match by_mm.is_finite().then(|| nearer(arm, target, by_mm, prev)).flatten() {
                Some((shift, t)) => d.with_help(format!(
                    "move it {} mm toward the shoulder: {} is within reach with this orientation",
                    fmt_mm(shift),
                    fmt_p(&t)
                )),
                None => d.with_help("bring the pose nearer the arm's shoulder"),
            }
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
    crate::world::diagnostics::position_text(t)
}

/// Millimetres to a tenth; past 1e9 (which the world's bound keeps from
/// here) in exponent form, never hundreds of digits.
fn fmt_mm(x: f64) -> String {
    if x.abs() < 1e9 { format!("{x:.1}") } else { format!("{x:.3e}") }
}

/// Why no solution is within the limits: that of the solution nearest
/// the previous state, named as the paper does, by link; `others` is how
/// many other solutions there were.
pub(super) fn limit_error(profile: &Profile, span: Span, refused: &Refused, others: usize) -> Diagnostic {
    let links = &refused.nearest.links;
    let d = match refused.violation {
        Violation::Link { joint, angle } => {
            let j = &profile.drive.joints[joint];
            Diagnostic::error(
                codes::LINK_LIMIT,
                format!(
                    "this MOVE needs the {} link at {:.1}°, outside its range {} to {}°",
                    j.name,
                    angle.to_degrees(),
                    j.min_deg,
                    j.max_deg
                ),
            )
            .with_label(span, format!("{} at {:.1}°", j.name, angle.to_degrees()))
        }
        Violation::Motor { motor, counts, limit, .. } => Diagnostic::error(
            codes::MOTOR_LIMIT,
            format!(
                "this MOVE needs motor {motor} at {counts} counts, outside its range {} to {}",
                limit.min, limit.max
            ),
        )
        .with_label(span, format!("motor {motor} at {counts} counts"))
        .with_note("the motor's angle combines several links (the profile's coupling)"),
    };
    let d = d.with_note(format!("link angles of that solution: {}", fmt_links(links, profile)));
    if others > 0 {
        let (others, verb) = match others {
            1 => ("other solution".to_string(), "breaks"),
            n => (format!("{n} other solutions"), "break"),
        };
        d.with_note(format!("the arm's {others} for this pose {verb} a limit too"))
    } else {
        d
    }
}

fn fmt_links(q: &Links, profile: &Profile) -> String {
    let parts: Vec<String> =
        q.iter().zip(&profile.drive.joints).map(|(x, j)| format!("{} {:.1}°", j.name, x.to_degrees())).collect();
    parts.join(", ")
}
