//! `rhino sim`: the graphic simulator, on the terminal
//! ([`super::sim_terminal`]) or as a page (`--html`), of a program or a
//! drive file.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use rhino::trace::Window;
use rhino::viewer::Page;

use crate::Inputs;

/// `rhino sim FILE --html OUT.html [--from K] [--to L]`: the page (of
/// samples K to L), written even when the program has errors (they are
/// the simulator's business), never when an input cannot be read or the
/// page would hold more than [`rhino::viewer::MAX_SAMPLES`]. Written as it
/// is made, atomically.
pub fn run(
    inputs: &Inputs,
    html: Option<PathBuf>,
    from: Option<usize>,
    to: Option<usize>,
) -> Result<ExitCode, ExitCode> {
    let Some(html) = html else {
        use std::io::IsTerminal;
        if !std::io::stdout().is_terminal() {
            eprintln!(
                "error: the terminal simulator needs a terminal; for a page to open in a browser use --html OUT.html, for the samples `rhino trace`"
            );
            return Err(super::io_failure());
        }
        return super::sim_terminal::run(inputs);
    };
    let window = Window { from: from.unwrap_or(0), to: to.unwrap_or(usize::MAX) };
    if window.from > window.to {
        let d = rhino::diag::input::page_window_reversed(window.from, window.to);
        let map = rhino::source::SourceMap::default();
        let _ = rhino::render::render(&mut std::io::stderr().lock(), &map, [&d], super::format(inputs.message_format));
        return Err(ExitCode::from(2));
    }
    let (page, code) = super::trace::load_part::<Page>(inputs, window, Some(rhino::viewer::MAX_SAMPLES))?;
    super::files::write_with(&html, |file| {
        let mut out = std::io::BufWriter::with_capacity(1 << 16, file);
        rhino::viewer::write_page(&page, &mut out)?;
        out.flush()
    })
    .map_err(|e| {
        eprintln!("error: cannot write `{}`: {e}", html.display());
        super::io_failure()
    })?;
    Ok(ExitCode::from(code))
}
