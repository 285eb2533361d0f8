//! MOVES in the planner: the target checked as a MOVE's is, then the line
//! ([`super::line`]) planned from the current state in its configuration,
//! its steps checked against the table as executed, and each way
//! a line can fail told with where along it and by how much.

use rhino_drive::SegmentKind;

use super::line::{self, Fault, Line, SPIN_DEG, SPIN_MM};
use super::{Planner, Segment, State, frame_labels, table, unsolved};
use crate::diag::{Diagnostic, codes};
use crate::kin::{Config, Links, ORIENTATION_TOL_DEG, Violation};
use crate::lower::ir::Op;
use crate::resolve::Target;
use crate::span::Span;

impl Planner<'_> {
    pub(super) fn moves_to(&mut self, index: usize, op: &Op, target: &Target, state: State) -> State {
        // The target itself, with a MOVE's diagnostics (and their helps).
        let sols = match self.arm.ik(&target.transform, &state.links) {
            Ok(s) => s,
            Err(e) => {
                let d = unsolved::diagnostic(e, op.span, &target.transform, self.arm, &state.links);
                self.report(index, op, frame_labels(Some(target), d), None);
                return state;
            }
        };
        if let Err(refused) = self.arm.nearest(&sols, &state.links) {
            let d = unsolved::limit_error(self.profile, op.span, &refused, sols.as_slice().len() - 1);
            self.report(index, op, frame_labels(Some(target), d), None);
            return state;
        }
        let from = self.arm.fk(&state.links);
        let Some(line) = Line::new(&from, &target.transform) else {
            let d = Diagnostic::error(
                codes::LINE_HALF_TURN,
                "this MOVES turns the gripper half a turn: no unique turn leads from the start's orientation to the target's",
            )
            .with_label(op.span, "the orientation turns 180° along this line")
            .with_help("add a MOVES to an orientation between the two first");
            self.report(index, op, frame_labels(Some(target), d), None);
            return state;
        };
        let Some(config) = state.config.or_else(|| self.config_of(&state.links)) else {
            // Never skipped in silence: the arm would not be where the
            // program says.
            let d = Diagnostic::error(
                codes::LINE_CONFIG,
                "this MOVES starts where the arm has no configuration to hold along a line",
            )
            .with_label(op.span, "the pose before this line does not solve back to its own link angles")
            .with_help("reach a pose off the base axis with MOVE first, then go on with MOVES");
            self.report(index, op, frame_labels(Some(target), d), None);
            return state;
        };
        let setup = line::Setup {
            arm: self.arm,
            motors: &self.motors,
            max_step: self.max_step,
            tolerance_mm: self.profile.line_tolerance_mm,
            path: &self.path,
            start: state.counts,
        };
        let planned = match line::plan(&setup, &line, &state.links, config) {
            Ok(p) => p,
            Err(fault) => {
                let d = self.fault_diagnostic(&fault, &line, op.span, config);
                self.report(index, op, frame_labels(Some(target), d), None);
                return state;
            }
        };
        let Some(&end) = planned.links.last() else {
            return State { config: Some(config), ..state };
        };
        // The table all along every step as executed, the link ranges over
        // each step's box.
        let n = planned.counts.len();
        if let Some(dip) = table::lowest(self.arm, &self.path, &state.counts, &planned.counts) {
            let t = self.time_if_shown(op, codes::BELOW_TABLE, &state.counts, &planned.counts[..=dip.sample]);
            let mut d = table::diagnostic(&dip, n, t, op.span);
            if dip.sample + 1 < n {
                let along = line.mm(planned.fractions[dip.sample]);
                d.help = Some(format!(
                    "the line passes too low {along:.1} mm along: raise both its ends by {:.1} mm or more",
                    -dip.z
                ));
            }
            self.report(index, op, frame_labels(Some(target), d), Some(dip.sample));
        }
        self.check_ranges_between(index, op, Some(target), &state.counts, &planned.counts);
        let counts = *planned.counts.last().expect("as many counts as links");
        let (samples, fractions, links) = (planned.counts, planned.fractions, planned.links);
        let seg = Segment::new(index, SegmentKind::Moves, state.links, end, samples, fractions, links);
        self.segments.push(seg);
        State { links: end, counts, config: Some(config) }
    }

    /// The configuration (elbow up, flipped) link angles `q` are in.
    fn config_of(&self, q: &Links) -> Option<Config> {
        let sols = self.arm.ik(&self.arm.fk(q), q).ok()?;
        let near = |s: &&crate::kin::Solution| crate::kin::ik_distance2(&s.links, q);
        sols.as_slice().iter().min_by(|a, b| near(a).total_cmp(&near(b))).map(|s| s.config())
    }

    fn fault_diagnostic(&self, fault: &Fault, line: &Line, span: Span, config: Config) -> Diagnostic {
        let of = format!("of {:.1} mm", line.length);
        let joints = &self.profile.drive.joints;
        let split = "split the line with a MOVES to a pose between that avoids it, or reach the target with MOVE";
        match *fault {
            Fault::Reach { at_mm, worst_mm } => Diagnostic::error(
                codes::LINE_REACH,
                format!(
                    "this line leaves the arm's reach {at_mm:.1} mm from its start ({of}): up to {} mm out of reach",
                    mm(worst_mm)
                ),
            )
            .with_label(span, format!("the wrist cannot follow the line past {at_mm:.1} mm"))
            .with_note("both ends are within reach; the straight line between them is not")
            .with_help("go through a pose nearer the shoulder with two MOVES, or use MOVE: its tip curves within reach"),
            Fault::Orientation { at_mm, worst_deg, worst_at_mm } => Diagnostic::error(
                codes::LINE_ORIENTATION,
                format!(
                    "the five-axis arm cannot take this line's orientations: {at_mm:.1} mm from its start ({of}) the approach vector leaves the arm's vertical plane, by up to {worst_deg:.2}° at {worst_at_mm:.1} mm"
                ),
            )
            .with_label(span, format!("{worst_deg:.2}° off at worst; the limit is {ORIENTATION_TOL_DEG}°"))
            .with_note("along a MOVES the orientation turns by slerp while the arm's vertical plane turns with the waist")
            .with_help(
                "keep the gripper pointing straight down (or up) along the line, or keep the line in one vertical plane through the base axis",
            ),
            Fault::Limit { at_mm, violation: Violation::Link { joint, angle }, worst } => {
                let j = &joints[joint];
                Diagnostic::error(
                    codes::LINE_LIMIT,
                    format!(
                        "this line needs the {} link outside its range {} to {}° from {at_mm:.1} mm along ({of}), by up to {worst:.1}°",
                        j.name, j.min_deg, j.max_deg
                    ),
                )
                .with_label(span, format!("{} at {:.1}° there", j.name, angle.to_degrees()))
                .with_help(split)
            }
            Fault::Limit { at_mm, violation: Violation::Motor { motor, counts, limit, .. }, worst } => {
                Diagnostic::error(
                    codes::LINE_LIMIT,
                    format!(
                        "this line needs motor {motor} outside its range {} to {} from {at_mm:.1} mm along ({of}), by up to {worst:.0} counts",
                        limit.min, limit.max
                    ),
                )
                .with_label(span, format!("motor {motor} at {counts} counts there"))
                .with_note("the motor's angle combines several links (the profile's coupling)")
                .with_help(split)
            }
            Fault::Branch { at_mm } => Diagnostic::error(
                codes::LINE_CONFIG,
                format!(
                    "the arm cannot stay {} along this line: from {at_mm:.1} mm along ({of}) only another configuration reaches it",
                    config_name(config)
                ),
            )
            .with_label(span, "a MOVES keeps the arm's configuration from start to end")
            .with_help(split),
            Fault::Jump { at_mm, joint, turn_deg } => Diagnostic::error(
                codes::LINE_CONFIG,
                format!(
                    "the arm's configuration would jump {at_mm:.1} mm along this line ({of}): the {} link turns {turn_deg:.0}° at once",
                    joints[joint].name
                ),
            )
            .with_label(span, "a MOVES keeps the arm's configuration from start to end")
            .with_help(split),
            Fault::Tolerance { at_mm, achievable_mm } => Diagnostic::error(
                codes::LINE_TOLERANCE,
                format!(
                    "this line cannot be held within {} mm: {at_mm:.1} mm from its start ({of}) the arm's counts come no closer to it than {achievable_mm:.2} mm",
                    self.profile.line_tolerance_mm
                ),
            )
            .with_label(span, format!("{achievable_mm:.2} mm off the line at best there"))
            .with_note(
                "the tolerance holds on the path the controller executes, at whole motor counts: a count of a motor far from its axis moves the tip that far",
            )
            .with_help(format!(
                "raise [motion] line_tolerance_mm in the robot profile to {:.2} or more, or move the line nearer the base",
                (achievable_mm * 100.0).ceil() / 100.0
            )),
            Fault::Spin { at_mm, from_axis_mm, turn_deg } => Diagnostic::error(
                codes::LINE_CONFIG,
                format!(
                    "the line passes {from_axis_mm:.1} mm from the waist axis at {at_mm:.0} mm along; the waist would turn {turn_deg:.0}° there"
                ),
            )
            .with_label(span, "the waist would spin on this line")
            .with_note(format!(
                "near the base axis the waist follows the wrist's direction from it: a line within {SPIN_MM} mm of the axis may turn it at most {SPIN_DEG}°"
            ))
            .with_help(format!(
                "move the line at least {SPIN_MM} mm off the base axis, or go around the axis with two MOVES"
            )),
        }
    }
}

fn config_name(Config { elbow_up, flipped }: Config) -> String {
    let elbow = if elbow_up { "elbow up" } else { "elbow down" };
    let facing = if flipped { "reaching back over the shoulder" } else { "facing the wrist" };
    format!("in its configuration ({elbow}, {facing})")
}

/// Millimetres to a tenth; a pose too far to be solved at all as "more
/// than" the workspace.
fn mm(x: f64) -> String {
    if x.is_finite() { format!("{x:.1}") } else { "more than 100000".to_string() }
}
