//! What `rhino-play` refuses before the first byte, and how it asks.

mod common;
mod rig;

use std::process::{Command, Stdio};
use std::time::Duration;

use rig::{Rig, moves, scratch, serial, text};

fn refused_before_the_port(rig: &Rig, file: &std::path::Path, args: &[&str], says: &str) {
    let mut c = Command::new(rig::rhino_play());
    // The rig's port has no controller behind it: reaching it would say
    // "cannot open".
    c.arg(file).args(["--port", &rig.port, "--yes"]).args(args).env("XDG_STATE_HOME", rig.dir.join("state"));
    let o = c.output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains(says) && !text(&o).contains("cannot open"), "{says}: {}", text(&o));
}

#[test]
fn damaged_or_unsafe_files_are_refused_before_the_port_is_opened() {
    let rig = Rig::new("refuse", "pins", 1000.0);
    rig.at_start();
    let mut bytes = std::fs::read(&rig.file).unwrap();
    bytes[300] ^= 4;
    let bad = rig.dir.join("bad.rhd");
    std::fs::write(&bad, &bytes).unwrap();
    refused_before_the_port(&rig, &bad, &[], "is refused: checksum mismatch");

    // A file with a valid checksum that leaves the limits.
    let mut f = rhino_drive::read(&std::fs::read(&rig.file).unwrap()).unwrap();
    f.segments[0].steps = vec![[0, 0, 0, 0, 0, -50]; 20];
    f.segments[0].end_counts = [0, 0, 0, 0, 0, -1000];
    f.header.sample_count = f.segments.iter().map(|s| s.steps.len() as u64).sum();
    f.ahead = rhino_drive::Ahead::none(f.header.sample_count);
    let unsafe_file = rig.dir.join("unsafe.rhd");
    std::fs::write(&unsafe_file, rhino_drive::encode(&f)).unwrap();
    refused_before_the_port(&rig, &unsafe_file, &[], "outside its limits");

    // Not a file at all.
    refused_before_the_port(&rig, std::path::Path::new("/dev/zero"), &[], "not a regular file");
}

#[test]
fn a_file_for_another_controller_is_refused() {
    let rig = Rig::new("kind", "pins", 1000.0);
    // The controller kind is an enum in the file: give it a variant that
    // this reader does not know (0 is the Mark III, 1 the Mark IV), as a
    // file for a later controller would.
    let f = rhino_drive::read(&std::fs::read(&rig.file).unwrap()).unwrap();
    let mut bytes = std::fs::read(&rig.file).unwrap();
    let controller = postcard::to_allocvec(&f.header.profile.controller).unwrap();
    let at = bytes.windows(controller.len()).position(|w| w == controller.as_slice()).unwrap();
    bytes[at] = 2;
    let n = bytes.len();
    let crc = crc32fast::hash(&bytes[..n - 4]);
    bytes[n - 4..].copy_from_slice(&crc.to_le_bytes());
    let other = rig.dir.join("later.rhd");
    std::fs::write(&other, &bytes).unwrap();
    refused_before_the_port(&rig, &other, &[], "is refused");
}

#[test]
fn motors_too_fast_for_the_confirmation_are_refused_saying_why() {
    // The XR-2 profile's 9600 baud with motors at 3000 counts/s: pins's
    // smallest command, 7 counts, can finish before its reply can leave.
    // Not the built-in, so under a name of its own.
    let dir = scratch("too-fast");
    let o = Command::new(env!("CARGO_BIN_EXE_rhino")).args(["robot", "show"]).output().unwrap();
    let profile = String::from_utf8(o.stdout)
        .unwrap()
        .replace("counts_per_second = 150.0", "counts_per_second = 3000.0")
        .replace("name = \"xr2\"", "name = \"xr2-fast\"");
    std::fs::write(dir.join("fast.toml"), profile).unwrap();
    // The pins' frames alone: at this speed a sample's commands take a
    // large share of its motion, and the staircase the motors then follow
    // carries the pin into the block's hole wall.
    let world = std::fs::read(std::path::Path::new(rig::ROOT).join("examples/pins.world.toml")).unwrap();
    std::fs::write(dir.join("pins.world.toml"), common::frames_only(&world)).unwrap();
    let file = dir.join("pins.rhd");
    let o = Command::new(env!("CARGO_BIN_EXE_rhino"))
        .current_dir(rig::ROOT)
        .args([
            "compile",
            "examples/pins.rpl",
            "--robot",
            dir.join("fast.toml").to_str().unwrap(),
            "--world",
            dir.join("pins.world.toml").to_str().unwrap(),
            "-o",
            file.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let o = Command::new(rig::rhino_play()).arg(&file).args(["--port", "/dev/no-such-port", "--yes"]).output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let msg = text(&o);
    assert!(
        msg.contains("could not tell it from a command lost on the line") && msg.contains("at up to 6000 counts/s"),
        "{msg}"
    );
    assert!(
        msg.contains("a command of 7 counts") && msg.contains("soundly with motors of up to 1527 counts/s"),
        "{msg}"
    );
}

#[test]
fn absurd_arguments_are_usage_errors() {
    for args in
        [&["--baud", "0"][..], &["--cycles", "17723342345328784885"], &["--cycles", "0"], &["--reply-limit", "0"]]
    {
        let o = Command::new(rig::rhino_play()).arg("x.rhd").args(["--port", "p"]).args(args).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o));
        assert!(!text(&o).contains("panicked"), "{}", text(&o));
    }
    let o = Command::new(rig::rhino_play()).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "no file is a usage error");
    let o = Command::new(rig::rhino_play()).arg("--list-ports").output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
}

#[test]
fn cycles_on_a_program_that_does_not_cycle_is_refused() {
    let rig = Rig::new("no-cycle", "pins", 1000.0);
    rig.at_start();
    refused_before_the_port(&rig, &rig.file, &["--cycles", "2"], "--cycles is for a program that cycles");
}

#[test]
fn no_controller_on_the_port_is_a_clear_error() {
    let _serial = serial();
    let rig = Rig::new("silent", "pins", 1000.0);
    // A pseudo-terminal with nothing answering on the other side.
    let (_master, slave) = serialport::TTYPort::pair().unwrap();
    let name = serialport::SerialPort::name(&slave).unwrap();
    std::os::unix::fs::symlink(&name, &rig.port).unwrap();
    rig.at_start();
    let o = rig.play(&["--reply-limit", "100"]);
    assert_eq!(o.status.code(), Some(1));
    let port = &rig.port;
    assert!(
        text(&o).contains(&format!("no reply on {port} at 115200 7E2: is the controller on and in host mode?")),
        "{}",
        text(&o)
    );
}

#[test]
fn dry_run_prints_the_command_stream_and_the_estimate() {
    let file = rig::compile(&scratch("dry"), "pins", None);
    let o = Command::new(rig::rhino_play()).arg(&file).arg("--dry-run").output().unwrap();
    assert!(o.status.success());
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("F-12 E+40 D+48 B-21") && out.contains("# estimated time: 16.7 s a pass"), "{out}");
}

/// Without `--yes`, on a terminal, playback asks first; anything but `yes`
/// starts nothing.
#[test]
fn on_a_terminal_playback_waits_for_a_typed_yes() {
    use std::io::Write;
    let _serial = serial();
    let mut rig = Rig::new("confirm", "pins", 1000.0);
    let vc = rig.controller(&[]);
    rig.at_start();
    for (answer, code) in [("no\n", 1), ("yes\n", 0)] {
        // A pseudo-terminal as standard input, as an operator's would be.
        let (mut terminal, tty) = serialport::TTYPort::pair().unwrap();
        let stdin = std::fs::OpenOptions::new().read(true).open(serialport::SerialPort::name(&tty).unwrap()).unwrap();
        let child = Command::new(rig::rhino_play())
            .arg(&rig.file)
            .args(["--port", &rig.port, "--quiet", "--reply-limit", "200"])
            .env("XDG_STATE_HOME", rig.dir.join("state"))
            .stdin(stdin)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(600));
        terminal.write_all(answer.as_bytes()).unwrap();
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(code), "{answer:?}: {}", text(&o));
        let prompt = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(prompt.contains("Type `yes` to start"), "{}", text(&o));
        // The arm the operator confirms: its profile by name and hash.
        let hash = rhino_drive::hex(&rhino_drive::profile_sha256(
            &rhino_drive::read(&std::fs::read(&rig.file).unwrap()).unwrap().header.profile,
        ));
        let arm = format!("The arm will move (the arm's robot profile: `xr2-bench`, sha256 {})", &hash[..16]);
        assert!(prompt.contains(&arm), "{arm}: {prompt}");
        if code == 1 {
            assert!(moves(&vc.log).is_empty(), "nothing may move before the operator says yes");
        }
    }
    rig.assert_exact(vec![], vc);
}

/// pins × `times`: the task in `REPEAT times`, compiled for `robot`, in
/// the pins world's frames alone: the first pass leaves the pins in their
/// holes, where the next pass's fingers would come down on them.
fn pins_times(rig: &Rig, times: u32, robot: &std::path::Path) -> std::path::PathBuf {
    let body: String = std::fs::read_to_string(format!("{}/examples/pins.rpl", rig::ROOT))
        .unwrap()
        .lines()
        .map(|l| l.trim_start_matches(|c: char| c.is_ascii_digit()).trim())
        .filter(|l| *l != "END")
        .map(|l| format!("{l}\n"))
        .collect();
    let program = rig.dir.join(format!("pins{times}.rpl"));
    std::fs::write(&program, format!("REPEAT {times}\n{body}AGAIN\nEND\n")).unwrap();
    let world = std::fs::read(format!("{}/examples/pins.world.toml", rig::ROOT)).unwrap();
    std::fs::write(rig.dir.join(format!("pins{times}.world.toml")), common::frames_only(&world)).unwrap();
    let file = rig.dir.join(format!("pins{times}.rhd"));
    let o = Command::new(env!("CARGO_BIN_EXE_rhino"))
        .arg("compile")
        .arg(&program)
        .arg("--robot")
        .arg(robot)
        .arg("-o")
        .arg(&file)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", text(&o));
    file
}

/// The time of a character on the 9600-baud 7E2 line (11 bits).
const CHAR_TIME: f64 = 11.0 / 9600.0;

/// The file's samples as `rhino dump` prints them: each motor's command.
fn dumped_samples(file: &std::path::Path) -> Vec<Vec<String>> {
    let o = Command::new(env!("CARGO_BIN_EXE_rhino")).arg("dump").arg(file).output().unwrap();
    let dump = String::from_utf8(o.stdout).unwrap();
    dump.lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
        .map(|l| l.split(' ').filter(|c| *c != ">").map(str::to_string).collect())
        .collect()
}

/// How many of the file's samples let a motor go ahead into the next.
fn ahead_samples(file: &std::path::Path) -> usize {
    let o = Command::new(env!("CARGO_BIN_EXE_rhino")).arg("dump").arg(file).output().unwrap();
    String::from_utf8(o.stdout).unwrap().lines().filter(|l| !l.starts_with('#') && l.ends_with(" >")).count()
}

/// How many counts a command moves its motor.
fn counts(command: &str) -> i32 {
    command[1..].parse::<i32>().unwrap().abs()
}

/// A sample's share of the lower bound: its slowest motor's move, or its
/// commands on the line, whichever is longer; and its largest step.
fn sample_floor(rig: &Rig, steps: &[String]) -> (f64, i32) {
    let largest = steps.iter().map(|c| counts(c)).max().unwrap();
    let chars: usize = steps.iter().map(|c| c.len() + 1).sum();
    ((f64::from(largest) / rig.speed).max(chars as f64 * CHAR_TIME), largest)
}

/// What no schedule can beat on a line that confirms each sample's end
/// before the next starts, as a ratio to the lower bound: per sample, the
/// reply that its last motor is done (one character) and the slowest
/// motor's next command (its characters) on top of its motion.
fn protocol_bound(rig: &Rig, file: &std::path::Path) -> f64 {
    let (mut floor, mut bound) = (0.0, 0.0);
    for steps in dumped_samples(file) {
        let (f, largest) = sample_floor(rig, &steps);
        floor += f;
        bound += f.max(f64::from(largest) / rig.speed + (1 + largest.to_string().len() + 3) as f64 * CHAR_TIME);
    }
    bound / floor
}

/// What a schedule that lets the motors run out of step could reach, as a
/// ratio to the lower bound: each motor on its own still waits, for every
/// step, for the reply that its last one is done and for its next command
/// to cross the line; the busiest motor's chain against the bound. Under
/// 1.0: such a schedule is not held back by the protocol, only by the path
/// it would take (off the one the compiler checked).
fn out_of_step_bound(rig: &Rig, file: &std::path::Path) -> f64 {
    let (mut floor, mut chains) = (0.0, std::collections::BTreeMap::<char, f64>::new());
    for steps in dumped_samples(file) {
        floor += sample_floor(rig, &steps).0;
        for c in &steps {
            let chain = chains.entry(c.chars().next().unwrap()).or_default();
            *chain += f64::from(counts(c)) / rig.speed + (1 + c.len() + 1) as f64 * CHAR_TIME;
        }
    }
    chains.values().copied().fold(0.0, f64::max) / floor
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 { v[n / 2] } else { (v[n / 2 - 1] + v[n / 2]) / 2.0 }
}

/// The benchmark of playback speed (the README's figures): `pins.rhd`
/// and pins × 20 played on the virtual controller with the line rate
/// enforced at the profile's 9600 baud, the motors and the profile at
/// 150 and at 400 counts/s, as the ratio of the playback time to the
/// lower bound the player prints. Run with `cargo test --release --test
/// play_checks -- --ignored --nocapture`; `RHINO_PLAY_BENCH_RUNS` runs of
/// pins (default 5) and `RHINO_PLAY_BENCH_LONG_RUNS` of pins × 20
/// (default 1) at each speed, medians printed; then pins with every sample
/// the reader allows letting a motor ahead, for what that can reach. No
/// time is asserted.
#[test]
#[ignore]
fn playback_time_against_the_lower_bound() {
    let _serial = serial();
    let runs = |var: &str, default: usize| std::env::var(var).ok().and_then(|s| s.parse().ok()).unwrap_or(default);
    let (short, long) = (runs("RHINO_PLAY_BENCH_RUNS", 5), runs("RHINO_PLAY_BENCH_LONG_RUNS", 1));
    for speed in [150.0, 400.0] {
        // The XR-2 profile at this speed and its own 9600 baud.
        let mut rig = Rig::with_profile(&format!("timing-{speed}"), "pins", speed, &|t| {
            t.replace("baud = 115200", "baud = 9600")
        });
        rig.line_rate = 9600;
        let robot = rig.dir.join("test-robot.toml");
        let files = [
            ("pins", rig.file.clone(), short),
            ("pins x 20", pins_times(&rig, 20, &robot), long),
            // What letting motors ahead can reach at most: every sample
            // the reader allows letting them (unchecked against the cell).
            ("pins, every sample ahead", rig.ahead_file(), short),
        ];
        for (name, file, n) in files {
            let mut ratios = Vec::new();
            for _ in 0..n {
                let vc = rig.controller(&[]);
                rig.file = file.clone();
                rig.at_start();
                let o = rig.play(&[]);
                assert_eq!(o.status.code(), Some(0), "{}", text(&o));
                let out = String::from_utf8_lossy(&o.stdout).to_string();
                let line = out.lines().find(|l| l.starts_with("completed: ")).unwrap().to_string();
                let ratio: f64 =
                    line.split("× the lower bound").next().unwrap().rsplit('(').next().unwrap().parse().unwrap();
                eprintln!("{name} at {speed} counts/s: {line}");
                ratios.push(ratio);
                rig.assert_exact(vec![], vc);
            }
            eprintln!(
                "{name} at {speed} counts/s: median {:.3} × the lower bound over {n} runs, {} of {} samples letting a motor ahead (with each sample's end heard before the next starts, at best {:.3}; with the motors out of step, at best {:.3})",
                median(ratios),
                ahead_samples(&file),
                dumped_samples(&file).len(),
                protocol_bound(&rig, &file),
                out_of_step_bound(&rig, &file)
            );
        }
    }
}
