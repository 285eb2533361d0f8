//! What the inputs are refused for, E0001 to E0004: one constructor per
//! problem, its wording and help here and nowhere else.

use std::path::Path;

use super::{Diagnostic, codes};
use crate::span::Span;

/// E0001: file `name`, whose byte `byte` at `offset` (at `at`) is the
/// first that is not UTF-8.
pub(crate) fn not_utf8(name: &str, byte: u8, offset: usize, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::NOT_UTF8,
        format!("`{name}` is not UTF-8: byte 0x{byte:02X} at offset {offset} is not valid"),
    )
    .with_label(at, "the first invalid byte is here")
    .with_help("save the file as UTF-8 text (plain ASCII is fine)")
}

/// E0002: a program whose first MOVE, at `first_move`, needs a world
/// file; `looked` is where one was looked for (none for a program not
/// read from a file).
pub(crate) fn no_world(looked: Option<&Path>, first_move: Span) -> Diagnostic {
    let (why, help) = match looked {
        Some(path) => (
            format!("looked for `{}`", path.display()),
            format!("create `{}`, or name a world file with `--world FILE`", path.display()),
        ),
        None => (
            "it is not read from a file, so none is beside it".to_string(),
            "name a world file with `--world FILE`".to_string(),
        ),
    };
    Diagnostic::error(codes::NO_WORLD, format!("this program moves the arm, but it has no world file: {why}"))
        .with_label(first_move, "the first MOVE, whose frames need a world file")
        .with_help(help)
}

/// `1234567` as `1,234,567`: sample numbers as the page's messages say
/// them.
fn thousands(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// How the samples of a motion whose last is `last` are numbered.
fn numbering(last: usize) -> String {
    format!("samples are numbered as `rhino trace` numbers them: 0 is the start, {} the last", thousands(last))
}

/// E0004: a page asked `--from from --to to`, the first after the last.
pub fn page_window_reversed(from: usize, to: usize) -> Diagnostic {
    Diagnostic::error(
        codes::PAGE_WINDOW,
        format!("--from {from} --to {to} asks for a page whose first sample is after its last"),
    )
    .with_help("give --to a sample at or after --from's")
}

/// E0004: a page from sample `from`, past the last, `last`, of program
/// `name`'s motion.
pub fn page_window_past(name: &str, from: usize, last: usize) -> Diagnostic {
    Diagnostic::error(
        codes::PAGE_WINDOW,
        format!(
            "--from {} is past the end of {name}'s motion, whose last sample is {}",
            thousands(from),
            thousands(last)
        ),
    )
    .with_note(numbering(last))
    .with_help(format!("give --from a sample from 0 to {}", thousands(last)))
}

/// E0003: a page of program `name`'s motion (of `total` samples) holding
/// more than `max`: the whole motion, or `part`, its samples from, to (the
/// last there is) and how many.
pub fn page_too_long(name: &str, part: Option<(usize, usize, usize)>, total: usize, max: usize) -> Diagnostic {
    let last = total.saturating_sub(1);
    let (what, from) = match part {
        None => (format!("{name}'s motion has {} samples", thousands(total)), 0),
        Some((from, to, len)) => (
            format!("samples {} to {} of {name}'s motion are {}", thousands(from), thousands(to), thousands(len)),
            from,
        ),
    };
    let to = (from + max - 1).min(last);
    Diagnostic::error(
        codes::PAGE_TOO_LONG,
        format!("{what}, more than the {} samples one simulator page holds", thousands(max)),
    )
    .with_note(format!(
        "a browser holds every sample of a page and the executed path between them: \
             past {} samples it takes many seconds and gigabytes to open one",
        thousands(max)
    ))
    .with_note(numbering(last))
    .with_help(format!(
        "make the page of a part of at most {} samples with --from and --to: \
             `rhino sim {name} --html PAGE.html --from {from} --to {to}`",
        thousands(max)
    ))
}
