//! Golden files: `golden/NAME.txt` is `rhino dump` of each
//! `examples/NAME.rpl` compiled with its world. A change in the generated
//! motor commands fails here with a diff; `RHINO_BLESS=1 cargo test`
//! rewrites the files after a change that is meant.

mod common;

use common::compile_example;
use rhino_drive as drive;

#[test]
fn every_example_matches_its_golden_dump() {
    let root = env!("CARGO_MANIFEST_DIR");
    let mut names: Vec<String> = std::fs::read_dir(format!("{root}/examples"))
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "rpl").then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    names.sort();
    assert!(names.len() >= 4);
    let mut failures = Vec::new();
    for name in &names {
        let file = compile_example(name);
        // What is written is what is read back: the golden text is of the
        // verified file, not of the compiler's memory.
        let file = drive::read(&drive::encode(&file)).unwrap();
        let golden = std::path::PathBuf::from(format!("{root}/golden/{name}.txt"));
        if let Some(f) = common::compare(&golden, &drive::dump::text(&file)) {
            failures.push(f);
        }
    }
    assert!(
        failures.is_empty(),
        "golden files differ (RHINO_BLESS=1 cargo test rewrites them):\n{}",
        failures.join("\n")
    );
}

/// Every byte of a compiled file, not only what the dump shows: the
/// SHA-256 of `examples/pins.rpl` compiled. It changes only with the
/// format's version, the compiler's version or the motion; bless it then.
#[test]
fn the_pins_drive_file_is_the_same_to_the_byte() {
    let bytes = drive::encode(&compile_example("pins"));
    let sha = drive::hex(&drive::sha256(&bytes));
    let path = std::path::PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/golden/pins.rhd.sha256"));
    if let Some(f) = common::compare(&path, &format!("{sha}\n")) {
        panic!("the bytes of pins.rhd changed (RHINO_BLESS=1 cargo test rewrites the hash):\n{f}");
    }
}

/// What `rhino compile` writes (encoded straight into the file, each
/// distinct segment once) is the file's encoding to the byte: every
/// example, and pins in a loop, whose passes are copies of one plan.
#[test]
fn rhino_compile_writes_the_files_bytes() {
    let root = env!("CARGO_MANIFEST_DIR");
    let dir = tempfile::tempdir().unwrap();
    for name in ["pins", "pins_mid", "pins_straight", "cell", "shuttle"] {
        let out = dir.path().join(format!("{name}.rhd"));
        let o = common::rhino(&["compile", &format!("examples/{name}.rpl"), "-o", out.to_str().unwrap()]);
        assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(std::fs::read(&out).unwrap() == drive::encode(&compile_example(name)), "{name}: the bytes differ");
    }
    let pins = std::fs::read_to_string(format!("{root}/examples/pins.rpl")).unwrap();
    let body: Vec<&str> =
        pins.lines().filter_map(|l| l.split_once(' ').map(|(_, s)| s)).filter(|s| *s != "END").collect();
    let program = format!("REPEAT 300\n{}\nAGAIN\nEND\n", body.join("\n"));
    let world = common::frames_only(&std::fs::read(format!("{root}/examples/pins.world.toml")).unwrap());
    std::fs::write(dir.path().join("loop.rpl"), &program).unwrap();
    std::fs::write(dir.path().join("loop.world.toml"), &world).unwrap();
    let out = dir.path().join("loop.rhd");
    let o = common::rhino(&["compile", dir.path().join("loop.rpl").to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut files = common::in_memory(vec![("loop.world.toml", world)]);
    let source = rhino::pipeline::Source { path: "loop.rpl".into(), bytes: program.into_bytes() };
    let opts = rhino::pipeline::Options { drive: true, ..rhino::pipeline::Options::default() };
    let file = rhino::pipeline::run(source, &mut files, &opts).unwrap().drive.unwrap();
    assert_eq!(file.header.segment_count, 300 * 16);
    assert!(std::fs::read(&out).unwrap() == drive::encode(&file), "the loop's bytes differ");
}
