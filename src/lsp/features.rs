//! What the server says about a program: the compiler's diagnostics in
//! the protocol's form, and on hover their codes' documentation (the
//! protocol's `code_description` is a link, of no use off-line); hover,
//! definition and completion of frame names from the program's world file.

use std::path::Path;

use lsp_types::{
    CompletionItem, CompletionItemKind, Diagnostic, DiagnosticRelatedInformation, DiagnosticSeverity, Hover,
    HoverContents, Location, MarkupContent, MarkupKind, NumberOrString, Position, Range, Uri,
};

use super::text::{self, uri_of};
use crate::diag::{self, Severity};
use crate::source::SourceMap;
use crate::span::Span;
use crate::syntax::token::{self, Token};
use crate::world::{self, Frame, World};

/// One of the run's diagnostics, for the document it points into.
pub(crate) struct Placed {
    /// The file its primary span is in (`None`: no span).
    pub file: Option<String>,
    pub diagnostic: Diagnostic,
}

fn range_of(map: &SourceMap, span: Span) -> Range {
    text::range(&map.get(span.file).text, span.range())
}

/// The run's diagnostic as the protocol has it: code, range, message (with
/// its primary label, notes and help, which the protocol has no place
/// for), and each other label as related information in its own file.
pub(crate) fn diagnostic(map: &SourceMap, d: &diag::Diagnostic) -> Placed {
    let primary = d.labels.first();
    let mut message = d.message.clone();
    if let Some(label) = primary.filter(|l| !l.message.is_empty()) {
        message.push_str(&format!(" ({})", label.message));
    }
    for note in &d.notes {
        message.push_str(&format!("\nnote: {note}"));
    }
    if let Some(help) = &d.help {
        message.push_str(&format!("\nhelp: {help}"));
    }
    let related: Vec<DiagnosticRelatedInformation> = d
        .labels
        .iter()
        .skip(1)
        .filter_map(|l| {
            let uri = uri_of(Path::new(&map.get(l.span.file).name))?;
            Some(DiagnosticRelatedInformation {
                location: Location { uri, range: range_of(map, l.span) },
                message: if l.message.is_empty() { "here".into() } else { l.message.clone() },
            })
        })
        .collect();
    let diagnostic = Diagnostic {
        range: primary.map_or_else(Range::default, |l| range_of(map, l.span)),
        severity: Some(match d.severity {
            Severity::Error => DiagnosticSeverity::ERROR,
            Severity::Warning => DiagnosticSeverity::WARNING,
        }),
        code: Some(NumberOrString::String(d.code.to_string())),
        source: Some("rhino".into()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        ..Diagnostic::default()
    };
    Placed { file: primary.map(|l| map.get(l.span.file).name.clone()), diagnostic }
}

/// A diagnostic of a file that is not open, shown at the top of the
/// program that read it, pointing there.
pub(crate) fn elsewhere(file: &str, mut d: Diagnostic) -> Diagnostic {
    if let Some(uri) = uri_of(Path::new(file)) {
        let here = DiagnosticRelatedInformation { location: Location { uri, range: d.range }, message: "here".into() };
        d.related_information.get_or_insert_with(Vec::new).insert(0, here);
    }
    d.message = format!("in `{file}`: {}", d.message);
    d.range = Range::default();
    d
}

/// The world file as the frame features read it: loaded alone (no program
/// needed), `None` when it has errors (its diagnostics say why).
pub(crate) struct WorldText {
    pub uri: Uri,
    pub text: String,
}

fn load(w: &WorldText) -> Option<(SourceMap, World)> {
    let mut map = SourceMap::new();
    let (file, bad) = map.add("world", w.text.as_bytes().to_vec());
    if bad.is_some() {
        return None;
    }
    let world = world::load(&map, file).0?;
    Some((map, world))
}

/// The name under (or just before) the cursor in a program.
fn name_at(program: &str, at: Position) -> Option<(&str, Span)> {
    let offset = text::offset(program, at);
    // The lexer wants a file for its spans; only their offsets are used.
    let (file, _) = SourceMap::new().add("program", Vec::new());
    token::lex(file, program).into_iter().find_map(|(tok, span)| match tok {
        Token::Ident(name) if span.range().contains(&offset) || span.end as usize == offset => Some((name, span)),
        _ => None,
    })
}

fn frame_at<'w>(world: &'w World, program: &str, at: Position) -> Option<(&'w Frame, Range)> {
    let (name, span) = name_at(program, at)?;
    Some((world.get(name)?, text::range(program, span.range())))
}

fn number(x: f64) -> String {
    let r = format!("{x:.3}");
    let r = r.trim_end_matches('0').trim_end_matches('.');
    if r == "-0" { "0".into() } else { r.to_string() }
}

/// The frame's 4×4 transform, and its position and roll-pitch-yaw as the
/// world file's `position`/`rpy` form would give it.
pub(crate) fn hover(program: &str, at: Position, w: &WorldText) -> Option<Hover> {
    let (_, world) = load(w)?;
    let (frame, range) = frame_at(&world, program, at)?;
    let m = frame.transform.to_homogeneous();
    let rows: Vec<String> =
        (0..4).map(|r| (0..4).map(|c| format!("{:>9}", number(m[(r, c)]))).collect::<Vec<_>>().join(" ")).collect();
    let p = frame.transform.translation.vector;
    let rpy = crate::urdf::rpy(&frame.transform.rotation.to_rotation_matrix()).map(f64::to_degrees);
    let kind = if frame.offset { "an offset (a bare `translate`), composed with a place" } else { "a place" };
    let value = format!(
        "**{}**: {kind}\n\n```text\n{}\n```\n\nposition = [{}, {}, {}] mm  \nrpy = [{}, {}, {}]°",
        frame.name,
        rows.join("\n"),
        number(p.x),
        number(p.y),
        number(p.z),
        number(rpy[0]),
        number(rpy[1]),
        number(rpy[2]),
    );
    Some(Hover {
        contents: HoverContents::Markup(MarkupContent { kind: MarkupKind::Markdown, value }),
        range: Some(range),
    })
}

/// The documentation of each code among the diagnostics whose range holds
/// `at` (as `rhino explain` prints it), once each; the range of the first.
pub(crate) fn explain(shown: &[Diagnostic], at: Position) -> Option<Hover> {
    let under: Vec<&Diagnostic> = shown.iter().filter(|d| d.range.start <= at && at <= d.range.end).collect();
    let mut codes: Vec<&'static diag::codes::Code> = Vec::new();
    for d in &under {
        let Some(NumberOrString::String(name)) = &d.code else { continue };
        if let Some(code) = diag::codes::find(name).filter(|c| !codes.contains(c)) {
            codes.push(code);
        }
    }
    let value = codes.iter().map(|c| c.explanation()).collect::<Vec<_>>().join("\n\n---\n\n");
    (!codes.is_empty()).then(|| Hover {
        contents: HoverContents::Markup(MarkupContent { kind: MarkupKind::Markdown, value }),
        range: under.first().map(|d| d.range),
    })
}

/// One hover of a diagnostic's explanation and a frame's: both, the
/// explanation first; the frame's (narrower) range.
pub(crate) fn joined(explained: Option<Hover>, frame: Option<Hover>) -> Option<Hover> {
    let text = |h: Hover| match h.contents {
        HoverContents::Markup(m) => m.value,
        // Only markup is made here.
        _ => String::new(),
    };
    match (explained, frame) {
        (Some(e), Some(f)) => {
            let range = f.range.or(e.range);
            let value = format!("{}\n\n---\n\n{}", text(e), text(f));
            Some(Hover { contents: HoverContents::Markup(MarkupContent { kind: MarkupKind::Markdown, value }), range })
        }
        (e, f) => e.or(f),
    }
}

/// Where the frame under the cursor is defined: its `[frames.NAME]`.
pub(crate) fn definition(program: &str, at: Position, w: &WorldText) -> Option<Location> {
    let (map, world) = load(w)?;
    let (frame, _) = frame_at(&world, program, at)?;
    Some(Location { uri: w.uri.clone(), range: range_of(&map, frame.span) })
}

/// The keywords (the lexer's list: those a statement starts with, then
/// `MID`), and the world's frames (with their positions).
pub(crate) fn completion(w: Option<&WorldText>) -> Vec<CompletionItem> {
    let mut items: Vec<CompletionItem> = token::KEYWORDS
        .iter()
        .map(|k| CompletionItem {
            label: k.to_string(),
            kind: Some(CompletionItemKind::KEYWORD),
            detail: Some(if token::is_statement_keyword(k) { "statement" } else { "inside a pose: A MID B" }.into()),
            ..Default::default()
        })
        .collect();
    if let Some((_, world)) = w.and_then(load) {
        items.extend(world.frames.iter().map(|f| {
            let p = f.transform.translation.vector;
            CompletionItem {
                label: f.name.clone(),
                kind: Some(CompletionItemKind::CONSTANT),
                detail: Some(format!("frame at [{}, {}, {}] mm", number(p.x), number(p.y), number(p.z))),
                ..Default::default()
            }
        }));
    }
    items
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(line: u32, character: u32) -> Position {
        Position { line, character }
    }

    fn shown(code: &str, from: Position, to: Position) -> Diagnostic {
        Diagnostic {
            range: Range { start: from, end: to },
            code: Some(NumberOrString::String(code.into())),
            ..Diagnostic::default()
        }
    }

    fn value(h: &Hover) -> &str {
        match &h.contents {
            HoverContents::Markup(m) => &m.value,
            _ => "",
        }
    }

    /// Each code under the cursor once, in the order shown; a code that is
    /// none (a server's own message) and a place outside any range: nothing.
    #[test]
    fn the_codes_under_the_cursor_are_explained_once_each() {
        let d = [
            shown("E0605", at(1, 0), at(1, 10)),
            shown("E0605", at(1, 0), at(1, 10)),
            shown("W0602", at(1, 5), at(2, 3)),
            shown("X9999", at(1, 0), at(1, 10)),
        ];
        let h = explain(&d, at(1, 6)).unwrap();
        let e0605 = diag::codes::find("E0605").unwrap().explanation();
        let w0602 = diag::codes::find("W0602").unwrap().explanation();
        assert_eq!(value(&h), format!("{e0605}\n\n---\n\n{w0602}"));
        assert_eq!(h.range, Some(d[0].range));
        assert_eq!(value(&explain(&d, at(2, 0)).unwrap()), w0602);
        assert!(explain(&d, at(0, 4)).is_none());
        assert!(explain(&d[3..], at(1, 1)).is_none());
    }

    #[test]
    fn an_explanation_and_a_frame_are_one_hover_with_the_frames_range() {
        let d = [shown("E0601", at(0, 0), at(0, 10))];
        let frame = Hover {
            contents: HoverContents::Markup(MarkupContent { kind: MarkupKind::Markdown, value: "**far**".into() }),
            range: Some(Range { start: at(0, 5), end: at(0, 8) }),
        };
        let h = joined(explain(&d, at(0, 6)), Some(frame.clone())).unwrap();
        assert!(value(&h).starts_with("# E0601: ") && value(&h).ends_with("\n\n---\n\n**far**"), "{}", value(&h));
        assert_eq!(h.range, frame.range);
        assert_eq!(joined(None, Some(frame.clone())), Some(frame));
        assert_eq!(joined(None, None), None);
    }
}
