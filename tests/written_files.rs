//! The law between the compiler and the reader: every drive file the
//! compiler writes, its own verified reader accepts (and the player then
//! plays). Checked over generated programs of every statement kind that
//! compile, at least nine in ten of them.

use std::path::Path;

use std::collections::BTreeMap;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU32, Ordering};

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use rhino::pipeline::{self, Options, Source};

const WORLD: &str = "\
[frames.a]\nposition = [300, 0, 100]\nrpy = [180, 0, 0]\n\
[frames.b]\nposition = [250, 100, 150]\nrpy = [180, 0, 0]\n\
[frames.c]\nposition = [300, -80, 60]\nrpy = [180, 0, 0]\n";

/// A statement that ends where it starts in the text: no jump, no loop.
fn simple() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => prop::sample::select(vec!["a", "b", "c"]).prop_map(|f| format!("MOVE {f}")),
        1 => Just("MOVE a MID b".to_string()),
        2 => prop::sample::select(vec!["a", "b", "c"]).prop_map(|f| format!("MOVES {f}")),
        2 => prop::sample::select(vec![0u32, 10, 30, 50]).prop_map(|n| format!("CLOSE {n}")),
        2 => Just("OPEN".to_string()),
        1 => Just("RESET".to_string()),
    ]
}

/// Statements with loops nested in them, each `REPEAT n` closed by its
/// `AGAIN`, as lines.
fn block() -> impl Strategy<Value = Vec<String>> {
    let leaf = prop::collection::vec(simple(), 1..4);
    leaf.prop_recursive(3, 24, 4, |inner| {
        prop::collection::vec(
            prop_oneof![
                3 => simple().prop_map(|s| vec![s]),
                1 => ((1u32..4), inner).prop_map(|(n, body)| {
                    let mut lines = vec![format!("REPEAT {n}")];
                    lines.extend(body);
                    lines.push("AGAIN".to_string());
                    lines
                }),
            ],
            1..4,
        )
        .prop_map(|parts| parts.concat())
    })
}

/// How a program's top-level pieces end: on to the next, a jump back or
/// forward to a labelled piece, or `END`.
#[derive(Clone, Debug)]
enum Then {
    On,
    Jump(usize),
    End,
}

/// A program that compiles: top-level pieces `L0`.. each a labelled
/// block, the jumps only to labels there are, between pieces (never into
/// or out of a loop); labels, jumps back and forward, lines, nested
/// repeats, cycles that move only once, gripper commands that move nothing.
fn program() -> impl Strategy<Value = String> {
    prop::collection::vec(
        (block(), prop_oneof![6 => Just(Then::On), 2 => (0usize..8).prop_map(Then::Jump), 1 => Just(Then::End)]),
        1..6,
    )
    .prop_map(|pieces| {
        let n = pieces.len();
        let mut text = String::new();
        for (k, (lines, then)) in pieces.into_iter().enumerate() {
            for (i, line) in lines.iter().enumerate() {
                if i == 0 {
                    text.push_str(&format!("L{k}: "));
                }
                text.push_str(line);
                text.push('\n');
            }
            match then {
                Then::On => {}
                Then::Jump(to) => text.push_str(&format!("JUMP L{}\n", to % n)),
                Then::End => text.push_str("END\n"),
            }
        }
        text
    })
}

fn compile(program: &str) -> Option<rhino_drive::DriveFile> {
    compile_both(program).ok().map(|(file, _)| file)
}

/// The drive file as tools get it, and as `rhino compile` writes it; or
/// the codes of the errors that stopped it.
fn compile_both(program: &str) -> Result<(rhino_drive::DriveFile, rhino::emit::Encoded), String> {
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
    match (outcome.drive, outcome.encoded) {
        (Some(d), Some(e)) => Ok((d, e)),
        _ => {
            let codes: Vec<&str> = outcome.diags.iter().filter(|d| d.is_error()).map(|d| d.code.code).collect();
            Err(codes.join(" "))
        }
    }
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

/// The law over programs that compile, and a floor on how many do: a
/// generator whose programs fail checks nothing.
#[test]
fn every_file_the_compiler_writes_its_reader_accepts() {
    const CASES: u32 = 400;
    let mut runner = TestRunner::new(Config { cases: CASES, failure_persistence: None, ..Config::default() });
    let compiled = AtomicU32::new(0);
    let failed: Mutex<BTreeMap<String, u32>> = Mutex::default();
    let result = runner.run(&program(), |text| {
        match compile_both(&text) {
            Ok((file, encoded)) => {
                compiled.fetch_add(1, Ordering::Relaxed);
                same_file(&file, &encoded)?;
                let bytes = rhino_drive::encode(&file);
                let read = rhino_drive::read(&bytes);
                prop_assert!(read.is_ok(), "the reader refuses the file of\n{text}: {}", read.unwrap_err());
            }
            Err(codes) => *failed.lock().unwrap().entry(codes).or_default() += 1,
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let compiled = compiled.into_inner();
    let failed = failed.into_inner().unwrap();
    eprintln!("{compiled} of {CASES} generated programs compiled; the others' errors: {failed:?}");
    assert!(compiled >= CASES * 9 / 10, "only {compiled} of {CASES} compiled: {failed:?}");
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
