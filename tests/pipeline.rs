//! The pipeline on programs and files held in memory: it reads only
//! through the reader it is handed, and says what happened as types.

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use rhino::pipeline::{self, Options, Source, Stage, Status};

const PINS_WORLD: &str = include_str!("../examples/pins.world.toml");

/// Runs `program` (at `cell/task.rpl`) on the files given, recording every
/// path the pipeline asks for.
fn run(
    program: &str,
    files: &[(&str, String)],
    opts: &Options,
) -> (Result<pipeline::Outcome, pipeline::ReadError>, Vec<PathBuf>) {
    let asked = RefCell::new(Vec::new());
    let mut reader = |path: &Path| {
        asked.borrow_mut().push(path.to_path_buf());
        files
            .iter()
            .find(|(p, _)| Path::new(p) == path)
            .map(|(_, text)| text.clone().into_bytes())
            .ok_or_else(|| std::io::ErrorKind::NotFound.into())
    };
    let source = Source { path: "cell/task.rpl".into(), bytes: program.as_bytes().to_vec() };
    let outcome = pipeline::run(source, &mut reader, opts);
    (outcome, asked.into_inner())
}

#[test]
fn the_world_beside_the_program_and_the_profile_it_names_are_read_through_the_reader() {
    let world = format!("robot = \"arm.toml\"\n{PINS_WORLD}");
    let profile = rhino::robot::builtin("xr2").unwrap().to_string();
    let files = [("cell/task.world.toml", world), ("cell/arm.toml", profile)];
    let (outcome, asked) = run("MOVE pin1 approach\nEND\n", &files, &Options { drive: true, ..Options::default() });
    let outcome = outcome.unwrap();
    assert_eq!(outcome.status, Status::Clean, "{:?}", outcome.diags);
    assert_eq!(asked, [PathBuf::from("cell/task.world.toml"), PathBuf::from("cell/arm.toml")]);
    let summary = outcome.summary.unwrap();
    assert_eq!((summary.statements, summary.motions, summary.robot.as_str()), (2, 1, "xr2"));
    assert_eq!(outcome.drive.unwrap().header.program_name, "task.rpl");
}

#[test]
fn a_program_that_moves_without_a_world_is_missing_its_input_not_wrong() {
    let (outcome, _) = run("MOVE pin1 approach\nEND\n", &[], &Options::default());
    let outcome = outcome.unwrap();
    assert_eq!(outcome.status, Status::NoWorld);
    assert_eq!(outcome.diags.iter().map(|d| d.code.code).collect::<Vec<_>>(), ["E0002"]);
    assert!(outcome.summary.is_none());
    // One that does not move needs none.
    let (outcome, _) = run("CLOSE 10\nOPEN\nEND\n", &[], &Options::default());
    assert_eq!(outcome.unwrap().status, Status::Clean);
}

#[test]
fn a_named_file_that_cannot_be_read_stops_the_run_before_it_starts() {
    let opts = Options { world: Some("elsewhere.toml".into()), ..Options::default() };
    let (outcome, asked) = run("MOVE pin1 approach\nEND\n", &[], &opts);
    let e = outcome.err().expect("a read error");
    assert_eq!((e.what, e.path.as_path()), ("world file", Path::new("elsewhere.toml")));
    assert_eq!(asked, [PathBuf::from("elsewhere.toml")]);
}

#[test]
fn an_emitted_stage_is_the_outcome_and_the_run_stops_there() {
    let files = [("cell/task.world.toml", PINS_WORLD.to_string())];
    let opts = Options { emit: Some(Stage::Ir), drive: true, ..Options::default() };
    let (outcome, _) = run("REPEAT 2\nOPEN\nAGAIN\nEND\n", &files, &opts);
    let outcome = outcome.unwrap();
    assert_eq!(outcome.status, Status::Clean);
    assert!(outcome.dump.unwrap().contains("OPEN"));
    assert!(outcome.summary.is_none() && outcome.drive.is_none());
    for stage in Stage::ALL {
        assert_eq!(Stage::from_name(stage.name()), Some(stage));
    }
}
