//! MOVES in the planner: the target checked as a MOVE's is, then the line
//! ([`super::line`]) planned from the current state in its configuration,
//! its steps checked against the table as executed, and each way
//! a line can fail told with where along it and by how much.

use rhino_drive::SegmentKind;

use super::line::{self, Fault, Line};
use super::{Planner, Segment, State, diagnostics, frame_labels, table, unsolved};
use crate::diag::{Diagnostic, codes};
use crate::kin::{Config, Links, Violation};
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
            let d = diagnostics::line_half_turn(op.span);
            self.report(index, op, frame_labels(Some(target), d), None);
            return state;
        };
        let Some(config) = state.config.or_else(|| self.config_of(&state.links)) else {
            // Never skipped in silence: the arm would not be where the
            // program says.
            let d = diagnostics::line_no_config(op.span);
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
            let along = line.mm(planned.fractions[dip.sample]);
            let d = table::diagnostic(&dip, n, t, op.span, Some(along));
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
        let length = line.length;
        let joints = &self.profile.drive.joints;
        match *fault {
            Fault::Reach { at_mm, worst_mm } => diagnostics::line_reach(at_mm, worst_mm, length, span),
            Fault::Orientation { at_mm, worst_deg, worst_at_mm } => {
                diagnostics::line_orientation(at_mm, worst_deg, worst_at_mm, length, span)
            }
            Fault::Limit { at_mm, violation: Violation::Link { joint, angle }, worst } => {
                diagnostics::line_link_limit(&joints[joint], angle, at_mm, worst, length, span)
            }
            Fault::Limit { at_mm, violation: Violation::Motor { motor, counts, limit, .. }, worst } => {
                diagnostics::line_motor_limit(motor, counts, limit, at_mm, worst, length, span)
            }
            Fault::Branch { at_mm } => diagnostics::line_branch(config, at_mm, length, span),
            Fault::Jump { at_mm, joint, turn_deg } => {
                diagnostics::line_jump(&joints[joint], turn_deg, at_mm, length, span)
            }
            Fault::Tolerance { at_mm, achievable_mm } => {
                diagnostics::line_tolerance(self.profile.line_tolerance_mm, at_mm, achievable_mm, length, span)
            }
            Fault::Spin { at_mm, from_axis_mm, turn_deg } => {
                diagnostics::line_spin(from_axis_mm, turn_deg, at_mm, span)
            }
        }
    }
}
