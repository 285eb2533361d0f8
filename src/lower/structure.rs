//! The static shape of a program: statement numbers, labels, which AGAIN
//! closes which REPEAT, and where every JUMP goes. All of it is checked
//! here, so that running the program (in `run`) cannot go wrong.

use std::collections::HashMap;

use super::diagnostics;
use crate::diag::{Diagnostic, Diagnostics};
use crate::suggest::did_you_mean;
use crate::syntax::ast::{Program, StmtKind, Target};

pub(super) struct Structure {
    /// For a REPEAT, its AGAIN; for an AGAIN, its REPEAT.
    pub partner: Vec<Option<usize>>,
    /// For a JUMP, the statement it goes to.
    pub target: Vec<Option<usize>>,
    /// The innermost REPEAT whose body contains each statement (a body runs
    /// from the statement after REPEAT to its AGAIN inclusive); the next
    /// one out is `inner[that REPEAT]`. One entry a statement, however
    /// deep the nesting.
    pub inner: Vec<Option<usize>>,
}

impl Structure {
    /// Does the body of the REPEAT at `repeat` contain statement `i`?
    pub(super) fn body_contains(&self, repeat: usize, i: usize) -> bool {
        self.partner[repeat].is_some_and(|again| repeat < i && i <= again)
    }

    /// The outermost REPEAT whose body contains `t` but not `from`: the
    /// loop a JUMP from `from` to `t` would enter other than through its
    /// REPEAT. Bodies nest, so the walk out from `t` stops at the first
    /// body that also holds `from`.
    fn entered(&self, from: usize, t: usize) -> Option<usize> {
        let mut found = None;
        let mut at = self.inner[t];
        while let Some(r) = at.filter(|&r| !self.body_contains(r, from)) {
            found = Some(r);
            at = self.inner[r];
        }
        found
    }
}

pub(super) fn analyse(program: &Program, diags: &mut Diagnostics) -> Structure {
    let n = program.stmts.len();
    let numbers = numbering(program, diags);
    let labels = labels(program, diags);
    let partner = loops(program, diags);
    let inner = innermost(program, &partner);
    let mut s = Structure { partner, target: vec![None; n], inner };
    for (i, stmt) in program.stmts.iter().enumerate() {
        let StmtKind::Jump(target) = &stmt.kind else { continue };
        let found = match target {
            Target::Number(c) => numbers.iter().position(|&no| no == c.value).or_else(|| {
                diags.push(unknown_line(program, &numbers, c.value, target));
                None
            }),
            Target::Label(name) => labels.get(name.key.as_str()).copied().or_else(|| {
                let nearest = did_you_mean(&name.text, labels.keys().copied());
                diags.push(diagnostics::unknown_label(&name.text, name.span, nearest));
                None
            }),
        };
        let Some(t) = found else { continue };
        // Entering a body other than through its REPEAT would leave the
        // loop's count undefined, so it is refused.
        if let Some(repeat) = s.entered(i, t) {
            diags.push(diagnostics::jump_into_loop(target.span(), program.stmts[repeat].span, program.stmts[t].span));
        }
        s.target[i] = Some(t);
    }
    s
}

/// Each statement's number: as written, or 1, 2, 3… when none is written.
fn numbering(program: &Program, diags: &mut Diagnostics) -> Vec<u32> {
    let stmts = &program.stmts;
    let Some(first) = stmts.first() else { return Vec::new() };
    let numbered = first.number.is_some();
    let odd: Vec<_> = stmts.iter().filter(|s| s.number.is_some() != numbered).collect();
    if let Some(o) = odd.first() {
        let (at, first_at) = (o.number.map_or(o.span, |n| n.span), first.number.map_or(first.span, |n| n.span));
        diags.push(diagnostics::mixed_numbering(numbered, at, first_at, odd.len()));
    }
    let mut prev = None;
    for s in stmts {
        let Some(no) = s.number else { continue };
        if let Some(p) = prev.filter(|p: &crate::syntax::ast::Count| no.value <= p.value) {
            diags.push(diagnostics::number_order(no.value, no.span, p.value, p.span));
        }
        prev = Some(no);
    }
    if numbered {
        stmts.iter().map(|s| s.number.map_or(0, |n| n.value)).collect()
    } else {
        (1..=stmts.len() as u32).collect()
    }
}

fn labels<'p>(program: &'p Program, diags: &mut Diagnostics) -> HashMap<&'p str, usize> {
    let mut map: HashMap<&str, usize> = HashMap::new();
    let mut first_span = HashMap::new();
    for (i, s) in program.stmts.iter().enumerate() {
        for l in &s.labels {
            if let Some(prev) = first_span.get(l.key.as_str()) {
                diags.push(diagnostics::duplicate_label(&l.text, l.span, *prev));
            } else {
                first_span.insert(l.key.as_str(), l.span);
                map.insert(l.key.as_str(), i);
            }
        }
    }
    map
}

/// Which AGAIN closes which REPEAT (each the other's partner).
fn loops(program: &Program, diags: &mut Diagnostics) -> Vec<Option<usize>> {
    let n = program.stmts.len();
    let mut partner = vec![None; n];
    let mut open: Vec<usize> = Vec::new();
    for (i, s) in program.stmts.iter().enumerate() {
        match s.kind {
            StmtKind::Repeat(_) => open.push(i),
            StmtKind::Again => match open.pop() {
                Some(r) => {
                    partner[r] = Some(i);
                    partner[i] = Some(r);
                }
                None => {
                    // The REPEAT the writer probably meant, closed earlier.
                    let closed = (0..i).rev().find(|&j| matches!(program.stmts[j].kind, StmtKind::Again));
                    diags.push(diagnostics::again_without_repeat(s.span, closed.map(|j| program.stmts[j].span)));
                }
            },
            _ => {}
        }
    }
    for r in open {
        // An AGAIN after it belongs to a loop nested inside: say so, since
        // that AGAIN is usually the one the writer meant for this loop.
        let nested = (r + 1..n).rev().find(|&a| partner[a].is_some_and(|p| p > r));
        diags.push(diagnostics::repeat_without_again(program.stmts[r].span, nested.map(|a| program.stmts[a].span)));
    }
    partner
}

/// [`Structure::inner`]: a statement inside an unclosed loop is in no body
/// of that loop at all.
fn innermost(program: &Program, partner: &[Option<usize>]) -> Vec<Option<usize>> {
    let mut inner = vec![None; partner.len()];
    let mut open: Vec<usize> = Vec::new();
    for (i, s) in program.stmts.iter().enumerate() {
        inner[i] = open.last().copied();
        match s.kind {
            StmtKind::Repeat(_) if partner[i].is_some() => open.push(i),
            StmtKind::Again if partner[i].is_some() => {
                open.pop();
            }
            _ => {}
        }
    }
    inner
}

fn unknown_line(program: &Program, numbers: &[u32], wanted: u32, target: &Target) -> Diagnostic {
    let below = numbers.iter().filter(|&&n| n < wanted).max();
    let above = numbers.iter().filter(|&&n| n > wanted).min();
    let numbered = program.stmts.first().is_some_and(|s| s.number.is_some());
    diagnostics::unknown_line(wanted, target.span(), numbered, numbers.len(), below.copied(), above.copied())
}
