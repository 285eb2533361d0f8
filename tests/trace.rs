//! The trace: golden files of the examples, and the law that ties it to
//! what the controller is told: the counts are the drive file's, and the
//! tip the program's trace shows is the tip the drive file's counts put
//! the arm at (to the counts' own resolution).

mod common;

use std::path::Path;

use proptest::prelude::*;
use rhino::kin::Arm;
use rhino::pipeline::{self, Options, Source};
use rhino::trace::{self, Trace};

fn trace_of(program: &str, world: &str, drive: bool) -> (Option<Trace>, Option<rhino_drive::DriveFile>) {
    let world = world.to_string();
    let mut files = |p: &Path| {
        if p.ends_with("task.world.toml") {
            Ok(world.clone().into_bytes())
        } else {
            Err(std::io::ErrorKind::NotFound.into())
        }
    };
    let source = Source { path: "task.rpl".into(), bytes: program.as_bytes().to_vec() };
    let o = pipeline::run(source, &mut files, &Options { trace: true, drive, ..Options::default() }).unwrap();
    (o.trace, o.drive)
}

#[test]
fn every_example_matches_its_golden_trace() {
    let root = env!("CARGO_MANIFEST_DIR");
    let mut failures = Vec::new();
    for name in ["pins", "pins_mid", "pins_straight", "shuttle", "cell"] {
        let o = common::rhino(&["trace", &format!("examples/{name}.rpl"), "--format", "csv"]);
        assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
        let golden = std::path::PathBuf::from(format!("{root}/golden/{name}.trace.csv"));
        if let Some(f) = common::compare(&golden, &String::from_utf8(o.stdout).unwrap()) {
            failures.push(f);
        }
    }
    assert!(failures.is_empty(), "traces differ (RHINO_BLESS=1 cargo test rewrites them):\n{}", failures.join("\n"));
}

#[test]
fn a_trace_starts_at_the_start_and_keeps_time() {
    let o = common::rhino(&["trace", "examples/pins.rpl"]);
    let t: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(t["format"], trace::FORMAT);
    let samples = t["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 60, "the start and the 59 samples");
    assert_eq!(samples[0]["t"], 0.0);
    // A sample whose motors all went ahead and finished during the one
    // before is done with it.
    assert!(samples.windows(2).all(|w| w[1]["t"].as_f64() >= w[0]["t"].as_f64()), "time never goes back");
    assert!(samples[1]["t"].as_f64() > Some(0.0), "the first sample takes time");
    // The last sample's time is the drive file's estimate.
    let end = samples.last().unwrap()["t"].as_f64().unwrap();
    assert!((end - 16.7).abs() < 0.05, "{end}");
    // Frames for places, not offsets.
    let frames: Vec<&str> = t["frames"].as_array().unwrap().iter().map(|f| f["name"].as_str().unwrap()).collect();
    assert!(frames.contains(&"pin1") && frames.contains(&"hole1") && !frames.contains(&"approach"), "{frames:?}");
}

#[test]
fn a_failing_program_is_traced_to_its_failure() {
    let o = common::rhino(&["trace", "tests/ui/motion_out_of_reach.rpl", "--world", "tests/ui/motion.world.toml"]);
    assert_eq!(o.status.code(), Some(1));
    let t: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let segments = t["segments"].as_array().unwrap();
    let last = segments.last().unwrap();
    assert_eq!((last["text"].as_str(), last["samples"].as_u64()), (Some("MOVE far"), Some(0)));
    assert_eq!(last["error"]["code"], "E0601");
    assert_eq!(t["failed_target"]["segment"], segments.len() - 1);
    let final_sample = t["samples"].as_array().unwrap().last().unwrap();
    assert_eq!(final_sample["flags"]["error"]["code"], "E0601");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// For any two reachable poses, the program's trace and the trace of
    /// its drive file agree: the same samples, the same counts, and tips
    /// within what a count's rounding moves them.
    #[test]
    fn the_program_trace_is_what_the_drive_file_says(a in common::links_within_limits(170.0), b in common::links_within_limits(170.0)) {
        let profile = rhino::robot::load_builtin("xr2").unwrap();
        let arm = Arm::new(&profile);
        let frame = |name: &str, q: &rhino::kin::Links| {
            let m = arm.fk(q).to_homogeneous();
            let row = |r: usize| format!("[{}, {}, {}]", m[(0, r)], m[(1, r)], m[(2, r)]);
            format!("[frames.{name}]\nn = {}\no = {}\na = {}\np = {}\n", row(0), row(1), row(2), row(3))
        };
        let world = format!("{}{}", frame("a", &a), frame("b", &b));
        let (trace, drive) = trace_of("MOVE a\nMOVE b\nEND\n", &world, true);
        let trace = trace.unwrap();
        // Poses under the table, or a configuration the planner refuses:
        // no drive file, nothing to compare.
        prop_assume!(drive.is_some());
        let from_drive = Trace::from_drive("task.rhd", &drive.unwrap()).unwrap();
        prop_assert_eq!(trace.samples.len(), from_drive.samples.len());
        for (p, d) in trace.samples.iter().zip(&from_drive.samples) {
            prop_assert_eq!(&p.counts, &d.counts);
            let dist = (0..3).map(|k| (p.tip[k][3] - d.tip[k][3]).powi(2)).sum::<f64>().sqrt();
            prop_assert!(dist < 2.0, "sample {}: the tips differ by {dist} mm", p.index);
        }
    }
}

/// On a Mark IV every motor of a sample starts and ends together (`MC`),
/// so the trace's executed path from one sample to the next is the
/// straight line in counts: halfway through a sample's runs the arm is
/// halfway between the two samples' counts, on every motor.
#[test]
fn the_xr4s_executed_path_is_a_straight_line_from_sample_to_sample() {
    let file = common::compile_example("pins_xr4");
    let t = Trace::from_drive("pins_xr4.rhd", &file).expect("a trace of the file");
    let counts = |s: &trace::Sample| -> Vec<f64> {
        rhino_drive::Motor::driven().map(|m| s.counts[&m.to_string()] as f64).collect()
    };
    let mut coordinated = 0;
    for w in t.samples.windows(2) {
        let (before, s) = (&w[0], &w[1]);
        let Some(first) = s.runs.first() else { continue };
        if s.runs.iter().all(|r| r.motor == 'A') {
            continue; // the gripper's own command
        }
        assert!(
            s.runs.iter().all(|r| r.start == first.start && r.end == first.end),
            "sample {}: {:?}",
            s.index,
            s.runs
        );
        let mid = t.counts_at((first.start + first.end) / 2.0);
        let want: Vec<f64> = counts(before).iter().zip(counts(s)).map(|(a, b)| (a + b) / 2.0).collect();
        for (m, (got, want)) in mid.iter().zip(&want).enumerate() {
            assert!((got - want).abs() < 1e-9, "sample {} motor {m}: {got} against {want}", s.index);
        }
        coordinated += 1;
    }
    assert!(coordinated > 50, "{coordinated}");
}
