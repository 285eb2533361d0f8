//! What a robot profile is refused for, E0502 to E0512: one constructor
//! per problem, its wording and help here and nowhere else; the checks
//! pass the names, numbers and places they found.

use std::fmt::Display;
use std::ops::RangeInclusive;

use crate::diag::{Diagnostic, codes};
use crate::span::Span;
use rhino_drive::{JOINTS, Motor};

/// E0502: a profile with `count` joints.
pub(super) fn joint_count(count: usize, at: Span) -> Diagnostic {
    Diagnostic::error(codes::PROFILE_JOINTS, format!("the profile has {count} joints; the XR-2 has {JOINTS}"))
        .with_label(at, "expected waist, shoulder, elbow, wrist pitch and wrist roll, in that order")
}

/// E0503: `letter`, no Mark III motor's.
pub(super) fn not_a_letter(letter: &str, at: Span) -> Diagnostic {
    Diagnostic::error(codes::PROFILE_MOTOR, format!("`{letter}` is not a Mark III motor letter"))
        .with_label(at, "expected one letter, A to F")
}

/// E0503: motor `m` named by two joints, at `again` and first at `first`.
pub(super) fn motor_twice(m: Motor, again: Span, first: Span) -> Diagnostic {
    Diagnostic::error(codes::PROFILE_MOTOR, format!("motor {m} drives two joints"))
        .with_label(again, "used again here")
        .with_label(first, "first used here")
}

/// E0503: joint `joint`'s motor `m`, which has no entry.
pub(super) fn motor_missing(joint: &str, m: Motor, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::PROFILE_MOTOR,
        format!("joint `{joint}` is driven by motor {m}, which has no `[motors.{m}]`"),
    )
    .with_label(at, "this motor")
    .with_help(format!("add `[motors.{m}]` with counts_per_deg and coupling"))
}

/// E0503: the entry `[motors.{key}]`, which no joint names.
pub(super) fn motor_unused(key: &str, at: Span) -> Diagnostic {
    Diagnostic::error(codes::PROFILE_MOTOR, format!("`[motors.{key}]` drives no joint"))
        .with_label(at, "no joint names this motor")
        .with_help("remove it, or name it as a joint's `motor`")
}

/// E0503: the gripper's motor, at `at`, a joint's too, at `joint`.
pub(super) fn gripper_motor_shared(at: Span, joint: Span) -> Diagnostic {
    Diagnostic::error(codes::PROFILE_MOTOR, "the gripper's motor also drives a joint")
        .with_label(at, "the gripper's motor")
        .with_label(joint, "the joint's motor")
}

/// E0503: a speed for `letter`, no motor's.
pub(super) fn speed_not_a_motor(letter: &str, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::PROFILE_MOTOR,
        format!("motor_counts_per_second names `{letter}`, which is not a motor A..F"),
    )
    .with_label(at, "not a motor letter")
    .with_help("name the motors by their controller letters: A (gripper) to F (waist)")
}

/// E0504: motor `m`'s coupling row of `entries`.
pub(super) fn coupling_row(m: Motor, entries: usize, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::PROFILE_COUPLING,
        format!("motor {m}'s coupling has {entries} entries; it needs one per joint ({JOINTS})"),
    )
    .with_label(at, "the row of the map from link angles to this motor's angle")
    .with_help("for a motor driven by its own joint only, write 1 in that joint's place and 0 elsewhere")
}

/// E0504: a coupling that cannot be inverted (the profile's check refuses
/// it first; the planner says so should one reach it).
pub(crate) fn coupling_singular() -> Diagnostic {
    Diagnostic::error(codes::PROFILE_COUPLING, "the robot profile's coupling cannot be inverted")
}

/// E0505: `max_counts_per_command` of `chunk`, beyond the controller's
/// `largest` step, `why` that is its largest and `advice` what to write.
pub(super) fn chunk(chunk: i64, largest: impl Display, why: &str, advice: &str, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::PROFILE_CHUNK,
        format!("max_counts_per_command is {chunk}; it must be within 1..={largest}"),
    )
    .with_label(at, "out of range")
    .with_note(why.to_string())
    .with_help(advice.to_string())
}

/// E0506: `what`'s minimum `min` above its maximum `max`.
pub(super) fn min_above_max(what: &str, min: (f64, Span), max: (f64, Span)) -> Diagnostic {
    Diagnostic::error(
        codes::PROFILE_RANGE,
        format!("{what}: the minimum {} is greater than the maximum {}", min.0, max.0),
    )
    .with_label(min.1, "minimum")
    .with_label(max.1, "maximum")
    .with_help("swap them")
}

/// E0506: a limit switch for motor `m`, which the `controller` reports
/// for the motors `ports` only.
pub(super) fn switch_missing(controller: &str, m: Motor, ports: &str, at: Span) -> Diagnostic {
    switch(format!("the {controller} reports no limit switch for motor {m}: only {ports} have one"), at)
}

/// E0506: motor `m`'s limit switch at `counts`, at the reference position
/// or beyond its count limits.
pub(super) fn switch_off_range(m: Motor, counts: impl Display, at: Span) -> Diagnostic {
    switch(
        format!("motor {m}'s switch at {counts} counts must be off the reference position and within its count limits"),
        at,
    )
}

fn switch(problem: String, at: Span) -> Diagnostic {
    Diagnostic::error(codes::PROFILE_RANGE, problem)
        .with_label(at, "this switch position")
        .with_help("remove `switch_counts`, or give the count at which the switch closes")
}

/// E0506: what `rhino_drive::Profile::check` refuses, `what`.
pub(super) fn unsound(what: &str, at: Span) -> Diagnostic {
    Diagnostic::error(codes::PROFILE_RANGE, format!("the robot profile is not sound: {what}"))
        .with_label(at, "in this profile")
}

/// E0507: `what`, written `value`, not positive.
pub(super) fn not_positive(what: &str, value: impl Display, at: Span) -> Diagnostic {
    Diagnostic::error(codes::PROFILE_POSITIVE, format!("{what} must be a positive number, found {value}"))
        .with_label(at, "not positive")
}

/// E0507: a length of the arm's body, `what`, written `value`, not
/// positive.
pub(super) fn not_positive_mm(what: &str, value: f64, at: Span) -> Diagnostic {
    Diagnostic::error(codes::PROFILE_POSITIVE, format!("{what} must be a positive number of mm, not {value}"))
        .with_label(at, "not positive")
}

/// E0507: the gripper's `max_close_counts`, not positive.
pub(super) fn max_close_not_positive(at: Span) -> Diagnostic {
    Diagnostic::error(codes::PROFILE_POSITIVE, "the gripper's max_close_counts must be positive")
        .with_label(at, "not positive")
}

/// E0507: link `link`'s ends not finite.
pub(super) fn link_not_finite(link: &str, at: Span) -> Diagnostic {
    Diagnostic::error(codes::PROFILE_POSITIVE, format!("link `{link}`'s ends must be finite"))
        .with_label(at, "in this link")
}

/// E0507: the line tolerance, `mm`, outside `range`.
pub(super) fn line_tolerance(mm: f64, range: &RangeInclusive<f64>, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::PROFILE_POSITIVE,
        format!("the motion's line_tolerance_mm is {mm}; it must be within {}..={} mm", range.start(), range.end()),
    )
    .with_label(at, "out of range")
    .with_note("how far a MOVES may let the tip stray from its straight line between two samples")
}

/// E0507: the speed of `motor` (the controller's, for all, when `None`),
/// `speed`, outside `range`.
pub(super) fn speed<T: Display>(motor: Option<Motor>, speed: T, range: &RangeInclusive<T>, at: Span) -> Diagnostic {
    let whose = match motor {
        Some(m) => format!("motor {m}'s"),
        None => "the controller's".to_string(),
    };
    Diagnostic::error(
        codes::PROFILE_POSITIVE,
        format!("{whose} counts_per_second is {speed}; it must be within {}..={}", range.start(), range.end()),
    )
    .with_label(at, "out of range")
    .with_note("the player times every move and detects stalls from this speed")
}

/// A controller setting the controller does not have.
pub(super) enum Setting<'a> {
    Kind(&'a str),
    Baud(u32),
    /// The bits, and the controller that uses 7.
    DataBits(u8, &'a str),
    Parity(&'a str),
    StopBits(u8),
}

/// E0508: `setting`, at `at`.
pub(super) fn controller(setting: Setting<'_>, at: Span) -> Diagnostic {
    let (problem, allowed) = match setting {
        Setting::Kind(other) => (format!("controller kind `{other}` is not supported"), "\"mark3\" or \"mark4\""),
        Setting::Baud(baud) => (
            format!("the baud rate {baud} is outside {}..={}", rhino_drive::BAUD.start(), rhino_drive::BAUD.end()),
            "not a serial line's rate",
        ),
        Setting::DataBits(bits, controller) => {
            (format!("{bits} data bits: the {controller} uses 7 (8 is allowed)"), "7 or 8")
        }
        Setting::Parity(other) => (format!("parity `{other}` is not none, even or odd"), "none, even or odd"),
        Setting::StopBits(bits) => (format!("{bits} stop bits: there are 1 or 2"), "1 or 2"),
    };
    Diagnostic::error(codes::PROFILE_CONTROLLER, problem).with_label(at, allowed)
}

/// E0510: `what`'s range, `min` to `max`, without the reference position.
pub(super) fn reference(what: &str, min: (f64, Span), max: (f64, Span)) -> Diagnostic {
    Diagnostic::error(
        codes::PROFILE_REFERENCE,
        format!("{what}: the range {} to {} excludes 0, the reference position", min.0, max.0),
    )
    .with_label(min.1, "minimum")
    .with_label(max.1, "maximum")
    .with_note("every link angle and motor count is 0 at the reference position (RESET goes there)")
}

/// E0511: joint `index` (from 1), `name`, whose alpha must be `alpha`.
pub(super) fn shape(index: usize, name: &str, alpha: f64, at: Span) -> Diagnostic {
    Diagnostic::error(codes::PROFILE_SHAPE, format!("joint {index} (`{name}`) is not of the XR-2's shape"))
        .with_label(at, format!("alpha_deg here must be {alpha}"))
        .with_note("the closed-form IK solves arms with alpha = [-90, 0, 0, -90, 0], a1 = a5 = 0 and d2 = d3 = d4 = 0")
}

/// E0512: link `link` moving with `frame`, none of the arm's `frames`.
pub(super) fn link_frame(link: &str, frame: &str, frames: &[String], at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::PROFILE_LINK_FRAME,
        format!("link `{link}` moves with `{frame}`, which is not a frame of the arm"),
    )
    .with_label(at, "no frame of this name")
    .with_help(format!("the frames are {}", frames.join(", ")))
}

/// E0509: the world file naming profile `key`, at `at`, outside its
/// folder.
pub(crate) fn robot_outside(key: &str, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::UNKNOWN_ROBOT,
        format!("the world file names the robot profile `{key}`, outside the world file's folder"),
    )
    .with_label(at, "an absolute path, or one through `..`")
    .with_help(
        "put the profile in the world file's folder (or below it), pass it with `--robot FILE`, \
             or allow this with `--allow-robot-path`",
    )
}

/// E0509: the world file naming profile `key`, at `at`, which could not be
/// read from `path`: `error`.
pub(crate) fn robot_unreadable(key: &str, error: impl Display, path: &std::path::Path, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::UNKNOWN_ROBOT,
        format!("cannot read the robot profile `{key}` that the world file names: {error}"),
    )
    .with_label(at, format!("looked for `{}`", path.display()))
    .with_help("a profile file is named relative to the world file")
}

/// E0509: the world file asking for robot `key`, at `at`, none of the
/// profiles built in, `builtins`.
pub(crate) fn robot_unknown(key: &str, builtins: &[&str], at: Span) -> Diagnostic {
    Diagnostic::error(codes::UNKNOWN_ROBOT, format!("the world file asks for robot `{key}`, which is not a built-in profile"))
        .with_label(at, format!("built in: {}", builtins.join(", ")))
        .with_help("for a profile of your own, name its file (`robot = \"my_arm.toml\"`, beside the world file) or pass `--robot FILE`")
}

/// W0501: the world file for robot `key`, at `at`, run with the profile
/// `profile` that `--robot` gave.
pub(crate) fn robot_mismatch(key: &str, profile: &str, at: Span) -> Diagnostic {
    Diagnostic::warning(
        codes::ROBOT_MISMATCH,
        format!("the world file is for robot `{key}`, but the profile in use is `{profile}`"),
    )
    .with_label(at, "the world file's robot")
    .with_note("`--robot` takes precedence over the world file")
}
