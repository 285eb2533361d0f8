//! What resolving poses reports, E0401 to E0403: one constructor per
//! problem, its wording and help here and nowhere else.

use nalgebra::Isometry3;

use crate::diag::{Diagnostic, codes};
use crate::span::Span;
use crate::world::diagnostics::{bound_text, position_text};

/// A secondary label on world frame `name`, defined at `at`: where the
/// diagnostics about a pose point into the world file.
pub(crate) fn defined_here(d: Diagnostic, name: &str, at: Span) -> Diagnostic {
    d.with_label(at, format!("`{name}` is defined here"))
}

/// E0401: a MOVE naming `name` (its key `key`), which the world file does
/// not define; `nearest` is the frame it nearly is, and where, if one is.
pub(super) fn unknown_frame(name: &str, key: &str, at: Span, nearest: Option<(&str, Span)>) -> Diagnostic {
    let d = Diagnostic::error(codes::UNKNOWN_FRAME, format!("the world file has no frame `{name}`"))
        .with_label(at, "no frame of this name");
    match nearest {
        Some((other, defined)) => defined_here(d, other, defined).with_help(format!("did you mean `{other}`?")),
        None => d.with_help(format!("add `[frames.{key}]` to the world file")),
    }
}

/// E0402: the pose `pose` (as written, at `at`), halfway between two
/// orientations half a turn apart.
pub(super) fn mid_ambiguous(pose: &str, at: Span) -> Diagnostic {
    Diagnostic::error(codes::MID_AMBIGUOUS, format!("`{pose}` has no single halfway orientation"))
        .with_label(at, "the two orientations are 180° apart")
        .with_help("turn one of the frames slightly, or MOVE to an explicit frame in between")
}

/// E0403: the pose `pose` (as written, at `at`) composing to `t`, beyond
/// the workspace bound though each of its `frames` (each named once, with
/// where it is defined) is within it.
pub(super) fn pose_beyond(pose: &str, at: Span, t: &Isometry3<f64>, frames: &[(&str, Span)]) -> Diagnostic {
    let d = Diagnostic::error(
        codes::POSE_BOUND,
        format!("the pose `{pose}` lies beyond the workspace bound of {}", bound_text()),
    )
    .with_label(at, format!("composes to {}", position_text(t)));
    let d = frames.iter().fold(d, |d, (name, defined)| defined_here(d, name, *defined));
    d.with_help("each frame is within the bound, but their composition is not: check their translations")
}
