//! `rhino ros`'s signals and terminal modes. SIGINT (Ctrl-C while a
//! command runs: the terminal is not raw then) stops the command: its
//! check runs on a thread ([`Threaded`]) that is abandoned, and the prompt
//! comes back with everything the command had changed. SIGTERM and SIGHUP
//! put the terminal back as it was and leave; the recovery file was
//! written ahead of every change, and no write is cut short (they wait for
//! [`WRITING`]). While a command runs the terminal does not echo, so keys
//! typed ahead reach the next prompt as if typed there.

use std::io::{IsTerminal, Write};
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

use nix::sys::termios::{self, InputFlags, LocalFlags, SetArg, SpecialCharacterIndices, Termios};

use crossbeam_channel::{Receiver, Sender};
use rhino::monitor::{Job, Runner};
use rhino::pipeline::Outcome;
use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};

/// The player is running (ROBOT): Ctrl-C asks it to stop where the
/// sample in flight is done ([`play_stop`]), and does not stop the
/// monitor's command.
pub static PLAYING: AtomicBool = AtomicBool::new(false);
/// The player's stop flag, while it runs.
static PLAY_STOP: OnceLock<Arc<AtomicBool>> = OnceLock::new();
/// The simulator is on the screen: a signal stops it first.
pub static SIMULATING: AtomicBool = AtomicBool::new(false);
/// SIGTERM or SIGHUP came while the simulator or the player had the
/// terminal: leave once it is back.
static LEAVE_AFTER: AtomicI32 = AtomicI32::new(0);
/// Held while a file is written: a signal leaves only between writes.
pub static WRITING: Mutex<()> = Mutex::new(());
/// What to say on leaving by a signal: where unsaved changes are kept.
static NOTE: Mutex<String> = Mutex::new(String::new());
/// The terminal as it was when the monitor started.
static ORIGINAL: OnceLock<libc::termios> = OnceLock::new();

/// Keeps the terminal's settings, to put back on leaving however it
/// leaves.
pub fn save_terminal() {
    let stdin = std::io::stdin();
    if stdin.is_terminal()
        && let Ok(t) = termios::tcgetattr(&stdin)
    {
        let _ = ORIGINAL.set(t.into());
    }
}

fn set(t: &Termios) {
    let _ = termios::tcsetattr(std::io::stdin(), SetArg::TCSANOW, t);
}

/// The terminal as it was at the start (cooked, echoing).
pub fn restore_terminal() {
    if let Some(t) = ORIGINAL.get() {
        set(&Termios::from(*t));
    }
}

/// While a command runs: no echo and no line editing, so keys typed ahead
/// wait, unshown, for the next prompt (the line editor reads them as
/// keys); signals on, so Ctrl-C is SIGINT.
pub fn command_mode() {
    let Some(original) = ORIGINAL.get() else { return };
    let mut t = Termios::from(*original);
    t.local_flags &= !(LocalFlags::ECHO | LocalFlags::ICANON | LocalFlags::IEXTEN);
    // Ctrl-C does not flush what was typed ahead.
    t.local_flags |= LocalFlags::ISIG | LocalFlags::NOFLSH;
    t.input_flags &=
        !(InputFlags::ICRNL | InputFlags::IXON | InputFlags::BRKINT | InputFlags::INPCK | InputFlags::ISTRIP);
    t.control_chars[SpecialCharacterIndices::VMIN as usize] = 1;
    t.control_chars[SpecialCharacterIndices::VTIME as usize] = 0;
    set(&t);
}

/// What leaving by a signal says (empty: nothing is unsaved).
pub fn set_note(note: String) {
    *NOTE.lock().unwrap_or_else(|e| e.into_inner()) = note;
}

/// Leaves for `signal`: after any write under way, with the terminal as
/// it was and bracketed paste off, status 128 + the signal.
pub fn leave(signal: i32) -> ! {
    let _writing = WRITING.lock().unwrap_or_else(|e| e.into_inner());
    restore_terminal();
    let name = match signal {
        SIGINT => "interrupted",
        SIGHUP => "the terminal hung up",
        _ => "terminated",
    };
    let note = NOTE.lock().map(|n| n.clone()).unwrap_or_default();
    let mut text = String::new();
    if ORIGINAL.get().is_some() {
        text.push_str("\x1b[?2004l");
    }
    text.push_str(&format!("\nrhino ros: {name}\n{note}"));
    // A terminal that hung up takes nothing: that is fine.
    let _ = std::io::stderr().write_all(text.as_bytes());
    std::process::exit(128 + signal)
}

/// After the simulator or the player gave the terminal back: leave if a
/// SIGTERM or SIGHUP came meanwhile.
pub fn leave_if_asked() {
    match LEAVE_AFTER.load(Ordering::SeqCst) {
        0 => {}
        signal => leave(signal),
    }
}

/// Takes SIGINT, SIGTERM and SIGHUP from now on; the receiver gets a
/// message for each Ctrl-C meant for the command running (at a terminal;
/// a script is interrupted, status 130).
pub fn install(interactive: bool, arm_stop: Arc<AtomicBool>) -> Receiver<()> {
    // The simulator's own handler is not set after this one (one ctrlc
    // handler a process), so it cannot take the signals from the one below.
    let _ = ctrlc::set_handler(|| {});
    let (cancel, cancelled) = crossbeam_channel::bounded(1);
    match signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) {
        Ok(mut signals) => {
            let spawned = std::thread::Builder::new().name("signals".into()).spawn(move || {
                for signal in signals.forever() {
                    on_signal(signal, interactive, &cancel, &arm_stop);
                }
            });
            if let Err(e) = spawned {
                eprintln!("warning: Ctrl-C will not stop a command: {e}");
            }
        }
        Err(e) => eprintln!("warning: Ctrl-C will not stop a command: {e}"),
    }
    cancelled
}

/// The flag the player stops by, cleared for a new run: set on Ctrl-C
/// (and on SIGTERM or SIGHUP, which then leave once it has stopped).
pub fn play_stop() -> Arc<AtomicBool> {
    let stop = PLAY_STOP.get_or_init(|| Arc::new(AtomicBool::new(false)));
    stop.store(false, Ordering::SeqCst);
    Arc::clone(stop)
}

fn stop_playing() {
    if let Some(stop) = PLAY_STOP.get() {
        stop.store(true, Ordering::SeqCst);
    }
}

fn on_signal(signal: i32, interactive: bool, cancel: &Sender<()>, arm_stop: &AtomicBool) {
    let simulating = SIMULATING.load(Ordering::SeqCst);
    let playing = PLAYING.load(Ordering::SeqCst);
    if simulating {
        super::sim_terminal::request_stop();
    }
    if signal == SIGINT {
        // A jog or homing under way stops where its sample is done.
        arm_stop.store(true, Ordering::SeqCst);
        if playing {
            stop_playing();
        } else if simulating {
            // The simulator stops (asked above).
        } else if interactive {
            let _ = cancel.try_send(());
        } else {
            leave(signal);
        }
        return;
    }
    if simulating || playing {
        if playing {
            stop_playing();
        }
        LEAVE_AFTER.store(signal, Ordering::SeqCst);
        return;
    }
    leave(signal);
}

/// Forgets Ctrl-Cs that came when no command ran.
pub fn drain(cancelled: &Receiver<()>) {
    while cancelled.try_recv().is_ok() {}
}

/// Each check on a thread of its own, given up on Ctrl-C: the prompt comes
/// back at once, and the check runs on to its end unseen, its result
/// dropped.
pub struct Threaded {
    pub cancelled: Receiver<()>,
}

impl Runner for Threaded {
    fn run(&mut self, job: Job) -> Option<Result<Outcome, String>> {
        let (tx, rx) = crossbeam_channel::bounded(1);
        let spawned = std::thread::Builder::new().name("check".into()).spawn(move || {
            let _ = tx.send(job.run());
        });
        if let Err(e) = spawned {
            return Some(Err(format!("cannot start the check: {e}")));
        }
        crossbeam_channel::select! {
            recv(rx) -> result => Some(result.unwrap_or_else(|_| Err("the check failed (an internal error, reported above)".into()))),
            recv(self.cancelled) -> _ => None,
        }
    }
}
