//! What lowering reports, E02xx and W02xx: one constructor per problem,
//! its wording and help here and nowhere else; the checks pass the
//! statements and numbers they found.

use crate::diag::{Diagnostic, codes};
use crate::span::Span;

/// E0201: statement `odd` is numbered otherwise than the first, as
/// `count` statements in all are; `numbered` is whether the first is.
pub(super) fn mixed_numbering(numbered: bool, odd: Span, first: Span, count: usize) -> Diagnostic {
    let (msg, here, there) = if numbered {
        ("this statement has no number, but the first one does", "no number", "numbered")
    } else {
        ("this statement is numbered, but the first one is not", "numbered", "not numbered")
    };
    let d = Diagnostic::error(codes::MIXED_NUMBERING, msg)
        .with_label(odd, here)
        .with_label(first, format!("the first statement is {there}"))
        .with_help("number every statement or none");
    if count > 1 { d.with_note(format!("{count} statements in all are {here}")) } else { d }
}

/// E0202: number `no` after `prev`, which is not less.
pub(super) fn number_order(no: u32, at: Span, prev: u32, prev_at: Span) -> Diagnostic {
    let msg = if no == prev {
        format!("statement number {no} is used twice")
    } else {
        format!("statement number {no} comes after {prev}: numbers must increase")
    };
    Diagnostic::error(codes::NUMBER_ORDER, msg)
        .with_label(at, "not greater than the number before it")
        .with_label(prev_at, "the previous number")
        .with_help(format!("use a number greater than {prev}"))
}

/// E0203: label `label` defined at `again`, and first at `first`.
pub(super) fn duplicate_label(label: &str, again: Span, first: Span) -> Diagnostic {
    Diagnostic::error(codes::DUPLICATE_LABEL, format!("label `{label}` is defined twice"))
        .with_label(again, "defined again here")
        .with_label(first, "first defined here")
        .with_help("labels ignore case: give each a different name")
}

/// E0204: an AGAIN with no REPEAT open; `closed` is the AGAIN before it,
/// which closed the REPEAT the writer probably meant.
pub(super) fn again_without_repeat(at: Span, closed: Option<Span>) -> Diagnostic {
    let d = Diagnostic::error(codes::AGAIN_WITHOUT_REPEAT, "AGAIN without a REPEAT to close")
        .with_label(at, "no open REPEAT before this");
    let d = match closed {
        Some(s) => d.with_label(s, "the last REPEAT was already closed here"),
        None => d,
    };
    d.with_help("remove this AGAIN, or put `REPEAT n` before the statements to repeat")
}

/// E0205: a REPEAT never closed; `nested` is an AGAIN after it that closes
/// a loop nested inside, usually the one the writer meant for this loop.
pub(super) fn repeat_without_again(at: Span, nested: Option<Span>) -> Diagnostic {
    let d = Diagnostic::error(codes::REPEAT_WITHOUT_AGAIN, "REPEAT without a matching AGAIN")
        .with_label(at, "this loop is never closed");
    let d = match nested {
        Some(s) => d.with_label(s, "this AGAIN closes the REPEAT nested inside, not this one"),
        None => d,
    };
    d.with_help("put AGAIN after the last statement to repeat")
}

/// E0206: a JUMP to statement `wanted` of a program whose `count`
/// statements are `numbered` (or counted 1, 2, 3…); `below` and `above`
/// are the nearest numbers there are.
pub(super) fn unknown_line(
    wanted: u32,
    at: Span,
    numbered: bool,
    count: usize,
    below: Option<u32>,
    above: Option<u32>,
) -> Diagnostic {
    let help = match (below, above) {
        (Some(b), Some(a)) => format!("the nearest statements are numbered {b} and {a}"),
        (Some(b), None) => format!("the last statement is numbered {b}"),
        (None, Some(a)) => format!("the first statement is numbered {a}"),
        (None, None) => "the program has no statements".to_string(),
    };
    let message = if numbered {
        format!("JUMP to statement {wanted}, but no statement is numbered {wanted}")
    } else {
        format!("JUMP to statement {wanted}, but the program's statements are numbered 1 to {count}")
    };
    Diagnostic::error(codes::UNKNOWN_LINE, message).with_label(at, "no such statement").with_help(help)
}

/// E0207: a JUMP to `label`, which no statement has; `nearest` is the
/// help naming a label it nearly is, if one is.
pub(super) fn unknown_label(label: &str, at: Span, nearest: Option<String>) -> Diagnostic {
    let help = nearest.unwrap_or_else(|| "put `NAME:` before the statement to jump to".to_string());
    Diagnostic::error(codes::UNKNOWN_LABEL, format!("JUMP to `{label}`, but no statement has that label"))
        .with_label(at, "no such label")
        .with_help(help)
}

/// E0208: the JUMP at `jump` into the loop of `repeat` at `target`.
pub(super) fn jump_into_loop(jump: Span, repeat: Span, target: Span) -> Diagnostic {
    Diagnostic::error(codes::JUMP_INTO_LOOP, "JUMP into the body of a REPEAT from outside it")
        .with_label(jump, "this jumps into the loop")
        .with_label(repeat, "the loop starts here")
        .with_label(target, "the target is inside its body")
        .with_help("jump to the REPEAT statement itself to run the loop from its start")
}

/// What a loop did toward the unrolled program's size.
pub(super) enum LoopShare {
    /// Still running when the limit was reached, at this iteration.
    Open { iteration: u32 },
    /// Done, having produced this many operations.
    Produced { ops: u64 },
}

/// E0209: the program unrolls to more than `limit` of `what` (ops, or
/// loop iterations), reached at `at`; `loops` are the REPEATs to blame,
/// each with its count and share; `max_ops` is the limit in force.
pub(super) fn too_long(
    limit: usize,
    what: &str,
    at: Span,
    loops: impl IntoIterator<Item = (Span, u32, LoopShare)>,
    max_ops: usize,
) -> Diagnostic {
    let d = Diagnostic::error(codes::TOO_LONG, format!("the program unrolls to more than {limit} {what}"))
        .with_label(at, "the limit was reached here");
    let d = loops.into_iter().fold(d, |d, (span, count, share)| {
        let msg = match share {
            LoopShare::Open { iteration } => {
                format!("repeats {count} times; at iteration {iteration} when the limit was reached")
            }
            LoopShare::Produced { ops } => format!("repeats {count} times; produced {ops} operations"),
        };
        d.with_label(span, msg)
    });
    d.with_help(format!("lower the repeat counts, or raise the limit with `--max-ops` (now {max_ops})"))
}

/// E0210: the JUMP at `jump` closes a cycle that moves nothing from
/// `from` (its target statement, when that is not the JUMP itself).
pub(super) fn empty_cycle(jump: Span, from: Option<Span>) -> Diagnostic {
    let d = Diagnostic::error(codes::EMPTY_CYCLE, "this JUMP makes an endless cycle in which the arm never moves")
        .with_label(jump, "jumps back forever");
    let d = match from {
        Some(s) => d.with_label(s, "and from here to the JUMP nothing moves the arm or gripper"),
        None => d,
    };
    d.with_help("put a MOVE, OPEN, CLOSE or RESET in the cycle, or end it with END")
}

/// W0201: the program runs off its end, `last` its last statement.
pub(super) fn missing_end(last: Option<Span>) -> Diagnostic {
    let d = Diagnostic::warning(codes::MISSING_END, "the program runs past its last statement without reaching END");
    match last {
        Some(s) => {
            d.with_label(s, "the program stops after this statement").with_help("add `END` as the last statement")
        }
        None => d,
    }
}

/// W0202: `count` statements at `span` that never run; `keyword` is the
/// first one's.
pub(super) fn unreachable(count: usize, keyword: &str, span: Span) -> Diagnostic {
    let (msg, help) = if count == 1 {
        (format!("this {keyword} statement never runs"), "remove it, or label it and JUMP to it")
    } else {
        (format!("these {count} statements never run"), "remove them, or label the first one and JUMP to it")
    };
    Diagnostic::warning(codes::UNREACHABLE, msg)
        .with_label(span, "never reached by any path through the program")
        .with_help(help)
}
