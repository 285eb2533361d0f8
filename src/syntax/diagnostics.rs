//! What the parser reports, E01xx: one constructor per problem, its
//! wording and help here and nowhere else; the parser passes what it found.

use crate::diag::{Diagnostic, codes};
use crate::span::Span;

/// E0101: a character the lexer does not know.
pub(crate) fn unexpected_char(span: Span) -> Diagnostic {
    Diagnostic::error(codes::UNEXPECTED_CHAR, "this character is not part of the task language")
        .with_label(span, "not a name, number, keyword, `:` or `;` comment")
        .with_help("names are letters, digits and `_`; comments start with `;`")
}

/// E0102: a line that starts with a name that is neither a statement
/// keyword nor a label; `help` is the keyword it nearly is, if one is.
pub(crate) fn not_a_statement(word: &str, span: Span, keywords: &[&str], help: Option<String>) -> Diagnostic {
    let help = help.unwrap_or_else(|| format!("a statement starts with one of {}", keywords.join(", ")));
    Diagnostic::error(codes::UNEXPECTED_TOKEN, format!("`{word}` is not a statement"))
        .with_label(span, "expected a statement keyword here")
        .with_help(help)
}

/// E0102: what the grammar expected and what it found (empty when the
/// parser gave a reason of its own); `keyword` when what it found is a
/// keyword where a frame name was expected (`MOVE close`).
pub(crate) fn unexpected_token(span: Span, expected: &str, found: &str, keyword: bool) -> Diagnostic {
    let message = if found.is_empty() { expected.to_string() } else { format!("expected {expected}, found {found}") };
    let d = Diagnostic::error(codes::UNEXPECTED_TOKEN, message).with_label(span, format!("expected {expected} here"));
    if !keyword {
        return d;
    }
    // A frame the world file names after a keyword (`[frames.close]`):
    // the program's side says why it cannot be used, as the world's does.
    let name = found.to_lowercase();
    d.with_note(format!("`{name}` is a keyword of the task language, so it cannot name a frame"))
        .with_help(format!("rename the frame in the world file and here, e.g. `{name}_pose`"))
}

/// E0102: a statement number alone on its line.
pub(crate) fn number_alone(number: u32, span: Span) -> Diagnostic {
    Diagnostic::error(codes::UNEXPECTED_TOKEN, format!("statement number {number} has no statement"))
        .with_label(span, "a number must be followed by a statement on its line")
}

/// E0103: a count (`what`, written `text`) beyond a `u32`.
pub(crate) fn number_range(what: &str, text: &str, span: Span) -> Diagnostic {
    Diagnostic::error(codes::NUMBER_RANGE, format!("{what} {text} is too large"))
        .with_label(span, format!("at most {}", u32::MAX))
}

/// E0104: a count (`what`, written `text`) below zero.
pub(crate) fn negative(what: &str, text: &str, span: Span) -> Diagnostic {
    Diagnostic::error(codes::NEGATIVE, format!("{what} must not be negative, found {text}"))
        .with_label(span, "negative")
}

/// E0105: labels at the end of the program, `label` the first of them.
pub(crate) fn label_alone(label: &str, span: Span) -> Diagnostic {
    Diagnostic::error(codes::LABEL_ALONE, format!("label `{label}` labels no statement"))
        .with_label(span, "no statement follows this label")
        .with_help("put the label before the statement it names, or remove it")
}
