//! `rhino-play` against the virtual Mark III on a pseudo-terminal.

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Output, Stdio};
use std::time::{Duration, Instant};

use serialport::SerialPort;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// One playback at a time: the timing test measures real time, and the
/// others must not share the two cores with it.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

struct Vc {
    child: Child,
    stdin: Option<ChildStdin>,
    out: BufReader<std::process::ChildStdout>,
    port: String,
    log: PathBuf,
}

impl Vc {
    fn start(dir: &Path, name: &str, args: &[&str]) -> Vc {
        let log = dir.join(format!("{name}.log"));
        let mut child = Command::new(env!("CARGO_BIN_EXE_rhino"))
            .args(["virtual-mark3", "--exit-on-eof"])
            .args(["--log", log.to_str().unwrap()])
            .args(args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .unwrap();
        let mut out = BufReader::new(child.stdout.take().unwrap());
        let mut port = String::new();
        out.read_line(&mut port).unwrap();
        Vc { stdin: child.stdin.take(), child, out, port: port.trim().to_string(), log }
    }

    /// Ends the controller (end of its input) and returns its final counts
    /// of motors A..F, as `A0 B-189 ...`.
    fn finish(mut self) -> String {
        drop(self.stdin.take());
        let mut rest = String::new();
        self.out.read_to_string(&mut rest).unwrap();
        self.child.wait().unwrap();
        let line =
            rest.lines().find(|l| l.starts_with("final ")).unwrap_or_else(|| panic!("no final line in {rest:?}"));
        line["final ".len()..].split(' ').take(6).collect::<Vec<_>>().join(" ")
    }

    fn moves(&self) -> Vec<String> {
        std::fs::read_to_string(&self.log).unwrap().lines().filter(|l| !l.starts_with('#')).map(String::from).collect()
    }
}

fn scratch_dir(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("rhino-play-{name}-{}", std::process::id()))
}

fn scratch(name: &str) -> PathBuf {
    let dir = scratch_dir(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Compiles an example (with the fast test profile unless `profile` says).
fn compile(dir: &Path, example: &str, profile: Option<&str>) -> PathBuf {
    let out = dir.join(format!("{example}.rhd"));
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_rhino"));
    cmd.current_dir(ROOT).args(["compile", &format!("examples/{example}.rpl"), "-o", out.to_str().unwrap()]);
    if let Some(p) = profile.or(Some("tests/play/fast.toml")).filter(|p| !p.is_empty()) {
        cmd.args(["--robot", p]);
    }
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

fn play(file: &Path, port: &str, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rhino-play"))
        .arg(file)
        .args(["--port", port, "--yes", "--quiet"])
        .args(extra)
        .output()
        .unwrap()
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

/// The commands `rhino dump` lists, in order, and the file's final counts.
fn dumped(file: &Path) -> (Vec<String>, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_rhino")).arg("dump").arg(file).output().unwrap();
    let dump = String::from_utf8(o.stdout).unwrap();
    let commands = dump
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
        .flat_map(|l| l.split(' '))
        .map(String::from)
        .collect();
    let last = dump.lines().rfind(|l| l.starts_with("# end ")).unwrap()["# end ".len()..].to_string();
    (commands, last)
}

/// Asserts what a user relies on after a complete run: the controller
/// executed exactly the dumped commands (`before` it, in an earlier run,
/// the first ones) and its motors rest at the file's final counts.
fn assert_exact(file: &Path, before: Vec<String>, vc: Vc) {
    let (commands, last) = dumped(file);
    let mut all = before;
    all.extend(vc.moves());
    assert_eq!(all, commands, "every command exactly once, in order");
    assert_eq!(vc.finish(), last);
}

#[test]
fn pins_plays_to_the_end_with_exact_counts_and_the_dumped_commands() {
    let _serial = serial();
    completes_exactly_despite("pins", &[]);
    let journal = scratch_dir("pins").join("pins.rhd.journal");
    assert!(!journal.exists(), "a finished run leaves no journal");
}

#[test]
fn a_stalled_motor_stops_playback_naming_it_and_its_line_and_nothing_follows() {
    let _serial = serial();
    let dir = scratch("stall");
    let file = compile(&dir, "pins", None);
    // F (the waist) goes -12 a sample on line 1: it stalls in sample 4.
    let vc = Vc::start(&dir, "vc", &["--speed", "3000", "--stall", "F:-50"]);
    let t = Instant::now();
    let o = play(&file, &vc.port, &[]);
    assert!(t.elapsed() < Duration::from_secs(5), "the stall took {:?} to detect", t.elapsed());
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let msg = text(&o);
    assert!(msg.contains("motor F stalled") && msg.contains("line 1: MOVE PIN1 APPROACH"), "{msg}");
    assert!(msg.contains("sample 4 "), "{msg}");
    // Nothing after the stalled sample: its commands are the last sent.
    let (commands, _) = dumped(&file);
    let moves = vc.moves();
    assert_eq!(moves, commands[..moves.len()].to_vec());
    assert_eq!(moves.len(), 5 * 4, "four commands a sample, samples 0..=4");
    vc.finish();
}

/// Plays the pins example on a fast controller with `faults`: it must
/// complete, exactly.
fn completes_exactly_despite(name: &str, faults: &[&str]) {
    let dir = scratch(name);
    let file = compile(&dir, "pins", None);
    let vc = Vc::start(&dir, "vc", &[&["--speed", "3000"], faults].concat());
    let o = play(&file, &vc.port, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert_exact(&file, vec![], vc);
}

#[test]
fn garbled_replies_are_asked_again_and_the_run_stays_exact() {
    let _serial = serial();
    completes_exactly_despite("garbage", &["--garbage-every", "7"]);
}

#[test]
fn a_dropped_query_byte_is_recovered() {
    let _serial = serial();
    // Byte 1 is the probe `I`; 2..6 are `F-12` CR, 7 and 8 `F?`: drop the `?`.
    completes_exactly_despite("drop-query", &["--drop-byte", "8"]);
}

#[test]
fn a_dropped_command_byte_is_caught_never_skipped_and_resume_finishes_exactly() {
    let _serial = serial();
    let dir = scratch("drop-command");
    let file = compile(&dir, "pins", None);
    // Byte 6 is the carriage return of the first command, `F-12`.
    let vc = Vc::start(&dir, "vc", &["--speed", "3000", "--drop-byte", "6"]);
    let o = play(&file, &vc.port, &[]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("motor F did not start `F-12`"), "{}", text(&o));
    assert!(vc.moves().is_empty(), "nothing was executed: {:?}", vc.moves());
    let o = play(&file, &vc.port, &["--resume"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert_exact(&file, vec![], vc);
}

#[test]
fn a_garbled_count_stops_playback_and_resume_waits_for_the_operator() {
    let _serial = serial();
    let dir = scratch("garbled");
    let file = compile(&dir, "pins", Some(""));
    // Byte 5 is the `2` of `F-12`: the controller executes `F-1`.
    let vc = Vc::start(&dir, "vc", &["--speed", "150", "--drop-byte", "5"]);
    let o = play(&file, &vc.port, &[]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("garbled"), "{}", text(&o));
    assert_eq!(vc.moves(), vec!["F-1"]);
    let o = play(&file, &vc.port, &["--resume"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("whether motor F moved, and by how much, is not known"), "{}", text(&o));
    vc.finish();
}

#[test]
fn a_hang_up_leaves_a_journal_from_which_resume_finishes_exactly() {
    let _serial = serial();
    let dir = scratch("hangup");
    let file = compile(&dir, "pins", None);
    let vc = Vc::start(&dir, "vc1", &["--speed", "3000", "--hangup-after", "300"]);
    let o = play(&file, &vc.port, &[]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("to continue: rhino-play"), "{}", text(&o));
    let first = vc.moves();
    let at = vc.finish();
    // The arm stayed where the line dropped: a controller that comes back
    // finds the motors there.
    let start: Vec<String> = at.split(' ').map(String::from).collect();
    let vc2 = Vc::start(&dir, "vc2", &["--speed", "3000", "--start", &start.join(",")]);
    let o = play(&file, &vc2.port, &["--resume"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert_exact(&file, first, vc2);
}

#[test]
fn ctrl_c_finishes_the_sample_in_flight_and_says_how_to_resume() {
    let _serial = serial();
    let dir = scratch("ctrl-c");
    let file = compile(&dir, "shuttle", None);
    let vc = Vc::start(&dir, "vc", &["--speed", "3000"]);
    let child = Command::new(env!("CARGO_BIN_EXE_rhino-play"))
        .arg(&file)
        .args(["--port", &vc.port, "--yes", "--quiet"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(700));
    Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("stopped after sample") && out.contains(" samples done"), "{out}");
    assert!(out.contains("to resume: rhino-play") && out.contains("--resume"), "{out}");
    let o = play(&file, &vc.port, &["--resume"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert_exact(&file, vec![], vc);
}

#[test]
fn a_cycling_program_plays_its_cycle_the_given_number_of_times() {
    let _serial = serial();
    let dir = scratch("cycle");
    let file = compile(&dir, "cell", None);
    let vc = Vc::start(&dir, "vc", &["--speed", "3000"]);
    let o = play(&file, &vc.port, &["--cycles", "3"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let (commands, last) = dumped(&file);
    // Segments 0..8 once, then the cycle (segments 8..16) twice more.
    let dump =
        String::from_utf8(Command::new(env!("CARGO_BIN_EXE_rhino")).arg("dump").arg(&file).output().unwrap().stdout)
            .unwrap();
    let cycle_at = dump
        .lines()
        .take_while(|l| !l.starts_with("# cycle:"))
        .filter(|l| !l.starts_with('#') && !l.is_empty())
        .flat_map(|l| l.split(' '))
        .count();
    let mut expected = commands.clone();
    for _ in 0..2 {
        expected.extend_from_slice(&commands[cycle_at..]);
    }
    assert_eq!(vc.moves(), expected);
    assert_eq!(vc.finish(), last);
}

#[test]
fn damaged_or_unsafe_files_are_refused_before_the_port_is_opened() {
    let _serial = serial();
    let dir = scratch("refuse");
    let file = compile(&dir, "pins", None);
    let mut bytes = std::fs::read(&file).unwrap();
    bytes[300] ^= 4;
    let bad = dir.join("bad.rhd");
    std::fs::write(&bad, &bytes).unwrap();
    let o = play(&bad, "/dev/no-such-port", &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("is refused: checksum mismatch") && !text(&o).contains("cannot open"), "{}", text(&o));

    // A file with a valid checksum that leaves the limits.
    let mut f = rhino::drive::read(&std::fs::read(&file).unwrap()).unwrap();
    f.segments[0].steps = vec![[0, 0, 0, 0, 0, -50]; 20];
    f.segments[0].end_counts = [0, 0, 0, 0, 0, -1000];
    f.header.sample_count = f.segments.iter().map(|s| s.steps.len() as u64).sum();
    let unsafe_file = dir.join("unsafe.rhd");
    std::fs::write(&unsafe_file, rhino::drive::encode(&f)).unwrap();
    let o = play(&unsafe_file, "/dev/no-such-port", &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("outside its limits") && !text(&o).contains("cannot open"), "{}", text(&o));
}

#[test]
fn no_controller_on_the_port_is_a_clear_error() {
    let _serial = serial();
    let dir = scratch("silent");
    let file = compile(&dir, "pins", None);
    // A pseudo-terminal with nothing answering on the other side.
    let (_master, slave) = serialport::TTYPort::pair().unwrap();
    let name = slave.name().unwrap();
    let o = play(&file, &name, &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o).contains(&format!("no reply on {name} at 9600 7E2: is the controller on and in host mode?")),
        "{}",
        text(&o)
    );
}

#[test]
fn dry_run_prints_the_command_stream_and_the_estimate() {
    let _serial = serial();
    let dir = scratch("dry");
    let file = compile(&dir, "pins", Some(""));
    let o = Command::new(env!("CARGO_BIN_EXE_rhino-play")).arg(&file).arg("--dry-run").output().unwrap();
    assert!(o.status.success());
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("F-12 E+40 D+48 B-21") && out.contains("# estimated time: 17.2 s a pass"), "{out}");
}

/// With the line rate enforced and the XR-2's motor speed, playback takes
/// at most 1.2 times the lower bound (per sample, the longer of its motion
/// and its bytes' wire time).
#[test]
fn playback_at_9600_baud_is_within_1_2_of_the_lower_bound() {
    let _serial = serial();
    let dir = scratch("timing");
    let file = compile(&dir, "pins", Some(""));
    let vc = Vc::start(&dir, "vc", &["--speed", "150", "--line-rate", "9600"]);
    let o = play(&file, &vc.port, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    // "completed: 59 samples in 18.3 s (lower bound 17.2 s); ..."
    let num = |after: &str| -> f64 { out.split(after).nth(1).unwrap().split(' ').next().unwrap().parse().unwrap() };
    let (took, bound) = (num(" samples in "), num("(lower bound "));
    eprintln!("playback {took} s, lower bound {bound} s, ratio {:.3}", took / bound);
    assert!(took <= 1.2 * bound, "{out}");
    let (_, last) = dumped(&file);
    assert_eq!(vc.finish(), last);
}

#[test]
fn a_file_for_another_controller_is_refused() {
    let _serial = serial();
    let dir = scratch("kind");
    let file = compile(&dir, "pins", None);
    let mut f = rhino::drive::read(&std::fs::read(&file).unwrap()).unwrap();
    f.header.controller.kind = "mark4".into();
    let other = dir.join("mark4.rhd");
    std::fs::write(&other, rhino::drive::encode(&f)).unwrap();
    let o = play(&other, "/dev/no-such-port", &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("compiled for a `mark4` controller"), "{}", text(&o));
}

#[test]
fn listing_ports_works_without_a_file() {
    let _serial = serial();
    let o = Command::new(env!("CARGO_BIN_EXE_rhino-play")).arg("--list-ports").output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let o = Command::new(env!("CARGO_BIN_EXE_rhino-play")).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "no file is a usage error");
}

/// Without `--yes`, on a terminal, playback asks first; anything but `yes`
/// starts nothing.
#[test]
fn on_a_terminal_playback_waits_for_a_typed_yes() {
    use std::io::Write;
    let _serial = serial();
    let dir = scratch("confirm");
    let file = compile(&dir, "pins", None);
    let vc = Vc::start(&dir, "vc", &["--speed", "3000"]);
    for (answer, code) in [("no\n", 1), ("yes\n", 0)] {
        // A pseudo-terminal as standard input, as an operator's would be.
        let (mut terminal, tty) = serialport::TTYPort::pair().unwrap();
        let stdin = std::fs::OpenOptions::new().read(true).open(tty.name().unwrap()).unwrap();
        let child = Command::new(env!("CARGO_BIN_EXE_rhino-play"))
            .arg(&file)
            .args(["--port", &vc.port, "--quiet"])
            .stdin(stdin)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(300));
        terminal.write_all(answer.as_bytes()).unwrap();
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(code), "{answer:?}: {}", text(&o));
        assert!(String::from_utf8_lossy(&o.stderr).contains("Type `yes` to start"), "{}", text(&o));
        if code == 1 {
            assert!(vc.moves().is_empty(), "nothing may move before the operator says yes");
        }
    }
    assert_exact(&file, vec![], vc);
}
