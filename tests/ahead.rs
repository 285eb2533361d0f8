//! The samples' ahead bits in compiled files: set where the compiler
//! proves the box between three samples safe, never by a gripper's step,
//! read back as written; and compiling with them reports what checking
//! without them does.

mod common;

use common::{compile_example, in_memory};
use rhino::pipeline::{self, Options, Source};
use rhino_drive as drive;

/// Per sample of the file, in play order: its segment's statement and
/// whether it moves the gripper.
fn samples(file: &drive::DriveFile) -> Vec<(String, bool)> {
    let g = file.header.profile.gripper.motor.index();
    file.segments.iter().flat_map(|s| s.steps.iter().map(move |st| (s.text.clone(), st[g] != 0))).collect()
}

#[test]
fn pins_lets_motors_ahead_but_never_by_its_gripper() {
    let file = compile_example("pins");
    let samples = samples(&file);
    assert_eq!(file.ahead.len(), samples.len() as u64);
    assert!(file.ahead.count() > 0, "the pins program has samples far from everything");
    for (i, (text, gripper)) in samples.iter().enumerate() {
        let i = i as u64;
        if *gripper {
            assert!(!file.ahead.get(i), "sample {i} moves the gripper ({text})");
            assert!(i == 0 || !file.ahead.get(i - 1), "sample {i} moves the gripper: none before it");
        }
    }
    assert!(!file.ahead.get(samples.len() as u64 - 1), "the last sample");
    // Where the fingers close round a pin, or a pin goes into its hole,
    // a box reaches something: the last two samples of each such move.
    for (i, (text, _)) in samples.iter().enumerate() {
        let last_two = samples.get(i + 2).is_none_or(|(next, _)| next != text);
        if (text.ends_with("GRASP") || text.ends_with("INSERT")) && last_two {
            assert!(!file.ahead.get(i as u64), "sample {i} of {text}");
        }
    }
    // Written and read back, verified: the same bits.
    let read = drive::read(&drive::encode(&file)).unwrap();
    assert_eq!(read.ahead, file.ahead);
}

/// `rhino compile` works out the bits as well as checking: its
/// diagnostics are `rhino check`'s.
#[test]
fn compiling_reports_what_checking_does() {
    let root = env!("CARGO_MANIFEST_DIR");
    let mut world = std::fs::read(format!("{root}/examples/pins.world.toml")).unwrap();
    world.extend_from_slice(b"\n[cell]\nclearance_mm = 15\n");
    let program =
        "REPEAT 4\nMOVE HOLE1 APPROACH\nMOVE HOLE2 APPROACH\nCLOSE 30\nMOVE BLOCK APPROACH\nOPEN\nAGAIN\nEND\n";
    let run = |drive: bool| {
        let mut files = in_memory(vec![("cell.world.toml", world.clone())]);
        let opts = Options { world: Some("cell.world.toml".into()), drive, ..Options::default() };
        let source = Source { path: "near.rpl".into(), bytes: program.as_bytes().to_vec() };
        pipeline::run(source, &mut files, &opts).unwrap()
    };
    let (checked, compiled) = (run(false), run(true));
    assert!(!checked.diags.is_empty(), "a CLOSE grips nothing");
    assert_eq!(format!("{:?}", checked.diags), format!("{:?}", compiled.diags));
    assert!(compiled.drive.unwrap().ahead.count() > 0);
}
