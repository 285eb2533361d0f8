//! `rhino ros` reading a script: its lines read ahead on a thread, each
//! echoed with the monitor's prompt and its reply, lines appended in a
//! run checked together.

use std::io::{self, BufRead};
use std::path::Path;
use std::process::ExitCode;

use rhino::monitor::{Effect, Monitor};

use super::out;

/// How many lines a script's reader holds ahead of the monitor, at most.
const AHEAD: usize = 1 << 16;

/// A script's lines, read on a thread of their own as fast as they come,
/// so that a pipe's writer is never held up by the pipe's few kilobytes
/// while a check runs, and every line written meanwhile is there for the
/// next run of appended lines.
struct ScriptLines {
    rx: std::sync::mpsc::Receiver<io::Result<String>>,
    /// An error read after lines taken with it, told once they have run.
    failed: Option<io::Error>,
}

impl ScriptLines {
    fn new(source: Box<dyn io::Read + Send>) -> ScriptLines {
        let (tx, rx) = std::sync::mpsc::sync_channel(AHEAD);
        std::thread::spawn(move || {
            let mut input = io::BufReader::with_capacity(1 << 16, source);
            loop {
                let mut line = String::new();
                let next = match input.read_line(&mut line) {
                    Ok(0) => return,
                    Ok(_) => {
                        if line.ends_with('\n') {
                            line.pop();
                            if line.ends_with('\r') {
                                line.pop();
                            }
                        }
                        Ok(line)
                    }
                    Err(e) => Err(e),
                };
                let stop = next.is_err();
                if tx.send(next).is_err() || stop {
                    return;
                }
            }
        });
        ScriptLines { rx, failed: None }
    }

    /// The next line (waiting for it), and after it every line already
    /// read (never waiting for more: a pipe's writer may be waiting for
    /// the answer); none at the script's end.
    fn read_ahead(&mut self, lines: &mut Vec<String>) -> Result<(), ExitCode> {
        lines.clear();
        let failed = |e: io::Error| {
            eprintln!("error: reading the script: {e}");
            super::io_failure()
        };
        if let Some(e) = self.failed.take() {
            return Err(failed(e));
        }
        match self.rx.recv() {
            Ok(Ok(line)) => lines.push(line),
            Ok(Err(e)) => return Err(failed(e)),
            Err(_) => return Ok(()),
        }
        while lines.len() < AHEAD {
            match self.rx.try_recv() {
                Ok(Ok(line)) => lines.push(line),
                Ok(Err(e)) => {
                    self.failed = Some(e);
                    break;
                }
                Err(_) => break,
            }
        }
        Ok(())
    }
}

/// A script's own comment, shown as it is.
fn comment(line: &str) -> bool {
    line.trim_start().starts_with('#')
}

/// Commands from a file or a pipe: each echoed after its prompt, nothing
/// asked; exit 1 at the first that fails (or at the end, with
/// `--keep-going`). Program lines appended one after another that are
/// already read in are checked together (`Monitor::execute_appends`),
/// each reply as it would have been alone. What needs a device is done
/// by `carry_out` (the simulator, the player), as at a terminal.
pub(super) fn script(
    monitor: &mut Monitor,
    path: Option<&Path>,
    keep_going: bool,
    carry_out: fn(Effect, bool) -> bool,
) -> Result<ExitCode, ExitCode> {
    let source: Box<dyn io::Read + Send> = match path {
        Some(path) => match std::fs::File::open(path) {
            Ok(f) => Box::new(f),
            Err(e) => {
                eprintln!("error: cannot read the script `{}`: {e}", path.display());
                return Err(super::io_failure());
            }
        },
        None => Box::new(io::stdin()),
    };
    let mut input = ScriptLines::new(source);
    let mut failed = false;
    let mut lines: Vec<String> = Vec::new();
    let mut at = 0;
    loop {
        if at == lines.len() {
            input.read_ahead(&mut lines)?;
            at = 0;
            if lines.is_empty() {
                break;
            }
        }
        let line = &lines[at];
        if comment(line) {
            out(&format!("{line}\n"));
            at += 1;
            continue;
        }
        // The program lines that follow, up to a comment.
        let appending = monitor.appends(&lines[at..]);
        let run = at + lines[at..at + appending].iter().position(|l| comment(l)).unwrap_or(appending);
        if run - at >= 2 {
            let prompt = monitor.mode().prompt();
            let replies = monitor.execute_appends(&lines[at..run], !keep_going);
            for (line, reply) in lines[at..].iter().zip(&replies) {
                out(&format!("{prompt}{line}\n"));
                out(&reply.text);
                if !reply.ok {
                    failed = true;
                    if !keep_going {
                        return Ok(ExitCode::from(1));
                    }
                }
            }
            at += replies.len();
            continue;
        }
        out(&format!("{}{line}\n", monitor.mode().prompt()));
        let reply = monitor.execute(line);
        at += 1;
        out(&reply.text);
        let (ok, quit) = match reply.effect {
            Effect::Quit => (reply.ok, true),
            effect => (reply.ok && carry_out(effect, false), false),
        };
        if !ok {
            failed = true;
            if !keep_going {
                return Ok(ExitCode::from(1));
            }
        }
        if quit {
            break;
        }
    }
    Ok(ExitCode::from(u8::from(failed)))
}
