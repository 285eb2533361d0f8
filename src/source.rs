//! The files of one run: read once, checked for UTF-8, addressed by [`FileId`].

use crate::diag::Diagnostic;
pub use crate::span::FileId;
use crate::span::Span;

pub struct SourceFile {
    /// The path as the user gave it: shown in diagnostics.
    pub name: String,
    /// The text. For a file that is not UTF-8, the valid prefix with the
    /// rest replaced, so that diagnostics can still show where it broke.
    pub text: String,
    /// The byte offset of every line's start: a position's line is a
    /// binary search, not a scan of the text before it (a file with many
    /// diagnostics would otherwise cost its length for each).
    line_starts: Vec<usize>,
    /// Bytes are characters: a column is a subtraction.
    ascii: bool,
}

#[derive(Default)]
pub struct SourceMap {
    files: Vec<SourceFile>,
}

impl SourceMap {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a file from its bytes. Bytes that are not UTF-8 give an error
    /// naming the byte offset of the first bad byte; the file is still added
    /// (lossily) so the error can point into it.
    /// A leading UTF-8 byte-order mark (as Notepad writes) is dropped.
    pub fn add(&mut self, name: impl Into<String>, mut bytes: Vec<u8>) -> (FileId, Option<Diagnostic>) {
        let id = FileId::new(self.files.len());
        let name = name.into();
        if bytes.starts_with(&[0xEF, 0xBB, 0xBF]) {
            bytes.drain(..3);
        }
        let (text, diag) = match String::from_utf8(bytes) {
            Ok(text) => (text, None),
            Err(err) => {
                let at = err.utf8_error().valid_up_to();
                let bad = err.as_bytes()[at];
                let text = String::from_utf8_lossy(err.as_bytes()).into_owned();
                let span = Span::new(id, at..at + char_len_at(&text, at));
                let diag = crate::diag::input::not_utf8(&name, bad, at, span);
                (text, Some(diag))
            }
        };
        let line_starts = std::iter::once(0).chain(text.match_indices('\n').map(|(i, _)| i + 1)).collect();
        let ascii = text.is_ascii();
        self.files.push(SourceFile { name, text, line_starts, ascii });
        (id, diag)
    }

    pub fn get(&self, id: FileId) -> &SourceFile {
        &self.files[id.index()]
    }

    pub fn files(&self) -> impl Iterator<Item = (FileId, &SourceFile)> {
        self.files.iter().enumerate().map(|(i, f)| (FileId::new(i), f))
    }

    /// The text a span covers (empty if it falls outside the file).
    pub fn slice(&self, span: Span) -> &str {
        self.get(span.file).text.get(span.range()).unwrap_or("")
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_col(&self, file: FileId, offset: usize) -> (usize, usize) {
        let f = self.get(file);
        let offset = floor_char_boundary(&f.text, offset.min(f.text.len()));
        let line = f.line_starts.partition_point(|&start| start <= offset);
        let line_start = f.line_starts[line - 1];
        let col = if f.ascii { offset - line_start } else { f.text[line_start..offset].chars().count() };
        (line, col + 1)
    }
}

fn char_len_at(text: &str, at: usize) -> usize {
    text.get(at..).and_then(|s| s.chars().next()).map_or(0, char::len_utf8)
}

pub(crate) fn floor_char_boundary(text: &str, mut at: usize) -> usize {
    while at > 0 && !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The index gives what counting the text before the offset gives.
        #[test]
        fn line_and_column_are_those_of_the_text_before(text in "[a\\né\\r\\t]{0,80}", at in 0usize..100) {
            let mut map = SourceMap::new();
            let (id, _) = map.add("f", text.clone().into_bytes());
            let offset = floor_char_boundary(&text, at.min(text.len()));
            let before = &text[..offset];
            let line = before.matches('\n').count() + 1;
            let col = before[before.rfind('\n').map_or(0, |i| i + 1)..].chars().count() + 1;
            prop_assert_eq!(map.line_col(id, at), (line, col));
        }
    }
}
