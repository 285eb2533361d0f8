//! Robot profiles: the arm's geometry, limits, motors and controller, from
//! TOML. The XR-2's is built in. Entry: [`load`]; [`builtin`] names the
//! built-in ones.

mod convert;
mod schema;

use nalgebra::Isometry3;
use toml::Spanned;

use crate::diag::{Diagnostic, Diagnostics, codes};
use crate::source::SourceMap;
use crate::span::{FileId, Span};
use rhino_drive::{self as drive, ControllerKind, Parity};
use schema::ProfileFile;

pub const JOINTS: usize = 5;
/// The Mark III's motors that drive the arm and gripper. G and H drive
/// auxiliary axes (a slide base, a turntable) that no profile describes yet.
pub const MOTOR_LETTERS: &str = "ABCDEF";

/// The built-in profiles, by name.
const BUILTIN: &[(&str, &str)] = &[("xr2", include_str!("xr2.toml"))];

pub fn builtin(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| n.eq_ignore_ascii_case(name)).map(|(_, t)| *t)
}

/// A built-in profile, loaded and checked (they are tested to be valid).
pub fn load_builtin(name: &str) -> Option<Profile> {
    let mut map = SourceMap::new();
    let (file, _) = map.add(format!("<built-in {name}>"), builtin(name)?.as_bytes().to_vec());
    load(&map, file).0
}

pub fn builtin_names() -> impl Iterator<Item = &'static str> {
    BUILTIN.iter().map(|(n, _)| *n)
}

#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub name: String,
    pub motor: char,
    pub d_mm: f64,
    pub a_mm: f64,
    pub alpha_deg: f64,
    pub offset_deg: f64,
    pub min_deg: f64,
    pub max_deg: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Motor {
    pub letter: char,
    pub counts_per_deg: f64,
    pub min_counts: Option<i64>,
    pub max_counts: Option<i64>,
    /// Motor angle = coupling · link angles (degrees).
    pub coupling: [f64; JOINTS],
    /// Where its limit switch closes, counts from the reference position.
    pub switch_counts: Option<i64>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Gripper {
    pub motor: char,
    pub open_counts: i64,
    pub max_close_counts: i64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Controller {
    pub kind: ControllerKind,
    pub baud: u32,
    pub data_bits: u8,
    pub parity: Parity,
    pub stop_bits: u8,
    pub max_counts_per_command: i64,
    pub counts_per_second: f64,
}

/// A checked profile. Motors are in joint order: `motors[i]` drives the
/// motor of `joints[i]`.
#[derive(Clone, Debug)]
pub struct Profile {
    pub name: String,
    pub joints: Vec<Joint>,
    pub motors: Vec<Motor>,
    pub tool: Isometry3<f64>,
    /// The tool as the profile gives it (`tool` is made from it).
    pub tool_spec: drive::Tool,
    pub gripper: Gripper,
    pub controller: Controller,
    /// The profile re-serialized: the same for files that differ only in
    /// comments, layout or key order. What `rhino robot show` prints.
    pub canonical: String,
}

/// The shape the closed-form inverse kinematics solves (the XR-2's).
const ALPHA: [f64; JOINTS] = [-90.0, 0.0, 0.0, -90.0, 0.0];

pub fn load(map: &SourceMap, file: FileId) -> (Option<Profile>, Diagnostics) {
    let mut diags = Diagnostics::default();
    let text = &map.get(file).text;
    let spec: ProfileFile = match toml::from_str(text) {
        Ok(spec) => spec,
        Err(e) => {
            let d = Diagnostic::error(
                codes::PROFILE_SCHEMA,
                format!("the robot profile is not valid: {}", e.message().trim()),
            )
            .with_label(Span::new(file, e.span().unwrap_or(0..0)), "here");
            diags.push(d);
            return (None, diags);
        }
    };
    let profile = check(file, &spec, &mut diags);
    if diags.has_errors() {
        return (None, diags);
    }
    (profile, diags)
}

fn span<T>(file: FileId, s: &Spanned<T>) -> Span {
    Span::new(file, s.span())
}

fn letter(file: FileId, s: &Spanned<String>, diags: &mut Diagnostics) -> Option<char> {
    let mut chars = s.get_ref().chars();
    match (chars.next().map(|c| c.to_ascii_uppercase()), chars.next()) {
        (Some(c), None) if MOTOR_LETTERS.contains(c) => Some(c),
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
    if min.0 > max.0 {
        diags.push(
            Diagnostic::error(
                codes::PROFILE_RANGE,
                format!("{what}: the minimum {} is greater than the maximum {}", min.0, max.0),
            )
            .with_label(min.1, "minimum")
            .with_label(max.1, "maximum")
            .with_help("swap them"),
        );
    } else if min.0 > 0.0 || max.0 < 0.0 {
        diags.push(
            Diagnostic::error(
                codes::PROFILE_REFERENCE,
                format!("{what}: the range {} to {} excludes 0, the reference position", min.0, max.0),
            )
            .with_label(min.1, "minimum")
            .with_label(max.1, "maximum")
            .with_note("every link angle and motor count is 0 at the reference position (RESET goes there)"),
        );
    }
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

fn check(file: FileId, spec: &ProfileFile, diags: &mut Diagnostics) -> Option<Profile> {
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
    let mut joints = Vec::new();
    let mut motors = Vec::new();
    let mut used: Vec<(char, Span)> = Vec::new();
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
        joints.push(Joint {
            name: j.name.clone(),
            motor: m,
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
        if let Some(motor) = motor(file, m, ms.get_ref(), diags) {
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
    let tool_spec = drive::Tool { translate_mm: spec.tool.translate, rpy_deg: spec.tool.rpy };
    if diags.has_errors() {
        return None;
    }
    let mut profile = Profile {
        name: spec.name.get_ref().clone(),
        joints,
        motors,
        tool: convert::tool(&tool_spec),
        tool_spec,
        gripper: Gripper {
            motor: gripper_motor?,
            open_counts: *g.open_counts.get_ref(),
            max_close_counts: *g.max_close_counts.get_ref(),
        },
        controller: controller?,
        canonical: String::new(),
    };
    // What a drive file's reader will refuse, the compiler refuses first.
    if let Err(what) = profile.to_drive().check() {
        diags.push(
            Diagnostic::error(codes::PROFILE_RANGE, format!("the robot profile is not sound: {what}"))
                .with_label(span(file, &spec.name), "in this profile"),
        );
        return None;
    }
    profile.canonical = convert::canonical(&profile);
    Some(profile)
}

fn motor(file: FileId, letter: char, m: &schema::MotorSpec, diags: &mut Diagnostics) -> Option<Motor> {
    let before = diags.0.len();
    positive(file, &format!("motor {letter}'s counts_per_deg"), &m.counts_per_deg, diags);
    if let (Some(lo), Some(hi)) = (&m.min_counts, &m.max_counts) {
        range(
            &format!("motor {letter}"),
            (*lo.get_ref() as f64, span(file, lo)),
            (*hi.get_ref() as f64, span(file, hi)),
            diags,
        );
    }
    if let Some(sw) = &m.switch_counts {
        let counts = *sw.get_ref();
        let in_range = m.min_counts.as_ref().is_none_or(|lo| counts >= *lo.get_ref())
            && m.max_counts.as_ref().is_none_or(|hi| counts <= *hi.get_ref());
        // The controller section is read later; the one supported kind is
        // the Mark III (the drive form's check covers any other).
        let protocol = ControllerKind::Mark3.protocol();
        let reported = drive::Motor::from_letter(letter).and_then(|m| protocol.switch_bit(m)).is_some();
        let problem = if !reported {
            Some(format!("the Mark III reports no limit switch for motor {letter}: only C to H have one"))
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
    if row.len() != JOINTS || row.iter().any(|x| !x.is_finite()) {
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
    let mut coupling = [0.0; JOINTS];
    coupling.copy_from_slice(row);
    Some(Motor {
        letter,
        counts_per_deg: *m.counts_per_deg.get_ref(),
        min_counts: m.min_counts.as_ref().map(|s| *s.get_ref()),
        max_counts: m.max_counts.as_ref().map(|s| *s.get_ref()),
        coupling,
        switch_counts: m.switch_counts.as_ref().map(|s| *s.get_ref()),
    })
}

fn controller(file: FileId, c: &schema::ControllerSpec, diags: &mut Diagnostics) -> Option<Controller> {
    let before = diags.0.len();
    let mut bad = |s: Span, msg: String, label: &str| {
        diags.push(Diagnostic::error(codes::PROFILE_CONTROLLER, msg).with_label(s, label.to_string()));
    };
    let kind = match c.kind.get_ref().as_str() {
        "mark3" => Some(ControllerKind::Mark3),
        other => {
            bad(span(file, &c.kind), format!("controller kind `{other}` is not supported"), "only \"mark3\" is");
            None
        }
    };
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
            format!("{} data bits: the Mark III uses 7 (8 is allowed)", c.data_bits.get_ref()),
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
    if !(1..=95).contains(&chunk) {
        diags.push(
            Diagnostic::error(
                codes::PROFILE_CHUNK,
                format!("max_counts_per_command is {chunk}; it must be within 1..=95"),
            )
            .with_label(span(file, &c.max_counts_per_command), "out of range")
            .with_note(
                "the controller answers a query with one printable byte, remaining counts + 32: at most 95 counts",
            )
            .with_help("the drivers known to work use 5 to 50"),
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
    if diags.0.len() > before {
        return None;
    }
    Some(Controller {
        kind: kind?,
        baud,
        data_bits: *c.data_bits.get_ref(),
        parity: parity?,
        stop_bits: *c.stop_bits.get_ref(),
        max_counts_per_command: chunk,
        counts_per_second: *c.counts_per_second.get_ref(),
    })
}
