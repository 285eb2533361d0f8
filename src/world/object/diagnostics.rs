//! What the world file's objects and cell settings are refused for, E0314
//! to E0318: one constructor per problem, its wording and help here and
//! nowhere else; the checks pass the names, numbers and places they found.

use crate::diag::{Diagnostic, codes};
use crate::span::Span;

/// E0314: object `name` without a `shape`.
pub(super) fn no_shape(name: &str, at: Span) -> Diagnostic {
    Diagnostic::error(codes::OBJECT_SHAPE, format!("object `{name}` has no shape"))
        .with_label(at, "no `shape` here")
        .with_help("add `shape = \"box\"` (with `size`), \"cylinder\" (`radius`, `height`) or \"sphere\" (`radius`)")
}

/// E0314: object `name`'s shape `shape`, which is none; `nearest` is the
/// help naming a shape it nearly is, if one is.
pub(super) fn unknown_shape(name: &str, shape: &str, at: Span, nearest: Option<String>) -> Diagnostic {
    let help = nearest.unwrap_or_else(|| "the shapes are \"box\", \"cylinder\" and \"sphere\"".into());
    Diagnostic::error(codes::OBJECT_SHAPE, format!("object `{name}`: unknown shape \"{shape}\""))
        .with_label(at, "not a shape")
        .with_help(help)
}

/// What a shape takes, as its help says it.
fn takes(kind: &str, needs: &[&str]) -> String {
    format!("a {kind} takes {}", needs.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(" and "))
}

/// E0314: object `name`, a `kind` needing the keys `needs`, without `key`.
pub(super) fn shape_lacks(name: &str, kind: &str, key: &str, needs: &[&str], at: Span) -> Diagnostic {
    Diagnostic::error(codes::OBJECT_SHAPE, format!("object `{name}`: a {kind} needs `{key}`"))
        .with_label(at, format!("missing `{key}`"))
        .with_help(takes(kind, needs))
}

/// E0314: object `name`, a `kind` taking the keys `needs`, with `key`.
pub(super) fn shape_extra(name: &str, kind: &str, key: &str, needs: &[&str], at: Span) -> Diagnostic {
    Diagnostic::error(codes::OBJECT_SHAPE, format!("object `{name}`: a {kind} has no `{key}`"))
        .with_label(at, format!("not a key of a {kind}"))
        .with_help(takes(kind, needs))
}

/// E0314: object `name` grasped at a frame but fixed.
pub(super) fn grasp_fixed(name: &str, at: Span) -> Diagnostic {
    Diagnostic::error(codes::OBJECT_SHAPE, format!("object `{name}` has a grasp frame but is not movable"))
        .with_label(at, "a fixed object never moves, so nothing grasps it")
        .with_help("add `movable = true`, or remove `grasp`")
}

/// E0314: object `name` placed by `at` and by `position`/`rpy`.
pub(super) fn placed_twice(name: &str, at: Span) -> Diagnostic {
    Diagnostic::error(codes::OBJECT_SHAPE, format!("object `{name}` is placed twice: by `at` and by `position`/`rpy`"))
        .with_label(at, "an object takes one placement")
        .with_help("keep `at`, or `position` and `rpy`")
}

/// E0314: object `name` placed inline without `missing` (`position` or
/// `rpy`).
pub(super) fn placement_lacks(name: &str, missing: &str, at: Span) -> Diagnostic {
    Diagnostic::error(codes::OBJECT_SHAPE, format!("object `{name}` lacks `{missing}`"))
        .with_label(at, format!("missing `{missing}`"))
        .with_help("an inline placement takes both `position` and `rpy`")
}

/// E0314: object `name` placed nowhere.
pub(super) fn not_placed(name: &str, at: Span) -> Diagnostic {
    Diagnostic::error(codes::OBJECT_SHAPE, format!("object `{name}` is not placed"))
        .with_label(at, "no `at`, and no `position` and `rpy`")
        .with_help("add `at = \"FRAME\"`, or `position = [x, y, z]` and `rpy = [roll, pitch, yaw]`")
}

/// E0315: cell setting `key`, written `text`, outside 0 to 1000.
pub(super) fn setting_range(key: &str, text: &str, at: Span) -> Diagnostic {
    Diagnostic::error(codes::OBJECT_SIZE, format!("`{key}` must be between 0 and 1000, not {text}"))
        .with_label(at, "out of range")
}

/// E0315: object `object`'s `key`, written `text`, not a positive length;
/// `side` for one side of a `size`.
pub(super) fn not_a_length(object: &str, key: &str, side: bool, text: &str, at: Span) -> Diagnostic {
    let message = if side {
        format!("object `{object}`: every side of `{key}` must be a positive length in mm, not {text}")
    } else {
        format!("object `{object}`: `{key}` must be a positive length in mm, not {text}")
    };
    Diagnostic::error(codes::OBJECT_SIZE, message)
        .with_label(at, "not a positive length")
        .with_help("sizes are in mm, greater than 0")
}

/// E0316: `key` (`at`, `grasp`) naming no frame.
pub(super) fn names_no_frame(key: &str, at: Span) -> Diagnostic {
    Diagnostic::error(codes::OBJECT_FRAME, format!("`{key}` names no frame"))
        .with_label(at, "empty")
        .with_help(format!("name a frame of the world file, or frames to compose: {key} = \"pin1 grasp\""))
}

/// E0316: `key` naming `word`, which is no frame; `help` names one it
/// nearly is, if one is.
pub(super) fn unknown_frame(key: &str, word: &str, at: Span, help: Option<String>) -> Diagnostic {
    Diagnostic::error(codes::OBJECT_FRAME, format!("`{key}` names `{word}`, which is not a frame"))
        .with_label(at, "no frame of this name")
        .with_help_opt(help)
}

/// E0317: object `name` sunk `depth` mm into the table.
pub(super) fn into_table(name: &str, depth: f64, at: Span) -> Diagnostic {
    Diagnostic::error(codes::OBJECT_OVERLAP, format!("object `{name}` is {depth:.1} mm into the table"))
        .with_label(at, "placed here")
        .with_note("the table is the plane z = 0 of the base frame")
        .with_help(format!("raise it by {depth:.1} mm"))
}

/// E0317: objects `a` and `b` overlapping by `depth` mm, more than
/// `allowed`.
pub(super) fn overlap(a: (&str, Span), b: (&str, Span), depth: f64, allowed: f64) -> Diagnostic {
    Diagnostic::error(
        codes::OBJECT_OVERLAP,
        format!("objects `{}` and `{}` overlap by {depth:.1} mm where they start", a.0, b.0),
    )
    .with_label(a.1, "this object")
    .with_label(b.1, "overlaps this one")
    .with_note(format!("objects may touch, or overlap by up to {allowed} mm"))
    .with_help("move one of them, or make it smaller")
}

/// E0305: `holes` not an array of tables.
pub(super) fn holes_not_tables(at: Span) -> Diagnostic {
    Diagnostic::error(codes::BAD_VALUE, "`holes` must be an array of tables")
        .with_label(at, "expected [{ at = \"FRAME\", diameter = 18 }]")
}

/// E0318: a hole of object `name` without `at` or `diameter`.
pub(super) fn hole_lacks(name: &str, at: Span) -> Diagnostic {
    Diagnostic::error(codes::OBJECT_HOLE, format!("a hole of `{name}` needs `at` and `diameter`"))
        .with_label(at, "in this hole")
        .with_help("{ at = \"hole1\", diameter = 18, depth = 20 }")
}

/// How a hole does not fit its box.
pub(super) enum Misfit {
    /// Its frame this far from the box's bottom face, on neither face.
    OffFace { z: f64 },
    /// An opening of this diameter, centred there, beyond the face's sides.
    Outside { diameter: f64, at: [f64; 2], face: [f64; 2] },
    /// Deeper than the box is high.
    TooDeep { depth: f64, height: f64 },
}

/// E0318: a hole of object `name` that does not fit its box.
pub(super) fn hole_misfit(name: &str, misfit: Misfit, at: Span) -> Diagnostic {
    let why = match misfit {
        Misfit::OffFace { z } => {
            format!("its frame is {z:.1} mm from the box's bottom face along the box's z, not on a face")
        }
        Misfit::Outside { diameter, at: [x, y], face: [w, l] } => {
            format!("a {diameter} mm opening at [{x:.1}, {y:.1}] leaves the box's {w} × {l} mm face")
        }
        Misfit::TooDeep { depth, height } => format!("it is {depth} mm deep in a box {height} mm high"),
    };
    Diagnostic::error(codes::OBJECT_HOLE, format!("a hole of `{name}` does not fit the box: {why}"))
        .with_label(at, "this hole")
        .with_help("a hole's frame lies on the box's top or bottom face, its opening within that face")
}

/// E0318: holes in object `name`, a `shape`, which is not a box.
pub(super) fn holes_not_box(name: &str, shape: &str, at: Span) -> Diagnostic {
    Diagnostic::error(codes::OBJECT_HOLE, format!("object `{name}` is a {shape}: only a box has holes"))
        .with_label(at, "holes here")
}
