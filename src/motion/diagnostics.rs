//! What the planner reports, E0601 to E0615 and W0601 to W0603 (and the
//! pose checks it repeats, E0403): one constructor per problem, its
//! wording and help here and nowhere else; the planner passes the angles,
//! counts, distances and places it found.

use nalgebra::{Isometry3, Point3};
use rhino_drive::{Joint, Limit, Motor};

use super::line::{SPIN_DEG, SPIN_MM};
use crate::diag::{Diagnostic, codes};
use crate::kin::{Config, ORIENTATION_TOL_DEG};
use crate::span::Span;
use crate::world::diagnostics::position_text;

/// Millimetres to a tenth; past 1e9 (which the world's bound keeps from
/// here) in exponent form, never hundreds of digits.
fn fmt_mm(x: f64) -> String {
    if x.abs() < 1e9 { format!("{x:.1}") } else { format!("{x:.3e}") }
}

/// E0601: the pose `target` of the MOVE at `at`, `by_mm` beyond reach;
/// `nearer` is how far toward the shoulder a pose of its orientation is
/// within reach, and that pose, if one was found.
pub(super) fn out_of_reach(
    by_mm: f64,
    at: Span,
    target: &Isometry3<f64>,
    nearer: Option<(f64, Isometry3<f64>)>,
) -> Diagnostic {
    let d = Diagnostic::error(codes::OUT_OF_REACH, format!("this pose is {} mm out of the arm's reach", fmt_mm(by_mm)))
        .with_label(at, format!("the wrist cannot get there: {} mm too far from the shoulder", fmt_mm(by_mm)))
        .with_note(format!("the pose's position is {}", position_text(target)));
    match nearer {
        Some((shift, t)) => d.with_help(format!(
            "move it {} mm toward the shoulder: {} is within reach with this orientation",
            fmt_mm(shift),
            position_text(&t)
        )),
        None => d.with_help("bring the pose nearer the arm's shoulder"),
    }
}

/// E0403: a pose of numbers that are not finite, which the resolver keeps
/// from the planner; this is for poses given to it some other way.
pub(super) fn pose_not_rigid(at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::POSE_BOUND,
        "this pose is not a rigid transform of finite numbers: the inverse kinematics cannot solve it",
    )
    .with_label(at, "no link angles reach this pose")
}

/// E0602: an orientation `deviation_deg` out of the arm's vertical plane;
/// `nearest` is the nearest the arm takes.
pub(super) fn orientation(deviation_deg: f64, nearest: &Isometry3<f64>, at: Span) -> Diagnostic {
    let a = nearest.rotation * nalgebra::Vector3::z();
    let (r, p, y) = nearest.rotation.euler_angles();
    Diagnostic::error(
        codes::ORIENTATION,
        format!(
            "the five-axis arm cannot take this orientation: the approach vector is {deviation_deg:.2}° out of the arm's vertical plane"
        ),
    )
    .with_label(at, format!("{deviation_deg:.2}° off; the limit is {ORIENTATION_TOL_DEG}°"))
    .with_note(format!(
        "the nearest reachable orientation has approach vector [{:.4}, {:.4}, {:.4}], rpy [{:.2}, {:.2}, {:.2}]",
        a.x,
        a.y,
        a.z,
        r.to_degrees(),
        p.to_degrees(),
        y.to_degrees()
    ))
    .with_help("the gripper can only tilt within the vertical plane through the base axis and the wrist")
}

/// E0603: a MOVE that needs joint `j`'s link at `angle` (radians).
pub(super) fn link_limit(j: &Joint, angle: f64, at: Span) -> Diagnostic {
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
    .with_label(at, format!("{} at {:.1}°", j.name, angle.to_degrees()))
}

/// E0603: a JOG that takes joint `j`'s link to `angle` (radians) from
/// `now_deg`.
pub(crate) fn jog_link_limit(j: &Joint, angle: f64, now_deg: f64, at: Span) -> Diagnostic {
    let room = if angle.to_degrees() > j.max_deg { j.max_deg - now_deg } else { j.min_deg - now_deg };
    Diagnostic::error(
        codes::LINK_LIMIT,
        format!(
            "this JOG takes the {} link to {:.1}°, outside its range {} to {}°",
            j.name,
            angle.to_degrees(),
            j.min_deg,
            j.max_deg
        ),
    )
    .with_label(at, format!("{} at {:.1}°", j.name, angle.to_degrees()))
    .with_note(NOTHING_SENT)
    .with_help(format!("the {} link can turn {room:+.1}° from here ({:.1}°)", j.name, now_deg + 0.0))
}

/// Why a motor's counts are not its joint's angle.
const COUPLED: &str = "the motor's angle combines several links (the profile's coupling)";

/// A jog's limits, and that it was refused before it moved anything.
const NOTHING_SENT: &str = "the limits are the arm's robot profile's; nothing was sent";

/// E0604: a MOVE that needs `motor` at `counts`, outside `limit`.
pub(super) fn motor_limit(motor: Motor, counts: i64, limit: Limit, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::MOTOR_LIMIT,
        format!("this MOVE needs motor {motor} at {counts} counts, outside its range {} to {}", limit.min, limit.max),
    )
    .with_label(at, format!("motor {motor} at {counts} counts"))
    .with_note(COUPLED)
}

/// E0604: a JOG that takes `motor` to `counts`, outside `limit`, from
/// `from` counts.
pub(crate) fn jog_motor_limit(motor: Motor, counts: i64, limit: Limit, from: i64, at: Span) -> Diagnostic {
    let room = if counts > i64::from(limit.max) { i64::from(limit.max) - from } else { i64::from(limit.min) - from };
    Diagnostic::error(
        codes::MOTOR_LIMIT,
        format!("this JOG needs motor {motor} at {counts} counts, outside its range {} to {}", limit.min, limit.max),
    )
    .with_label(at, format!("motor {motor} at {counts} counts"))
    .with_note(NOTHING_SENT)
    .with_help(format!("motor {motor} can go {room:+} counts from here"))
}

/// The notes E0603 and E0604 end with: the refused solution's link angles
/// (`links`, as "waist 10.0°, ..."), and how many others broke a limit.
pub(super) fn with_solutions(d: Diagnostic, links: &str, others: usize) -> Diagnostic {
    let d = d.with_note(format!("link angles of that solution: {links}"));
    if others == 0 {
        return d;
    }
    let (others, verb) = match others {
        1 => ("other solution".to_string(), "breaks"),
        n => (format!("{n} other solutions"), "break"),
    };
    d.with_note(format!("the arm's {others} for this pose {verb} a limit too"))
}

/// Where the arm is deepest below the table during a move.
pub(super) struct Dip<'a> {
    /// How high (negative), in mm.
    pub z: f64,
    /// The sample, of `n`, and `t` seconds into the program's playback.
    pub sample: usize,
    pub n: usize,
    pub t: f64,
    /// The part of the arm that is deepest, and where the tip is then.
    pub what: &'a str,
    pub tip: Point3<f64>,
    /// For a MOVES, how far along its line the sample is.
    pub along_mm: Option<f64>,
}

/// E0605: the arm below the table during the move at `at`.
pub(super) fn below_table(dip: Dip<'_>, at: Span) -> Diagnostic {
    let Dip { z, sample: k, n, t, what, tip, along_mm } = dip;
    let d =
        Diagnostic::error(codes::BELOW_TABLE, format!("the {what} goes {:.1} mm below the table during this move", -z))
            .with_label(at, format!("lowest at sample {} of {n} (t = {t:.2} s): the {what} is at z = {z:.1} mm", k + 1))
            .with_note("the table is the plane z = 0 of the base frame");
    if k + 1 == n {
        return d
            .with_help(format!("the target itself puts the {what} below the table: raise it by {:.1} mm or more", -z));
    }
    if let Some(along) = along_mm {
        return d.with_help(format!(
            "the line passes too low {along:.1} mm along: raise both its ends by {:.1} mm or more",
            -z
        ));
    }
    let lift = -z + 20.0;
    d.with_help(format!(
        "add a MOVE before this one to a pose above the dip, e.g. the tip's position there raised by {lift:.0} mm: [{:.1}, {:.1}, {:.1}] mm",
        tip.x,
        tip.y,
        tip.z + lift
    ))
}

/// E0606: CLOSE `n`, beyond the profile `profile`'s largest, `max`.
pub(super) fn close_too_far(n: u32, max: i64, profile: &str, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::CLOSE_TOO_FAR,
        format!("CLOSE {n} is beyond the gripper's largest close amount, {max} counts"),
    )
    .with_label(at, format!("at most CLOSE {max}"))
    .with_note(format!("the robot profile `{profile}` sets gripper.max_close_counts = {max}"))
}

/// E0607: a cycle, closed by the JUMP at `jump`, whose passes end in
/// another configuration each.
pub(super) fn cycle_unsettled(jump: Span) -> Diagnostic {
    Diagnostic::error(
        codes::CYCLE_UNSETTLED,
        "the cycle's motion does not repeat: each pass ends in another arm configuration",
    )
    .with_label(jump, "the cycle closes here")
    .with_help("give the moves in the cycle poses with one arm configuration each")
}

/// The help of a line that fails part of the way along.
const SPLIT: &str = "split the line with a MOVES to a pose between that avoids it, or reach the target with MOVE";

/// Millimetres to a tenth; a pose too far to be solved at all as "more
/// than" the workspace.
fn line_mm(x: f64) -> String {
    if x.is_finite() { format!("{x:.1}") } else { "more than 100000".to_string() }
}

/// E0608: a line of `length` mm out of reach from `at_mm` along, by up to
/// `worst_mm`.
pub(super) fn line_reach(at_mm: f64, worst_mm: f64, length: f64, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::LINE_REACH,
        format!(
            "this line leaves the arm's reach {at_mm:.1} mm from its start (of {length:.1} mm): up to {} mm out of reach",
            line_mm(worst_mm)
        ),
    )
    .with_label(at, format!("the wrist cannot follow the line past {at_mm:.1} mm"))
    .with_note("both ends are within reach; the straight line between them is not")
    .with_help("go through a pose nearer the shoulder with two MOVES, or use MOVE: its tip curves within reach")
}

/// E0609: a line of `length` mm whose orientations leave the arm's plane
/// from `at_mm` along, by up to `worst_deg` at `worst_at_mm`.
pub(super) fn line_orientation(at_mm: f64, worst_deg: f64, worst_at_mm: f64, length: f64, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::LINE_ORIENTATION,
        format!(
            "the five-axis arm cannot take this line's orientations: {at_mm:.1} mm from its start (of {length:.1} mm) the approach vector leaves the arm's vertical plane, by up to {worst_deg:.2}° at {worst_at_mm:.1} mm"
        ),
    )
    .with_label(at, format!("{worst_deg:.2}° off at worst; the limit is {ORIENTATION_TOL_DEG}°"))
    .with_note("along a MOVES the orientation turns by slerp while the arm's vertical plane turns with the waist")
    .with_help(
        "keep the gripper pointing straight down (or up) along the line, or keep the line in one vertical plane through the base axis",
    )
}

/// E0610: a line of `length` mm that needs joint `j`'s link at `angle`
/// (radians) from `at_mm` along, by up to `worst` degrees.
pub(super) fn line_link_limit(j: &Joint, angle: f64, at_mm: f64, worst: f64, length: f64, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::LINE_LIMIT,
        format!(
            "this line needs the {} link outside its range {} to {}° from {at_mm:.1} mm along (of {length:.1} mm), by up to {worst:.1}°",
            j.name, j.min_deg, j.max_deg
        ),
    )
    .with_label(at, format!("{} at {:.1}° there", j.name, angle.to_degrees()))
    .with_help(SPLIT)
}

/// E0610: a line of `length` mm that needs `motor` at `counts`, outside
/// `limit`, from `at_mm` along, by up to `worst` counts.
#[allow(clippy::too_many_arguments)]
pub(super) fn line_motor_limit(
    motor: Motor,
    counts: i64,
    limit: Limit,
    at_mm: f64,
    worst: f64,
    length: f64,
    at: Span,
) -> Diagnostic {
    Diagnostic::error(
        codes::LINE_LIMIT,
        format!(
            "this line needs motor {motor} outside its range {} to {} from {at_mm:.1} mm along (of {length:.1} mm), by up to {worst:.0} counts",
            limit.min, limit.max
        ),
    )
    .with_label(at, format!("motor {motor} at {counts} counts there"))
    .with_note(COUPLED)
    .with_help(SPLIT)
}

/// The configuration (elbow up, flipped) as messages say it.
fn config_name(Config { elbow_up, flipped }: Config) -> String {
    let elbow = if elbow_up { "elbow up" } else { "elbow down" };
    let facing = if flipped { "reaching back over the shoulder" } else { "facing the wrist" };
    format!("in its configuration ({elbow}, {facing})")
}

/// E0611: a MOVES from a pose that does not solve back to its own links.
pub(super) fn line_no_config(at: Span) -> Diagnostic {
    Diagnostic::error(codes::LINE_CONFIG, "this MOVES starts where the arm has no configuration to hold along a line")
        .with_label(at, "the pose before this line does not solve back to its own link angles")
        .with_help("reach a pose off the base axis with MOVE first, then go on with MOVES")
}

/// E0611: a line of `length` mm that only another configuration than
/// `config` reaches from `at_mm` along.
pub(super) fn line_branch(config: Config, at_mm: f64, length: f64, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::LINE_CONFIG,
        format!(
            "the arm cannot stay {} along this line: from {at_mm:.1} mm along (of {length:.1} mm) only another configuration reaches it",
            config_name(config)
        ),
    )
    .with_label(at, "a MOVES keeps the arm's configuration from start to end")
    .with_help(SPLIT)
}

/// E0611: a line of `length` mm on which joint `j` turns `turn_deg` at
/// once, `at_mm` along.
pub(super) fn line_jump(j: &Joint, turn_deg: f64, at_mm: f64, length: f64, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::LINE_CONFIG,
        format!(
            "the arm's configuration would jump {at_mm:.1} mm along this line (of {length:.1} mm): the {} link turns {turn_deg:.0}° at once",
            j.name
        ),
    )
    .with_label(at, "a MOVES keeps the arm's configuration from start to end")
    .with_help(SPLIT)
}

/// E0611: a line passing `from_axis_mm` from the waist axis, `at_mm`
/// along, where the waist would turn `turn_deg`.
pub(super) fn line_spin(from_axis_mm: f64, turn_deg: f64, at_mm: f64, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::LINE_CONFIG,
        format!(
            "the line passes {from_axis_mm:.1} mm from the waist axis at {at_mm:.0} mm along; the waist would turn {turn_deg:.0}° there"
        ),
    )
    .with_label(at, "the waist would spin on this line")
    .with_note(format!(
        "near the base axis the waist follows the wrist's direction from it: a line within {SPIN_MM} mm of the axis may turn it at most {SPIN_DEG}°"
    ))
    .with_help(format!("move the line at least {SPIN_MM} mm off the base axis, or go around the axis with two MOVES"))
}

/// E0612: a MOVES between orientations half a turn apart.
pub(super) fn line_half_turn(at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::LINE_HALF_TURN,
        "this MOVES turns the gripper half a turn: no unique turn leads from the start's orientation to the target's",
    )
    .with_label(at, "the orientation turns 180° along this line")
    .with_help("add a MOVES to an orientation between the two first")
}

/// E0614: a line of `length` mm that the arm's counts hold no closer than
/// `achievable_mm` from `at_mm` along, where the profile asks `tolerance_mm`.
pub(super) fn line_tolerance(tolerance_mm: f64, at_mm: f64, achievable_mm: f64, length: f64, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::LINE_TOLERANCE,
        format!(
            "this line cannot be held within {tolerance_mm} mm: {at_mm:.1} mm from its start (of {length:.1} mm) the arm's counts come no closer to it than {achievable_mm:.2} mm"
        ),
    )
    .with_label(at, format!("{achievable_mm:.2} mm off the line at best there"))
    .with_note(
        "the tolerance holds on the path the controller executes, at whole motor counts: a count of a motor far from its axis moves the tip that far",
    )
    .with_help(format!(
        "raise [motion] line_tolerance_mm in the robot profile to {:.2} or more, or move the line nearer the base",
        (achievable_mm * 100.0).ceil() / 100.0
    ))
}

/// E0615: joint `j`'s link at `angle` (radians) on the executed step that
/// ends at sample `k` of `n`, `t` seconds into the program's playback.
pub(super) fn executed_limit(j: &Joint, angle: f64, k: usize, n: usize, t: f64, at: Span) -> Diagnostic {
    let deg = angle.to_degrees();
    let (lo, hi) = (j.min_deg, j.max_deg);
    let past = (lo - deg).max(deg - hi);
    Diagnostic::error(
        codes::EXECUTED_LIMIT,
        format!(
            "the {} link may leave its range {lo} to {hi}° during this move, by {past:.1}°, as the controller runs its motors one after another",
            j.name
        ),
    )
    .with_label(at, format!("between samples {k} and {} of {n} (t = {t:.2} s): {} at {deg:.1}°", k + 1, j.name))
    .with_note(
        "each motor runs its own count at its own speed from when its command is through the line, so between two samples each motor may be anywhere between its two counts: a coupled link swings while one motor has stopped and another still runs",
    )
    .with_help("keep the move farther from the link's limit, or split it with a MOVE to a pose between")
}

/// W0601: a pose on the base axis, where any waist angle reaches it.
pub(super) fn singular(at: Span) -> Diagnostic {
    Diagnostic::warning(
        codes::SINGULAR,
        "the wrist is on the base axis here: the waist angle is kept from the previous move",
    )
    .with_label(at, "any waist angle reaches this pose")
}

/// How the arm changes configuration between two moves.
pub(super) enum Flip {
    /// Over its shoulder, to reach back over itself.
    OverShoulder,
    /// Back over its shoulder, to face the wrist.
    BackOverShoulder,
    ElbowUp,
    ElbowDown,
}

/// W0602: a move that changes the arm's configuration, by `flip`;
/// `stays` when a solution in the previous one is within the limits too.
pub(super) fn config_change(flip: Flip, stays: bool, at: Span) -> Diagnostic {
    let what = match flip {
        Flip::OverShoulder => "the arm swings over its shoulder to reach back over itself",
        Flip::BackOverShoulder => "the arm swings back over its shoulder to face the wrist",
        Flip::ElbowUp => "the elbow flips up",
        Flip::ElbowDown => "the elbow flips down",
    };
    let why = if stays {
        "the nearest solution is in another configuration"
    } else {
        "no solution in the previous configuration is within the limits"
    };
    Diagnostic::warning(codes::CONFIG_CHANGE, format!("the arm changes configuration on this move: {what}"))
        .with_label(at, why)
        .with_help("check the path in the simulator: a flip sweeps the arm through a wide arc")
}

/// W0603: a cycle, closed by the JUMP at `jump`, that moves nothing after
/// its first pass.
pub(super) fn idle_cycle(jump: Span) -> Diagnostic {
    Diagnostic::warning(codes::IDLE_CYCLE, "after its first pass this cycle moves nothing: the arm holds still")
        .with_label(jump, "the cycle closes here")
        .with_note("the drive file ends after the first pass, where the arm stays")
}
