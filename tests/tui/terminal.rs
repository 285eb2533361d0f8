//! `rhino sim` itself on a pseudo-terminal that is its controlling
//! terminal, of a known size, as an ssh session gives it one: what it
//! draws, the keys it takes, and the terminal it leaves behind. Off a
//! terminal: the hint it gives instead.

use std::fs::File;
use std::io::{self, Read, Write};
use std::os::fd::AsRawFd;
use std::os::unix::process::CommandExt;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

/// Not the snapshots' size: the binary must take the terminal's own.
const SIZE: (u16, u16) = (100, 30);
const PATIENCE: Duration = Duration::from_secs(30);

#[path = "../common/pty.rs"]
mod pty;
use pty::{check, open_pty};

/// The terminal's modes: on Linux the master's are its slave's.
fn modes(master: &File) -> libc::termios {
    // SAFETY: termios is plain data, filled in by tcgetattr (checked).
    unsafe {
        let mut t: libc::termios = std::mem::zeroed();
        check(libc::tcgetattr(master.as_raw_fd(), &mut t), "tcgetattr");
        t
    }
}

fn canonical(t: &libc::termios) -> bool {
    t.c_lflag & libc::ICANON != 0 && t.c_lflag & libc::ECHO != 0
}

/// `rhino ARGS` on its pseudo-terminal, and all it has written there.
struct Session {
    child: Child,
    master: File,
    output: Receiver<Vec<u8>>,
    written: Vec<u8>,
    /// The modes the terminal had before the simulator started.
    cooked: libc::termios,
}

impl Session {
    fn start(args: &[&str]) -> Session {
        let (master, slave) = open_pty(SIZE.0, SIZE.1);
        let master = File::from(master);
        let cooked = modes(&master);
        assert!(canonical(&cooked), "a new terminal is in canonical mode");
        let mut command = Command::new(env!("CARGO_BIN_EXE_rhino"));
        command
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(args)
            .env("TERM", "xterm-256color")
            .env_remove("COLUMNS")
            .env_remove("LINES")
            .stdin(Stdio::from(slave.try_clone().unwrap()))
            .stdout(Stdio::from(slave))
            .stderr(Stdio::piped());
        // A session whose controlling terminal is the slave: /dev/tty, which
        // crossterm asks for the size, is then this terminal, not the one
        // the tests run in.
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
        // Our copies of the slave go with the command: the master's reads
        // end once the child has gone.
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
        Session { child, master, output, written: Vec::new(), cooked }
    }

    fn send(&mut self, keys: &[u8]) {
        self.master.write_all(keys).unwrap();
    }

    /// Reads until the screen satisfies `done`; the screen.
    fn wait_for(&mut self, what: &str, done: impl Fn(&str) -> bool) -> String {
        let deadline = Instant::now() + PATIENCE;
        loop {
            let shown = screen(&self.written, SIZE);
            if done(&shown) {
                return shown;
            }
            assert!(Instant::now() < deadline, "no {what} on the screen:\n{shown}");
            if let Ok(bytes) = self.output.recv_timeout(Duration::from_millis(50)) {
                self.written.extend(bytes);
            }
        }
    }

    /// Waits for the child to end and reads what it wrote last; its status
    /// and what it said on stderr.
    fn finish(&mut self, what: &str) -> (ExitStatus, String) {
        let deadline = Instant::now() + PATIENCE;
        let status = loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                break status;
            }
            assert!(Instant::now() < deadline, "{what} did not end the simulator");
            std::thread::sleep(Duration::from_millis(20));
        };
        loop {
            match self.output.recv_timeout(Duration::from_secs(5)) {
                Ok(bytes) => self.written.extend(bytes),
                Err(RecvTimeoutError::Disconnected) => break,
                Err(RecvTimeoutError::Timeout) => panic!("the terminal stayed open after the simulator ended"),
            }
        }
        let mut stderr = String::new();
        self.child.stderr.take().unwrap().read_to_string(&mut stderr).unwrap();
        (status, stderr)
    }

    /// The terminal as the simulator left it: off the alternate screen,
    /// the cursor shown, the modes it found.
    fn assert_restored(&self) {
        let raw = String::from_utf8_lossy(&self.written);
        assert!(raw.contains("\x1b[?1049h"), "it took the alternate screen");
        assert!(raw.rfind("\x1b[?1049l") > raw.rfind("\x1b[?1049h"), "it left the alternate screen");
        assert!(raw.rfind("\x1b[?25h") > raw.rfind("\x1b[?25l"), "it showed the cursor again");
        let now = modes(&self.master);
        assert!(canonical(&now), "raw mode is off: canonical input and echo again");
        let was = &self.cooked;
        assert_eq!(
            (now.c_iflag, now.c_oflag, now.c_lflag),
            (was.c_iflag, was.c_oflag, was.c_lflag),
            "every mode as it was"
        );
    }

    fn assert_raw(&self) {
        assert!(!canonical(&modes(&self.master)), "the simulator runs in raw mode");
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        // A failed test leaves no simulator behind.
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The screen a stream of output leaves: text at the cursor, the cursor
/// moved by `ESC [ row ; col H`; other sequences (colours, modes) skipped.
fn screen(bytes: &[u8], (w, h): (u16, u16)) -> String {
    let (w, h) = (usize::from(w), usize::from(h));
    let mut cells = vec![vec![' '; w]; h];
    let (mut row, mut col) = (0usize, 0usize);
    let text = String::from_utf8_lossy(bytes);
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\x1b' => {
                if chars.next_if_eq(&'[').is_none() {
                    chars.next();
                    continue;
                }
                let mut params = String::new();
                for p in chars.by_ref() {
                    if ('\x40'..='\x7e').contains(&p) {
                        if p == 'H' {
                            let mut n = params.split(';').map(|v| v.parse::<usize>().unwrap_or(1));
                            row = n.next().unwrap_or(1).saturating_sub(1);
                            col = n.next().unwrap_or(1).saturating_sub(1);
                        } else if p == 'J' && params == "2" {
                            cells = vec![vec![' '; w]; h];
                        }
                        break;
                    }
                    params.push(p);
                }
            }
            '\r' => col = 0,
            '\n' => row += 1,
            c if c >= ' ' => {
                if row < h && col < w {
                    cells[row][col] = c;
                }
                col += 1;
            }
            _ => {}
        }
    }
    cells.iter().map(|r| r.iter().collect::<String>().trim_end().to_string() + "\n").collect()
}

/// The number after "sample " on the status line.
fn sample_counter(screen: &str) -> Option<usize> {
    let at = screen.find("│ sample ")? + "│ sample ".len();
    screen[at..].split(' ').next()?.parse().ok()
}

/// The first frame of pins: the listing, the start pose's values, and a
/// timeline across the whole width of the terminal.
fn first_frame(s: &str) -> bool {
    sample_counter(s) == Some(0)
        && s.contains("MOVE PIN1 APPROACH")
        && s.contains("x   238.10")
        && s.contains("paused")
        && s.lines().any(|l| l.starts_with('●') && l.chars().count() == usize::from(SIZE.0))
}

/// `rhino sim examples/pins.rpl`: it draws the program, plays on a space,
/// steps on →, quits on `q` with status 0, and leaves the terminal as it
/// found it.
#[test]
fn the_binary_runs_on_a_terminal_and_restores_it() {
    let mut sim = Session::start(&["sim", "examples/pins.rpl"]);
    let first = sim.wait_for("first frame", first_frame);
    assert!(first.contains("examples/pins.rpl") && first.contains("waist") && first.contains("gripper"), "{first}");
    sim.assert_raw();
    sim.send(b" ");
    sim.wait_for("playing", |s| s.contains("▶ playing") && sample_counter(s) > Some(0));
    sim.send(b"\x1b[C");
    let stepped = sim.wait_for("a step", |s| s.contains("paused") && sample_counter(s) > Some(1));
    assert!(stepped.contains('▶'), "a current line in the listing:\n{stepped}");
    sim.send(b"q");
    let (status, stderr) = sim.finish("`q`");
    assert_eq!(status.code(), Some(0), "{stderr}");
    sim.assert_restored();
}

/// Ctrl-C is a key in raw mode: it quits as `q` does.
#[test]
fn ctrl_c_quits_and_restores_the_terminal() {
    let mut sim = Session::start(&["sim", "examples/pins.rpl"]);
    sim.wait_for("first frame", first_frame);
    sim.send(b"\x03");
    let (status, stderr) = sim.finish("Ctrl-C");
    assert_eq!(status.code(), Some(0), "{stderr}");
    sim.assert_restored();
}

/// A signal from elsewhere (a `kill`, a closed ssh session): the terminal
/// is put back, and the status says it was interrupted.
#[test]
fn a_signal_stops_it_and_restores_the_terminal() {
    let mut sim = Session::start(&["sim", "examples/pins.rpl"]);
    sim.wait_for("first frame", first_frame);
    let pid = libc::pid_t::try_from(sim.child.id()).unwrap();
    // SAFETY: a signal to our own child, which has not been waited for.
    check(unsafe { libc::kill(pid, libc::SIGTERM) }, "kill");
    let (status, stderr) = sim.finish("SIGTERM");
    assert_eq!(status.code(), Some(130), "{stderr}");
    sim.assert_restored();
}

/// Standard output not a terminal (a pipe, a file, CI): one line that
/// says what to use instead, a failing status, no screen and no panic.
#[test]
fn off_a_terminal_it_points_to_the_page_and_the_trace() {
    let out = Command::new(env!("CARGO_BIN_EXE_rhino"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["sim", "examples/pins.rpl"])
        .stdin(Stdio::null())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{stderr}");
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(out.stdout.is_empty(), "nothing on standard output");
    assert_eq!(stderr.lines().count(), 1, "one line:\n{stderr}");
    assert!(stderr.contains("--html") && stderr.contains("rhino trace"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
