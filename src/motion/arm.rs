//! How the planner moves the arm: a MOVE's target solved and its samples
//! made, checked against the table, the limits and the executed path
//! between samples.

use rhino_drive::SegmentKind;

use super::diagnostics::{self, Flip};
use super::report::frame_labels;
use super::{Counts, Planner, Segment, State, interp, table, unsolved};
use crate::diag::codes;
use crate::kin::Links;
use crate::lower::ir::Op;
use crate::resolve::Target;

impl Planner<'_> {
    /// Samples of the arm from `state` to `to`, checked against the table:
    /// their counts and fractions.
    pub(super) fn arm_samples(
        &mut self,
        index: usize,
        op: &Op,
        target: Option<&Target>,
        state: &State,
        to: &Links,
    ) -> (Vec<Counts>, Vec<f64>) {
        let samples = interp::arm(self.arm, &self.motors, &state.links, to, &state.counts, self.max_step);
        let (counts, fractions): (Vec<Counts>, Vec<f64>) = samples.into_iter().map(|s| (s.counts, s.fraction)).unzip();
        self.check_executed(index, op, target, &state.counts, &counts);
        (counts, fractions)
    }

    /// The table all along the executed path of the samples `samples` from
    /// `start`, as the controller runs each step's motors (a staircase in
    /// counts, not the line between the samples), and the link ranges over
    /// each step's box of counts.
    pub(super) fn check_executed(
        &mut self,
        index: usize,
        op: &Op,
        target: Option<&Target>,
        start: &Counts,
        samples: &[Counts],
    ) {
        if let Some(dip) = table::lowest(self.arm, &self.path, start, samples) {
            let t = self.time_if_shown(op, codes::BELOW_TABLE, start, &samples[..=dip.sample]);
            let d = frame_labels(target, table::diagnostic(&dip, samples.len(), t, op.span, None));
            self.report(index, op, d, Some(dip.sample));
        }
        self.check_ranges_between(index, op, target, start, samples);
    }

    /// Every link within its range over the box of counts of every step of
    /// `samples` from `start` (E0615 at the first step that leaves it).
    pub(super) fn check_ranges_between(
        &mut self,
        index: usize,
        op: &Op,
        target: Option<&Target>,
        start: &Counts,
        samples: &[Counts],
    ) {
        let mut prev = *start;
        for (k, s) in samples.iter().enumerate() {
            if let Some(e) = self.path.excess(&prev, s) {
                let t = self.time_if_shown(op, codes::EXECUTED_LIMIT, start, &samples[..=k]);
                let d = frame_labels(
                    target,
                    diagnostics::executed_limit(
                        &self.profile.drive.joints[e.joint],
                        e.angle,
                        k,
                        samples.len(),
                        t,
                        op.span,
                    ),
                );
                self.report(index, op, d, Some(k));
                break;
            }
            prev = *s;
        }
    }

    pub(super) fn move_to(&mut self, index: usize, op: &Op, target: &Target, state: State) -> State {
        let sols = match self.arm.ik(&target.transform, &state.links) {
            Ok(s) => s,
            Err(e) => {
                let d = unsolved::diagnostic(e, op.span, &target.transform, self.arm, &state.links);
                let d = frame_labels(Some(target), d);
                self.report(index, op, d, None);
                return state;
            }
        };
        if sols.singular {
            let d = diagnostics::singular(op.span);
            self.report(index, op, d, None);
        }
        let best = match self.arm.nearest(&sols, &state.links) {
            Ok(best) => best,
            Err(refused) => {
                let d = unsolved::limit_error(self.profile, op.span, &refused, sols.as_slice().len() - 1);
                let d = frame_labels(Some(target), d);
                self.report(index, op, d, None);
                return state;
            }
        };
        if let Some(prev) = state.config.filter(|c| *c != best.config()) {
            let flip = match (prev.flipped != best.flipped, best.flipped) {
                (true, true) => Flip::OverShoulder,
                (true, false) => Flip::BackOverShoulder,
                _ if best.elbow_up => Flip::ElbowUp,
                _ => Flip::ElbowDown,
            };
            let stays = sols.as_slice().iter().any(|s| s.config() == prev && self.arm.within_limits(&s.links));
            let d = diagnostics::config_change(flip, stays, op.span);
            self.report(index, op, d, None);
        }
        let (samples, fractions) = self.arm_samples(index, op, Some(target), &state, &best.links);
        let counts = samples.last().copied().unwrap_or(state.counts);
        if !samples.is_empty() {
            let seg = Segment::new(index, SegmentKind::Move, state.links, best.links, samples, fractions, Vec::new());
            self.segments.push(seg);
        }
        State { links: best.links, counts, config: Some(best.config()) }
    }
}
