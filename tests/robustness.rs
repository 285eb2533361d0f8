//! Whatever the bytes, checking never panics and always ends.

use proptest::prelude::*;
use rhino::pipeline::{self, Options, Source};
use rhino::render::{Format, render};

mod common;

const PINS_WORLD: &str = include_str!("../examples/pins.world.toml");

/// `world`: the world file beside `fuzz.rpl`, if there is one.
fn run(program: Vec<u8>, world: Option<Vec<u8>>) {
    let opts = Options { max_ops: 20_000, ..Options::default() };
    let files = world.map(|bytes| ("fuzz.world.toml", bytes)).into_iter().collect();
    let source = Source { path: "fuzz.rpl".into(), bytes: program };
    let outcome = pipeline::run(source, &mut common::in_memory(files), &opts).unwrap();
    for format in [Format::Human { color: false, ascii: true }, Format::Json] {
        let mut sink = Vec::new();
        render(&mut sink, &outcome.map, &outcome.diags, format).unwrap();
    }
    // Every diagnostic the user sees has a code and a message.
    for d in &outcome.diags {
        assert!(!d.message.is_empty() && d.code.code.len() == 5, "{d:?}");
    }
}

fn soup() -> impl Strategy<Value = String> {
    let word = prop::sample::select(vec![
        "MOVE",
        "move",
        "MOVES",
        "OPEN",
        "CLOSE",
        "JUMP",
        "REPEAT",
        "AGAIN",
        "RESET",
        "END",
        "MID",
        "pin1",
        "hole1",
        "approach",
        "grasp",
        "nowhere",
        "top",
        "top:",
        ":",
        "0",
        "1",
        "2",
        "3",
        "17",
        "-4",
        "99999999999",
        "\n",
        "\n",
        "\n",
        "; note",
        "@",
        "é",
        "\t",
        "\r\n",
    ]);
    prop::collection::vec(word, 0..60).prop_map(|w| w.join(" "))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_program_bytes(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        run(bytes, Some(PINS_WORLD.as_bytes().to_vec()));
    }

    #[test]
    fn arbitrary_world_bytes(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        run(b"MOVE pin1 approach\nEND\n".to_vec(), Some(bytes));
    }

    #[test]
    fn token_soup(program in soup()) {
        run(program.clone().into_bytes(), Some(PINS_WORLD.as_bytes().to_vec()));
        run(program.into_bytes(), None);
    }

    #[test]
    fn world_soup(lines in prop::collection::vec(prop::sample::select(vec![
        "[frames.a]", "[frames.b]", "[frames.A]", "[frames.move]", "position = [1, 2, 3]", "rpy = [180, 0, 0]",
        "translate = [0, 0, 1]", "define = \"a b\"", "define = \"b a\"", "define = \"\"", "identity = true",
        "identity = false", "n = [1, 0, 0]", "o = [0, 1, 0]", "a = [0, 0, 1]", "p = [0, 0, 0]", "robot = \"xr2\"",
        "x = 1", "[frames]", "position = [1e400, 0, 0]", "[[frames.c]]",
    ]), 0..20)) {
        run(b"MOVE a b\nMOVE a MID b\nMOVES b\nMOVES a MID b\nEND\n".to_vec(), Some(lines.join("\n").into_bytes()));
    }

    /// The cell's objects in any order and mix, checked against a program
    /// that takes and leaves and one that never moves: diagnostics only.
    #[test]
    fn object_soup(lines in prop::collection::vec(prop::sample::select(vec![
        "[frames.a]", "position = [300, 0, 40]", "rpy = [180, 0, 0]", "[frames.b]", "position = [250, 150, 30]",
        "[frames.up]", "translate = [0, 0, -60]", "[objects.p]", "[objects.q]", "[objects.r]", "shape = \"box\"",
        "shape = \"cylinder\"", "shape = \"sphere\"", "shape = \"cone\"", "size = [20, 20, 40]", "size = [0, 1, 1]",
        "size = [1e400, 1, 1]", "radius = 8", "radius = -1", "height = 40", "at = \"a\"", "at = \"b up\"",
        "at = \"nowhere\"", "at = \"\"", "grasp = \"a\"", "movable = true", "movable = 1",
        "holes = [{ at = \"b\", diameter = 10, depth = 5 }]", "holes = [{ at = \"a\" }]", "holes = 3",
        "[cell]", "clearance_mm = 50", "grasp_mm = 1000", "grasp_deg = nan",
    ]), 0..24)) {
        let world = Some(lines.join("\n").into_bytes());
        run(b"MOVE a up\nMOVE a\nCLOSE 30\nMOVE b up\nMOVE b\nOPEN\nEND\n".to_vec(), world.clone());
        run(b"END\n".to_vec(), world);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// A damaged journal is an error message, never a panic.
    #[test]
    fn arbitrary_journals(lines in prop::collection::vec(prop::sample::select(vec![
        "rhino-play journal 1", "file abc", "done 3", "done x", "sent 4 F-12", "sent 4 é", "sent 4", "uncertain 4 E+40",
        "unsent 4 E+40", "sent 9 F-1", "garbage", "", "done 18446744073709551616",
    ]), 0..12)) {
        let path = std::env::temp_dir().join(format!("rhino-journal-fuzz-{}", std::process::id()));
        std::fs::write(&path, lines.join("\n")).unwrap();
        let _ = rhino_play::journal::load(&path);
    }

    /// The virtual controller's parser takes any bytes.
    #[test]
    fn arbitrary_controller_input(bytes in prop::collection::vec(any::<u8>(), 0..200)) {
        let mut p = rhino_play::sim::Parser::default();
        for b in bytes {
            let _ = p.feed(b);
        }
    }
}
