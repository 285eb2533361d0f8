//! `rhino ros` on a pseudo-terminal that is its controlling terminal: the
//! prompt, Tab completion, MODIFY's line put into the editor, questions,
//! NEW asking for N, O, A and P, Ctrl-C and Ctrl-D, the history file.

use std::fs::File;
use std::io::{self, Read, Write};
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{self, Receiver};
use std::time::{Duration, Instant};

const PATIENCE: Duration = Duration::from_secs(30);

#[path = "../common/pty.rs"]
mod pty;
use pty::open_pty;

/// What was written, without escape sequences: the text as it went by.
fn plain(bytes: &[u8]) -> String {
    let text = String::from_utf8_lossy(bytes);
    let mut out = String::new();
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '\x1b' {
            if chars.next_if_eq(&'[').is_some() {
                for p in chars.by_ref() {
                    if ('\x40'..='\x7e').contains(&p) {
                        break;
                    }
                }
            } else {
                chars.next();
            }
        } else if c != '\r' {
            out.push(c);
        }
    }
    out
}

pub struct Session {
    child: Child,
    master: File,
    output: Receiver<Vec<u8>>,
    written: Vec<u8>,
    /// Where the text looked at so far ends.
    seen: usize,
}

impl Session {
    /// `rhino ros ARGS` in `dir`, with its history under `dir/data` and
    /// its recovery files under `dir/state`.
    pub fn start(dir: &Path, args: &[&str]) -> Session {
        let (master, slave) = open_pty(100, 30);
        let master = File::from(master);
        let mut command = Command::new(env!("CARGO_BIN_EXE_rhino"));
        command
            .current_dir(dir)
            .arg("ros")
            .args(args)
            .env("TERM", "xterm")
            .env("NO_COLOR", "1")
            .env("XDG_DATA_HOME", dir.join("data"))
            .env("XDG_STATE_HOME", dir.join("state"))
            .stdin(Stdio::from(slave.try_clone().unwrap()))
            .stdout(Stdio::from(slave.try_clone().unwrap()))
            .stderr(Stdio::from(slave));
        // SAFETY: only async-signal-safe calls between fork and exec.
        unsafe {
            command.pre_exec(|| {
                if libc::setsid() < 0 || libc::ioctl(0, libc::TIOCSCTTY, 0) < 0 {
                    return Err(io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let child = command.spawn().unwrap();
        drop(command);
        let mut reader = master.try_clone().unwrap();
        let (tx, output) = mpsc::channel();
        std::thread::spawn(move || {
            let mut buf = [0u8; 1 << 16];
            while let Ok(n @ 1..) = reader.read(&mut buf) {
                if tx.send(buf[..n].to_vec()).is_err() {
                    break;
                }
            }
        });
        Session { child, master, output, written: Vec::new(), seen: 0 }
    }

    pub fn send(&mut self, keys: &str) {
        self.master.write_all(keys.as_bytes()).unwrap();
    }

    /// Waits until `text` appears after what was waited for last; the text
    /// up to and including it.
    pub fn expect(&mut self, text: &str) -> String {
        let deadline = Instant::now() + PATIENCE;
        loop {
            let all = plain(&self.written);
            if let Some(at) = all.get(self.seen..).and_then(|rest| rest.find(text)) {
                let upto = self.seen + at + text.len();
                let got = all[self.seen..upto].to_string();
                self.seen = upto;
                return got;
            }
            assert!(Instant::now() < deadline, "no {text:?} after:\n{}", all.get(self.seen..).unwrap_or(""));
            if let Ok(bytes) = self.output.recv_timeout(Duration::from_millis(50)) {
                self.written.extend(bytes);
            }
        }
    }

    /// `kill -9`: no handler runs, nothing is put back.
    pub fn kill(&mut self) {
        self.child.kill().unwrap();
        self.child.wait().unwrap();
    }

    pub fn finish(&mut self) -> Option<i32> {
        let deadline = Instant::now() + PATIENCE;
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return status.code();
            }
            assert!(Instant::now() < deadline, "the monitor did not end:\n{}", plain(&self.written));
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
