//! What the world file's frames are refused for, E0302 to E0313: one
//! constructor per problem, its wording and help here and nowhere else;
//! the checks pass the names, numbers and places they found. (An
//! object's problems are `object::diagnostics`'.)

use nalgebra::Isometry3;

use super::{ORTHONORMAL_TOL, WORKSPACE_MM};
use crate::diag::{Diagnostic, codes};
use crate::span::Span;

/// The workspace bound as messages say it.
pub(crate) fn bound_text() -> String {
    format!("±{WORKSPACE_MM} mm (±{} m)", WORKSPACE_MM / 1000.0)
}

/// A position for a message, to a tenth of a millimetre; never hundreds of
/// digits long (past 1e9 in exponent form).
pub(crate) fn position_text(t: &Isometry3<f64>) -> String {
    let fmt = |x: f64| if x.abs() < 1e9 { format!("{x:.1}") } else { format!("{x:.3e}") };
    let v = t.translation.vector;
    format!("[{}, {}, {}] mm", fmt(v.x), fmt(v.y), fmt(v.z))
}

/// E0302: key `name` at `at`, not one of `allowed` `place` ("in frame
/// `pin`"); `nearest` is the help naming a key it nearly is, if one is.
pub(crate) fn unknown_key(name: &str, at: Span, allowed: &[&str], place: &str, nearest: Option<String>) -> Diagnostic {
    let help = nearest.unwrap_or_else(|| {
        let keys: Vec<String> = allowed.iter().map(|a| format!("`{a}`")).collect();
        format!("the keys allowed here are {}", keys.join(", "))
    });
    Diagnostic::error(codes::UNKNOWN_KEY, format!("unknown key `{name}` {place}"))
        .with_label(at, "not a key of the world file here")
        .with_help(help)
}

/// E0303: frame `name` given in each of `forms`, each with where its key
/// is, if it has one.
pub(super) fn two_forms(name: &str, at: Span, forms: &[(&str, Option<Span>)]) -> Diagnostic {
    let names: Vec<&str> = forms.iter().map(|(f, _)| *f).collect();
    let d = Diagnostic::error(
        codes::TWO_FORMS,
        format!("frame `{name}` is given in {} forms: {}", forms.len(), names.join(" and ")),
    )
    .with_label(at, "a frame takes exactly one form");
    let d = forms.iter().fold(d, |d, (form, key)| match key {
        Some(k) => d.with_label(*k, format!("{form} here")),
        None => d,
    });
    d.with_help("keep one form and remove the others")
}

/// E0304: frame `name` gives no form.
pub(super) fn no_form(name: &str, at: Span) -> Diagnostic {
    Diagnostic::error(codes::NO_FORM, format!("frame `{name}` has no transform"))
        .with_label(at, "this frame gives no form")
        .with_help("give one of: `position` + `rpy`, `n` `o` `a` `p`, `translate`, `identity = true`, `define`")
}

/// E0305: `key` of the wrong type: `wanted`, found a `found`.
pub(super) fn bad_value(key: &str, wanted: &str, found: &str, at: Span) -> Diagnostic {
    Diagnostic::error(codes::BAD_VALUE, format!("`{key}` must be {wanted}, found {found}"))
        .with_label(at, format!("expected {wanted}"))
}

/// E0305: `identity = false`.
pub(super) fn identity_false(at: Span) -> Diagnostic {
    Diagnostic::error(codes::BAD_VALUE, "`identity = false` gives no transform")
        .with_label(at, "only `identity = true` is meaningful")
        .with_help("write `identity = true`, or give the frame another form")
}

/// E0305: a `define` that is not a string; `found` is what it is.
pub(super) fn define_not_string(found: &str, at: Span) -> Diagnostic {
    Diagnostic::error(codes::BAD_VALUE, format!("`define` must be a string of frame names, found {found}"))
        .with_label(at, "expected a string such as \"pin1 grasp\"")
}

/// E0305: `mid` elsewhere than between two frames.
pub(super) fn define_mid_misplaced(at: Span) -> Diagnostic {
    Diagnostic::error(codes::BAD_VALUE, "`mid` in a define goes between two frames")
        .with_label(at, "expected \"a mid b\"")
        .with_help("halfway between two frames: define = \"pin1 mid hole1\"")
}

/// E0305: an empty `define`.
pub(super) fn define_empty(at: Span) -> Diagnostic {
    Diagnostic::error(codes::BAD_VALUE, "`define` names no frame")
        .with_label(at, "empty")
        .with_help("write the frames to compose, left to right: define = \"table pin1\"")
}

/// How far n, o, a are from orthonormal, at their worst.
pub(super) enum Skew {
    /// One vector of this length.
    Length(f64),
    /// Two vectors of this dot product.
    Dot(f64),
}

/// E0306: frame `name`'s n, o, a, off by `skew` at the vectors `worst`
/// (each its key and place: one for a length, two for a dot product).
pub(super) fn not_orthonormal(name: &str, at: Span, skew: Skew, worst: &[(&str, Span)]) -> Diagnostic {
    let how = match skew {
        Skew::Length(norm) => format!("|{}| = {norm:.4}, not 1", worst[0].0),
        Skew::Dot(d) => {
            let angle = d.clamp(-1.0, 1.0).acos().to_degrees();
            format!("{} · {} = {d:.4}, not 0: they are {angle:.2}° apart, not 90°", worst[0].0, worst[1].0)
        }
    };
    let d = Diagnostic::error(codes::NOT_ORTHONORMAL, format!("frame `{name}`: n, o, a are not orthonormal: {how}"))
        .with_label(at, "in this frame")
        .with_note(format!("each must be a unit vector at right angles to the others (tolerance {ORTHONORMAL_TOL})"));
    worst.iter().fold(d, |d, (key, s)| d.with_label(*s, format!("`{key}` is here")))
}

/// E0306: a component (`part`, written `literal`) of `key` larger than a
/// unit vector's can be.
pub(super) fn not_unit(frame: &str, key: &str, part: &str, literal: &str, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::NOT_ORTHONORMAL,
        format!("frame `{frame}`: `{key}` {part} = {literal}, which no unit vector has"),
    )
    .with_label(at, "a unit vector's components are within ±1")
    .with_help(format!("give `{key}` as a unit vector, such as [0, 0, -1]"))
}

/// E0307: frame `name`'s n, o, a, left-handed.
pub(super) fn left_handed(name: &str, at: Span, a: Span) -> Diagnostic {
    Diagnostic::error(codes::LEFT_HANDED, format!("frame `{name}`: n, o, a are left-handed: n × o = -a"))
        .with_label(a, "`a` points the wrong way")
        .with_label(at, "in this frame")
        .with_help("negate `a`, or swap `n` and `o`")
}

/// E0308: frame `frame`, in the define at `define`, composed of `name` at
/// `at`, which is no frame; `help` names one it nearly is, if one is.
pub(super) fn define_unknown(frame: &str, name: &str, at: Span, define: Span, help: Option<String>) -> Diagnostic {
    Diagnostic::error(codes::DEFINE_UNKNOWN, format!("frame `{frame}` is defined from `{name}`, which is not a frame"))
        .with_label(at, "no frame of this name")
        .with_label(define, "in this define")
        .with_help_opt(help)
}

/// E0309: frames defined from each other, in the order of the cycle (the
/// first again at the end), each with its define's place, if it has one.
pub(super) fn define_cycle(names: &[&str], defines: &[(&str, Span)]) -> Diagnostic {
    let d = Diagnostic::error(codes::DEFINE_CYCLE, format!("frames are defined in a cycle: {}", names.join(" -> ")));
    let d = defines.iter().fold(d, |d, (name, s)| d.with_label(*s, format!("`{name}` is defined from this")));
    d.with_help("define one of these frames directly (position + rpy, n o a p, or translate)")
}

/// E0309: frame `name` defined from itself, at each of `own`.
pub(super) fn self_cycle(name: &str, own: &[Span]) -> Diagnostic {
    let d = Diagnostic::error(
        codes::DEFINE_CYCLE,
        format!("frame `{name}` is defined from itself, a cycle of one: {name} -> {name}"),
    );
    let d = own.iter().fold(d, |d, s| d.with_label(*s, format!("`{name}` refers to itself here")));
    d.with_help(format!(
        "compose `{name}` of other frames only, or define it directly (position + rpy, n o a p, or translate)"
    ))
}

/// E0310: frame `name` at `again`, first at `first`.
pub(super) fn duplicate_frame(name: &str, again: Span, first: Span) -> Diagnostic {
    Diagnostic::error(codes::DUPLICATE_FRAME, format!("frame `{name}` is defined twice (names ignore case)"))
        .with_label(again, "defined again here")
        .with_label(first, "first defined here")
        .with_help("remove one of them or rename it")
}

/// E0311: frame name `name`, not a program name; `keyword` when it is a
/// keyword of the language.
pub(super) fn bad_frame_name(name: &str, at: Span, keyword: bool) -> Diagnostic {
    let why = if keyword {
        "it is a keyword of the task language"
    } else {
        "a name is letters, digits and `_`, starting with a letter or `_`"
    };
    Diagnostic::error(codes::BAD_FRAME_NAME, format!("frame name `{name}` cannot be used in a program"))
        .with_label(at, why)
        .with_help("rename the frame")
}

/// E0312: frame `name` in form `form` without the keys `missing`;
/// `translate` when only `rpy` is missing from `position` + `rpy`, for
/// which a translation is the likelier meaning.
pub(super) fn incomplete_form(name: &str, at: Span, form: &str, missing: &[&str], translate: bool) -> Diagnostic {
    let help = if translate {
        "add `rpy = [0, 0, 0]`, or write `translate` for a pure translation".to_string()
    } else {
        format!("add {}", missing.iter().map(|m| format!("`{m}`")).collect::<Vec<_>>().join(", "))
    };
    Diagnostic::error(
        codes::INCOMPLETE_FORM,
        format!("frame `{name}` uses the {form} form but lacks {}", missing.join(", ")),
    )
    .with_label(at, format!("missing {}", missing.join(", ")))
    .with_help(help)
}

/// E0313: component `part` of `key` (written `literal`) NaN or infinite;
/// `overflow` when it was written as a number too large for one.
pub(crate) fn not_finite(
    frame: &str,
    key: &str,
    part: &str,
    literal: &str,
    overflow: bool,
    at: Span,
    help: String,
) -> Diagnostic {
    let what = if overflow { "too large for a number (it overflows to infinity)" } else { "not a finite number" };
    Diagnostic::error(codes::WORLD_BOUND, format!("frame `{frame}`: `{key}` {part} is `{literal}`, {what}"))
        .with_label(at, "not a finite number")
        .with_help(help)
}

/// E0313: component `part` of position `key` (written `literal`) beyond
/// the workspace bound.
pub(super) fn position_beyond(frame: &str, key: &str, part: &str, literal: &str, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::WORLD_BOUND,
        format!("frame `{frame}`: `{key}` {part} = {literal} mm is beyond the workspace bound of {}", bound_text()),
    )
    .with_label(at, format!("beyond ±{WORKSPACE_MM} mm"))
    .with_help("positions are in millimetres; no arm reaches 100 m: check the units and the exponent")
}

/// E0313: frame `frame`, composed of `names` at `at`, whose position `t`
/// lies beyond the bound though each frame's is within it.
pub(super) fn define_beyond(frame: &str, names: &[&str], at: Span, t: &Isometry3<f64>) -> Diagnostic {
    Diagnostic::error(
        codes::WORLD_BOUND,
        format!(
            "frame `{frame}` = `{}` lies beyond the workspace bound of {}: its position is {}",
            names.join(" "),
            bound_text(),
            position_text(t)
        ),
    )
    .with_label(at, format!("composes to a position beyond ±{WORKSPACE_MM} mm"))
    .with_help("each frame it composes is within the bound, but their composition is not: check their translations")
}

/// E0305: `key`, which must be `wanted`, with `count` numbers.
pub(super) fn bad_count(key: &str, wanted: &str, count: usize, at: Span) -> Diagnostic {
    Diagnostic::error(codes::BAD_VALUE, format!("`{key}` must be {wanted}, found {count} numbers"))
        .with_label(at, format!("expected {wanted}"))
}

/// E0402: frame `name` halfway between frames `a` and `b`, whose
/// rotations are half a turn apart.
pub(super) fn mid_ambiguous(name: &str, a: &str, b: &str, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::MID_AMBIGUOUS,
        format!("frame `{name}` is halfway between `{a}` and `{b}`, whose rotations are 180° apart"),
    )
    .with_label(at, "no unique halfway rotation")
    .with_help("turn one of the two frames a little, or give the frame directly")
}
