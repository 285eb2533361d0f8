//! The checks that still stand when some MOVE's pose did not resolve (a
//! frame the world lacks): every statement that does not depend on it, as
//! a compiler reports independent errors in one run. Entry:
//! [`check_unresolved`].
//!
//! An unresolved MOVE leaves the arm where nothing says. Until it is known
//! again, the path is not checked (it would be a path the arm does not
//! take); the next resolved MOVE's own target is (reach, orientation,
//! limits), and the arm is taken to be there; a RESET takes it home. A
//! CLOSE's amount and every statement before the first unresolved MOVE are
//! checked as always.

use super::{Counts, Planner, State, plan_with};
use crate::diag::Diagnostics;
use crate::kin::{Arm, Config, Links};
use crate::lower::ir::{Ir, Op, OpKind};
use crate::resolve::Target;
use crate::robot::Profile;
use rhino_drive::JOINTS;

/// The diagnostics of planning `ir` where `targets[k]` is `None` for each
/// pose the world could not resolve (whose errors are the caller's). The
/// motion is not kept: nothing is built from a program with errors.
pub fn check_unresolved(ir: &Ir, targets: &[Option<Target>], profile: &Profile, arm: &Arm) -> Diagnostics {
    let unresolved: Vec<bool> = targets.iter().map(Option::is_none).collect();
    // Never read for an unresolved pose: a stand-in keeps the indices.
    let stand_in = || Target { transform: nalgebra::Isometry3::identity(), frames: Vec::new() };
    let targets: Vec<Target> = targets.iter().map(|t| t.clone().unwrap_or_else(stand_in)).collect();
    plan_with(ir, &targets, &unresolved, profile, arm, true).1
}

impl Planner<'_> {
    /// Whether `op` is planned around an unresolved pose: its own, or
    /// one before it that left the arm where nothing says. Every other op
    /// is planned (and reused) as always.
    pub(super) fn around(&self, op: &Op) -> bool {
        !self.unresolved.is_empty() && (self.lost || op.kind.pose().is_some_and(|p| self.unresolved[p.0 as usize]))
    }

    /// An op for which [`Planner::around`] holds.
    pub(super) fn around_unresolved(&mut self, index: usize, op: &Op, state: State) -> State {
        let pid = op.kind.pose().map(|p| p.0 as usize);
        if let Some(k) = pid
            && self.unresolved[k]
        {
            self.lost = true;
            return state;
        }
        if let Some(k) = pid {
            return self.arrive(index, op, &self.targets[k], state);
        }
        match &op.kind {
            OpKind::Move(_) | OpKind::Moves(_) => state,
            OpKind::Reset => {
                self.lost = false;
                let home = self.at_links(&state, &[0.0; JOINTS], None);
                State { counts: self.with_gripper(&home.counts, self.open), ..home }
            }
            OpKind::Open => State { counts: self.with_gripper(&state.counts, self.open), ..state },
            OpKind::Close(n) => {
                if !self.close_within(index, op, *n) {
                    return state;
                }
                State { counts: self.with_gripper(&state.counts, self.open + i64::from(*n)), ..state }
            }
        }
    }

    /// A MOVE from a pose not known: its target alone, with a MOVE's
    /// diagnostics; the arm is then there.
    fn arrive(&mut self, index: usize, op: &Op, target: &Target, state: State) -> State {
        let sols = match self.arm.ik(&target.transform, &state.links) {
            Ok(s) => s,
            Err(e) => {
                let d = super::unsolved::diagnostic(e, op.span, &target.transform, self.arm, &state.links);
                self.report(index, op, super::frame_labels(Some(target), d), None);
                return state;
            }
        };
        match self.arm.nearest(&sols, &state.links) {
            Ok(best) => {
                self.lost = false;
                self.at_links(&state, &best.links, Some(best.config()))
            }
            Err(refused) => {
                let d = super::unsolved::limit_error(self.profile, op.span, &refused, sols.as_slice().len() - 1);
                self.report(index, op, super::frame_labels(Some(target), d), None);
                state
            }
        }
    }

    /// The arm at `links`, the gripper as in `state`.
    fn at_links(&self, state: &State, links: &Links, config: Option<Config>) -> State {
        let real = self.arm.motor_counts(links);
        let mut counts = state.counts;
        for (j, m) in self.motors.iter().enumerate() {
            counts[m.index()] = real[j].round() as i64;
        }
        State { links: *links, counts, config }
    }

    fn with_gripper(&self, counts: &Counts, to: i64) -> Counts {
        let mut c = *counts;
        c[self.gripper.index()] = to;
        c
    }
}
