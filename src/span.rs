//! One span type for every stage: a byte range in one source file.

use std::ops::Range;

/// A file of a run: made only by `SourceMap::add` (the one caller of
/// [`FileId::new`]), so that every one names a file of its map.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FileId(u32);

impl FileId {
    pub(crate) fn new(index: usize) -> FileId {
        FileId(index as u32)
    }

    /// Its place in its map.
    pub(crate) fn index(self) -> usize {
        self.0 as usize
    }
}

/// A byte range `start..end` in file `file`. Byte offsets, never char offsets:
/// the renderer is configured for bytes too, so the two always agree.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Span {
    pub file: FileId,
    pub start: u32,
    pub end: u32,
}

impl Span {
    pub fn new(file: FileId, range: Range<usize>) -> Self {
        let start = range.start.min(u32::MAX as usize) as u32;
        let end = range.end.min(u32::MAX as usize).max(range.start) as u32;
        Span { file, start, end }
    }

    /// The smallest span covering both (same file assumed).
    pub fn to(self, other: Span) -> Span {
        Span { file: self.file, start: self.start.min(other.start), end: self.end.max(other.end) }
    }

    pub fn range(self) -> Range<usize> {
        self.start as usize..self.end as usize
    }
}
