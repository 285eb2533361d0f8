//! The checks of a profile file, each problem a diagnostic into it; what
//! passes them is a [`drive::Profile`] that its own `check` accepts.

use toml::Spanned;

use super::schema::{self, ProfileFile};
use crate::diag::{Diagnostic, Diagnostics, codes};
use crate::span::{FileId, Span};
use rhino_drive::{self as drive, ControllerKind, JOINTS, MOTORS, Motor, Parity};

/// The shape the closed-form inverse kinematics solves (the XR-2's).
const ALPHA: [f64; JOINTS] = [-90.0, 0.0, 0.0, -90.0, 0.0];

fn span<T>(file: FileId, s: &Spanned<T>) -> Span {
    Span::new(file, s.span())
}

/// One of the motors a drive file commands, A..F. G and H drive
/// auxiliary axes (a slide base, a turntable) that no profile describes yet.
fn letter(file: FileId, s: &Spanned<String>, diags: &mut Diagnostics) -> Option<Motor> {
    let mut chars = s.get_ref().chars();
    match (chars.next().and_then(Motor::from_letter), chars.next()) {
        (Some(m), None) if m.index() < MOTORS => Some(m),
        _ => {
            diags.push(
                Diagnostic::error(codes::PROFILE_MOTOR, format!("`{}` is not a Mark III motor letter", s.get_ref()))
                    .with_label(span(file, s), "expected one letter, A to F"),
            );
            None
        }
    }
}

fn range(what: &str, min: (f64, Span), max: (f64, Span), diags: &mut Diagnostics) {
    let (code, message) = if min.0 > max.0 {
        (codes::PROFILE_RANGE, format!("{what}: the minimum {} is greater than the maximum {}", min.0, max.0))
    } else if min.0 > 0.0 || max.0 < 0.0 {
        (
            codes::PROFILE_REFERENCE,
            format!("{what}: the range {} to {} excludes 0, the reference position", min.0, max.0),
        )
    } else {
        return;
    };
    let d = Diagnostic::error(code, message).with_label(min.1, "minimum").with_label(max.1, "maximum");
    diags.push(if code == codes::PROFILE_RANGE {
        d.with_help("swap them")
    } else {
        d.with_note("every link angle and motor count is 0 at the reference position (RESET goes there)")
    });
}

fn positive(file: FileId, what: &str, v: &Spanned<f64>, diags: &mut Diagnostics) {
    if !(v.get_ref().is_finite() && *v.get_ref() > 0.0) {
        diags.push(
            Diagnostic::error(
                codes::PROFILE_POSITIVE,
                format!("{what} must be a positive number, found {}", v.get_ref()),
            )
            .with_label(span(file, v), "not positive"),
        );
    }
}

pub(super) fn check(file: FileId, spec: &ProfileFile, diags: &mut Diagnostics) -> Option<drive::Profile> {
    let joints_spec = spec.joints.get_ref();
    if joints_spec.len() != JOINTS {
        diags.push(
            Diagnostic::error(
                codes::PROFILE_JOINTS,
                format!("the profile has {} joints; the XR-2 has {JOINTS}", joints_spec.len()),
            )
            .with_label(
                span(file, &spec.joints),
                "expected waist, shoulder, elbow, wrist pitch and wrist roll, in that order",
            ),
        );
        return None;
    }
    // An unsupported kind is reported with the controller; the motors are
    // checked meanwhile as the Mark III's.
    let kind = kind_of(spec.controller.get_ref()).unwrap_or(ControllerKind::Mark3);
    let mut joints = Vec::new();
    let mut motors = Vec::new();
    let mut used: Vec<(Motor, Span)> = Vec::new();
    for (i, j) in joints_spec.iter().enumerate() {
        let j = j.get_ref();
        let alpha = *j.alpha_deg.get_ref();
        let flat = |x: f64, must_be_zero: bool| !must_be_zero || x == 0.0;
        let shape_ok =
            (alpha - ALPHA[i]).abs() < 1e-9 && flat(j.a_mm, i == 0 || i == 4) && flat(j.d_mm, (1..=3).contains(&i));
        if !shape_ok {
            diags.push(
                Diagnostic::error(
                    codes::PROFILE_SHAPE,
                    format!("joint {} (`{}`) is not of the XR-2's shape", i + 1, j.name),
                )
                .with_label(span(file, &j.alpha_deg), format!("alpha_deg here must be {}", ALPHA[i]))
                .with_note(
                    "the closed-form IK solves arms with alpha = [-90, 0, 0, -90, 0], a1 = a5 = 0 and d2 = d3 = d4 = 0",
                ),
            );
        }
        range(
            &format!("joint `{}`", j.name),
            (*j.min_deg.get_ref(), span(file, &j.min_deg)),
            (*j.max_deg.get_ref(), span(file, &j.max_deg)),
            diags,
        );
        let Some(m) = letter(file, &j.motor, diags) else { continue };
        if let Some((_, first)) = used.iter().find(|(c, _)| *c == m) {
            diags.push(
                Diagnostic::error(codes::PROFILE_MOTOR, format!("motor {m} drives two joints"))
                    .with_label(span(file, &j.motor), "used again here")
                    .with_label(*first, "first used here"),
            );
        }
        used.push((m, span(file, &j.motor)));
        joints.push(drive::Joint {
            name: j.name.clone(),
            d_mm: j.d_mm,
            a_mm: j.a_mm,
            alpha_deg: alpha,
            offset_deg: j.offset_deg,
            min_deg: *j.min_deg.get_ref(),
            max_deg: *j.max_deg.get_ref(),
        });
        let Some((_, ms)) = spec.motors.get_ref().iter().find(|(k, _)| k.eq_ignore_ascii_case(&m.to_string())) else {
            diags.push(
                Diagnostic::error(
                    codes::PROFILE_MOTOR,
                    format!("joint `{}` is driven by motor {m}, which has no `[motors.{m}]`", j.name),
                )
                .with_label(span(file, &j.motor), "this motor")
                .with_help(format!("add `[motors.{m}]` with counts_per_deg and coupling")),
            );
            continue;
        };
        if let Some(motor) = motor(file, m, ms.get_ref(), kind, diags) {
            motors.push(motor);
        }
    }
    for (k, ms) in spec.motors.get_ref() {
        if !used.iter().any(|(c, _)| c.to_string().eq_ignore_ascii_case(k)) {
            diags.push(
                Diagnostic::error(codes::PROFILE_MOTOR, format!("`[motors.{k}]` drives no joint"))
                    .with_label(span(file, ms), "no joint names this motor")
                    .with_help("remove it, or name it as a joint's `motor`"),
            );
        }
    }
    let g = spec.gripper.get_ref();
    let gripper_motor = letter(file, &g.motor, diags);
    if let Some((_, first)) = gripper_motor.and_then(|gm| used.iter().find(|(c, _)| *c == gm)) {
        diags.push(
            Diagnostic::error(codes::PROFILE_MOTOR, "the gripper's motor also drives a joint")
                .with_label(span(file, &g.motor), "the gripper's motor")
                .with_label(*first, "the joint's motor"),
        );
    }
    if *g.max_close_counts.get_ref() <= 0 {
        diags.push(
            Diagnostic::error(codes::PROFILE_POSITIVE, "the gripper's max_close_counts must be positive")
                .with_label(span(file, &g.max_close_counts), "not positive"),
        );
    }
    let controller = controller(file, spec.controller.get_ref(), diags);
    let tol = &spec.motion.line_tolerance_mm;
    if !super::LINE_TOLERANCE_RANGE.contains(tol.get_ref()) {
        let (lo, hi) = (super::LINE_TOLERANCE_RANGE.start(), super::LINE_TOLERANCE_RANGE.end());
        diags.push(
            Diagnostic::error(
                codes::PROFILE_POSITIVE,
                format!("the motion's line_tolerance_mm is {}; it must be within {lo}..={hi} mm", tol.get_ref()),
            )
            .with_label(span(file, tol), "out of range")
            .with_note("how far a MOVES may let the tip stray from its straight line between two samples"),
        );
    }
    if diags.has_errors() {
        return None;
    }
    let profile = drive::Profile {
        name: spec.name.get_ref().clone(),
        joints: joints.try_into().ok()?,
        motors: motors.try_into().ok()?,
        tool: drive::Tool { translate_mm: spec.tool.translate, rpy_deg: spec.tool.rpy },
        gripper: drive::Gripper {
            motor: gripper_motor?,
            open_counts: *g.open_counts.get_ref(),
            max_close_counts: *g.max_close_counts.get_ref(),
        },
        controller: controller?,
    };
    // What a drive file's reader will refuse, the compiler refuses first.
    if let Err(what) = profile.check() {
        diags.push(
            Diagnostic::error(codes::PROFILE_RANGE, format!("the robot profile is not sound: {what}"))
                .with_label(span(file, &spec.name), "in this profile"),
        );
        return None;
    }
    Some(profile)
}

/// The controller kind a profile names, if it is one supported
/// (`controller` reports one that is not).
fn kind_of(c: &schema::ControllerSpec) -> Option<ControllerKind> {
    match c.kind.get_ref().as_str() {
        "mark3" => Some(ControllerKind::Mark3),
        "mark4" => Some(ControllerKind::Mark4),
        _ => None,
    }
}

/// The ports whose switches a controller reports: `C to H`.
fn switch_ports(protocol: &dyn drive::controller::Protocol) -> String {
    let with: Vec<Motor> = Motor::ALL.into_iter().filter(|&m| protocol.switch_bit(m).is_some()).collect();
    match (with.first(), with.last()) {
        (Some(a), Some(b)) => format!("{a} to {b}"),
        _ => "none".into(),
    }
}

fn motor(
    file: FileId,
    letter: Motor,
    m: &schema::MotorSpec,
    kind: ControllerKind,
    diags: &mut Diagnostics,
) -> Option<drive::JointMotor> {
    let before = diags.0.len();
    positive(file, &format!("motor {letter}'s counts_per_deg"), &m.counts_per_deg, diags);
    if let (Some(lo), Some(hi)) = (&m.min_counts, &m.max_counts) {
        range(
            &format!("motor {letter}"),
            (f64::from(*lo.get_ref()), span(file, lo)),
            (f64::from(*hi.get_ref()), span(file, hi)),
            diags,
        );
    }
    if let Some(sw) = &m.switch_counts {
        let counts = *sw.get_ref();
        let in_range = m.min_counts.as_ref().is_none_or(|lo| counts >= *lo.get_ref())
            && m.max_counts.as_ref().is_none_or(|hi| counts <= *hi.get_ref());
        let protocol = kind.protocol();
        let problem = if protocol.switch_bit(letter).is_none() {
            Some(format!(
                "the {} reports no limit switch for motor {letter}: only {} have one",
                protocol.name(),
                switch_ports(protocol)
            ))
        } else if counts == 0 || !in_range {
            Some(format!(
                "motor {letter}'s switch at {counts} counts must be off the reference position and within its count limits"
            ))
        } else {
            None
        };
        if let Some(msg) = problem {
            diags.push(
                Diagnostic::error(codes::PROFILE_RANGE, msg)
                    .with_label(span(file, sw), "this switch position")
                    .with_help("remove `switch_counts`, or give the count at which the switch closes"),
            );
        }
    }
    let row = m.coupling.get_ref();
    let coupling: Option<[f64; JOINTS]> =
        row.as_slice().try_into().ok().filter(|r: &[f64; JOINTS]| r.iter().all(|x| x.is_finite()));
    if coupling.is_none() {
        diags.push(
            Diagnostic::error(
                codes::PROFILE_COUPLING,
                format!("motor {letter}'s coupling has {} entries; it needs one per joint ({JOINTS})", row.len()),
            )
            .with_label(span(file, &m.coupling), "the row of the map from link angles to this motor's angle")
            .with_help("for a motor driven by its own joint only, write 1 in that joint's place and 0 elsewhere"),
        );
    }
    if diags.0.len() > before {
        return None;
    }
    Some(drive::JointMotor {
        motor: letter,
        counts_per_deg: *m.counts_per_deg.get_ref(),
        min_counts: m.min_counts.as_ref().map(|s| *s.get_ref()),
        max_counts: m.max_counts.as_ref().map(|s| *s.get_ref()),
        coupling: coupling?,
        switch_counts: m.switch_counts.as_ref().map(|s| *s.get_ref()),
    })
}

fn controller(file: FileId, c: &schema::ControllerSpec, diags: &mut Diagnostics) -> Option<drive::Controller> {
    let before = diags.0.len();
    let mut bad = |s: Span, msg: String, label: &str| {
        diags.push(Diagnostic::error(codes::PROFILE_CONTROLLER, msg).with_label(s, label.to_string()));
    };
    let kind = kind_of(c);
    if kind.is_none() {
        let other = c.kind.get_ref();
        bad(span(file, &c.kind), format!("controller kind `{other}` is not supported"), "\"mark3\" or \"mark4\"");
    }
    let protocol = kind.unwrap_or(ControllerKind::Mark3).protocol();
    let baud = *c.baud.get_ref();
    if !drive::BAUD.contains(&baud) {
        bad(
            span(file, &c.baud),
            format!("the baud rate {baud} is outside {}..={}", drive::BAUD.start(), drive::BAUD.end()),
            "not a serial line's rate",
        );
    }
    if !matches!(c.data_bits.get_ref(), 7 | 8) {
        bad(
            span(file, &c.data_bits),
            format!("{} data bits: the {} uses 7 (8 is allowed)", c.data_bits.get_ref(), protocol.name()),
            "7 or 8",
        );
    }
    let parity = match c.parity.get_ref().as_str() {
        "none" => Some(Parity::None),
        "even" => Some(Parity::Even),
        "odd" => Some(Parity::Odd),
        other => {
            bad(span(file, &c.parity), format!("parity `{other}` is not none, even or odd"), "none, even or odd");
            None
        }
    };
    if !matches!(c.stop_bits.get_ref(), 1 | 2) {
        bad(span(file, &c.stop_bits), format!("{} stop bits: there are 1 or 2", c.stop_bits.get_ref()), "1 or 2");
    }
    let chunk = *c.max_counts_per_command.get_ref();
    let largest = protocol.largest_step();
    if !(1..=i64::from(largest)).contains(&chunk) {
        diags.push(
            Diagnostic::error(
                codes::PROFILE_CHUNK,
                format!("max_counts_per_command is {chunk}; it must be within 1..={largest}"),
            )
            .with_label(span(file, &c.max_counts_per_command), "out of range")
            .with_note(protocol.largest_step_why())
            .with_help(protocol.step_advice()),
        );
    }
    let speed = *c.counts_per_second.get_ref();
    if !drive::COUNTS_PER_SECOND.contains(&speed) {
        diags.push(
            Diagnostic::error(
                codes::PROFILE_POSITIVE,
                format!(
                    "the controller's counts_per_second is {speed}; it must be within {}..={}",
                    drive::COUNTS_PER_SECOND.start(),
                    drive::COUNTS_PER_SECOND.end()
                ),
            )
            .with_label(span(file, &c.counts_per_second), "out of range")
            .with_note("the player times every move and detects stalls from this speed"),
        );
    }
    let mut motor_speeds = [speed; drive::MOTORS];
    for (letter, v) in &c.motor_counts_per_second {
        let m = drive::Motor::from_letter(letter.get_ref().chars().next().unwrap_or('?'))
            .filter(|m| m.index() < drive::MOTORS && letter.get_ref().len() == 1);
        let Some(m) = m else {
            diags.push(
                Diagnostic::error(
                    codes::PROFILE_MOTOR,
                    format!("motor_counts_per_second names `{}`, which is not a motor A..F", letter.get_ref()),
                )
                .with_label(span(file, letter), "not a motor letter")
                .with_help("name the motors by their controller letters: A (gripper) to F (waist)"),
            );
            continue;
        };
        let v_ = *v.get_ref();
        if !drive::COUNTS_PER_SECOND.contains(&v_) {
            diags.push(
                Diagnostic::error(
                    codes::PROFILE_POSITIVE,
                    format!(
                        "motor {m}'s counts_per_second is {v_}; it must be within {}..={}",
                        drive::COUNTS_PER_SECOND.start(),
                        drive::COUNTS_PER_SECOND.end()
                    ),
                )
                .with_label(span(file, v), "out of range")
                .with_note("the player times every move and detects stalls from this speed"),
            );
        }
        motor_speeds[m.index()] = v_;
    }
    if diags.0.len() > before {
        return None;
    }
    Some(drive::Controller {
        kind: kind?,
        baud,
        data_bits: *c.data_bits.get_ref(),
        parity: parity?,
        stop_bits: *c.stop_bits.get_ref(),
        max_counts_per_command: u8::try_from(chunk).ok()?,
        counts_per_second: *c.counts_per_second.get_ref(),
        motor_counts_per_second: motor_speeds,
    })
}
