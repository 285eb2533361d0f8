//! Static pictures of a trace, for a report: the link angles (or the motor
//! counts) over time, a panel a joint with its limit band and the
//! statements' spans marked by their line numbers ([`Kind::Links`],
//! [`Kind::Counts`]); or the tip's path and the arm at the end of each
//! MOVE, seen from above, the side or the front ([`Kind::View`]). Paths
//! are the executed ones (`trace::executed`: each motor at its own speed,
//! corner to corner, on the controller's time), the straight line from
//! sample to sample a pale ghost under them.
//!
//! Pure functions of a [`Trace`]: [`svg`] gives the same text for the same
//! trace on every run (whole-pixel coordinates, no dates), so a golden file
//! can hold it; [`png`] the same picture as a bitmap. What failed is red:
//! the failing statement's span and samples, and its message at the foot.
//!
//! Text is drawn with the Go font compiled in (`font/`, BSD licence), so no
//! system font is needed.

mod time;
mod view;

use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::trace::{Segment, Trace};

/// What to draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Link angles (degrees) over time, a panel a joint.
    Links,
    /// Motor counts over time, a panel a motor (the gripper's last).
    Counts,
    /// The tip's path and the arm at each MOVE's end, in one projection.
    View(View),
}

/// The projection of [`Kind::View`]: the base frame's x forward, y to the
/// arm's left, z up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// From above: x to the right, y up.
    Top,
    /// From the arm's right (−y): x to the right, z up.
    Side,
    /// From in front of the arm (+x), facing it: y to the right, z up.
    Front,
}

impl View {
    pub fn name(self) -> &'static str {
        match self {
            View::Top => "top",
            View::Side => "side",
            View::Front => "front",
        }
    }
}

/// The picture's file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Svg,
    Png,
}

impl Format {
    /// The format a file's extension names (`.svg`, `.png`, any case).
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "svg" => Some(Format::Svg),
            "png" => Some(Format::Png),
            _ => None,
        }
    }

    /// The picture in this format, as the file's bytes.
    pub fn render(self, trace: &Trace, opts: &Options) -> Result<Vec<u8>, Error> {
        match self {
            Format::Svg => svg(trace, opts).map(String::into_bytes),
            Format::Png => png(trace, opts),
        }
    }
}

#[derive(Clone, Copy, Debug)]
pub struct Options {
    pub kind: Kind,
    /// Pixels (SVG user units).
    pub width: u32,
    pub height: u32,
}

impl Default for Options {
    fn default() -> Self {
        Options { kind: Kind::Links, width: 1200, height: 900 }
    }
}

/// The sides a picture may have, in pixels (`rhino plot --help` says so
/// too).
pub const SIDE: std::ops::RangeInclusive<u32> = 400..=8000;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("a plot is {} to {} pixels on a side, not {w}×{h}", SIDE.start(), SIDE.end(), w = .0, h = .1)]
    Size(u32, u32),
    #[error("the plot's font cannot be loaded")]
    Font,
    #[error("the plot cannot be drawn: {0}")]
    Draw(String),
}

/// The picture as SVG text.
pub fn svg(trace: &Trace, opts: &Options) -> Result<String, Error> {
    check(opts)?;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (opts.width, opts.height)).into_drawing_area();
        draw(&root, Pen { glyphs: false }, trace, opts).map_err(|e| Error::Draw(e.to_string()))?;
        root.present().map_err(|e| Error::Draw(e.to_string()))?;
    }
    Ok(out)
}

/// The picture as a PNG file's bytes (8-bit RGB).
pub fn png(trace: &Trace, opts: &Options) -> Result<Vec<u8>, Error> {
    check(opts)?;
    let (w, h) = (opts.width, opts.height);
    let mut pixels = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
        draw(&root, Pen { glyphs: true }, trace, opts).map_err(|e| Error::Draw(e.to_string()))?;
        root.present().map_err(|e| Error::Draw(e.to_string()))?;
    }
    let mut bytes = Vec::new();
    let mut encoder = ::png::Encoder::new(&mut bytes, w, h);
    encoder.set_color(::png::ColorType::Rgb);
    encoder.set_depth(::png::BitDepth::Eight);
    let encode = |e: ::png::EncodingError| Error::Draw(e.to_string());
    let mut writer = encoder.write_header().map_err(encode)?;
    writer.write_image_data(&pixels).map_err(encode)?;
    writer.finish().map_err(encode)?;
    Ok(bytes)
}

fn check(opts: &Options) -> Result<(), Error> {
    if !SIDE.contains(&opts.width) || !SIDE.contains(&opts.height) {
        return Err(Error::Size(opts.width, opts.height));
    }
    font()
}

const FONT: &[u8] = include_bytes!("font/Go-Regular.ttf");
const FAMILY: &str = "sans-serif";

/// Registers the compiled-in font once, for every backend.
fn font() -> Result<(), Error> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED
        .get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok() && glyphs().is_some());
    if ok { Ok(()) } else { Err(Error::Font) }
}

/// The font, for placing glyphs (see [`Pen`]).
fn glyphs() -> Option<&'static ab_glyph::FontRef<'static>> {
    static FONT_REF: OnceLock<Option<ab_glyph::FontRef<'static>>> = OnceLock::new();
    FONT_REF.get_or_init(|| ab_glyph::FontRef::try_from_slice(FONT).ok()).as_ref()
}

/// How text is written. To SVG, whole strings: the viewer lays them out.
/// To a bitmap, glyph by glyph: plotters' bitmap text sets each glyph's
/// ink where the one before it ends, without its side bearing, which
/// spaces the letters unevenly (`wai st`); placed one by one, at the pen's
/// position plus the bearing, they sit as the font means them to.
#[derive(Clone, Copy)]
struct Pen {
    glyphs: bool,
}

impl Pen {
    /// `text` at pixel `pos` of `area`, anchored as `style` says.
    fn text<DB: DrawingBackend>(
        self,
        area: &DrawingArea<DB, Shift>,
        text: &str,
        pos: (i32, i32),
        style: &TextStyle,
    ) -> DrawResult<DB> {
        let font = glyphs().filter(|_| self.glyphs);
        let Some(font) = font else {
            return area.draw(&Text::new(text.to_string(), pos, style.clone()));
        };
        use ab_glyph::{Font, ScaleFont};
        let scaled = font.as_scaled(style.font.get_size() as f32);
        let mut pen = 0.0f32;
        let mut prev = None;
        let mut placed = Vec::new();
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(p) = prev {
                pen += scaled.kern(p, id);
            }
            let bearing = scaled.outline_glyph(scaled.scaled_glyph(c)).map(|o| o.px_bounds().min.x);
            placed.push((c, pen, bearing));
            pen += scaled.h_advance(id);
            prev = Some(id);
        }
        let start = pos.0 as f32
            - match style.pos.h_pos {
                HPos::Left => 0.0,
                HPos::Center => pen / 2.0,
                HPos::Right => pen,
            };
        let one = style.pos(Pos::new(HPos::Left, style.pos.v_pos));
        for (c, at, bearing) in placed {
            if let Some(bearing) = bearing {
                let x = (start + at).round() as i32 + bearing as i32;
                area.draw(&Text::new(c.to_string(), (x, pos.1), one.clone()))?;
            }
        }
        Ok(())
    }
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Colours, shared by both kinds of picture.
mod colour {
    use plotters::style::RGBColor;
    pub(super) const INK: RGBColor = RGBColor(30, 30, 30);
    pub(super) const MUTED: RGBColor = RGBColor(100, 100, 100);
    pub(super) const GRID: RGBColor = RGBColor(225, 225, 225);
    pub(super) const PATH: RGBColor = RGBColor(31, 86, 170);
    /// The planned line from sample to sample, under the executed path.
    pub(super) const PLANNED: RGBColor = RGBColor(165, 190, 228);
    pub(super) const ARM: RGBColor = RGBColor(130, 130, 130);
    pub(super) const START: RGBColor = RGBColor(200, 200, 200);
    pub(super) const BOUNDARY: RGBColor = RGBColor(175, 175, 175);
    pub(super) const BAND: RGBColor = RGBColor(229, 242, 229);
    pub(super) const NEAR: RGBColor = RGBColor(253, 236, 200);
    pub(super) const OUTSIDE: RGBColor = RGBColor(250, 222, 222);
    pub(super) const LIMIT: RGBColor = RGBColor(95, 150, 95);
    pub(super) const ERROR: RGBColor = RGBColor(200, 25, 25);
    pub(super) const ERROR_SPAN: RGBColor = RGBColor(245, 190, 190);
    pub(super) const TABLE: RGBColor = RGBColor(236, 232, 224);
}

/// Text of `size` pixels. Sizes are even: plotters sets a glyph's top at
/// half the size plus the glyph's rise, truncated, so at an odd size the
/// glyphs that rise above the middle drop a pixel below the others' line
/// (`1.5` with its dot raised).
fn plain(size: f64, colour: RGBColor) -> TextStyle<'static> {
    debug_assert!(size.fract() == 0.0 && (size as u32).is_multiple_of(2), "an odd text size: {size}");
    TextStyle { font: (FAMILY, size).into_font(), color: colour.to_backend_color(), pos: Pos::default() }
}

fn text_style(size: f64, colour: RGBColor, h: HPos, v: VPos) -> TextStyle<'static> {
    plain(size, colour).pos(Pos::new(h, v))
}

/// How wide `text` is drawn in `style`, in pixels.
fn text_width<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, text: &str, style: &TextStyle) -> i32 {
    area.estimate_text_size(text, style).map_or(0, |(w, _)| w as i32)
}

const HEADER: u32 = 54;
const FOOTER_LINE: u32 = 20;
const MAX_NOTES: usize = 3;

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, pen: Pen, trace: &Trace, opts: &Options) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let (title, key) = match opts.kind {
        Kind::Links => ("link angles (degrees)", time::KEY),
        Kind::Counts => ("motor counts", time::KEY),
        Kind::View(v) => (
            match v {
                View::Top => "the tip's path and the arm, from above",
                View::Side => "the tip's path and the arm, from the side",
                View::Front => "the tip's path and the arm, from the front",
            },
            view::KEY,
        ),
    };
    let notes = errors(trace);
    let shown = notes.len().min(MAX_NOTES + 1);
    let footer = if notes.is_empty() { 0 } else { FOOTER_LINE * shown as u32 + 10 };
    let (w, h) = root.dim_in_pixel();
    header(root, pen, trace, title, key, w)?;
    let body = root.margin(HEADER, footer, 0, 0);
    match opts.kind {
        Kind::Links => time::draw(&body, pen, trace, false)?,
        Kind::Counts => time::draw(&body, pen, trace, true)?,
        Kind::View(v) => view::draw(&body, pen, trace, v)?,
    }
    let mut y = (h - footer + 6) as i32;
    let red = text_style(16.0, colour::ERROR, HPos::Left, VPos::Top);
    for (i, note) in notes.iter().enumerate().take(shown) {
        let text =
            if i == MAX_NOTES { format!("… and {} more errors", notes.len() - MAX_NOTES) } else { note.clone() };
        pen.text(root, &text, (14, y), &red)?;
        y += FOOTER_LINE as i32;
    }
    Ok(())
}

fn header<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    pen: Pen,
    trace: &Trace,
    title: &str,
    key: &str,
    w: u32,
) -> DrawResult<DB> {
    let end = trace.samples.last().map_or(0.0, |s| s.t);
    let name = if trace.source.name.is_empty() { "the trace" } else { &trace.source.name };
    pen.text(root, &format!("{name}: {title}"), (14, 10), &text_style(22.0, colour::INK, HPos::Left, VPos::Top))?;
    let count = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    let facts = format!(
        "{}, {}, {}, {} s",
        trace.robot.name,
        count(trace.segments.len(), "motion"),
        count(trace.samples.len(), "sample"),
        crate::text::fixed(end, 2)
    );
    pen.text(root, &facts, (w as i32 - 14, 12), &text_style(16.0, colour::MUTED, HPos::Right, VPos::Top))?;
    pen.text(root, key, (14, 34), &text_style(14.0, colour::MUTED, HPos::Left, VPos::Top))?;
    Ok(())
}

/// The errors to print at the foot: the program's, each with its line;
/// for a trace without diagnostics, its failing statements'.
fn errors(trace: &Trace) -> Vec<String> {
    let from_notes: Vec<String> = trace
        .diagnostics
        .iter()
        .filter(|n| n.severity == "error")
        .map(|n| match n.line {
            Some(l) => format!("line {l}: {} {}", n.code, n.message),
            None => format!("{} {}", n.code, n.message),
        })
        .collect();
    if !from_notes.is_empty() {
        return from_notes;
    }
    trace
        .segments
        .iter()
        .filter_map(|s| s.error.as_ref().map(|e| format!("line {}: {} {}", s.line, e.code, e.message)))
        .collect()
}

/// A segment's time span: from the end of the sample before its first to
/// the end of its last (a segment without samples is an instant).
fn span(trace: &Trace, seg: &Segment) -> (f64, f64) {
    let t = |i: usize| trace.samples.get(i).map_or(0.0, |s| s.t);
    let start = t(seg.first_sample.saturating_sub(1).min(trace.samples.len().saturating_sub(1)));
    let end = if seg.samples == 0 { start } else { t(seg.first_sample + seg.samples - 1) };
    (start, end)
}

/// Tick labels: at most `prec` decimals, trailing zeros trimmed.
fn tick(x: f64, prec: usize) -> String {
    let s = crate::text::fixed(x, prec);
    if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_format_follows_the_extension() {
        assert_eq!(Format::from_path(Path::new("a/b.svg")), Some(Format::Svg));
        assert_eq!(Format::from_path(Path::new("b.PNG")), Some(Format::Png));
        assert_eq!(Format::from_path(Path::new("b.pdf")), None);
        assert_eq!(Format::from_path(Path::new("svg")), None);
    }

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(2.5, 2), "2.5");
        assert_eq!(tick(10.0, 2), "10");
        assert_eq!(tick(-0.0001, 2), "0");
        assert_eq!(tick(0.30000000000000004, 2), "0.3");
    }

    #[test]
    fn the_font_loads() {
        assert!(font().is_ok());
    }
}
