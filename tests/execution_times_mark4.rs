//! The model of the Mark IV's execution (`controller/mark4_execution.rs`)
//! against the virtual Mark IV: the first samples of pins for the XR-4,
//! played by `rhino-play` with the line held to 9600 baud and the motors
//! at the profile's speed, each `MC` as the controller logs it
//! (`--log-times`: when its carriage return arrived, when its motors
//! stop) held to the model's runs: every motor of a sample starting and
//! ending together, each sample's start after the one before's as the
//! model times its destinations, read-backs, `MC`, `SA` and `PA`s.

mod rig;

use rhino_drive::controller::execution::Timing;
use rhino_drive::{self as drive, ControllerKind, DriveFile, MOTORS, Segment, SegmentKind};
use rig::{Rig, serial, text};

const SPEED: f64 = 400.0;
const BAUD: u32 = 9600;
/// One character at [`BAUD`] (11 bits: 7O2), seconds.
const CHAR: f64 = 11.0 / BAUD as f64;

/// How far a sample's start after the one before's may be from the
/// model's: 2 ms for the host's and the controller's latencies over a
/// sample's dozen questions (the model takes them as nil; each costs
/// ~0.15 ms here, two processes on a pseudo-terminal), and 5 characters.
/// The shortest exchange the model could count wrongly, a read-back of a
/// one-digit position (`PA,B` CR, `8` CR), is 7 characters (8 ms), a
/// status poll more 5 characters and the 5 ms between polls: beyond this.
const BOUND: f64 = 5.0 * CHAR + 2e-3;

/// `MC start=0.104583 stop=0.404583` lines of a `--log-times` log.
fn logged(log: &std::path::Path) -> Vec<(f64, f64)> {
    rig::moves(log)
        .iter()
        .filter(|l| l.starts_with("MC "))
        .map(|l| {
            let field = |name: &str| {
                let w = l.split(' ').find_map(|w| w.strip_prefix(name)).unwrap_or_else(|| panic!("{name} in {l}"));
                w.parse::<f64>().unwrap()
            };
            (field("start="), field("stop="))
        })
        .collect()
}

/// The first `n` samples of `template`'s first segment, alone in a file at
/// [`BAUD`] and [`SPEED`].
fn first_samples(template: &DriveFile, n: usize) -> DriveFile {
    let mut file = template.clone();
    let c = &mut file.header.profile.controller;
    (c.baud, c.counts_per_second) = (BAUD, SPEED);
    c.motor_counts_per_second = [SPEED; MOTORS];
    let steps: Vec<[i8; MOTORS]> = template.segments[0].steps[..n].to_vec();
    let mut end = file.header.start_counts;
    for s in &steps {
        for m in 0..MOTORS {
            end[m] += i32::from(s[m]);
        }
    }
    let count = steps.len() as u64;
    file.segments = vec![Segment { kind: SegmentKind::Move, end_counts: end, steps, ..template.segments[0].clone() }];
    (file.header.segment_count, file.header.sample_count, file.header.cycle_start) = (1, count, None);
    file.ahead = drive::Ahead::none(count);
    file
}

#[test]
fn the_virtual_mark4_runs_each_sample_as_the_model_says() {
    let _serial = serial();
    let mut rig = Rig::mark4("m4-times", "pins_xr4", SPEED);
    let template = drive::read(&std::fs::read(&rig.file).unwrap()).unwrap();
    let file = first_samples(&template, 6);
    let path = rig.dir.join("first.rhd");
    std::fs::write(&path, drive::encode(&file)).unwrap();
    drive::read(&std::fs::read(&path).unwrap()).expect("a file the reader takes");
    rig.file = path;
    rig.line_rate = BAUD;
    let timing = Timing::of(&file.header.profile.controller, BAUD);
    // The model's sample by sample: the motors' common start and end.
    let mut e = ControllerKind::Mark4.protocol().executor(timing);
    let want: Vec<(f64, f64)> = file.segments[0]
        .steps
        .iter()
        .map(|s| {
            let r = e.sample(s, None).runs;
            (r[0].start, r[0].end)
        })
        .collect();
    // A play that an OS hiccup delayed (another test on the two cores) is
    // played again, up to five times; a disagreement of the model's shows
    // in every one.
    let mut worst = Vec::new();
    for _ in 0..5 {
        let vc = rig.controller(&["--log-times"]);
        rig.at_start();
        let journal = format!("/dev/shm/rhino-times4-{}.journal", std::process::id());
        let o = rig.play(&["--journal", &journal, "--baud", &BAUD.to_string()]);
        let _ = std::fs::remove_file(&journal);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o));
        let got = logged(&vc.log);
        vc.finish();
        assert_eq!(got.len(), want.len(), "one `MC` a sample");
        let mut w: f64 = 0.0;
        for k in 0..got.len() {
            // Every motor of the sample ran its span, as the model says.
            let span = (got[k].1 - got[k].0) - (want[k].1 - want[k].0);
            assert!(span.abs() < 1e-3, "sample {k}'s move lasts {span:+.6} s more than the model's");
            if k > 0 {
                w = w.max(((got[k].0 - got[k - 1].0) - (want[k].0 - want[k - 1].0)).abs());
            }
        }
        worst.push(w);
        if w <= BOUND {
            eprintln!("worst sample-to-sample difference {:.2} ms (bound {:.2} ms)", w * 1e3, BOUND * 1e3);
            return;
        }
    }
    panic!(
        "a sample's start after the one before's differs from the model's by more than {BOUND} s in every play: {worst:?}"
    );
}
