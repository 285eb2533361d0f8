//! The graphic simulator's page: `page.html` with its style, its scripts
//! (`executed.js`, the executed path off the trace's runs; the page's
//! modules in `page/`; `decode.js`, which reads the trace and starts the
//! page) and the trace inlined, compressed (`encode`), one file that opens
//! from the file system with no network (see `README.md` here for the
//! page's contract). Made as the trace is ([`Page`]: the trace's samples
//! go straight into the page's columns) and written as it goes: what a
//! long program's page holds in memory is a few bytes a sample.

mod encode;

use std::io::{self, BufWriter, Write};

use crate::trace::{ProgramRun, Trace, Window};
use rhino_drive::DriveFile;

pub use encode::Columns;

/// A page's data: a trace's other fields, and its samples and segments
/// as the page's columns.
pub struct Page {
    /// The trace, without its samples and segments: they are in `columns`.
    trace: Trace,
    columns: Columns,
}

impl Page {
    /// The page of `trace`.
    pub fn of(trace: &Trace) -> Page {
        Page { trace: trace.without_samples(), columns: Columns::of(trace) }
    }

    /// The page of the samples of a program's run that `window` holds,
    /// made with no sample kept.
    pub(crate) fn of_motion(run: &ProgramRun, window: Window) -> Page {
        let first = window.from;
        let (trace, columns) = Trace::from_motion_into(run, window, Columns::new(first));
        Page { trace, columns }
    }

    /// The page of the samples of a drive file that `window` holds; `None`
    /// as [`Trace::from_drive_part`].
    pub fn of_drive(name: &str, file: &DriveFile, window: Window) -> Option<Page> {
        let (trace, columns) = Trace::from_drive_into(name, file, window, Columns::new(window.from))?;
        Some(Page { trace, columns })
    }

    /// How many bytes its columns hold, before they are compressed.
    pub fn columns_len(&self) -> usize {
        self.columns.bytes()
    }
}

const HTML: &str = include_str!("page.html");
const CSS: &str = include_str!("page.css");
const EXECUTED_JS: &str = include_str!("executed.js");
const DECODE_JS: &str = include_str!("decode.js");

/// The page's modules, in the order they are inlined: together they are
/// the body of one function of the trace (`rhinoPage` in `page.html`), so
/// each sees what those before it define.
const MODULES: [(&str, &str); 7] = [
    ("model.js", include_str!("page/model.js")),
    ("scene.js", include_str!("page/scene.js")),
    ("view.js", include_str!("page/view.js")),
    ("overlays.js", include_str!("page/overlays.js")),
    ("plot.js", include_str!("page/plot.js")),
    ("panel.js", include_str!("page/panel.js")),
    ("controls.js", include_str!("page/controls.js")),
];

/// The most samples one page holds. Its data stays small (a long program
/// repeats its steps, and the page carries differences, compressed: the
/// 60,000 samples of pins × 1000 take well under a megabyte), but the
/// browser holds every sample and the executed path's corners as it
/// draws: past a million samples a page takes many seconds and gigabytes
/// to open, and `rhino sim --html` refuses; `--from` and `--to` make the
/// page of a part.
pub const MAX_SAMPLES: usize = 1_000_000;

/// What goes where a placeholder is.
enum Piece {
    Text(&'static str),
    Modules,
    Trace,
}

const PLACEHOLDERS: [(&str, Piece); 5] = [
    ("/*RHINO_CSS*/", Piece::Text(CSS)),
    ("/*RHINO_EXECUTED_JS*/", Piece::Text(EXECUTED_JS)),
    ("/*RHINO_JS*/", Piece::Modules),
    ("/*RHINO_DECODE_JS*/", Piece::Text(DECODE_JS)),
    ("/*RHINO_TRACE*/", Piece::Trace),
];

/// Writes the page of `trace` into `out` (see [`write_page`]).
pub fn write(trace: &Trace, out: &mut dyn Write) -> io::Result<()> {
    write_page(&Page::of(trace), out)
}

/// Writes `page` into `out`, in one pass over the template (nothing
/// substituted into it is searched again), the trace compressed and put
/// in base64 as it is written.
pub fn write_page(page: &Page, out: &mut dyn Write) -> io::Result<()> {
    let mut rest = HTML;
    while let Some((at, key, piece)) =
        PLACEHOLDERS.iter().filter_map(|(k, p)| rest.find(k).map(|i| (i, *k, p))).min_by_key(|(i, _, _)| *i)
    {
        out.write_all(&rest.as_bytes()[..at])?;
        match piece {
            Piece::Text(text) => out.write_all(text.as_bytes())?,
            Piece::Modules => {
                for (_, module) in MODULES {
                    out.write_all(module.as_bytes())?;
                }
            }
            Piece::Trace => trace_data(page, out)?,
        }
        rest = &rest[at + key.len()..];
    }
    out.write_all(rest.as_bytes())
}

/// The trace as the page carries it: base64 of zlib's deflate of the
/// payload (`encode::payload`), which `decode.js` reads.
fn trace_data(page: &Page, out: &mut dyn Write) -> io::Result<()> {
    let z = flate2::write::ZlibEncoder::new(encode::Base64::new(out), flate2::Compression::best());
    let buffered = encode::payload(&page.trace, &page.columns, BufWriter::with_capacity(1 << 16, z))?;
    let z = buffered.into_inner().map_err(io::IntoInnerError::into_error)?;
    z.finish()?.finish()?;
    Ok(())
}

/// The page, in memory (the CLI writes it with [`write`]).
pub fn page(trace: &Trace) -> String {
    let mut out = Vec::new();
    write(trace, &mut out).expect("writing into memory does not fail");
    String::from_utf8(out).expect("the page is UTF-8")
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_template_has_each_placeholder_once_and_the_assets_none() {
        let mut assets = vec![super::CSS, super::EXECUTED_JS, super::DECODE_JS];
        assets.extend(super::MODULES.iter().map(|(_, m)| *m));
        for (key, _) in &super::PLACEHOLDERS {
            assert_eq!(super::HTML.matches(key).count(), 1, "{key}");
            assert!(assets.iter().all(|a| !a.contains(key)), "{key}");
        }
        for (name, js) in
            super::MODULES.iter().chain([("executed.js", super::EXECUTED_JS), ("decode.js", super::DECODE_JS)].iter())
        {
            assert!(!js.contains("</script"), "{name}");
        }
        assert!(!super::CSS.contains("</style"));
    }

    /// No source file of the page over about 400 lines: each module stays
    /// one that can be read whole.
    #[test]
    fn the_pages_modules_are_short() {
        for (name, js) in
            super::MODULES.iter().chain([("executed.js", super::EXECUTED_JS), ("decode.js", super::DECODE_JS)].iter())
        {
            let lines = js.lines().count();
            assert!(lines <= 400, "{name} has {lines} lines");
        }
    }
}
