//! Names printed beside marks on a canvas (the frames', the failed
//! target's code) where they fit, without printing over one another.

use ratatui::style::Style;
use ratatui::text::Span;

/// A label and the point of the canvas it is printed at.
pub(super) struct Label {
    pub(super) x: f64,
    pub(super) y: f64,
    pub(super) text: Span<'static>,
}

/// The marks in one cell, and their names joined.
struct Group {
    cell: (i64, i64),
    at: (f64, f64),
    text: String,
    style: Style,
}

/// A canvas's cells over its bounds, as ratatui places printed text.
pub(super) struct Grid {
    pub(super) xb: [f64; 2],
    pub(super) yb: [f64; 2],
    pub(super) cols: u16,
    pub(super) rows: u16,
}

impl Grid {
    /// The cell a point is printed in.
    fn cell(&self, (x, y): (f64, f64)) -> (i64, i64) {
        let across = (x - self.xb[0]) / (self.xb[1] - self.xb[0]) * f64::from(self.cols.saturating_sub(1));
        let down = (self.yb[1] - y) / (self.yb[1] - self.yb[0]) * f64::from(self.rows.saturating_sub(1));
        (across as i64, down as i64)
    }

    /// A point printed in column `col` of the row of `y`.
    fn at(&self, col: i64, y: f64) -> (f64, f64) {
        let per_col = (self.xb[1] - self.xb[0]) / f64::from(self.cols.saturating_sub(1).max(1));
        (self.xb[0] + (col as f64 + 0.5) * per_col, y)
    }

    /// Labels beside the marks at `places`: the names of places in one
    /// cell (a frame above another) joined, each to the right of its mark
    /// or, where that is taken or too narrow, to its left; a label with
    /// room on neither side is left out rather than garble another.
    /// The first places are placed first: the failed target's code
    /// before the frames' names.
    pub(super) fn labels<'a>(&self, places: impl Iterator<Item = ((f64, f64), &'a str, Style)>) -> Vec<Label> {
        let mut groups: Vec<Group> = Vec::new();
        for (at, name, style) in places {
            let cell = self.cell(at);
            match groups.iter_mut().find(|g| g.cell == cell && g.style == style) {
                Some(g) => {
                    g.text.push('/');
                    g.text.push_str(name);
                }
                None => groups.push(Group { cell, at, text: name.to_string(), style }),
            }
        }
        // (row, first column, column after), marks first.
        let mut taken: Vec<(i64, i64, i64)> = groups.iter().map(|g| (g.cell.1, g.cell.0, g.cell.0 + 1)).collect();
        let mut out = Vec::new();
        for Group { cell: (col, row), at, text, style } in groups {
            let width = text.chars().count() as i64;
            let fits = |start: i64| {
                let free = |&(r, a, b): &(i64, i64, i64)| r != row || b <= start || a >= start + width;
                start >= 0 && start + width <= i64::from(self.cols) && taken.iter().all(free)
            };
            let Some(start) = [col + 1, col - width].into_iter().find(|&s| fits(s)) else { continue };
            taken.push((row, start, start + width));
            let (x, y) = self.at(start, at.1);
            out.push(Label { x, y, text: Span::styled(text, style) });
        }
        out
    }
}
