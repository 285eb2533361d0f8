//! `rhino virtual-mark3` as a host sees it: the real binary, spoken to over
//! its pseudo-terminal byte by byte.

use std::io::{BufRead, BufReader, Read, Write};
use std::path::PathBuf;
use std::process::{Child, ChildStdin, ChildStdout, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use serialport::SerialPort;

struct Vc {
    child: Child,
    stdin: Option<ChildStdin>,
    out: BufReader<ChildStdout>,
    port: String,
    log: PathBuf,
}

impl Vc {
    /// Starts the controller with `args` and waits for its port's name.
    /// With `eof`, it ends when its standard input (a pipe) is closed; else
    /// its standard input is /dev/null and only a signal ends it.
    fn start(name: &str, args: &[&str], eof: bool) -> Vc {
        let log = std::env::temp_dir().join(format!("rhino-vc-{name}-{}.log", std::process::id()));
        let mut child = Command::new(env!("CARGO_BIN_EXE_rhino"))
            .arg("virtual-mark3")
            .args(["--log", log.to_str().unwrap()])
            .args(eof.then_some("--exit-on-eof"))
            .args(args)
            .stdin(if eof { Stdio::piped() } else { Stdio::null() })
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .unwrap();
        let mut out = BufReader::new(child.stdout.take().unwrap());
        let mut port = String::new();
        out.read_line(&mut port).unwrap();
        Vc { stdin: child.stdin.take(), child, out, port: port.trim().to_string(), log }
    }

    fn open(&self) -> Box<dyn SerialPort> {
        serialport::new(&self.port, 9600).timeout(Duration::from_secs(1)).open().unwrap()
    }

    fn log(&self) -> String {
        std::fs::read_to_string(&self.log).unwrap()
    }

    /// Waits for the controller to end by itself (at most 3 s) and returns
    /// its exit status and its final line.
    fn wait(mut self) -> (ExitStatus, String) {
        let t = Instant::now();
        let status = loop {
            if let Some(s) = self.child.try_wait().unwrap() {
                break s;
            }
            if t.elapsed() > Duration::from_secs(3) {
                let _ = self.child.kill();
                panic!("the controller did not end");
            }
            std::thread::sleep(Duration::from_millis(10));
        };
        let mut rest = String::new();
        self.out.read_to_string(&mut rest).unwrap();
        let line = rest.lines().find(|l| l.starts_with("final ")).unwrap_or_else(|| panic!("no final line: {rest:?}"));
        (status, line.to_string())
    }

    /// Closes its standard input (with `--exit-on-eof`, that ends it).
    fn finish(mut self) -> String {
        drop(self.stdin.take());
        let (status, line) = self.wait();
        assert!(status.success(), "{status}");
        line
    }

    fn signal(&self, name: &str) {
        let ok = Command::new("kill").args([&format!("-{name}"), &self.child.id().to_string()]).status().unwrap();
        assert!(ok.success());
    }
}

fn ask(port: &mut Box<dyn SerialPort>, bytes: &[u8]) -> u8 {
    port.write_all(bytes).unwrap();
    read_byte(port)
}

fn read_byte(port: &mut Box<dyn SerialPort>) -> u8 {
    let mut b = [0u8; 1];
    port.read_exact(&mut b).unwrap();
    b[0]
}

fn sleep_ms(ms: u64) {
    std::thread::sleep(Duration::from_millis(ms));
}

/// `I` with every switch open: 32 + bits 0..5 all set.
const ALL_OPEN: u8 = 32 + 0b11_1111;

#[test]
fn the_virtual_controller_speaks_the_protocol() {
    let vc = Vc::start("protocol", &["--speed", "1000"], true);
    let mut port = vc.open();
    // The default switches (C, D, E, F at -50) are open at the reference.
    assert_eq!(ask(&mut port, b"I"), ALL_OPEN);
    // A move, at once queried: all 40 counts still to go.
    let r = ask(&mut port, b"E+40\rE?");
    assert!((38..=40).contains(&(r - 32)), "{r}");
    sleep_ms(100);
    assert_eq!(ask(&mut port, b"E?"), 32, "done after 40 ms at 1000 counts/s");
    assert_eq!(ask(&mut port, b"I"), ALL_OPEN, "the shoulder went away from its switch");
    // Past its switch at -50 the shoulder's bit (2) clears.
    port.write_all(b"E-100\r").unwrap();
    sleep_ms(200);
    assert_eq!(ask(&mut port, b"E?"), 32);
    assert_eq!(ask(&mut port, b"I"), ALL_OPEN - 0b100);
    // The waist exactly at its switch: closed too.
    port.write_all(b"F-50\r").unwrap();
    sleep_ms(120);
    assert_eq!(ask(&mut port, b"I"), ALL_OPEN - 0b1100);
    // A count that does not fit the signed byte is refused, not executed;
    // so is a move without its sign.
    assert_eq!(ask(&mut port, b"D+200\rD?"), 32);
    assert_eq!(ask(&mut port, b"D12\rD?"), 32);
    // Beyond 95 remaining the reply stays at 95 + 32.
    assert_eq!(ask(&mut port, b"A+127\rA?"), 127);
    let log = vc.log();
    assert!(log.contains("# protocol error: D+200 does not fit a signed byte"), "{log}");
    assert!(log.contains("# protocol error: motor letter D followed by 0x31"), "{log}");
    let moves: Vec<&str> = log.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(moves, ["E+40", "E-100", "F-50", "A+127"]);
    drop(port);
    assert_eq!(vc.finish(), "final A127 B0 C0 D0 E-60 F-50 G0 H0");
}

#[test]
fn a_count_is_done_only_once_fully_travelled() {
    let vc = Vc::start("encoder", &["--speed", "10"], true);
    let mut port = vc.open();
    port.write_all(b"E+5\r").unwrap();
    // 4.5 counts travelled: one still to go (a rounding model says 0 or 1).
    sleep_ms(450);
    assert_eq!(ask(&mut port, b"E?"), 33);
    sleep_ms(150);
    assert_eq!(ask(&mut port, b"E?"), 32);
    drop(port);
    assert_eq!(vc.finish(), "final A0 B0 C0 D0 E5 F0 G0 H0");
}

#[test]
fn switches_can_be_placed_or_left_out() {
    let vc = Vc::start("switches", &["--speed", "1000", "--switch", "C:-5", "--switch", "G:30"], true);
    let mut port = vc.open();
    assert_eq!(ask(&mut port, b"I"), ALL_OPEN);
    // D, E, F have no switch now: far out, their bits stay set.
    port.write_all(b"D-120\rE-120\rF-120\rC-5\rG+29\r").unwrap();
    sleep_ms(150);
    assert_eq!(ask(&mut port, b"I"), ALL_OPEN - 0b1);
    assert_eq!(ask(&mut port, b"G+1\rI"), ALL_OPEN - 0b1, "G's switch closes once its count is reached");
    sleep_ms(20);
    assert_eq!(ask(&mut port, b"I"), ALL_OPEN - 0b1_0001);
    assert_eq!(ask(&mut port, b"C+1\rI"), ALL_OPEN - 0b1_0001, "C at -4.x reads -5 until -4 is reached");
    sleep_ms(20);
    assert_eq!(ask(&mut port, b"I"), ALL_OPEN - 0b1_0000);
    drop(port);
    vc.finish();

    let vc = Vc::start("no-switches", &["--speed", "1000", "--no-switches"], true);
    let mut port = vc.open();
    port.write_all(b"C-100\rD-100\rE-100\rF-100\r").unwrap();
    sleep_ms(150);
    assert_eq!(ask(&mut port, b"I"), ALL_OPEN);
    drop(port);
    vc.finish();
}

#[test]
fn a_late_reply_comes_after_its_hold_and_before_the_next() {
    let vc = Vc::start("late", &["--speed", "20", "--late-every", "3", "--late-ms", "300"], true);
    let mut port = vc.open();
    assert_eq!(ask(&mut port, b"I"), ALL_OPEN, "reply 1");
    let r = ask(&mut port, b"E+40\rE?");
    assert!((38..=40).contains(&(r - 32)), "reply 2: {r}");
    // Reply 3 (E) is held; reply 4 (D) queues behind it.
    let t = Instant::now();
    port.write_all(b"E?D?").unwrap();
    sleep_ms(100);
    assert_eq!(port.bytes_to_read().unwrap(), 0, "nothing may overtake the late reply");
    // Meanwhile the controller reads and executes.
    port.write_all(b"F+5\r").unwrap();
    sleep_ms(50);
    let log = vc.log();
    assert!(log.contains("\nF+5\n") && log.contains("# reply 3 (0x"), "{log}");
    assert!(log.contains("held back 300 ms"), "{log}");
    let late = read_byte(&mut port);
    let waited = t.elapsed();
    assert!(waited >= Duration::from_millis(300), "{waited:?}");
    // Its value is from when it was asked, not from when it was sent.
    assert!((38..=40).contains(&(late - 32)), "reply 3: {late}");
    assert_eq!(read_byte(&mut port), 32, "reply 4, the D query, after it");
    // The motor kept moving while the reply was held.
    let r = ask(&mut port, b"E?");
    assert!(r - 32 <= 34, "reply 5: {r}");
    drop(port);
    vc.finish();
}

#[test]
fn replies_are_paced_at_the_line_rate_and_garbage_replaces_the_nth() {
    // 2200 baud: 5 ms a character each way.
    let vc = Vc::start("line-rate", &["--line-rate", "2200", "--garbage-every", "4"], true);
    let mut port = vc.open();
    let t = Instant::now();
    port.write_all(&[b'I'; 20]).unwrap();
    let mut replies = [0u8; 20];
    port.read_exact(&mut replies).unwrap();
    let took = t.elapsed();
    assert!(took >= Duration::from_millis(100), "20 characters at 5 ms each took {took:?}");
    for (i, r) in replies.iter().enumerate() {
        assert_eq!(*r, if (i + 1) % 4 == 0 { 0x15 } else { ALL_OPEN }, "reply {}", i + 1);
    }
    drop(port);
    vc.finish();
}

#[test]
fn with_log_times_each_move_says_when_its_motor_started_and_stops() {
    // 2200 baud: 5 ms a character each way; 100 counts/s.
    let args = ["--log-times", "--line-rate", "2200", "--speed", "100", "--stall", "D:-5"];
    let vc = Vc::start("times", &args, true);
    let mut port = vc.open();
    // Each reply is asked for 10 ms after its carriage return: a count on.
    for (bytes, step) in [(&b"E+40\rE?"[..], 40), (b"F-5\rF?", 5), (b"D-20\rD?", 20)] {
        let r = ask(&mut port, bytes) - 32;
        assert!((step - 2..=step).contains(&r), "{r}");
    }
    sleep_ms(450);
    assert_eq!(ask(&mut port, b"E?"), 32);
    drop(port);
    let text = vc.log();
    vc.finish();
    let log: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    let field = |line: &str, name: &str| -> Option<f64> {
        line.split(' ').find_map(|w| w.strip_prefix(name)?.strip_prefix('=')?.parse().ok())
    };
    let (e, f, d) = (log[0], log[1], log[2]);
    assert!(e.starts_with("E+40 start=") && f.starts_with("F-5 start=") && d.starts_with("D-20 start="), "{log:?}");
    assert!(d.ends_with(" stop=never"), "D stalls at -5: {log:?}");
    let (e0, e1) = (field(e, "start").unwrap(), field(e, "stop").unwrap());
    let (f0, f1) = (field(f, "start").unwrap(), field(f, "stop").unwrap());
    // Each at its speed from its carriage return, to the microsecond.
    assert!((e1 - e0 - 0.4).abs() < 2e-6 && (f1 - f0 - 0.05).abs() < 2e-6, "{log:?}");
    // F's carriage return came after `E?`, its reply and `F-5` CR: 7
    // characters, 35 ms, and the host's turn-around.
    assert!((0.035..0.035 + 0.03).contains(&(f0 - e0)), "{log:?}");
}

#[test]
fn without_exit_on_eof_it_ignores_its_input_and_runs_until_a_signal() {
    for signal in ["TERM", "INT"] {
        let mut vc = Vc::start(&format!("signal-{signal}"), &[], false);
        sleep_ms(200);
        assert!(vc.child.try_wait().unwrap().is_none(), "it ended with standard input at /dev/null");
        let mut port = vc.open();
        assert_eq!(ask(&mut port, b"F+3\rI"), ALL_OPEN);
        drop(port);
        vc.signal(signal);
        let (status, line) = vc.wait();
        assert!(status.success(), "SIG{signal}: {status}");
        assert_eq!(line, "final A0 B0 C0 D0 E0 F3 G0 H0");
    }
}

#[test]
fn with_exit_on_eof_it_ends_when_its_input_ends() {
    let vc = Vc::start("eof", &["--start", "A30,F-107", "--speed", "1"], true);
    let mut port = vc.open();
    port.write_all(b"F-10\r").unwrap();
    assert_eq!(ask(&mut port, b"F?"), 42);
    drop(port);
    // The move under way finishes: the final counts are where it comes to rest.
    assert_eq!(vc.finish(), "final A30 B0 C0 D0 E0 F-117 G0 H0");
}

#[test]
fn bad_arguments_exit_2_with_a_message_and_no_panic() {
    let cases: &[(&[&str], &str)] = &[
        (&["--line-rate", "0"], "--line-rate"),
        (&["--line-rate", "-9600"], "--line-rate"),
        (&["--speed", "0"], "--speed"),
        (&["--speed", "-5"], "--speed"),
        (&["--speed", "NaN"], "--speed"),
        (&["--speed", "inf"], "--speed"),
        (&["--late-every", "0", "--late-ms", "10"], "--late-every"),
        (&["--late-every", "2", "--late-ms", "0"], "--late-ms"),
        (&["--late-every", "2"], "--late-ms"),
        (&["--late-ms", "5"], "--late-every"),
        (&["--garbage-every", "0"], "--garbage-every"),
        (&["--drop-byte", "0"], "--drop-byte"),
        (&["--switch", "B:-50"], "--switch"),
        (&["--switch", "C:0"], "--switch"),
        (&["--switch", "C"], "--switch"),
        (&["--switch", "C:x"], "--switch"),
        (&["--switch", "C:-50", "--switch", "C:-40"], "--switch"),
        (&["--switch", "C:-50", "--no-switches"], "--no-switches"),
        (&["--stall", "F"], "--stall"),
        (&["--stall", "Z:5"], "--stall"),
        (&["--stall", "F:1.5"], "--stall"),
        (&["--start", "A30,Q5"], "--start"),
        (&["--start", "F-"], "--start"),
    ];
    for (args, flag) in cases {
        // With `--exit-on-eof` and no input, a wrongly accepted argument
        // shows as a run that ends at once with status 0.
        let o = Command::new(env!("CARGO_BIN_EXE_rhino"))
            .args(["virtual-mark3", "--exit-on-eof"])
            .args(*args)
            .stdin(Stdio::null())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        let first = err.lines().next().unwrap_or_default();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(first.starts_with("error: ") && first.contains(flag), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(o.stdout.is_empty(), "{args:?}: no port is opened");
    }
}
