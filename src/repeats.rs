//! Diagnostics at IR ops, once per statement and code: the same problem at
//! the same statement in another pass of a loop is counted, not repeated,
//! and the one shown says how many more there were and in which loop
//! iteration it was first met. The planner's and the cell check's.

use std::collections::HashMap;

use crate::diag::{Code, Diagnostic, Diagnostics};
use crate::lower::ir::{Op, StmtId};

#[derive(Default)]
pub(crate) struct PerStatement {
    /// Per (statement, code): the diagnostic's index and how many times.
    seen: HashMap<(StmtId, &'static Code), (usize, usize)>,
    diags: Vec<Diagnostic>,
    /// Every diagnostic pushed, shown or counted.
    pushed: usize,
}

impl PerStatement {
    /// Whether a diagnostic of `code` is already shown at `op`'s statement.
    pub(crate) fn shown(&self, op: &Op, code: &'static Code) -> bool {
        self.seen.contains_key(&(op.stmt, code))
    }

    /// `d` at `op`: shown, with the loop iterations it is in, or counted.
    pub(crate) fn push(&mut self, op: &Op, mut d: Diagnostic) {
        self.pushed += 1;
        let key = (op.stmt, d.code);
        if let Some((_, count)) = self.seen.get_mut(&key) {
            *count += 1;
            return;
        }
        for l in op.loop_iters() {
            d = d.with_note(format!(
                "in iteration {} of {} of the REPEAT on line {}",
                l.iteration, l.count, l.repeat_line
            ));
        }
        self.seen.insert(key, (self.diags.len(), 1));
        self.diags.push(d);
    }

    /// A diagnostic of the whole program (not at one op).
    pub(crate) fn push_plain(&mut self, d: Diagnostic) {
        self.pushed += 1;
        self.diags.push(d);
    }

    /// How many diagnostics were pushed, shown or counted.
    pub(crate) fn pushed(&self) -> usize {
        self.pushed
    }

    /// Every diagnostic, each repeated one with its count.
    pub(crate) fn finish(mut self) -> Diagnostics {
        for (index, count) in self.seen.values() {
            if *count > 1 {
                self.diags[*index].notes.push(format!(
                    "the same happens {} at this statement; the first is shown",
                    rhino_drive::counted(*count as u64 - 1, "more time")
                ));
            }
        }
        let mut out = Diagnostics::default();
        out.extend(self.diags);
        out
    }
}
