//! The fault campaign on a Mark IV: seeded trials of `rhino-play` playing
//! pins for the XR-4 on the virtual Mark IV with a random fault (dropped
//! bytes, garbled replies, late replies, a hang-up) and/or a SIGKILL of the
//! player at a random moment, then continued exactly as the player tells
//! the operator to.
//!
//! What must hold in every trial:
//! - no panic, ever;
//! - the moves the controller made (each `MC` with the destinations it
//!   held) are, in order, the file's samples, each once (an `MC` sent
//!   again after a lost one moves nothing more): never another move;
//! - a run that says exactly where the arm is, is right;
//! - a run that completes leaves every joint motor at the file's counts;
//! - every trial completes: the positions read back leave nothing that
//!   only homing could settle.
//!
//! `cargo test --test campaign_mark4` runs a few trials; the long form,
//! `cargo test --release --test campaign_mark4 -- --ignored`, runs trials
//! for `RHINO_CAMPAIGN_SECONDS` (default 600), seeded by
//! `RHINO_CAMPAIGN_SEED`.

mod rig;

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use rig::{Rig, Rng, advice_args, counts_of, moves, serial, text};

#[derive(Debug)]
struct Trial {
    faults: Vec<String>,
    kill_after_ms: Option<u64>,
}

fn draw(rng: &mut Rng) -> Trial {
    let mut faults = Vec::new();
    let arg = |f: &mut Vec<String>, k: &str, v: u64| f.extend([k.to_string(), v.to_string()]);
    match rng.below(5) {
        0 => {}
        1 => {
            for _ in 0..1 + rng.below(4) {
                arg(&mut faults, "--drop-byte", 2 + rng.below(4000));
            }
        }
        2 => arg(&mut faults, "--garbage-every", 3 + rng.below(12)),
        3 => {
            arg(&mut faults, "--late-every", 4 + rng.below(20));
            arg(&mut faults, "--late-ms", 30 + rng.below(300));
        }
        _ => arg(&mut faults, "--hangup-after", 50 + rng.below(4000)),
    }
    Trial { faults, kill_after_ms: (rng.below(2) == 0).then(|| 100 + rng.below(2500)) }
}

/// The destinations of B..F at each `MC` of `commands` (a log's or a
/// dump's), from `start`.
fn moves_made(start: [i64; 6], commands: impl IntoIterator<Item = String>) -> Vec<[i64; 6]> {
    let mut dest = start;
    let mut out = Vec::new();
    for c in commands {
        let c = c.split(' ').next().unwrap_or("").to_string();
        if let Some(rest) = c.strip_prefix("PD,") {
            let (m, n) = rest.split_once(',').unwrap();
            dest[usize::from(m.as_bytes()[0] - b'A')] = n.parse().unwrap();
        } else if c == "MC" {
            out.push(dest);
        }
    }
    out
}

/// The file's moves and its final counts, from `rhino dump`.
fn file_moves(file: &Path, start: [i64; 6]) -> (Vec<[i64; 6]>, [i64; 6]) {
    let o = Command::new(env!("CARGO_BIN_EXE_rhino")).arg("dump").arg(file).output().unwrap();
    let dump = String::from_utf8(o.stdout).unwrap();
    let commands = dump.lines().filter(|l| !l.starts_with('#') && !l.is_empty()).flat_map(|l| l.split(' '));
    let last = dump.lines().rfind(|l| l.starts_with("# end ")).unwrap();
    (moves_made(start, commands.map(String::from)), counts_of(&last["# end ".len()..]).unwrap())
}

enum Next {
    Done,
    Home(&'static str),
    Run(Vec<String>),
}

fn follow(o: &Output) -> Next {
    let all = text(o);
    if o.status.code() == Some(0) {
        return Next::Done;
    }
    if o.status.code().is_none() {
        return Next::Run(Vec::new());
    }
    for line in all.lines().rev() {
        if let Some(i) = line.find("once it answers: ") {
            return Next::Run(advice_args(&line[i..]).unwrap());
        }
        if line.contains("with --resume") {
            return Next::Run(vec!["--resume".into()]);
        }
        if let Some(i) = line.find("Start the run with: ") {
            return Next::Run(advice_args(&line[i..]).unwrap());
        }
        if (line.starts_with("to continue: ") || line.starts_with("to resume: ") || line.contains(", then: "))
            && let Some(args) = advice_args(line)
        {
            return Next::Run(args);
        }
        if line.contains("Home it: ") {
            return Next::Home("the player said to home it");
        }
    }
    panic!("the player stopped without saying how to go on:\n{all}");
}

fn strs(f: &[String]) -> Vec<&str> {
    f.iter().map(String::as_str).collect()
}

fn run_trial(index: u64, trial: &Trial) -> &'static str {
    let mut rig = Rig::mark4(&format!("campaign4-{index}"), "pins_xr4", 3000.0);
    let origin = [0i64; 6];
    let (want, end) = file_moves(&rig.file, origin);
    let mut faults: Vec<String> = trial.faults.clone();
    let mut vc = rig.controller(&strs(&faults));
    rig.at_start();
    // Moves made by controllers the line hung up on, before this one.
    let mut made: Vec<[i64; 6]> = Vec::new();
    let late_ms = faults.iter().skip_while(|f| *f != "--late-ms").nth(1).map_or(0, |m| m.parse::<u64>().unwrap());
    let limit = 1000.max(3 * late_ms + 200).to_string();
    let mut args: Vec<String> = Vec::new();
    let mut kill = trial.kill_after_ms;
    let mut at = origin;
    for _ in 0..16 {
        let mut all: Vec<&str> = args.iter().map(String::as_str).collect();
        if !args.iter().any(|a| a == "--reply-limit") {
            all.extend(["--reply-limit", &limit]);
        }
        let mut cmd = rig.command(&rig.file, &all);
        let o = rig::output_or_kill(&mut cmd, kill.take());
        let out = text(&o);
        assert!(o.status.code() != Some(101) && !out.contains("panicked"), "trial {index} {trial:?}: a panic:\n{out}");
        let mut so_far = made.clone();
        so_far.extend(moves_made(at, moves(&vc.log)));
        so_far.dedup();
        assert!(
            so_far.len() <= want.len() && so_far[..] == want[..so_far.len()],
            "trial {index} {trial:?}: the controller made a move that is not the file's next:\n{out}"
        );
        let truth = so_far.last().copied().unwrap_or(origin);
        if let Some(l) = out.lines().find(|l| l.starts_with("the arm is at ") && !l.contains("straight line")) {
            let said = counts_of(&l["the arm is at ".len()..]).unwrap();
            assert_eq!(said[1..], truth[1..], "trial {index} {trial:?}: the player misstated the arm:\n{out}");
        }
        if std::fs::read_to_string(&vc.log).unwrap_or_default().contains("# hung up") {
            // The line dropped; a controller that comes back on the port
            // finds the arm where it came to rest.
            let rest = vc.finish();
            made = so_far.clone();
            at = counts_of(&rest).unwrap();
            if let Some(i) = faults.iter().position(|f| f == "--hangup-after") {
                faults.drain(i..i + 2);
            }
            let start = rest.replace(' ', ",");
            vc = rig.controller(&[&strs(&faults)[..], &["--start", &start]].concat());
        }
        match follow(&o) {
            Next::Done => {
                assert_eq!(so_far, want, "trial {index} {trial:?}: completed without every move:\n{out}");
                let rest = counts_of(&vc.finish()).unwrap();
                assert_eq!(rest[1..], end[1..], "trial {index} {trial:?}: completed with the arm elsewhere");
                return "completed";
            }
            // A Mark IV's positions are read back: nothing on the line
            // leaves the player unable to say where the arm is.
            Next::Home(why) => panic!("trial {index} {trial:?}: {why}:\n{out}"),
            Next::Run(next) => args = next,
        }
    }
    panic!("trial {index} {trial:?}: following the player's advice did not end");
}

fn campaign(trials: Option<u64>, seconds: u64) {
    let _serial = serial();
    let seed = std::env::var("RHINO_CAMPAIGN_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0x5eed_1986u64);
    eprintln!("Mark IV fault campaign, seed {seed}");
    let mut rng = Rng(seed | 1);
    let started = Instant::now();
    let mut i = 0;
    let mut ends: BTreeMap<&str, u64> = BTreeMap::new();
    while trials.is_none_or(|n| i < n) && started.elapsed() < Duration::from_secs(seconds) {
        let trial = draw(&mut rng);
        eprintln!("trial {i}: {trial:?}");
        *ends.entry(run_trial(i, &trial)).or_default() += 1;
        i += 1;
    }
    eprintln!("{i} trials in {:.0} s", started.elapsed().as_secs_f64());
    for (how, n) in &ends {
        eprintln!("  {n:>5}  {how}");
    }
}

#[test]
fn a_few_trials_of_faults_and_kills_on_a_mark_iv() {
    campaign(Some(2), 600);
}

#[test]
#[ignore]
fn the_long_campaign_on_a_mark_iv() {
    let seconds = std::env::var("RHINO_CAMPAIGN_SECONDS").ok().and_then(|s| s.parse().ok()).unwrap_or(600);
    campaign(None, seconds);
}
