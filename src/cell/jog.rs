//! A jog (the monitor's JOG: the arm moved from where it is by hand)
//! checked as a MOVE is, before a byte is sent: the links' ranges and the
//! motors' counts over every step's whole box of counts, and the work
//! cell (the world's objects and the table) along the path as the
//! controller executes it. The diagnostics point at the typed line.

use crate::diag::{Diagnostic, Diagnostics};
use crate::kin::{Arm, CountsToLinks};
use crate::lower::ir::{End, Ir, Op, OpKind, Pose, PoseId, StmtId};
use crate::motion::diagnostics as motion_diagnostics;
use crate::motion::{Motion, Segment};
use crate::robot::Profile;
use crate::span::Span;
use crate::world::World;
use rhino_drive::{MOTORS, SegmentKind};

/// The samples of a jog from `from` to `to`: the player's joint move in
/// counts (`rhino_drive::joint_move`), no motor more than the profile's
/// largest step in one sample, the last `to` exactly.
pub fn samples(profile: &Profile, from: &[i64; MOTORS], to: &[i64; MOTORS]) -> Vec<[i64; MOTORS]> {
    rhino_drive::joint_move::samples(from, to, profile.drive.controller.max_counts_per_command)
}

/// Every error and warning of the jog through `samples` from `from`, the
/// jog typed at `span`.
pub fn check(
    world: &World,
    profile: &Profile,
    arm: &Arm,
    from: &[i64; MOTORS],
    samples: &[[i64; MOTORS]],
    span: Span,
) -> Diagnostics {
    let mut diags = Diagnostics::default();
    if let Some(d) = limits(profile, arm, from, samples, span) {
        diags.push(d);
        return diags;
    }
    let Some(to_links) = CountsToLinks::new(profile) else { return diags };
    let Some(last) = samples.last() else { return diags };
    let n = samples.len();
    let fractions = (1..=n).map(|k| k as f64 / n as f64).collect();
    let segment = Segment::new(
        0,
        SegmentKind::Move,
        to_links.links(from),
        to_links.links(last),
        samples.to_vec(),
        fractions,
        Vec::new(),
    );
    let motion = Motion { start: *from, segments: vec![segment], cycle_from: None, failures: Vec::new() };
    let ir = Ir {
        ops: vec![Op { kind: OpKind::Move(PoseId(0)), stmt: StmtId(0), span, loops: None }],
        poses: vec![Pose::Compose(Vec::new())],
        end: End::FellOff,
    };
    let (_, cell) = super::check(&ir, &motion, world, profile, arm);
    diags.0.extend(cell.0);
    diags
}

/// The first limit the jog breaks: a motor's counts at a sample, or a
/// link's range at a corner of a step's box of counts (where the motors,
/// commanded one after another, may take it).
fn limits(
    profile: &Profile,
    arm: &Arm,
    from: &[i64; MOTORS],
    samples: &[[i64; MOTORS]],
    span: Span,
) -> Option<Diagnostic> {
    let limits = profile.drive.limits();
    // The counts move on a line: within the limits at its end, within
    // them all along.
    if let Some(s) = samples.last()
        && let Some(m) = (0..MOTORS).find(|&m| !limits[m].contains(s[m]))
    {
        let motor = rhino_drive::Motor::ALL[m];
        return Some(motion_diagnostics::jog_motor_limit(motor, s[m], limits[m], from[m], span));
    }
    let to_links = CountsToLinks::new(profile)?;
    let link_error = |joint: usize, angle: f64| {
        let now = to_links.links(from)[joint].to_degrees();
        motion_diagnostics::jog_link_limit(&profile.drive.joints[joint], angle, now, span)
    };
    // The target first: what the jog asks for, not where on the way it
    // first leaves the range.
    if let Some(s) = samples.last()
        && let Some(crate::kin::Violation::Link { joint, angle }) = arm.violation(&to_links.links(s))
    {
        return Some(link_error(joint, angle));
    }
    let mut prev = *from;
    for s in samples {
        let moving: Vec<usize> = (0..MOTORS).filter(|&m| s[m] != prev[m]).collect();
        for corner in 0..(1u32 << moving.len()) {
            let mut c = prev;
            for (bit, &m) in moving.iter().enumerate() {
                if corner & (1 << bit) != 0 {
                    c[m] = s[m];
                }
            }
            if let Some(crate::kin::Violation::Link { joint, angle }) = arm.violation(&to_links.links(&c)) {
                return Some(link_error(joint, angle));
            }
        }
        prev = *s;
    }
    None
}
