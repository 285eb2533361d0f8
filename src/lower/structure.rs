//! The static shape of a program: statement numbers, labels, which AGAIN
//! closes which REPEAT, and where every JUMP goes. All of it is checked
//! here, so that running the program (in `run`) cannot go wrong.

use std::collections::HashMap;

use crate::diag::{Diagnostic, Diagnostics, codes};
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
                let help = did_you_mean(&name.text, labels.keys().copied())
                    .unwrap_or_else(|| "put `NAME:` before the statement to jump to".to_string());
                diags.push(
                    Diagnostic::error(
                        codes::UNKNOWN_LABEL,
                        format!("JUMP to `{}`, but no statement has that label", name.text),
                    )
                    .with_label(name.span, "no such label")
                    .with_help(help),
                );
                None
            }),
        };
        let Some(t) = found else { continue };
        // Entering a body other than through its REPEAT would leave the
        // loop's count undefined, so it is refused.
        if let Some(repeat) = s.entered(i, t) {
            diags.push(
                Diagnostic::error(codes::JUMP_INTO_LOOP, "JUMP into the body of a REPEAT from outside it")
                    .with_label(target.span(), "this jumps into the loop")
                    .with_label(program.stmts[repeat].span, "the loop starts here")
                    .with_label(program.stmts[t].span, "the target is inside its body")
                    .with_help("jump to the REPEAT statement itself to run the loop from its start"),
            );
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
        let (msg, here, there) = if numbered {
            ("this statement has no number, but the first one does", "no number", "numbered")
        } else {
            ("this statement is numbered, but the first one is not", "numbered", "not numbered")
        };
        let mut d = Diagnostic::error(codes::MIXED_NUMBERING, msg)
            .with_label(o.number.map_or(o.span, |n| n.span), here)
            .with_label(first.number.map_or(first.span, |n| n.span), format!("the first statement is {there}"))
            .with_help("number every statement or none");
        if odd.len() > 1 {
            d = d.with_note(format!("{} statements in all are {here}", odd.len()));
        }
        diags.push(d);
    }
    let mut prev = None;
    for s in stmts {
        let Some(no) = s.number else { continue };
        if let Some(p) = prev.filter(|p: &crate::syntax::ast::Count| no.value <= p.value) {
            let msg = if no.value == p.value {
                format!("statement number {} is used twice", no.value)
            } else {
                format!("statement number {} comes after {}: numbers must increase", no.value, p.value)
            };
            diags.push(
                Diagnostic::error(codes::NUMBER_ORDER, msg)
                    .with_label(no.span, "not greater than the number before it")
                    .with_label(p.span, "the previous number")
                    .with_help(format!("use a number greater than {}", p.value)),
            );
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
                diags.push(
                    Diagnostic::error(codes::DUPLICATE_LABEL, format!("label `{}` is defined twice", l.text))
                        .with_label(l.span, "defined again here")
                        .with_label(*prev, "first defined here")
                        .with_help("labels ignore case: give each a different name"),
                );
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
                    let mut d = Diagnostic::error(codes::AGAIN_WITHOUT_REPEAT, "AGAIN without a REPEAT to close")
                        .with_label(s.span, "no open REPEAT before this");
                    // The REPEAT the writer probably meant, closed earlier.
                    if let Some(prev) = (0..i).rev().find(|&j| matches!(program.stmts[j].kind, StmtKind::Again)) {
                        d = d.with_label(program.stmts[prev].span, "the last REPEAT was already closed here");
                    }
                    diags.push(d.with_help("remove this AGAIN, or put `REPEAT n` before the statements to repeat"));
                }
            },
            _ => {}
        }
    }
    for r in open {
        let mut d = Diagnostic::error(codes::REPEAT_WITHOUT_AGAIN, "REPEAT without a matching AGAIN")
            .with_label(program.stmts[r].span, "this loop is never closed");
        // An AGAIN after it belongs to a loop nested inside: say so, since
        // that AGAIN is usually the one the writer meant for this loop.
        if let Some(a) = (r + 1..n).rev().find(|&a| partner[a].is_some_and(|p| p > r)) {
            d = d.with_label(program.stmts[a].span, "this AGAIN closes the REPEAT nested inside, not this one");
        }
        diags.push(d.with_help("put AGAIN after the last statement to repeat"));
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
    let help = match (below, above) {
        (Some(b), Some(a)) => format!("the nearest statements are numbered {b} and {a}"),
        (Some(b), None) => format!("the last statement is numbered {b}"),
        (None, Some(a)) => format!("the first statement is numbered {a}"),
        (None, None) => "the program has no statements".to_string(),
    };
    let numbered = program.stmts.first().is_some_and(|s| s.number.is_some());
    let message = if numbered {
        format!("JUMP to statement {wanted}, but no statement is numbered {wanted}")
    } else {
        format!("JUMP to statement {wanted}, but the program's statements are numbered 1 to {}", numbers.len())
    };
    Diagnostic::error(codes::UNKNOWN_LINE, message).with_label(target.span(), "no such statement").with_help(help)
}
