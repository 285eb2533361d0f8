//! TOML syntax errors, where a person looks for them. The parser names the
//! token where it noticed the fault, which for an unclosed `[` is the
//! start of the next line; the fault is at the end of the line before, and
//! the bracket that was never closed says why.

use std::ops::Range;

use crate::diag::{Code, Diagnostic};
use crate::span::{FileId, Span};

/// The innermost `[` or `{` still open at `end`, skipping strings and
/// comments; table headers close on their own line.
fn unclosed(text: &str, end: usize) -> Option<(usize, u8)> {
    let bytes = text.as_bytes();
    let mut open: Vec<(usize, u8)> = Vec::new();
    let mut i = 0;
    while i < end.min(bytes.len()) {
        match bytes[i] {
            b'#' => {
                while i < end && bytes[i] != b'\n' {
                    i += 1;
                }
            }
            q @ (b'"' | b'\'') => {
                i += 1;
                while i < end && bytes[i] != q && bytes[i] != b'\n' {
                    if q == b'"' && bytes[i] == b'\\' {
                        i += 1;
                    }
                    i += 1;
                }
            }
            b @ (b'[' | b'{') => open.push((i, b)),
            b']' | b'}' => {
                open.pop();
            }
            _ => {}
        }
        i += 1;
    }
    open.pop()
}

/// The error the TOML parser gave at `at`, as a diagnostic with `code` and
/// `message`, for the file `file` of text `text`.
pub(crate) fn diagnostic(
    file: FileId,
    text: &str,
    at: Option<Range<usize>>,
    code: &'static Code,
    message: String,
) -> Diagnostic {
    let at = at.unwrap_or(0..0);
    let start = at.start.min(text.len());
    let d = Diagnostic::error(code, message);
    // The last character of a value before the parser's place, if that
    // place is the first token of a later line.
    let before = text[..start].trim_end();
    let on_a_later_line = text[before.len()..start].contains('\n');
    match unclosed(text, start) {
        Some((open, bracket)) if on_a_later_line && !before.is_empty() => {
            let last = before.len() - before.chars().next_back().map_or(1, char::len_utf8);
            let (what, close) = if bracket == b'[' { ("array", ']') } else { ("inline table", '}') };
            d.with_label(Span::new(file, last..before.len()), format!("expected `,` or `{close}` after this"))
                .with_label(Span::new(file, open..open + 1), format!("the {what} opened here is not closed"))
                .with_help(format!("close the {what} with `{close}` at the end of its line"))
        }
        _ => d.with_label(Span::new(file, at), "here"),
    }
}
