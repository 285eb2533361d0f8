//! The model of the Mark III's execution (`rhino_drive::controller::
//! execution`) against the virtual Mark III: small random drive files,
//! played by `rhino-play` with the line held to 9600 baud and the motors
//! at the profile's speed, and each motor's start and stop as the
//! controller logs them (`--log-times`) held to the model's runs.

mod rig;

use std::cell::{Cell, RefCell};

use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use rhino_drive::controller::execution::{Run, Timing};
use rhino_drive::{self as drive, ControllerKind, DriveFile, MOTORS, Motor, Segment, SegmentKind};
use rig::{Rig, serial, text};

/// The profile's speed and the controller's, counts a second: a 95-count
/// step takes 237.5 ms, some 207 characters' time on the line, and a
/// 2-count step 5 ms, about four: the line and the motors both count.
const SPEED: f64 = 400.0;
const BAUD: u32 = 9600;

/// One move as the controller's timed log gives it.
#[derive(Clone, Copy, Debug)]
struct Logged {
    motor: Motor,
    step: i8,
    start: f64,
    stop: f64,
}

/// The moves of a `--log-times` log: `F-12 start=0.004583 stop=0.084583`.
fn logged(log: &std::path::Path) -> Vec<Logged> {
    rig::moves(log)
        .iter()
        .map(|line| {
            let mut words = line.split(' ');
            let command = words.next().unwrap();
            let mut field = |name: &str| {
                let w = words.next().unwrap_or_else(|| panic!("no {name} in {line:?}"));
                w.strip_prefix(name).and_then(|v| v.strip_prefix('=')).unwrap().parse::<f64>().unwrap()
            };
            let (start, stop) = (field("start"), field("stop"));
            Logged {
                motor: Motor::from_letter(command.chars().next().unwrap()).unwrap(),
                step: command[1..].parse().unwrap(),
                start,
                stop,
            }
        })
        .collect()
}

/// The runs of each motor, in time order: a motor's runs never overlap.
fn by_motor<T: Copy>(items: &[T], motor: impl Fn(&T) -> Motor, start: impl Fn(&T) -> f64) -> Vec<Vec<T>> {
    let mut out = vec![Vec::new(); MOTORS];
    for i in items {
        out[motor(i).index()].push(*i);
    }
    for runs in &mut out {
        runs.sort_by(|a, b| start(a).total_cmp(&start(b)));
    }
    out
}

/// Random samples: steps within ±95 but for ±1 (which the player refuses
/// at this speed and line rate: the motor could be done before its
/// confirmation), a motor idle in about a third of them, the gripper (the
/// template's, the XR-2's A) in most; and a wish per sample to let a motor
/// ahead (granted where the reader allows it).
fn samples() -> impl Strategy<Value = (Vec<[i8; MOTORS]>, Vec<bool>)> {
    let step = || prop_oneof![1 => Just(0i8), 1 => -95i8..=-2, 1 => 2i8..=95];
    // The gripper (A) idle in most samples: no motor goes ahead into or
    // out of its step.
    let gripper = prop_oneof![3 => Just(0i8), 1 => step()];
    let sample = (gripper, prop::array::uniform5(step())).prop_map(|(a, [b, c, d, e, f])| [a, b, c, d, e, f]);
    prop::collection::vec((sample, any::<bool>()), 2..=5).prop_map(|v| v.into_iter().unzip())
}

/// `template`'s header (its profile at [`SPEED`] and [`BAUD`], steps up to
/// 95) with one segment of `steps`, clamped to the limits, and the ahead
/// bits the reader allows where `ahead` asks for them.
fn file_of(template: &DriveFile, steps: &[[i8; MOTORS]], ahead: &[bool]) -> DriveFile {
    let mut file = template.clone();
    let c = &mut file.header.profile.controller;
    (c.baud, c.counts_per_second, c.max_counts_per_command) = (BAUD, SPEED, 95);
    let limits = file.header.profile.limits();
    let mut pos = file.header.start_counts;
    let steps: Vec<[i8; MOTORS]> = steps
        .iter()
        .map(|s| {
            std::array::from_fn(|m| {
                let to = (pos[m] + i32::from(s[m])).clamp(limits[m].min, limits[m].max);
                // A single count is refused at this speed and line rate:
                // the motor could be done before its confirmation.
                let step = if (to - pos[m]).abs() < 2 { 0 } else { (to - pos[m]) as i8 };
                pos[m] += i32::from(step);
                step
            })
        })
        .collect();
    let n = steps.len() as u64;
    file.segments = vec![Segment { kind: SegmentKind::Move, end_counts: pos, steps, ..template.segments[0].clone() }];
    (file.header.segment_count, file.header.sample_count, file.header.cycle_start) = (1, n, None);
    let allowed = drive::verify::ahead_allowed(&file);
    file.ahead = drive::Ahead::none(n);
    for k in (0..n).filter(|&k| allowed.get(k) && ahead[k as usize]) {
        file.ahead.set(k);
    }
    file
}

/// The model's runs of `file`, as `rhino-play` plays it at [`BAUD`], each
/// with the sample it belongs to (a motor that went ahead: the next).
fn model(file: &DriveFile) -> Vec<(usize, Run)> {
    let timing = Timing::of(&file.header.profile.controller, BAUD);
    let mut e = ControllerKind::Mark3.protocol().executor(timing);
    let steps = &file.segments[0].steps;
    let mut runs = Vec::new();
    for (k, s) in steps.iter().enumerate() {
        let next = steps.get(k + 1).filter(|_| file.ahead.get(k as u64));
        runs.extend(e.sample(s, next).runs.into_iter().map(|r| (k, r)));
    }
    runs
}

/// One character at [`BAUD`] (11 bits: 7E2), seconds.
const CHAR: f64 = 11.0 / BAUD as f64;

/// How far a run's start (or end) may be from the model's, relative to
/// the first start of its sample (and a sample's first start relative to
/// the sample before's), both sides: one poll interval, a query
/// and its reply (3 characters, 3.4 ms), and 2 ms for the host's and the
/// controller's latencies. The model takes the host's latency as nil; here
/// each command costs it ~0.2 ms (two processes on a pseudo-terminal, the
/// journal on tmpfs), and a sample holds at most six commands and their
/// polls, one round trip each. A poll more or less than the model's, or a
/// motor started a command too early or too late, is a round trip's
/// characters off: beyond this. Relative to the first command of the whole
/// file the latencies add up (the `drift`, reported, and held only to be
/// never early: the host's latency only ever delays).
const BOUND: f64 = 3.0 * CHAR + 2e-3;

/// The host's latency only delays: no run starts earlier, relative to the
/// file's first command, than the model says, but for the clocks' rounding
/// and a controller that reads a byte a little late (0.5 ms), and for one
/// tie: where a poll falls due just as a motor may go ahead, the player
/// whose clock ran a little late sends the motor first, where the model
/// polls first (a poll's round trip, 3 characters, earlier).
const EARLY: f64 = 3.0 * CHAR + 0.5e-3;

/// How far apart the model's and the controller's times are, seconds.
#[derive(Clone, Copy, Debug, Default)]
struct Worst {
    /// A run's start or end relative to its sample's first start.
    in_sample: f64,
    /// A sample's first start relative to the sample before's.
    between_samples: f64,
    /// A run's start relative to the file's first start (latencies added up).
    drift: f64,
    /// A run's length: its steps at the speed.
    duration: f64,
}

impl Worst {
    fn max(self, o: Worst) -> Worst {
        Worst {
            in_sample: self.in_sample.max(o.in_sample),
            between_samples: self.between_samples.max(o.between_samples),
            drift: self.drift.max(o.drift),
            duration: self.duration.max(o.duration),
        }
    }
}

/// Plays `file` on a fresh controller; the logged runs paired with the
/// model's, motor by motor in time order.
fn play(rig: &mut Rig, file: &DriveFile, case: usize) -> Result<Vec<(usize, Logged, Run)>, TestCaseError> {
    let path = rig.dir.join(format!("case-{case}.rhd"));
    std::fs::write(&path, drive::encode(file)).unwrap();
    drive::read(&std::fs::read(&path).unwrap()).expect("a file the reader takes");
    rig.file = path;
    let vc = rig.controller(&["--log-times"]);
    rig.at_start();
    // The journal's syncs on tmpfs: on a disk each command waits for two,
    // a host latency the model does not have (see the report below).
    let dir = std::env::var("RHINO_TIMES_JOURNAL").unwrap_or("/dev/shm".into());
    let journal = format!("{dir}/rhino-times-{}-{case}.journal", std::process::id());
    let o = rig.play(&["--journal", &journal]);
    let _ = std::fs::remove_file(&journal);
    prop_assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let log = vc.log.clone();
    prop_assert_eq!(vc.finish(), rig.dump().1);
    let (got, want) = (logged(&log), model(file));
    let got_m = by_motor(&got, |g| g.motor, |g| g.start);
    let want_m = by_motor(&want, |r| r.1.motor, |r| r.1.start);
    let mut pairs = Vec::new();
    for m in 0..MOTORS {
        let g: Vec<i8> = got_m[m].iter().map(|g| g.step).collect();
        let w: Vec<i8> = want_m[m].iter().map(|r| r.1.step).collect();
        prop_assert_eq!(&g, &w, "motor {}'s steps", Motor::ALL[m]);
        pairs.extend(got_m[m].iter().zip(&want_m[m]).map(|(g, (k, w))| (*k, *g, *w)));
    }
    pairs.sort_by(|a, b| a.1.start.total_cmp(&b.1.start));
    Ok(pairs)
}

/// How far the logged runs are from the model's.
fn compare(pairs: &[(usize, Logged, Run)], verbose: bool) -> Worst {
    let first = |k: Option<usize>| {
        let of = pairs.iter().filter(|p| k.is_none_or(|k| p.0 == k));
        let g = of.clone().map(|p| p.1.start).fold(f64::INFINITY, f64::min);
        (g, of.map(|p| p.2.start).fold(f64::INFINITY, f64::min))
    };
    let (t0, m0) = first(None);
    let mut worst = Worst::default();
    for &(k, g, w) in pairs {
        let (tk, mk) = first(Some(k));
        let start = (g.start - tk) - (w.start - mk);
        let end = (g.stop - tk) - (w.end - mk);
        let drift = (g.start - t0) - (w.start - m0);
        // The sample's first start against the one before's: the polls
        // and the command between them.
        let between = k.checked_sub(1).map_or(0.0, |j| {
            let (tj, mj) = first(Some(j));
            (tk - tj) - (mk - mj)
        });
        let duration = (g.stop - g.start) - (w.end - w.start);
        if verbose {
            eprintln!(
                "  sample {k} {}{:+}: log {:.6}..{:.6} model {:.6}..{:.6}: in sample {:+.6}, sample {:+.6}, drift {:+.6}",
                g.motor,
                g.step,
                g.start - t0,
                g.stop - t0,
                w.start - m0,
                w.end - m0,
                start,
                between,
                drift
            );
        }
        worst = worst.max(Worst {
            in_sample: start.abs().max(end.abs()),
            between_samples: between.abs(),
            drift: (-drift).max(0.0),
            duration: duration.abs(),
        });
    }
    worst
}

/// A case passes when one of its first five plays does: an OS hiccup
/// (another build on the two cores) delays a play by a few milliseconds
/// here and there, a disagreement of the model's shows in every one. (On
/// an idle machine the first play passes; under a load of 5 on two cores,
/// a case took up to four.)
const PLAYS: usize = 5;

#[test]
fn the_virtual_controller_runs_each_motor_as_the_model_says() {
    let _serial = serial();
    let mut rig = Rig::new("execution-times", "pins", SPEED);
    rig.line_rate = BAUD;
    let template = drive::read(&std::fs::read(&rig.file).unwrap()).unwrap();
    let config = Config { cases: 8, max_shrink_iters: 0, failure_persistence: None, ..Config::default() };
    let mut runner = TestRunner::new(config);
    // The runner takes a `Fn`: the rig, the case number and the worst
    // disagreement are carried across cases in cells.
    let (rig, case, worst) = (RefCell::new(rig), Cell::new(0), Cell::new(Worst::default()));
    let (drift_most, drift_last) = (Cell::new(0.0f64), Cell::new(0.0f64));
    let result = runner.run(&samples(), |(steps, ahead)| {
        case.set(case.get() + 1);
        let file = file_of(&template, &steps, &ahead);
        let mut tries = Vec::new();
        for _ in 0..PLAYS {
            let pairs = play(&mut rig.borrow_mut(), &file, case.get())?;
            let w = compare(&pairs, false);
            let late = pairs.last().map_or(0.0, |(_, g, w)| {
                (g.start - pairs[0].1.start) - (w.start - pairs.iter().map(|p| p.2.start).fold(f64::INFINITY, f64::min))
            });
            drift_most.set(drift_most.get().max(late));
            drift_last.set(late);
            tries.push((w, pairs));
            let ok = w.in_sample <= BOUND && w.between_samples <= BOUND && w.drift <= EARLY && w.duration <= 1e-5;
            if ok {
                break;
            }
        }
        let (w, pairs) = tries.last().unwrap();
        // Runs that started before the sample before them was done.
        let ahead = pairs
            .iter()
            .filter(|(k, g, _)| pairs.iter().any(|(j, before, _)| j + 1 == *k && before.stop > g.start))
            .count();
        eprintln!(
            "case {} ({} runs, {ahead} of them ahead, {} plays): {w:?}, the last run {:.6} s behind the model",
            case.get(),
            pairs.len(),
            tries.len(),
            drift_last.get()
        );
        worst.set(worst.get().max(*w));
        if tries.len() == PLAYS
            && !(w.in_sample <= BOUND && w.between_samples <= BOUND && w.drift <= EARLY && w.duration <= 1e-5)
        {
            compare(pairs, true);
            return Err(TestCaseError::fail(format!(
                "samples {:?}, ahead {:?}: {:?} over {PLAYS} plays, bound {BOUND:.6} s",
                file.segments[0].steps,
                (0..file.ahead.len()).filter(|&k| file.ahead.get(k)).collect::<Vec<_>>(),
                tries.iter().map(|t| t.0).collect::<Vec<_>>()
            )));
        }
        Ok(())
    });
    eprintln!(
        "worst over the cases: {:?}; the last run at most {:.6} s behind the model",
        worst.get(),
        drift_most.get()
    );
    result.unwrap();
}
