//! The fault campaign: seeded trials of `rhino-play` against the virtual
//! Mark III with a random fault (dropped bytes, garbled replies, late
//! replies, a hang-up) and/or a SIGKILL of the player at a random moment,
//! then continued exactly as the player tells the operator to, answering
//! its questions about the arm the way a person would: by looking at it
//! (here, the controller's log of what it executed).
//!
//! What must hold in every trial:
//! - no panic, ever;
//! - a run that says it completed leaves the controller exactly at the
//!   file's final counts, having executed every command exactly once;
//! - no motor ever travels more counts than the file holds for it;
//! - a run that stops says where the arm is, truly, and how to go on, and
//!   doing so reaches the file's end or an explicit "home and start over";
//! - an arm at neither of the two places the player offers for a command
//!   it cannot settle is short of that command alone (a digit lost): the
//!   player was right of every other motor, and said to home it.
//!
//! The summary counts the trials that completed and those homed, by why.
//!
//! `cargo test --test campaign` runs a few trials; the long form,
//! `cargo test --release --test campaign -- --ignored`, runs trials for
//! `RHINO_CAMPAIGN_SECONDS` (default 600). `RHINO_CAMPAIGN_SEED` repeats a
//! campaign; `RHINO_CAMPAIGN_SKIP=N` starts it at trial N.

mod rig;

use std::process::Output;
use std::time::{Duration, Instant};

use rig::{Rig, Rng, Vc, advice_args, counts_of, in_samples, moves, serial, text, travel};

/// One trial's faults, printed when it fails so that it can be re-run.
#[derive(Debug)]
struct Trial {
    faults: Vec<String>,
    /// Milliseconds after the start at which the player is killed.
    kill_after_ms: Option<u64>,
    /// Plays the file with every sample the reader allows letting a motor
    /// go ahead (`Rig::ahead_file`), not the file as compiled.
    ahead: bool,
}

fn draw(rng: &mut Rng) -> Trial {
    let mut faults = Vec::new();
    match rng.below(6) {
        0 => {}
        1 => {
            for _ in 0..1 + rng.below(3) {
                faults.extend(["--drop-byte".to_string(), (2 + rng.below(2500)).to_string()]);
            }
            // A controller that holds a move whose CR is lost.
            if rng.below(2) == 0 {
                faults.push("--hold-partial".to_string());
            }
        }
        2 => faults.extend(["--garbage-every".to_string(), (3 + rng.below(12)).to_string()]),
        3 => faults.extend([
            "--late-every".to_string(),
            (4 + rng.below(20)).to_string(),
            "--late-ms".to_string(),
            (30 + rng.below(500)).to_string(),
        ]),
        4 => faults.extend(["--hangup-after".to_string(), (50 + rng.below(2500)).to_string()]),
        _ => {
            faults.extend(["--drop-byte".to_string(), (2 + rng.below(2500)).to_string()]);
            faults.extend([
                "--late-every".to_string(),
                (5 + rng.below(10)).to_string(),
                "--late-ms".into(),
                "200".into(),
            ]);
        }
    }
    let kill_after_ms = (rng.below(2) == 0).then(|| 200 + rng.below(2800));
    Trial { faults, kill_after_ms, ahead: rng.below(3) != 0 }
}

/// Where the controller's motors come to rest, from its log: the start
/// plus every executed move.
fn resting(start: &[i64; 6], log_moves: &[String]) -> [i64; 6] {
    let mut at = *start;
    for m in log_moves {
        let letter = m.as_bytes()[0];
        if (b'A'..=b'F').contains(&letter) {
            at[usize::from(letter - b'A')] += m[1..].parse::<i64>().unwrap();
        }
    }
    at
}

enum Next {
    Done,
    /// Why the operator homes the arm.
    HomeAndStartOver(&'static str),
    Run(Vec<String>),
}

/// What the player's output tells the operator to do next.
fn follow(o: &Output, start: &[i64; 6], log: &[String]) -> Next {
    let all = text(o);
    if o.status.code() == Some(0) {
        return Next::Done;
    }
    if o.status.code().is_none() {
        // Killed: the operator starts it again, and it says what to do.
        return Next::Run(Vec::new());
    }
    // A reply to no question of the resume stands against either answer:
    // the operator who cannot tell from the arm homes it and starts over.
    if all.contains("--despite-reply") {
        return Next::HomeAndStartOver("a reply to no question of the resume");
    }
    // A question about a command the controller cannot settle: look at
    // the arm, and answer it truly.
    if let Some(i) = all.find(" if `") {
        let line = &all[all[..i].rfind("the arm is at ").unwrap()..];
        let without = counts_of(&line["the arm is at ".len()..]).unwrap();
        let j = line.find(", or at ").unwrap();
        let with = counts_of(&line[j + ", or at ".len()..]).unwrap();
        let truth = resting(start, log);
        let pick = |flag: &str| {
            let l = all.lines().find(|l| l.contains("Look at motor")).unwrap();
            let at = l.find(flag).unwrap();
            let cmd = &l[..at + flag.len()];
            advice_args(&cmd[cmd.rfind("rhino-play ").unwrap()..]).unwrap()
        };
        return if truth == with {
            Next::Run(pick("--assume-sent"))
        } else if truth == without {
            Next::Run(pick("--assume-not-sent"))
        } else {
            // Neither place: the command arrived short (a digit lost). The
            // player must have said so could be, and to home; and it must
            // have been right of every other motor, and of this one's
            // direction and reach.
            assert!(
                all.lines().any(|l| l.contains("Otherwise home it and start over") && l.trim_end().ends_with("--home")),
                "the arm at neither place offered, and the player did not say to home it:\n{all}"
            );
            let moved: Vec<usize> = (0..6).filter(|&m| truth[m] != without[m]).collect();
            let ok = match moved[..] {
                [] => false,
                [m] => {
                    let (got, full) = (truth[m] - without[m], with[m] - without[m]);
                    with.iter().zip(&without).enumerate().all(|(k, (a, b))| k == m || a == b)
                        && got.signum() == full.signum()
                        && got.abs() < full.abs()
                }
                _ => false,
            };
            assert!(
                ok,
                "the arm at {truth:?}, at neither place offered ({without:?}, {with:?}), nor short of the command's one motor:\n{all}"
            );
            Next::HomeAndStartOver("the arm short of a command")
        };
    }
    for line in all.lines().rev() {
        // No reply: the controller was not switched off, so it answers again.
        if let Some(i) = line.find("once it answers: ") {
            return Next::Run(advice_args(&line[i..]).unwrap());
        }
        if line.contains("with --resume") {
            return Next::Run(vec!["--resume".into()]);
        }
        if (line.starts_with("to continue: ") || line.starts_with("to resume: ") || line.contains(", then: "))
            && let Some(args) = advice_args(line)
        {
            return Next::Run(args);
        }
    }
    panic!("the player stopped without saying how to go on:\n{all}");
}

/// How the trial ended: `completed`, or why the arm was homed.
fn run_trial(index: u64, trial: &Trial) -> &'static str {
    let mut rig = Rig::new(&format!("campaign-{index}"), "pins", 1000.0);
    if trial.ahead {
        rig.file = rig.ahead_file();
    }
    let samples = rig.samples();
    let (commands, last, first) = rig.dump();
    let end = counts_of(&last).unwrap();
    let file_travel = travel(&commands);
    let mut faults: Vec<&str> = trial.faults.iter().map(String::as_str).collect();
    let mut vc: Vc = rig.controller(&faults);
    rig.at_start();
    let mut start = counts_of(&first).unwrap();
    let mut executed: Vec<String> = Vec::new();
    // The reply limit is the player's word on the line: the latest a reply
    // can come. Late replies queue behind each other, so give it room.
    let late_ms = trial.faults.iter().skip_while(|f| *f != "--late-ms").nth(1).map_or(0, |m| m.parse::<u64>().unwrap());
    let limit = (1000).max(3 * late_ms + 200).to_string();
    let mut args: Vec<String> = vec![];
    let mut kill = trial.kill_after_ms;
    for _ in 0..16 {
        let mut all: Vec<&str> = args.iter().map(String::as_str).collect();
        if !args.iter().any(|a| a == "--reply-limit") {
            all.extend(["--reply-limit", &limit]);
        }
        let mut cmd = rig.command(&rig.file, &all);
        let o = rig::output_or_kill(&mut cmd, kill.take());
        let out = text(&o);
        assert!(o.status.code() != Some(101) && !out.contains("panicked"), "trial {index} {trial:?}: a panic:\n{out}");
        let log: Vec<String> = executed.iter().cloned().chain(moves(&vc.log)).collect();
        let moved = travel(&log);
        for m in 0..6 {
            assert!(
                moved[m] <= file_travel[m],
                "trial {index} {trial:?}: motor {} moved {} counts, the file holds {}:\n{out}",
                (b'A' + m as u8) as char,
                moved[m],
                file_travel[m]
            );
        }
        // A stop that says exactly where the arm is must be right.
        if let Some(at) =
            out.lines().find(|l| l.starts_with("the arm is at ") && !l.contains(" if ") && !l.contains("once"))
        {
            let said = counts_of(&at["the arm is at ".len()..]).unwrap();
            let truth = resting(&start, &moves(&vc.log));
            assert_eq!(said, truth, "trial {index} {trial:?}: the player misstated the arm:\n{out}");
        }
        if std::fs::read_to_string(&vc.log).unwrap_or_default().contains("# hung up") {
            // The line dropped: the arm stays where it came to rest, and a
            // controller that comes back on the port finds it there.
            executed = log;
            let at = vc.finish();
            start = counts_of(&at).unwrap();
            let at = at.replace(' ', ",");
            let mut again: Vec<&str> = Vec::new();
            let mut f = faults.iter();
            while let Some(&x) = f.next() {
                if x == "--hangup-after" {
                    f.next();
                } else {
                    again.push(x);
                }
            }
            faults = again;
            vc = rig.controller(&[&faults[..], &["--start", &at]].concat());
        }
        match follow(&o, &start, &moves(&vc.log)) {
            Next::Done => {
                assert!(out.contains("completed:"), "trial {index} {trial:?}:\n{out}");
                // A command that lost its only nonzero digit (`E+40` read as
                // `E+0`) executes and moves nothing: not a move.
                let all: Vec<String> = executed
                    .iter()
                    .cloned()
                    .chain(moves(&vc.log))
                    .filter(|m| !m.ends_with("+0") && !m.ends_with("-0"))
                    .collect();
                if let Err(e) = in_samples(&all, &samples, true) {
                    panic!("trial {index} {trial:?}: every command exactly once, sample after sample: {e}:\n{out}");
                }
                assert_eq!(
                    resting(&start, &moves(&vc.log)),
                    end,
                    "trial {index} {trial:?}: completed with the arm elsewhere:\n{out}"
                );
                assert_eq!(vc.finish(), last, "trial {index} {trial:?}");
                return "completed";
            }
            Next::HomeAndStartOver(why) => {
                vc.finish();
                return why;
            }
            Next::Run(next) => args = next,
        }
    }
    panic!("trial {index} {trial:?}: following the player's advice did not end");
}

fn campaign(trials: Option<u64>, seconds: u64) {
    let _serial = serial();
    let seed = std::env::var("RHINO_CAMPAIGN_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0x5eed_1986u64);
    eprintln!("fault campaign, seed {seed}");
    let mut rng = Rng(seed | 1);
    // `RHINO_CAMPAIGN_SKIP=N` draws the first N trials without playing
    // them: a failing trial of a long campaign can be played alone.
    let skip: u64 = std::env::var("RHINO_CAMPAIGN_SKIP").ok().and_then(|s| s.parse().ok()).unwrap_or(0);
    for _ in 0..skip {
        draw(&mut rng);
    }
    let started = Instant::now();
    let mut i = skip;
    let mut ends: std::collections::BTreeMap<&str, u64> = Default::default();
    while trials.is_none_or(|n| i < skip + n) && started.elapsed() < Duration::from_secs(seconds) {
        let trial = draw(&mut rng);
        eprintln!("trial {i}: {trial:?}");
        *ends.entry(run_trial(i, &trial)).or_default() += 1;
        i += 1;
    }
    eprintln!("{} trials in {:.0} s", i - skip, started.elapsed().as_secs_f64());
    for (how, n) in &ends {
        let how = if *how == "completed" { how.to_string() } else { format!("homed and started over: {how}") };
        eprintln!("  {n:>5}  {how}");
    }
}

#[test]
fn a_few_trials_of_faults_and_kills() {
    campaign(Some(3), 600);
}

#[test]
#[ignore]
fn the_long_campaign() {
    let seconds = std::env::var("RHINO_CAMPAIGN_SECONDS").ok().and_then(|s| s.parse().ok()).unwrap_or(600);
    campaign(None, seconds);
}
