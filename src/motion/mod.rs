//! IR to checked motion: every MOVE through the inverse kinematics and the
//! limit checks of the paper's Table 2, then joint-interpolated into
//! samples of motor counts. Entry: [`plan`].

pub mod dump;
pub mod interp;
mod unsolved;

use std::collections::HashMap;

use nalgebra::Isometry3;

use crate::diag::{Diagnostic, Diagnostics, codes};
use crate::kin::{Arm, Links, Solution};
use crate::lower::ir::{End, Ir, Op, OpKind, StmtId};
use crate::robot::{JOINTS, Profile};
use crate::source::SourceMap;
use crate::syntax::ast::PoseExpr;
use crate::world::World;
pub use interp::{Counts, LETTERS, letter_index};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SegmentKind {
    Move,
    Gripper,
    Reset,
}

/// The motion of one executed op that moves something.
#[derive(Clone, Debug)]
pub struct Segment {
    /// The IR op that produced it.
    pub op: usize,
    pub kind: SegmentKind,
    pub start_links: Links,
    pub end_links: Links,
    /// Absolute counts after each sample; the last is the segment's end.
    pub samples: Vec<Counts>,
    /// Per sample, how far along the links are (1.0 from the first gripper
    /// sample on).
    pub fractions: Vec<f64>,
}

impl Segment {
    pub fn end_counts(&self) -> Counts {
        *self.samples.last().expect("a segment has samples")
    }
}

#[derive(Clone, Debug)]
pub struct Motion {
    /// Counts at the start: the reference position, gripper open.
    pub start: Counts,
    pub segments: Vec<Segment>,
    /// For a program that cycles: the segments from this index on repeat
    /// forever, each repetition ending where it began.
    pub cycle_from: Option<usize>,
}

impl Motion {
    pub fn samples(&self) -> usize {
        self.segments.iter().map(|s| s.samples.len()).sum()
    }
}

#[derive(Clone, Copy, PartialEq)]
struct State {
    links: Links,
    counts: Counts,
    config: Option<(bool, bool)>,
}

struct Planner<'a> {
    ir: &'a Ir,
    poses: &'a [Isometry3<f64>],
    world: Option<&'a World>,
    profile: &'a Profile,
    arm: &'a Arm,
    map: &'a SourceMap,
    motors: [usize; JOINTS],
    gripper: usize,
    max_step: i64,
    segments: Vec<Segment>,
    /// One diagnostic per (statement, code); the count of repeats.
    seen: HashMap<(StmtId, &'static str), (usize, usize)>,
    diags: Vec<Diagnostic>,
}

/// How many extra passes over a cycle may pass before its motion repeats.
const CYCLE_PASSES: usize = 4;

pub fn plan(
    ir: &Ir,
    poses: &[Isometry3<f64>],
    world: Option<&World>,
    profile: &Profile,
    arm: &Arm,
    map: &SourceMap,
) -> (Option<Motion>, Diagnostics) {
    let mut start = [0; LETTERS];
    let gripper = letter_index(profile.gripper.motor);
    start[gripper] = profile.gripper.open_counts;
    let mut p = Planner {
        ir,
        poses,
        world,
        profile,
        arm,
        map,
        motors: std::array::from_fn(|i| letter_index(profile.joints[i].motor)),
        gripper,
        max_step: profile.controller.max_counts_per_command,
        segments: Vec::new(),
        seen: HashMap::new(),
        diags: Vec::new(),
    };
    let mut state = State { links: [0.0; JOINTS], counts: start, config: None };
    let mut cycle_from = None;
    match ir.end {
        End::Cycle { to, jump } => {
            let mut entry = (state, 0);
            for (i, op) in ir.ops.iter().enumerate() {
                if i == to {
                    entry = (state, p.segments.len());
                }
                state = p.op(i, op, state);
            }
            for _ in 0..=CYCLE_PASSES {
                if same(&state, &entry.0) {
                    cycle_from = Some(entry.1);
                    break;
                }
                entry = (state, p.segments.len());
                for (i, op) in ir.ops.iter().enumerate().skip(to) {
                    state = p.op(i, op, state);
                }
            }
            if cycle_from.is_none() {
                p.diags.push(
                    Diagnostic::error(
                        codes::CYCLE_UNSETTLED,
                        "the cycle's motion does not repeat: each pass ends in another arm configuration",
                    )
                    .with_label(jump, "the cycle closes here")
                    .with_help("give the moves in the cycle poses with one arm configuration each"),
                );
            }
        }
        _ => {
            for (i, op) in ir.ops.iter().enumerate() {
                state = p.op(i, op, state);
            }
        }
    }
    let mut diags = Diagnostics::default();
    for (_, (index, count)) in p.seen.iter() {
        if *count > 1 {
            p.diags[*index]
                .notes
                .push(format!("the same happens {} more time(s) at this statement; the first is shown", count - 1));
        }
    }
    diags.extend(p.diags);
    if diags.has_errors() {
        return (None, diags);
    }
    (Some(Motion { start, segments: p.segments, cycle_from }), diags)
}

fn same(a: &State, b: &State) -> bool {
    a.counts == b.counts && a.links == b.links
}

impl Planner<'_> {
    fn op(&mut self, index: usize, op: &Op, state: State) -> State {
        match &op.kind {
            OpKind::Move(pid) => self.move_to(index, op, &self.poses[pid.0 as usize].clone(), state),
            OpKind::Open => self.gripper(index, self.profile.gripper.open_counts, state),
            OpKind::Close(n) => {
                let max = self.profile.gripper.max_close_counts;
                if i64::from(*n) > max {
                    let d = Diagnostic::error(
                        codes::CLOSE_TOO_FAR,
                        format!("CLOSE {n} is beyond the gripper's largest close amount, {max} counts"),
                    )
                    .with_label(op.span, format!("at most CLOSE {max}"))
                    .with_note(format!(
                        "the robot profile `{}` sets gripper.max_close_counts = {max}",
                        self.profile.name
                    ));
                    self.report(op, d);
                    return state;
                }
                self.gripper(index, self.profile.gripper.open_counts + i64::from(*n), state)
            }
            OpKind::Reset => {
                let home = [0.0; JOINTS];
                let mut seg = self.arm_segment(index, op, SegmentKind::Reset, &state, &home);
                let after = seg.samples.last().copied().unwrap_or(state.counts);
                for c in interp::single(self.gripper, self.profile.gripper.open_counts, &after, self.max_step) {
                    seg.samples.push(c);
                    seg.fractions.push(1.0);
                }
                let counts = seg.samples.last().copied().unwrap_or(state.counts);
                if !seg.samples.is_empty() {
                    self.segments.push(seg);
                }
                State { links: home, counts, config: None }
            }
        }
    }

    fn gripper(&mut self, index: usize, target: i64, state: State) -> State {
        let samples = interp::single(self.gripper, target, &state.counts, self.max_step);
        let Some(&counts) = samples.last() else { return state };
        self.segments.push(Segment {
            op: index,
            kind: SegmentKind::Gripper,
            start_links: state.links,
            end_links: state.links,
            fractions: vec![1.0; samples.len()],
            samples,
        });
        State { counts, ..state }
    }

    /// Samples of the arm from `state` to `to`, checked against the table.
    fn arm_segment(&mut self, index: usize, op: &Op, kind: SegmentKind, state: &State, to: &Links) -> Segment {
        let samples = interp::arm(self.arm, &self.motors, &state.links, to, &state.counts, self.max_step);
        for (k, s) in samples.iter().enumerate() {
            let points = self.arm.points(&interp::lerp(&state.links, to, s.fraction));
            let low = [("gripper tip", points.tcp), ("wrist", points.wrist), ("elbow", points.elbow)]
                .into_iter()
                .find(|(_, p)| p.z < 0.0);
            if let Some((what, p)) = low {
                let d = Diagnostic::error(
                    codes::BELOW_TABLE,
                    format!("the {what} goes {:.1} mm below the table during this move", -p.z),
                )
                .with_label(
                    op.span,
                    format!("at sample {} of {}, the {what} is at z = {:.1} mm", k + 1, samples.len(), p.z),
                )
                .with_note("the table is the plane z = 0 of the base frame");
                let d = self.frame_labels(op, d);
                self.report(op, d);
                break;
            }
        }
        Segment {
            op: index,
            kind,
            start_links: state.links,
            end_links: *to,
            fractions: samples.iter().map(|s| s.fraction).collect(),
            samples: samples.into_iter().map(|s| s.counts).collect(),
        }
    }

    fn move_to(&mut self, index: usize, op: &Op, target: &Isometry3<f64>, state: State) -> State {
        let sols = match self.arm.ik(target, &state.links) {
            Ok(s) => s,
            Err(e) => {
                let d = unsolved::diagnostic(e, op.span, target);
                let d = self.frame_labels(op, d);
                self.report(op, d);
                return state;
            }
        };
        if sols.singular {
            let d = Diagnostic::warning(
                codes::SINGULAR,
                "the wrist is on the base axis here: the waist angle is kept from the previous move",
            )
            .with_label(op.span, "any waist angle reaches this pose");
            self.report(op, d);
        }
        let Some(best) = self.arm.nearest(&sols, &state.links) else {
            let d = self.limit_error(op, &sols, &state.links);
            self.report(op, d);
            return state;
        };
        if let Some(prev) = state.config.filter(|c| *c != (best.elbow_up, best.flipped)) {
            let what = match (prev.1 != best.flipped, best.flipped) {
                (true, true) => "the arm swings over its shoulder to reach back over itself",
                (true, false) => "the arm swings back over its shoulder to face the wrist",
                _ if best.elbow_up => "the elbow flips up",
                _ => "the elbow flips down",
            };
            let stays = sols.as_slice().iter().any(|s| {
                (s.elbow_up, s.flipped) == prev
                    && self.arm.link_violation(&s.links).is_none()
                    && self.arm.motor_violation(&s.links).is_none()
            });
            let why = if stays {
                "the nearest solution is in another configuration"
            } else {
                "no solution in the previous configuration is within the limits"
            };
            let d = Diagnostic::warning(
                codes::CONFIG_CHANGE,
                format!("the arm changes configuration on this move: {what}"),
            )
            .with_label(op.span, why)
            .with_help("check the path in the simulator: a flip sweeps the arm through a wide arc");
            self.report(op, d);
        }
        let seg = self.arm_segment(index, op, SegmentKind::Move, &state, &best.links);
        let counts = seg.samples.last().copied().unwrap_or(state.counts);
        if !seg.samples.is_empty() {
            self.segments.push(seg);
        }
        State { links: best.links, counts, config: Some((best.elbow_up, best.flipped)) }
    }

    /// Why no solution is within the limits: that of the solution nearest
    /// the previous state, named as the paper does, by link.
    fn limit_error(&self, op: &Op, sols: &crate::kin::Solutions, prev: &Links) -> Diagnostic {
        let nearest: Solution = *sols
            .as_slice()
            .iter()
            .min_by(|x, y| crate::kin::distance2(&x.links, prev).total_cmp(&crate::kin::distance2(&y.links, prev)))
            .expect("ik returned solutions");
        let others = sols.as_slice().len() - 1;
        let d = if let Some((i, angle)) = self.arm.link_violation(&nearest.links) {
            let j = &self.profile.joints[i];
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
            .with_label(op.span, format!("{} at {:.1}°", j.name, angle.to_degrees()))
        } else {
            let (i, counts) =
                self.arm.motor_violation(&nearest.links).expect("a solution outside the limits breaks one");
            let m = &self.profile.motors[i];
            let range = format!(
                "{} to {}",
                m.min_counts.map_or("-inf".into(), |c| c.to_string()),
                m.max_counts.map_or("+inf".into(), |c| c.to_string())
            );
            Diagnostic::error(
                codes::MOTOR_LIMIT,
                format!("this MOVE needs motor {} at {counts} counts, outside its range {range}", m.letter),
            )
            .with_label(op.span, format!("motor {} at {counts} counts", m.letter))
            .with_note("the motor's angle combines several links (the profile's coupling)")
        };
        let d = d.with_note(format!("link angles of that solution: {}", fmt_links(&nearest.links, self.profile)));
        let d = if others > 0 {
            d.with_note(format!("the arm's {others} other solution(s) for this pose break a limit too"))
        } else {
            d
        };
        self.frame_labels(op, d)
    }

    /// Secondary labels on the world frames behind a MOVE, and notes on the
    /// loop iteration it happened in.
    fn frame_labels(&self, op: &Op, mut d: Diagnostic) -> Diagnostic {
        if let (OpKind::Move(pid), Some(world)) = (&op.kind, self.world) {
            let names: Vec<_> = match &self.ir.pose(*pid).expr {
                PoseExpr::Compose(n) => n.iter().collect(),
                PoseExpr::Mid(a, b) => vec![a, b],
            };
            for n in names {
                if let Some(f) = world.get(&n.key) {
                    d = d.with_label(f.span, format!("`{}` is defined here", f.name));
                }
            }
        }
        d
    }

    fn report(&mut self, op: &Op, mut d: Diagnostic) {
        let key = (op.stmt, d.code);
        if let Some((_, count)) = self.seen.get_mut(&key) {
            *count += 1;
            return;
        }
        for l in op.loops.iter() {
            let line = self.map.line_col(l.repeat_span.file, l.repeat_span.start as usize).0;
            d = d.with_note(format!("in iteration {} of {} of the REPEAT on line {line}", l.iteration, l.count));
        }
        self.seen.insert(key, (self.diags.len(), 1));
        self.diags.push(d);
    }
}

pub fn fmt_links(q: &Links, profile: &Profile) -> String {
    let parts: Vec<String> =
        q.iter().zip(&profile.joints).map(|(x, j)| format!("{} {:.1}°", j.name, x.to_degrees())).collect();
    parts.join(", ")
}
