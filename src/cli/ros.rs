//! `rhino ros`: the monitor at a terminal (rustyline: history, Tab
//! completion, a line edited in place) or reading a script. The monitor
//! itself, its modes and commands, is `rhino::monitor`'s; here are the
//! questions it asks, the simulator and the arm it hands over to, and the
//! exit status. Signals and the terminal's modes are `ros_signals`'.

use std::io::{self, IsTerminal};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use crossbeam_channel::Receiver;
use rhino::monitor::{Config, Disk, Effect, Monitor, Reply};
use rhino::render::Format;
use rustyline::error::ReadlineError;
use rustyline::history::FileHistory;
use rustyline::{
    Cmd, CompletionType, ConditionalEventHandler, Editor, Event, EventContext, EventHandler, KeyEvent, RepeatCount,
};

use super::ros_complete::Helper;
use super::ros_signals::{self as signals, PLAYING, SIMULATING, WRITING};
use super::{files, out};

#[derive(clap::Args)]
pub struct RosArgs {
    /// The program to start with: NAME.rpl and NAME.world.toml (a new program if there is none).
    pub name: Option<PathBuf>,
    /// The world file to start with; default: NAME.world.toml.
    #[arg(long)]
    pub world: Option<PathBuf>,
    /// A robot profile file (default: the world's `robot`, else the XR-2).
    #[arg(long)]
    pub robot: Option<PathBuf>,
    /// Read the commands from this file (as from a pipe: echoed, nothing asked).
    #[arg(long)]
    pub script: Option<PathBuf>,
    /// In a script: go on after a command fails (the exit status is still 1).
    #[arg(long)]
    pub keep_going: bool,
}

/// The disk, as the monitor sees it: bounded reads of regular files,
/// atomic writes through `files::write` (which refuses directories and
/// special files).
struct DiskFiles;

impl Disk for DiskFiles {
    fn read(&mut self, path: &Path) -> io::Result<Vec<u8>> {
        // Not `files::read`: a file the monitor read is one it may save.
        rhino_drive::read_regular(path, files::MAX_SOURCE_BYTES)
    }

    fn write(&mut self, path: &Path, bytes: &[u8]) -> io::Result<()> {
        let _writing = WRITING.lock().unwrap_or_else(|e| e.into_inner());
        files::write(path, bytes)
    }

    fn remove(&mut self, path: &Path) -> io::Result<()> {
        let _writing = WRITING.lock().unwrap_or_else(|e| e.into_inner());
        std::fs::remove_file(path)
    }

    fn make_dir(&mut self, dir: &Path) -> io::Result<()> {
        std::fs::create_dir_all(dir)
    }

    fn exists(&mut self, path: &Path) -> bool {
        path.exists()
    }

    fn list(&mut self, dir: &Path) -> io::Result<Vec<String>> {
        std::fs::read_dir(dir)?.map(|e| e.map(|e| e.file_name().to_string_lossy().into_owned())).collect()
    }
}

/// `$VAR/rhino`, else `~/DEFAULT/rhino`.
fn xdg(var: &str, default: &str) -> Option<PathBuf> {
    let dir = std::env::var_os(var)
        .filter(|d| !d.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").filter(|h| !h.is_empty()).map(|h| PathBuf::from(h).join(default)))?;
    Some(dir.join("rhino"))
}

/// `$XDG_DATA_HOME/rhino/history`, else `~/.local/share/rhino/history`.
fn history_path() -> Option<PathBuf> {
    Some(xdg("XDG_DATA_HOME", ".local/share")?.join("history"))
}

/// `$XDG_STATE_HOME/rhino/recovery`, else `~/.local/state/rhino/recovery`.
fn recovery_dir() -> Option<PathBuf> {
    Some(xdg("XDG_STATE_HOME", ".local/state")?.join("recovery"))
}

pub fn run(args: &RosArgs) -> Result<ExitCode, ExitCode> {
    let interactive = args.script.is_none() && io::stdin().is_terminal();
    let tty = io::stdout().is_terminal();
    let arm_stop = Arc::new(AtomicBool::new(false));
    let config = Config {
        interactive,
        arm_stop: Some(Arc::clone(&arm_stop)),
        robot: args.robot.clone(),
        format: Format::Human { color: tty && std::env::var_os("NO_COLOR").is_none(), ascii: !tty },
        recovery_dir: recovery_dir(),
        ..Config::default()
    };
    let mut monitor = Monitor::new(config, Box::new(DiskFiles));
    if interactive {
        signals::save_terminal();
    }
    let cancelled = signals::install(interactive, arm_stop);
    if interactive {
        monitor.set_runner(Box::new(signals::Threaded { cancelled: cancelled.clone() }));
    }
    // The first check runs as a command does: Ctrl-C stops it.
    signals::command_mode();
    let opened = match (&args.name, &args.world) {
        (Some(name), world) => Some(monitor.open(name, world.as_deref())),
        (None, Some(world)) => Some(monitor.open_world(world)),
        (None, None) => monitor.start_empty().map(|text| Reply { text, ok: true, effect: Effect::None }),
    };
    signals::restore_terminal();
    if let Some(reply) = opened {
        out(&reply.text);
        if !reply.ok {
            return Err(super::io_failure());
        }
    }
    if interactive {
        terminal(&mut monitor, &cancelled)
    } else {
        super::ros_script::script(&mut monitor, args.script.as_deref(), args.keep_going, carry_out)
    }
}

/// The simulator and the arm; `false` when they failed.
fn carry_out(effect: Effect, interactive: bool) -> bool {
    match effect {
        Effect::Sim(trace) => {
            if !io::stdout().is_terminal() {
                out("error: the simulator needs a terminal: run `rhino sim --html OUT.html` for a page\n");
                return false;
            }
            SIMULATING.store(true, Ordering::SeqCst);
            let shown = super::sim_terminal::show(&trace, 0);
            SIMULATING.store(false, Ordering::SeqCst);
            signals::leave_if_asked();
            if super::sim_terminal::take_stop_request() {
                out("the simulator was stopped by a signal\n");
            }
            shown.is_ok()
        }
        Effect::Robot { drive, args } => play(&drive, &args, interactive),
        // Questions are asked only at a terminal (see `terminal`).
        _ => true,
    }
}

/// `rhino-play DRIVE ARGS`, run in this process by the player's library:
/// its checks, its typed confirmation (asked only at a terminal), its
/// journal and its stop on Ctrl-C are the player's own, unchanged.
fn play(drive: &Path, args: &[String], interactive: bool) -> bool {
    let argv = ["rhino-play".into(), drive.as_os_str().to_owned()].into_iter().chain(args.iter().map(Into::into));
    let args = match <rhino_play::Args as clap::Parser>::try_parse_from(argv) {
        Ok(a) => a,
        Err(e) => {
            let _ = e.print();
            return !e.use_stderr();
        }
    };
    let console = rhino_play::shell::Console { can_ask: interactive, stop: Some(signals::play_stop()) };
    PLAYING.store(true, Ordering::SeqCst);
    signals::restore_terminal();
    let code = rhino_play::shell::run(&args, console);
    PLAYING.store(false, Ordering::SeqCst);
    signals::leave_if_asked();
    match code {
        0 => true,
        c => {
            out(&format!("error: the player ended with status {c}, as rhino-play would\n"));
            false
        }
    }
}

/// Ctrl-C at the prompt: notes whether the line was empty (the line
/// editor then clears it, as Ctrl-C does).
struct CtrlC(Arc<AtomicBool>);

impl ConditionalEventHandler for CtrlC {
    fn handle(&self, _: &Event, _: RepeatCount, _: bool, ctx: &EventContext) -> Option<Cmd> {
        self.0.store(ctx.line().is_empty(), Ordering::SeqCst);
        None
    }
}

/// One command (or its confirmed form) run as a command runs: Ctrl-Cs
/// from before forgotten, the terminal quiet while it runs (keys typed
/// ahead kept for the next prompt), and what leaving by a signal says
/// brought up to date.
fn command(monitor: &mut Monitor, cancelled: &Receiver<()>, run: impl FnOnce(&mut Monitor) -> Reply) -> Reply {
    signals::drain(cancelled);
    signals::command_mode();
    let reply = run(monitor);
    signals::restore_terminal();
    signals::set_note(monitor.unsaved_note());
    reply
}

fn terminal(monitor: &mut Monitor, cancelled: &Receiver<()>) -> Result<ExitCode, ExitCode> {
    let config = rustyline::Config::builder().completion_type(CompletionType::List).auto_add_history(false).build();
    let mut editor: Editor<Helper, FileHistory> = Editor::with_config(config).map_err(|e| {
        eprintln!("error: the terminal: {e}");
        super::io_failure()
    })?;
    editor.set_helper(Some(Helper::default()));
    let empty_line = Arc::new(AtomicBool::new(false));
    editor.bind_sequence(KeyEvent::ctrl('C'), EventHandler::Conditional(Box::new(CtrlC(Arc::clone(&empty_line)))));
    let history = history_path();
    if let Some(h) = &history {
        if let Some(dir) = h.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        let _ = editor.load_history(h);
    }
    out("RHINO robot operating system: WORLD, EDIT, RUN; HELP lists the commands\n");
    signals::set_note(monitor.unsaved_note());
    loop {
        if let Some(h) = editor.helper_mut() {
            h.update(monitor.mode(), monitor.frame_names());
        }
        let reply = match editor.readline(&monitor.mode().prompt()) {
            Ok(line) => {
                if !line.trim().is_empty() {
                    let _ = editor.add_history_entry(line.as_str());
                    if let Some(h) = &history {
                        let _ = editor.append_history(h);
                    }
                }
                command(monitor, cancelled, |m| m.execute(&line))
            }
            // Ctrl-C drops the line being typed, as in a shell; at an
            // empty prompt it says how to leave, rather than leaving.
            Err(ReadlineError::Interrupted) => {
                if empty_line.load(Ordering::SeqCst) {
                    out("(Ctrl-C stops a command and clears a line; QUIT or Ctrl-D leaves the monitor)\n");
                }
                continue;
            }
            Err(ReadlineError::Eof) => command(monitor, cancelled, |m| m.execute("QUIT")),
            Err(e) => {
                eprintln!("error: the terminal: {e}");
                return Err(super::io_failure());
            }
        };
        if handle(monitor, &mut editor, cancelled, reply) {
            return Ok(ExitCode::SUCCESS);
        }
    }
}

/// Prints a reply and does what it asks; `true` to leave.
fn handle(
    monitor: &mut Monitor,
    editor: &mut Editor<Helper, FileHistory>,
    cancelled: &Receiver<()>,
    reply: Reply,
) -> bool {
    out(&reply.text);
    let next = match reply.effect {
        Effect::Quit => return true,
        Effect::Confirm { question, then } => match editor.readline(&format!("{question} [y/N] ")) {
            Ok(a) if a.trim().to_ascii_lowercase().starts_with('y') => {
                command(monitor, cancelled, |m| m.execute_confirmed(&then))
            }
            _ => {
                out("not done\n");
                return false;
            }
        },
        Effect::AskFrame { name } => match ask_frame(editor) {
            Some(form) => command(monitor, cancelled, |m| m.execute(&format!("NEW {name} {form}"))),
            None => {
                out("NEW cancelled\n");
                return false;
            }
        },
        Effect::EditLine { n, text } => match editor.readline_with_initial(&format!("{n:>4} "), (&text, "")) {
            Ok(edited) if !edited.trim().is_empty() && edited.trim() != text => {
                command(monitor, cancelled, |m| m.execute(&format!("MODIFY {n} {edited}")))
            }
            Ok(_) => {
                out(&format!("line {n} unchanged\n"));
                return false;
            }
            Err(_) => {
                out(&format!("MODIFY cancelled: line {n} unchanged\n"));
                return false;
            }
        },
        Effect::JogKeys => {
            super::ros_jog::run(monitor, &mut |m, line| {
                let reply = command(m, cancelled, |m| m.execute(line));
                out(&reply.text);
            });
            return false;
        }
        effect => {
            carry_out(effect, true);
            return false;
        }
    };
    handle(monitor, editor, cancelled, next)
}

/// N, O, A and P asked in turn, as the paper's world mode asks them:
/// `n = [..], o = [..], a = [..], p = [..]`; `None` on Ctrl-C or Ctrl-D.
fn ask_frame(editor: &mut Editor<Helper, FileHistory>) -> Option<String> {
    out("the frame's n, o, a vectors and its position p, three numbers each (Ctrl-C cancels)\n");
    let mut parts = Vec::new();
    for key in ["n", "o", "a", "p"] {
        let answer = editor.readline(&format!("  {} = ", key.to_ascii_uppercase())).ok()?;
        let inner = answer.trim().trim_start_matches('[').trim_end_matches(']');
        parts.push(format!("{key} = [{inner}]"));
    }
    Some(parts.join(", "))
}
