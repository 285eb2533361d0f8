//! Positions and names as the protocol has them: lines and UTF-16 code
//! units (the compiler counts bytes, `SourceMap::line_col` characters),
//! and `file:` URIs for paths.

use std::path::{Path, PathBuf};

use lsp_types::{Position, Range, Uri};

/// The LSP position of byte `offset` in `text` (clamped to the text, and
/// to the start of a character it falls inside).
pub(crate) fn position(text: &str, offset: usize) -> Position {
    let offset = crate::source::floor_char_boundary(text, offset.min(text.len()));
    let before = &text[..offset];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line = before.matches('\n').count();
    let character: usize = before[line_start..].chars().map(char::len_utf16).sum();
    Position { line: line as u32, character: character as u32 }
}

pub(crate) fn range(text: &str, bytes: std::ops::Range<usize>) -> Range {
    Range { start: position(text, bytes.start), end: position(text, bytes.end) }
}

/// The byte offset of an LSP position: past a line's end is its end; past
/// the last line, the text's end; inside a surrogate pair, the character.
pub(crate) fn offset(text: &str, at: Position) -> usize {
    let mut line_start = 0;
    for _ in 0..at.line {
        match text[line_start..].find('\n') {
            Some(i) => line_start += i + 1,
            None => return text.len(),
        }
    }
    let line = &text[line_start..];
    let line = &line[..line.find('\n').unwrap_or(line.len())];
    let mut units = 0u32;
    for (i, c) in line.char_indices() {
        if units + c.len_utf16() as u32 > at.character {
            return line_start + i;
        }
        units += c.len_utf16() as u32;
    }
    line_start + line.len()
}

/// What a document is called in the run: its path for a `file:` URI, else
/// the URI in angle brackets (`<untitled:Untitled-1>`), which the pipeline
/// reads as text with no folder, so with no world file beside it.
pub(crate) fn path_of(uri: &Uri) -> PathBuf {
    let s = uri.as_str();
    match s.strip_prefix("file://") {
        // `file:///p` and `file://localhost/p`; another host is not ours.
        Some(rest) if rest.starts_with('/') || rest.starts_with("localhost/") => {
            let rest = rest.strip_prefix("localhost").unwrap_or(rest);
            PathBuf::from(percent_decode(rest))
        }
        _ => PathBuf::from(format!("<{s}>")),
    }
}

/// The URI of a path the run read: `None` for a name that is not a file
/// (`<built-in xr2>`) or not absolute (the run names files by absolute
/// paths, having been given them as URIs).
pub(crate) fn uri_of(path: &Path) -> Option<Uri> {
    let s = path.to_str()?;
    if !s.starts_with('/') {
        return None;
    }
    let mut out = String::from("file://");
    for b in s.bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' | b'/' => out.push(b as char),
            _ => out.push_str(&format!("%{b:02X}")),
        }
    }
    out.parse().ok()
}

fn percent_decode(s: &str) -> String {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = |k: usize| bytes.get(k).and_then(|b| (*b as char).to_digit(16));
        match (bytes[i], hex(i + 1), hex(i + 2)) {
            (b'%', Some(h), Some(l)) => {
                out.push((h * 16 + l) as u8);
                i += 3;
            }
            (b, _, _) => {
                out.push(b);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_count_utf16_units() {
        // 😀 is 4 bytes, 1 char, 2 UTF-16 units; é 2 bytes, 1 unit.
        let text = "; é😀\nMOVE x\n";
        let x = text.find('x').unwrap();
        assert_eq!(position(text, x), Position { line: 1, character: 5 });
        let end_of_comment = text.find('\n').unwrap();
        assert_eq!(position(text, end_of_comment), Position { line: 0, character: 5 });
        assert_eq!(offset(text, Position { line: 0, character: 5 }), end_of_comment);
        assert_eq!(offset(text, Position { line: 1, character: 5 }), x);
        // Inside the surrogate pair: the emoji's start.
        assert_eq!(offset(text, Position { line: 0, character: 4 }), text.find('😀').unwrap());
        assert_eq!(offset(text, Position { line: 9, character: 0 }), text.len());
        assert_eq!(offset(text, Position { line: 1, character: 99 }), text.len() - 1);
    }

    #[test]
    fn file_uris_and_paths_round_trip() {
        let path = Path::new("/tmp/a cell/pins é.rpl");
        let uri = uri_of(path).unwrap();
        assert_eq!(uri.as_str(), "file:///tmp/a%20cell/pins%20%C3%A9.rpl");
        assert_eq!(path_of(&uri), path);
        let untitled: Uri = "untitled:Untitled-1".parse().unwrap();
        assert_eq!(path_of(&untitled), Path::new("<untitled:Untitled-1>"));
        assert!(uri_of(Path::new("<built-in xr2>")).is_none());
    }
}
