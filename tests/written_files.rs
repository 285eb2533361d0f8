//! The law between the compiler and the reader: every drive file the
//! compiler writes, its own verified reader accepts (and the player then
//! plays). Checked over generated programs of every statement kind:
//! labels, jumps back and forward, lines, nested repeats, cycles that move only
//! once, gripper commands that move nothing.

use std::path::Path;

use proptest::prelude::*;
use rhino::pipeline::{self, Options, Source};

const WORLD: &str = "\
[frames.a]\nposition = [300, 0, 100]\nrpy = [180, 0, 0]\n\
[frames.b]\nposition = [250, 100, 150]\nrpy = [180, 0, 0]\n\
[frames.c]\nposition = [300, -80, 60]\nrpy = [180, 0, 0]\n";

fn statement() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => prop::sample::select(vec!["a", "b", "c"]).prop_map(|f| format!("MOVE {f}")),
        1 => Just("MOVE a MID b".to_string()),
        2 => prop::sample::select(vec!["a", "b", "c"]).prop_map(|f| format!("MOVES {f}")),
        2 => prop::sample::select(vec![0u32, 10, 30, 50]).prop_map(|n| format!("CLOSE {n}")),
        2 => Just("OPEN".to_string()),
        1 => Just("RESET".to_string()),
        2 => (1u32..4).prop_map(|n| format!("REPEAT {n}")),
        2 => Just("AGAIN".to_string()),
        2 => (0usize..3).prop_map(|k| format!("JUMP L{k}")),
        1 => Just("END".to_string()),
    ]
}

/// A program: statements, some of them labelled `L0`..`L2`.
fn program() -> impl Strategy<Value = String> {
    prop::collection::vec((statement(), prop::option::weighted(0.3, 0usize..3)), 1..12).prop_map(|lines| {
        lines
            .into_iter()
            .map(|(s, label)| match label {
                Some(k) => format!("L{k}: {s}\n"),
                None => format!("{s}\n"),
            })
            .collect()
    })
}

fn compile(program: &str) -> Option<rhino_drive::DriveFile> {
    compile_both(program).map(|(file, _)| file)
}

/// The drive file as tools get it, and as `rhino compile` writes it.
fn compile_both(program: &str) -> Option<(rhino_drive::DriveFile, rhino::emit::Encoded)> {
    let mut files = |p: &Path| {
        if p.ends_with("task.world.toml") {
            Ok(WORLD.as_bytes().to_vec())
        } else {
            Err(std::io::ErrorKind::NotFound.into())
        }
    };
    let source = Source { path: "task.rpl".into(), bytes: program.as_bytes().to_vec() };
    let opts = Options { drive: true, encode: true, ..Options::default() };
    let outcome = pipeline::run(source, &mut files, &opts).unwrap();
    assert_eq!(outcome.drive.is_some(), outcome.encoded.is_some());
    Some((outcome.drive?, outcome.encoded?))
}

/// What `rhino compile` writes is the drive file's encoding, and what it
/// says of it is what the file's readers say.
fn same_file(file: &rhino_drive::DriveFile, encoded: &rhino::emit::Encoded) -> Result<(), TestCaseError> {
    prop_assert_eq!(&encoded.header(), &&file.header);
    prop_assert!(encoded.to_bytes() == rhino_drive::encode(file), "the bytes differ");
    prop_assert_eq!(encoded.estimate_seconds().to_bits(), rhino_drive::estimate_seconds(file).to_bits());
    // The lines' cost: summed per distinct segment there, in order here.
    let (a, b) = (encoded.line_cost(), rhino_drive::line_cost(file));
    prop_assert_eq!((a.lines, a.samples, a.free_samples), (b.lines, b.samples, b.free_samples));
    prop_assert!((a.seconds - b.seconds).abs() < 1e-6 && (a.free_seconds - b.free_seconds).abs() < 1e-6);
    prop_assert_eq!(encoded.cycle_text(), rhino_drive::dump::cycle_text(file));
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn every_file_the_compiler_writes_its_reader_accepts(text in program()) {
        if let Some((file, encoded)) = compile_both(&text) {
            same_file(&file, &encoded)?;
            let bytes = rhino_drive::encode(&file);
            let read = rhino_drive::read(&bytes);
            prop_assert!(read.is_ok(), "the reader refuses the file of\n{text}: {}", read.unwrap_err());
        }
    }
}

#[test]
fn cycles_that_move_only_once_are_files_that_end() {
    for text in ["L: CLOSE 50\nJUMP L\n", "RESET\nJUMP 1\n", "MOVE a\nL: MOVE a\nJUMP L\n"] {
        let file = compile(text).unwrap_or_else(|| panic!("{text} compiles"));
        let file = rhino_drive::read(&rhino_drive::encode(&file)).unwrap();
        assert_eq!(file.header.cycle_start, None, "{text}");
    }
}

#[test]
fn the_examples_are_written_as_they_encode() {
    let root = env!("CARGO_MANIFEST_DIR");
    for name in ["pins", "pins_mid", "pins_straight", "cell", "shuttle"] {
        let program = std::fs::read(format!("{root}/examples/{name}.rpl")).unwrap();
        let world = std::fs::read(format!("{root}/examples/{name}.world.toml")).unwrap();
        let mut files = |_: &Path| Ok(world.clone());
        let source = Source { path: format!("{name}.rpl").into(), bytes: program };
        let opts = Options { drive: true, encode: true, ..Options::default() };
        let outcome = pipeline::run(source, &mut files, &opts).unwrap();
        let (file, encoded) = (outcome.drive.unwrap(), outcome.encoded.unwrap());
        same_file(&file, &encoded).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}
