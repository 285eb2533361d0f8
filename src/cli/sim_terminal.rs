//! `rhino sim FILE` on a terminal: the full-screen simulator. The screen
//! and the keys are `rhino::tui`'s; here are the terminal's raw mode and
//! alternate screen, the event loop, and putting the terminal back as it
//! was: on leaving, on Ctrl-C (a key in raw mode; SIGINT, SIGTERM and
//! SIGHUP from elsewhere) and on a panic.

use std::io::{self, Write};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use crossterm::event::{self, Event};
use crossterm::terminal::{self, EnterAlternateScreen, LeaveAlternateScreen};
use crossterm::{cursor, execute};
use ratatui::backend::CrosstermBackend;
use ratatui::layout::Rect;
use ratatui::{Terminal, TerminalOptions, Viewport};
use rhino::trace::Trace;
use rhino::tui::{self, Action, State};

use crate::Inputs;

/// How often the screen is drawn while playing, and how long the loop
/// waits for a key otherwise (a signal is noticed within that).
const FRAME: Duration = Duration::from_millis(33);
const IDLE: Duration = Duration::from_millis(200);

/// The terminal is in raw mode on the alternate screen.
static ENTERED: AtomicBool = AtomicBool::new(false);
/// A signal asked the simulator to stop.
static STOP: AtomicBool = AtomicBool::new(false);

fn enter() -> io::Result<()> {
    terminal::enable_raw_mode()?;
    ENTERED.store(true, Ordering::SeqCst);
    execute!(io::stdout(), EnterAlternateScreen, cursor::Hide)
}

/// Puts the terminal back, once, whoever asks first.
fn leave() {
    if ENTERED.swap(false, Ordering::SeqCst) {
        let _ = execute!(io::stdout(), cursor::Show, LeaveAlternateScreen);
        let _ = terminal::disable_raw_mode();
        let _ = io::stdout().flush();
    }
}

/// Leaves the screen when dropped: on every return from [`run`].
struct Screen;

impl Drop for Screen {
    fn drop(&mut self) {
        leave();
    }
}

/// The screen's size. A terminal that says 0×0 (a serial console) is
/// taken at `COLUMNS` × `LINES`, else 80 × 24; then the screen does not
/// follow a resize.
fn viewport() -> io::Result<Viewport> {
    let (w, h) = terminal::size()?;
    if w > 0 && h > 0 {
        return Ok(Viewport::Fullscreen);
    }
    let env = |name: &str, default: u16| std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default);
    Ok(Viewport::Fixed(Rect::new(0, 0, env("COLUMNS", 80), env("LINES", 24))))
}

pub fn run(inputs: &Inputs) -> Result<ExitCode, ExitCode> {
    let (trace, code) = super::trace::load(inputs)?;
    show(&trace, code)
}

/// A signal from elsewhere stops the simulator (for a process whose
/// handler is someone else's: the monitor's).
pub fn request_stop() {
    STOP.store(true, Ordering::SeqCst);
}

/// Whether a signal stopped the simulator, the request then forgotten
/// (the monitor shows it again after).
pub fn take_stop_request() -> bool {
    STOP.swap(false, Ordering::SeqCst)
}

/// The simulator on `trace` until a key or a signal ends it; `code` is
/// the status to leave with.
pub fn show(trace: &Trace, code: u8) -> Result<ExitCode, ExitCode> {
    let mut state = State::new(trace);
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        leave();
        hook(info);
    }));
    // Only the first handler of a process is set; none is needed after.
    let _ = ctrlc::set_handler(|| STOP.store(true, Ordering::SeqCst));
    let failed = |e: io::Error| {
        leave();
        eprintln!("error: the terminal: {e}");
        super::io_failure()
    };
    let viewport = viewport().map_err(failed)?;
    let _screen = Screen;
    enter().map_err(failed)?;
    let mut terminal =
        Terminal::with_options(CrosstermBackend::new(io::stdout()), TerminalOptions { viewport }).map_err(failed)?;
    play(&mut terminal, trace, &mut state).map_err(failed)?;
    // Stopped by a signal: the shell's status for an interrupted command.
    if STOP.load(Ordering::SeqCst) {
        return Ok(ExitCode::from(130));
    }
    Ok(ExitCode::from(code))
}

/// Draws, waits for a key or the next frame, moves the clock on; until a
/// key or a signal says to stop.
fn play(terminal: &mut Terminal<CrosstermBackend<io::Stdout>>, trace: &Trace, state: &mut State) -> io::Result<()> {
    let mut dirty = true;
    let mut last = Instant::now();
    while !STOP.load(Ordering::SeqCst) {
        if dirty {
            terminal.draw(|f| tui::render(f, trace, state))?;
            dirty = false;
        }
        let key = if event::poll(if state.playing() { FRAME } else { IDLE })? { Some(event::read()?) } else { None };
        // The time that went by is played before the key changes anything.
        let now = Instant::now();
        dirty |= state.tick(now - last);
        last = now;
        match key {
            Some(Event::Key(k)) => match state.key(k) {
                Action::Quit => break,
                Action::Redraw => dirty = true,
                Action::Nothing => {}
            },
            Some(Event::Resize(..)) => dirty = true,
            _ => {}
        }
    }
    Ok(())
}
