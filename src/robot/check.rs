//! The checks of a profile file, each problem a diagnostic into it; what
//! passes them is a [`drive::Profile`] that its own `check` accepts.

use toml::Spanned;

use super::diagnostics::{self, Setting};
use super::schema::{self, ProfileFile};
use crate::diag::Diagnostics;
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
            diags.push(diagnostics::not_a_letter(s.get_ref(), span(file, s)));
            None
        }
    }
}

fn range(what: &str, min: (f64, Span), max: (f64, Span), diags: &mut Diagnostics) {
    if min.0 > max.0 {
        diags.push(diagnostics::min_above_max(what, min, max));
    } else if min.0 > 0.0 || max.0 < 0.0 {
        diags.push(diagnostics::reference(what, min, max));
    }
}

fn positive(file: FileId, what: &str, v: &Spanned<f64>, diags: &mut Diagnostics) {
    if !(v.get_ref().is_finite() && *v.get_ref() > 0.0) {
        diags.push(diagnostics::not_positive(what, v.get_ref(), span(file, v)));
    }
}

pub(super) fn check(file: FileId, spec: &ProfileFile, diags: &mut Diagnostics) -> Option<drive::Profile> {
    let joints_spec = spec.joints.get_ref();
    if joints_spec.len() != JOINTS {
        diags.push(diagnostics::joint_count(joints_spec.len(), span(file, &spec.joints)));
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
            diags.push(diagnostics::shape(i + 1, &j.name, ALPHA[i], span(file, &j.alpha_deg)));
        }
        range(
            &format!("joint `{}`", j.name),
            (*j.min_deg.get_ref(), span(file, &j.min_deg)),
            (*j.max_deg.get_ref(), span(file, &j.max_deg)),
            diags,
        );
        let Some(m) = letter(file, &j.motor, diags) else { continue };
        if let Some((_, first)) = used.iter().find(|(c, _)| *c == m) {
            diags.push(diagnostics::motor_twice(m, span(file, &j.motor), *first));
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
            diags.push(diagnostics::motor_missing(&j.name, m, span(file, &j.motor)));
            continue;
        };
        if let Some(motor) = motor(file, m, ms.get_ref(), kind, diags) {
            motors.push(motor);
        }
    }
    for (k, ms) in spec.motors.get_ref() {
        if !used.iter().any(|(c, _)| c.to_string().eq_ignore_ascii_case(k)) {
            diags.push(diagnostics::motor_unused(k, span(file, ms)));
        }
    }
    let g = spec.gripper.get_ref();
    let gripper_motor = letter(file, &g.motor, diags);
    if let Some((_, first)) = gripper_motor.and_then(|gm| used.iter().find(|(c, _)| *c == gm)) {
        diags.push(diagnostics::gripper_motor_shared(span(file, &g.motor), *first));
    }
    if *g.max_close_counts.get_ref() <= 0 {
        diags.push(diagnostics::max_close_not_positive(span(file, &g.max_close_counts)));
    }
    let controller = controller(file, spec.controller.get_ref(), diags);
    let tol = &spec.motion.line_tolerance_mm;
    if !super::LINE_TOLERANCE_RANGE.contains(tol.get_ref()) {
        diags.push(diagnostics::line_tolerance(*tol.get_ref(), &super::LINE_TOLERANCE_RANGE, span(file, tol)));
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
        diags.push(diagnostics::unsound(&what.to_string(), span(file, &spec.name)));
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
        if protocol.switch_bit(letter).is_none() {
            let ports = switch_ports(protocol);
            diags.push(diagnostics::switch_missing(protocol.name(), letter, &ports, span(file, sw)));
        } else if counts == 0 || !in_range {
            diags.push(diagnostics::switch_off_range(letter, counts, span(file, sw)));
        }
    }
    let row = m.coupling.get_ref();
    let coupling: Option<[f64; JOINTS]> =
        row.as_slice().try_into().ok().filter(|r: &[f64; JOINTS]| r.iter().all(|x| x.is_finite()));
    if coupling.is_none() {
        diags.push(diagnostics::coupling_row(letter, row.len(), span(file, &m.coupling)));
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
    let mut bad = |s: Span, setting: Setting<'_>| diags.push(diagnostics::controller(setting, s));
    let kind = kind_of(c);
    if kind.is_none() {
        let other = c.kind.get_ref();
        bad(span(file, &c.kind), Setting::Kind(other));
    }
    let protocol = kind.unwrap_or(ControllerKind::Mark3).protocol();
    let baud = *c.baud.get_ref();
    if !drive::BAUD.contains(&baud) {
        bad(span(file, &c.baud), Setting::Baud(baud));
    }
    if !matches!(c.data_bits.get_ref(), 7 | 8) {
        bad(span(file, &c.data_bits), Setting::DataBits(*c.data_bits.get_ref(), protocol.name()));
    }
    let parity = match c.parity.get_ref().as_str() {
        "none" => Some(Parity::None),
        "even" => Some(Parity::Even),
        "odd" => Some(Parity::Odd),
        other => {
            bad(span(file, &c.parity), Setting::Parity(other));
            None
        }
    };
    if !matches!(c.stop_bits.get_ref(), 1 | 2) {
        bad(span(file, &c.stop_bits), Setting::StopBits(*c.stop_bits.get_ref()));
    }
    let chunk = *c.max_counts_per_command.get_ref();
    let largest = protocol.largest_step();
    if !(1..=i64::from(largest)).contains(&chunk) {
        diags.push(diagnostics::chunk(
            chunk,
            largest,
            protocol.largest_step_why(),
            protocol.step_advice(),
            span(file, &c.max_counts_per_command),
        ));
    }
    let speed = *c.counts_per_second.get_ref();
    if !drive::COUNTS_PER_SECOND.contains(&speed) {
        diags.push(diagnostics::speed(None, speed, &drive::COUNTS_PER_SECOND, span(file, &c.counts_per_second)));
    }
    let mut motor_speeds = [speed; drive::MOTORS];
    for (letter, v) in &c.motor_counts_per_second {
        let m = drive::Motor::from_letter(letter.get_ref().chars().next().unwrap_or('?'))
            .filter(|m| m.index() < drive::MOTORS && letter.get_ref().len() == 1);
        let Some(m) = m else {
            diags.push(diagnostics::speed_not_a_motor(letter.get_ref(), span(file, letter)));
            continue;
        };
        let v_ = *v.get_ref();
        if !drive::COUNTS_PER_SECOND.contains(&v_) {
            diags.push(diagnostics::speed(Some(m), v_, &drive::COUNTS_PER_SECOND, span(file, v)));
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
