//! JOG's key sub-mode at a terminal: each arrow key (and Page Up/Down) is
//! one `JOG` line of the monitor, checked and sent as a typed one is; the
//! step is changed with `+` and `-`; `q`, Esc or Ctrl-C go back to the
//! prompt. Raw mode holds only while a key is awaited: a jog runs with
//! the terminal as a command runs (so that Ctrl-C stops it).

use std::io::{self, Write};

use crossterm::event::{self, Event, KeyCode, KeyEvent, KeyEventKind, KeyModifiers};
use crossterm::terminal;
use rhino::monitor::Monitor;

/// The steps `+` and `-` go through, in counts.
const STEPS: [i64; 5] = [1, 5, 10, 20, 50];

/// What a key asks for.
enum Key {
    /// A motor and the sign of its step.
    Jog(char, i64),
    Finer,
    Coarser,
    Leave,
    Other,
}

fn key(k: &KeyEvent) -> Key {
    if k.modifiers.contains(KeyModifiers::CONTROL) && k.code == KeyCode::Char('c') {
        return Key::Leave;
    }
    match k.code {
        KeyCode::Left => Key::Jog('F', -1),
        KeyCode::Right => Key::Jog('F', 1),
        KeyCode::Up => Key::Jog('E', 1),
        KeyCode::Down => Key::Jog('E', -1),
        KeyCode::PageUp => Key::Jog('D', 1),
        KeyCode::PageDown => Key::Jog('D', -1),
        KeyCode::Home => Key::Jog('C', 1),
        KeyCode::End => Key::Jog('C', -1),
        KeyCode::Char('+') | KeyCode::Char('=') => Key::Coarser,
        KeyCode::Char('-') => Key::Finer,
        KeyCode::Char('q') | KeyCode::Esc => Key::Leave,
        _ => Key::Other,
    }
}

/// The next key press, in raw mode only while it is awaited.
fn next_key() -> io::Result<KeyEvent> {
    terminal::enable_raw_mode()?;
    let got = loop {
        match event::read() {
            Ok(Event::Key(k)) if k.kind != KeyEventKind::Release => break Ok(k),
            Ok(_) => {}
            Err(e) => break Err(e),
        }
    };
    terminal::disable_raw_mode()?;
    got
}

/// The key sub-mode, until it is left.
pub fn run(monitor: &mut Monitor, run_line: &mut dyn FnMut(&mut Monitor, &str)) {
    let mut step = 2;
    super::out(
        "jog keys: Left/Right waist (F), Up/Down shoulder (E), PgUp/PgDn elbow (D), Home/End wrist pitch (C); + and - the step; q, Esc or Ctrl-C to leave\n",
    );
    loop {
        super::out(&format!("jog step {} counts> ", STEPS[step]));
        let _ = io::stdout().flush();
        let k = match next_key() {
            Ok(k) => k,
            Err(e) => {
                super::out(&format!("\nerror: the terminal: {e}\n"));
                return;
            }
        };
        super::out("\n");
        match key(&k) {
            // A refused jog has said why; the next key may do better.
            Key::Jog(motor, sign) => run_line(monitor, &format!("JOG {motor} {:+}", sign * STEPS[step])),
            Key::Finer => step = step.saturating_sub(1),
            Key::Coarser => step = (step + 1).min(STEPS.len() - 1),
            Key::Leave => return,
            Key::Other => {}
        }
    }
}
