//! The edge where diagnostics become text: ariadne for people, JSON lines
//! for editors and CI. Nothing else in the crate formats a diagnostic.

use std::io::{self, Write};

use ariadne::{CharSet, Color, Config, IndexType, Label, Report, ReportKind};
use serde_json::json;

use crate::diag::{Diagnostic, Severity};
use crate::source::{SourceMap, floor_char_boundary};
use crate::span::Span;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Human { color: bool, ascii: bool },
    Json,
}

/// The most diagnostics a run prints: past a screenful, more of them help
/// no one, and printing each (with its source line) would make the time
/// and the output grow with their number times the file's length.
pub const SHOWN: usize = 100;

/// The diagnostics to print, in their order, and `... and 4900 more errors
/// and 2 more warnings, not shown (...)` when any are cut. Errors come
/// first in the choice: warnings early in a file never hide an error.
pub fn cap(diags: &[Diagnostic]) -> (Vec<&Diagnostic>, Option<String>) {
    if diags.len() <= SHOWN {
        return (diags.iter().collect(), None);
    }
    let is_error = |d: &&Diagnostic| d.severity == Severity::Error;
    let errors = diags.iter().filter(is_error).count();
    let warnings = SHOWN.saturating_sub(errors);
    let (mut e, mut w) = (0, 0);
    let shown: Vec<&Diagnostic> = diags
        .iter()
        .filter(|d| {
            let take = if is_error(d) { e < SHOWN } else { w < warnings };
            if is_error(d) {
                e += 1
            } else {
                w += 1
            }
            take
        })
        .collect();
    let more = more_text(diags, &shown);
    (shown, more)
}

fn more_text(diags: &[Diagnostic], shown: &[&Diagnostic]) -> Option<String> {
    let count = |ds: &mut dyn Iterator<Item = &Diagnostic>| ds.filter(|d| d.severity == Severity::Error).count();
    let errors = count(&mut diags.iter()) - count(&mut shown.iter().copied());
    let rest = diags.len() - shown.len();
    let parts: Vec<String> = [(errors, "more error"), (rest - errors, "more warning")]
        .into_iter()
        .filter(|(n, _)| *n > 0)
        .map(|(n, what)| rhino_drive::counted(n as u64, what))
        .collect();
    Some(format!(
        "... and {}, not shown (the first {SHOWN} of {} are)",
        parts.join(" and "),
        rhino_drive::counted(diags.len() as u64, "problem")
    ))
}

pub fn render<'a>(
    out: &mut dyn Write,
    map: &SourceMap,
    diags: impl IntoIterator<Item = &'a Diagnostic>,
    format: Format,
) -> io::Result<()> {
    match format {
        Format::Human { color, ascii } => {
            // One cache of the sources for all reports, not a copy of every
            // file for each.
            let mut cache = ariadne::sources(map.files().map(|(_, f)| (f.name.clone(), printable(&f.text))));
            for d in diags {
                human(out, map, &mut cache, d, color, ascii)?;
            }
        }
        Format::Json => {
            for d in diags {
                writeln!(out, "{}", to_json(map, d))?;
            }
        }
    }
    Ok(())
}

/// Each of `diags` rendered on its own, as [`render`] renders it, from
/// one cache of the sources: a check that keeps each diagnostic with its
/// line reads the files once, not once a diagnostic.
pub fn render_each(map: &SourceMap, diags: &[&Diagnostic], format: Format) -> Vec<String> {
    let text = |out: Vec<u8>| String::from_utf8_lossy(&out).into_owned();
    match format {
        Format::Human { color, ascii } => {
            if diags.is_empty() {
                return Vec::new();
            }
            let mut cache = ariadne::sources(map.files().map(|(_, f)| (f.name.clone(), printable(&f.text))));
            diags
                .iter()
                .map(|d| {
                    let mut out = Vec::new();
                    // Rendering into memory cannot fail.
                    let _ = human(&mut out, map, &mut cache, d, color, ascii);
                    text(out)
                })
                .collect()
        }
        Format::Json => diags.iter().map(|d| format!("{}\n", to_json(map, d))).collect(),
    }
}

/// `checked pins.rpl: 17 statements, 12 motions, 59 samples for xr2, 0
/// warnings`, and where a cycle starts: the line `rhino check` and the
/// monitor's CHECK end with.
pub fn summary(program: &str, s: &crate::pipeline::Summary) -> String {
    let plural = |n: usize, what: &str| rhino_drive::counted(n as u64, what);
    let mut text = format!(
        "checked {program}: {}, {}, {} for {}, {}",
        plural(s.statements, "statement"),
        plural(s.motions, "motion"),
        plural(s.samples, "sample"),
        s.robot,
        plural(s.warnings, "warning"),
    );
    if let Some((line, stmt)) = &s.cycle_from {
        text.push_str(&format!("; cycles forever from line {line}: {stmt}"));
    }
    text.push('\n');
    text.push_str(&moved(s));
    text
}

/// A line per object the program moved: where it ends.
pub fn moved(s: &crate::pipeline::Summary) -> String {
    let mut text = String::new();
    let f = |x: f64| crate::text::fixed(x, 1);
    for o in &s.moved {
        let p = o.pose.translation.vector;
        let (r, pi, y) = o.pose.rotation.euler_angles();
        text.push_str(&format!(
            "  `{}` ends at [{}, {}, {}] mm, rpy [{}, {}, {}]",
            o.name,
            f(p.x),
            f(p.y),
            f(p.z),
            f(r.to_degrees()),
            f(pi.to_degrees()),
            f(y.to_degrees())
        ));
        if let Some((frame, off)) = &o.nearest {
            text.push_str(&format!(": `{frame}` + [{}, {}, {}] mm", f(off[0]), f(off[1]), f(off[2])));
        }
        text.push('\n');
    }
    text
}

/// `text` as it may be shown on a terminal: control characters (an escape
/// sequence in a binary file would drive the terminal) become `?`, one a
/// byte, so every byte offset still points where it did.
fn printable(text: &str) -> String {
    text.chars()
        .flat_map(|c| {
            let control = c.is_control() && !matches!(c, '\n' | '\t' | '\r');
            let (shown, n) = if control { ('?', c.len_utf8()) } else { (c, 1) };
            std::iter::repeat_n(shown, n)
        })
        .collect()
}

/// Clamps a span into its file and onto character boundaries, so that no
/// span, however it was computed, can make the renderer panic.
fn clamp(map: &SourceMap, span: Span) -> Span {
    let text = &map.get(span.file).text;
    let start = floor_char_boundary(text, (span.start as usize).min(text.len()));
    let end = floor_char_boundary(text, (span.end as usize).min(text.len())).max(start);
    Span::new(span.file, start..end)
}

fn human(
    out: &mut dyn Write,
    map: &SourceMap,
    cache: &mut impl ariadne::Cache<String>,
    d: &Diagnostic,
    color: bool,
    ascii: bool,
) -> io::Result<()> {
    let (kind, tint) = match d.severity {
        Severity::Error => (ReportKind::Error, Color::Red),
        Severity::Warning => (ReportKind::Warning, Color::Yellow),
    };
    let Some(primary) = d.primary_span() else {
        writeln!(out, "[{}] {}: {}", d.code, kind, printable(&d.message))?;
        for note in &d.notes {
            writeln!(out, "    Note: {}", printable(note))?;
        }
        if let Some(help) = &d.help {
            writeln!(out, "    Help: {}", printable(help))?;
        }
        return Ok(());
    };
    // Messages quote the user's text (a key, a name): shown as the
    // snippets are, without control characters.
    let name = |s: Span| map.get(s.file).name.clone();
    let primary = clamp(map, primary);
    let config = Config::default().with_index_type(IndexType::Byte).with_color(color).with_char_set(if ascii {
        CharSet::Ascii
    } else {
        CharSet::Unicode
    });
    let mut report = Report::build(kind, (name(primary), primary.range()))
        .with_config(config)
        .with_code(d.code.code)
        .with_message(printable(&d.message));
    // ariadne starts a new snippet whenever a label's line goes backwards,
    // so labels are ordered by place: the primary's file first, then by line.
    let mut by_place: Vec<usize> = (0..d.labels.len()).collect();
    by_place.sort_by_key(|&i| {
        let s = d.labels[i].span;
        (s.file != primary.file, s.file, s.start)
    });
    for (i, label) in d.labels.iter().enumerate() {
        let span = clamp(map, label.span);
        let order = by_place.iter().position(|&j| j == i).unwrap_or(i);
        let mut l =
            Label::new((name(span), span.range())).with_message(printable(&label.message)).with_order(order as i32);
        if i == 0 {
            l = l.with_color(tint).with_priority(1);
        } else {
            l = l.with_color(Color::Blue);
        }
        report.add_label(l);
    }
    for note in &d.notes {
        report.add_note(printable(note));
    }
    if let Some(help) = &d.help {
        report.add_help(printable(help));
    }
    let mut buf = Vec::new();
    report.finish().write(cache, &mut buf)?;
    // ariadne pads some lines with spaces; trailing blanks only make
    // expected-output files fragile.
    let text = String::from_utf8_lossy(&buf);
    for line in text.lines() {
        writeln!(out, "{}", line.trim_end())?;
    }
    Ok(())
}

fn location(map: &SourceMap, span: Span) -> serde_json::Value {
    let span = clamp(map, span);
    let (line, column) = map.line_col(span.file, span.start as usize);
    json!({
        "file": map.get(span.file).name,
        "line": line,
        "column": column,
        "span": { "start": span.start, "end": span.end },
    })
}

pub(crate) fn to_json(map: &SourceMap, d: &Diagnostic) -> serde_json::Value {
    let mut v = json!({
        "code": d.code.code,
        "severity": match d.severity { Severity::Error => "error", Severity::Warning => "warning" },
        "message": d.message,
        "file": null, "line": null, "column": null, "span": null,
        "labels": d.labels.iter().enumerate().map(|(i, l)| {
            let mut loc = location(map, l.span);
            loc["message"] = json!(l.message);
            loc["primary"] = json!(i == 0);
            loc
        }).collect::<Vec<_>>(),
        "notes": d.notes,
        "help": d.help,
    });
    if let Some(span) = d.primary_span() {
        let loc = location(map, span);
        for key in ["file", "line", "column", "span"] {
            v[key] = loc[key].clone();
        }
    }
    v
}

#[cfg(test)]
mod tests {
    #[test]
    fn control_characters_are_shown_as_one_question_mark_a_byte() {
        let text = "MOVE a\x1b[2J\u{9b}x\tend\n";
        let shown = super::printable(text);
        assert_eq!(shown, "MOVE a?[2J??x\tend\n");
        assert_eq!(shown.len(), text.len());
    }

    #[test]
    fn warnings_early_in_a_file_never_hide_an_error() {
        use crate::diag::Diagnostic;
        let mut diags: Vec<Diagnostic> =
            (0..150).map(|_| Diagnostic::warning(crate::diag::codes::UNREACHABLE, "w")).collect();
        diags.push(Diagnostic::error(crate::diag::codes::UNKNOWN_FRAME, "e"));
        let (shown, more) = super::cap(&diags);
        assert_eq!(shown.len(), super::SHOWN);
        assert!(shown.iter().any(|d| d.is_error()), "the error is shown");
        assert_eq!(more.unwrap(), "... and 51 more warnings, not shown (the first 100 of 151 problems are)");
    }
}
