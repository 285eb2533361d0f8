//! What the planner says: diagnostics at an op (once per statement and
//! code, with a count of repeats), the world frames they name, and the
//! playback time at which a problem occurs.

use std::sync::Arc;

use super::{Counts, Failure, Planner};
use crate::diag::{Code, Diagnostic};
use crate::lower::ir::Op;
use crate::resolve::Target;

impl Planner<'_> {
    /// The playback time after `samples` from `from` in the op being
    /// planned, for a diagnostic `code` at `op`: 0 when one is already
    /// shown for the statement (a repeat is only counted), so that a loop
    /// full of the same error costs no walk over the segments each time.
    pub(super) fn time_if_shown(&self, op: &Op, code: &'static Code, from: &Counts, samples: &[Counts]) -> f64 {
        if self.shown.shown(op, code) { 0.0 } else { self.time_before() + self.time_of(from, samples) }
    }

    /// The playback time of every segment planned so far (the clock of
    /// `rhino-play --dry-run`).
    pub(super) fn time_before(&self) -> f64 {
        let mut at = None;
        let mut t = 0.0;
        for seg in &self.segments {
            let (from, rest) = match at {
                Some(c) => (c, seg.samples()),
                None => (seg.samples()[0], &seg.samples()[1..]),
            };
            t += self.time_of(&from, rest);
            at = seg.samples().last().copied();
        }
        t
    }

    /// The time `samples` take from counts `from`.
    pub(super) fn time_of(&self, from: &Counts, samples: &[Counts]) -> f64 {
        let c = &self.profile.drive.controller;
        let mut prev = *from;
        samples
            .iter()
            .map(|s| {
                let steps = super::interp::step(&prev, s);
                prev = *s;
                rhino_drive::sample_seconds(&steps, c, c.baud)
            })
            .sum()
    }

    /// Records `d` for op `index` (at sample `sample` of the segment it
    /// plans, for an error found along a move): once per statement and
    /// code, with a count of repeats.
    pub(super) fn report(&mut self, index: usize, op: &Op, d: Diagnostic, sample: Option<usize>) {
        self.reports += 1;
        if d.is_error() {
            // A loop's passes repeat an error word for word, a failure each:
            // they hold one diagnostic, not a copy a pass.
            let diagnostic = match self.failed.get(&(op.stmt, d.code)) {
                Some(last) if **last == d => Arc::clone(last),
                _ => {
                    let new = Arc::new(d.clone());
                    self.failed.insert((op.stmt, d.code), Arc::clone(&new));
                    new
                }
            };
            self.failures.push(Failure { op: index, segment: self.segments.len(), sample, diagnostic });
        }
        self.shown.push(op, d);
    }
}

/// Secondary labels on the world frames behind a MOVE.
pub(super) fn frame_labels(target: Option<&Target>, d: Diagnostic) -> Diagnostic {
    target
        .into_iter()
        .flat_map(|t| &t.frames)
        .fold(d, |d, f| crate::resolve::diagnostics::defined_here(d, &f.name, f.span))
}
