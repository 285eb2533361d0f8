//! `rhino ros` in a tmux window, as a person at a terminal has it: keys
//! sent, the screen read, and the shell's own view of the terminal
//! (`stty -a`) once the monitor has gone. Each session has its own tmux
//! server (`-L`), so tests run side by side.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

const PATIENCE: Duration = Duration::from_secs(30);

pub struct Tmux {
    socket: String,
    dir: PathBuf,
}

/// Whether tmux can be run here.
pub fn available() -> bool {
    Command::new("tmux").arg("-V").output().is_ok_and(|o| o.status.success())
}

impl Tmux {
    /// `rhino ros ARGS` in `dir` in a new window; when it ends, the shell
    /// writes its exit status to `dir/status` and `stty -a` to `dir/stty`.
    pub fn start(dir: &Path, args: &[&str]) -> Tmux {
        let socket = format!("rhino-test-{}-{}", std::process::id(), dir.file_name().unwrap().to_string_lossy());
        let script = format!(
            "cd '{dir}' && echo $$ > shell.pid && XDG_STATE_HOME='{dir}/state' XDG_DATA_HOME='{dir}/data' NO_COLOR=1 TERM=xterm '{rhino}' ros {args}; echo $? > status.tmp; stty -a > stty; mv status.tmp status; sleep 600",
            dir = dir.display(),
            rhino = env!("CARGO_BIN_EXE_rhino"),
            args = args.join(" "),
        );
        let ok = Command::new("tmux")
            .args(["-L", &socket, "-f", "/dev/null", "new-session", "-d", "-x", "100", "-y", "40", "sh", "-c", &script])
            .status()
            .unwrap();
        assert!(ok.success(), "tmux new-session");
        Tmux { socket, dir: dir.to_path_buf() }
    }

    fn tmux(&self, args: &[&str]) -> String {
        let out = Command::new("tmux").arg("-L").arg(&self.socket).args(args).output().unwrap();
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    /// Keys as tmux names them (`Enter`, `C-c`), or text with `-l`.
    pub fn keys(&self, keys: &[&str]) {
        let mut args = vec!["send-keys", "-t", "0"];
        args.extend(keys);
        self.tmux(&args);
    }

    pub fn type_line(&self, line: &str) {
        self.tmux(&["send-keys", "-t", "0", "-l", line]);
        self.keys(&["Enter"]);
    }

    /// The window's terminal device.
    pub fn pane_tty(&self) -> String {
        self.tmux(&["display-message", "-p", "-t", "0", "#{pane_tty}"]).trim().to_string()
    }

    pub fn screen(&self) -> String {
        self.tmux(&["capture-pane", "-p", "-t", "0", "-S", "-200"])
    }

    /// Waits until the screen shows `text` (a screen's lines end at their
    /// last character: a prompt's space is not there); the screen.
    pub fn wait_for(&self, text: &str) -> String {
        let deadline = Instant::now() + PATIENCE;
        loop {
            let screen = self.screen();
            if screen.contains(text.trim_end()) {
                return screen;
            }
            assert!(Instant::now() < deadline, "no {text:?} on the screen:\n{screen}");
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// The monitor's process: the shell's child (from `/proc`).
    pub fn monitor_pid(&self) -> i32 {
        let shell: i32 = std::fs::read_to_string(self.dir.join("shell.pid")).unwrap().trim().parse().unwrap();
        for entry in std::fs::read_dir("/proc").unwrap().flatten() {
            let Ok(pid) = entry.file_name().to_string_lossy().parse::<i32>() else { continue };
            let Ok(stat) = std::fs::read_to_string(entry.path().join("stat")) else { continue };
            // `pid (comm) state ppid ...`: the name may hold spaces, so after the last `)`.
            let ppid = stat.rsplit_once(')').and_then(|(_, rest)| rest.split_whitespace().nth(1));
            if ppid.and_then(|p| p.parse::<i32>().ok()) == Some(shell) {
                return pid;
            }
        }
        panic!("no monitor under the shell {shell}")
    }

    /// The monitor's exit status and `stty -a` after it, once it is gone.
    pub fn after(&self) -> (i32, String) {
        let deadline = Instant::now() + PATIENCE;
        loop {
            if let Ok(status) = std::fs::read_to_string(self.dir.join("status")) {
                let stty = std::fs::read_to_string(self.dir.join("stty")).unwrap();
                return (status.trim().parse().unwrap(), stty);
            }
            assert!(Instant::now() < deadline, "the monitor did not end:\n{}", self.screen());
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl Drop for Tmux {
    fn drop(&mut self) {
        self.tmux(&["kill-server"]);
    }
}
