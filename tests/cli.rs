//! The `rhino` command as a user runs it.

mod common;
use common::rhino;
use std::process::Command;

#[test]
fn the_papers_program_checks_clean_with_a_summary() {
    let out = rhino(&["check", "examples/pins.rpl"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(
        String::from_utf8_lossy(&out.stdout),
        "checked examples/pins.rpl: 17 statements, 12 motions, 59 samples for xr2, 0 warnings\n\
         \x20 `pin1` ends at [220.0, -100.0, 50.2] mm, rpy [180.0, 0.0, 0.0]: `hole1` + [0.0, 0.0, -20.2] mm\n\
         \x20 `pin2` ends at [220.0, 100.0, 50.2] mm, rpy [180.0, 0.0, 0.0]: `hole2` + [0.0, 0.0, -20.2] mm\n"
    );
}

#[test]
fn every_example_checks_clean() {
    let mut n = 0;
    for entry in std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/examples")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "rpl") {
            n += 1;
            let out = rhino(&["check", path.to_str().unwrap()]);
            assert_eq!(out.status.code(), Some(0), "{}: {}", path.display(), String::from_utf8_lossy(&out.stderr));
            assert!(out.stderr.is_empty(), "{}: {}", path.display(), String::from_utf8_lossy(&out.stderr));
        }
    }
    assert!(n >= 4, "expected the four shipped examples, found {n}");
}

#[test]
fn the_paper_listing_is_kept_exactly() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/pins.rpl")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 17);
    assert_eq!(lines[0], "1 MOVE PIN1 APPROACH");
    assert_eq!(lines[2], "3 CLOSE 30");
    assert_eq!(lines[16], "17 END");
}

#[test]
fn json_diagnostics_are_one_object_per_line_on_stdout() {
    let out = rhino(&[
        "check",
        "tests/ui/format_json.rpl",
        "--world",
        "examples/pins.world.toml",
        "--message-format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8(out.stdout).unwrap();
    let diags: Vec<serde_json::Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    // The syntax error, and the unknown frame of a statement that parsed:
    // every problem in one run, in the order of the file.
    let codes: Vec<&str> = diags.iter().map(|d| d["code"].as_str().unwrap()).collect();
    assert_eq!(codes, ["E0401", "E0102"], "{text}");
    let d = &diags[1];
    for key in ["code", "severity", "message", "file", "line", "column", "span", "labels", "help", "notes"] {
        assert!(d.get(key).is_some(), "missing `{key}` in {d}");
    }
    assert_eq!(d["code"], "E0102");
    assert_eq!(d["line"], 4);
    assert_eq!(d["labels"][0]["primary"], true);
}

#[test]
fn a_missing_program_or_world_is_an_io_error() {
    let out = rhino(&["check", "examples/nope.rpl"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read the program `examples/nope.rpl`"));
    let out = rhino(&["check", "examples/pins.rpl", "--world", "examples/nope.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read the world file"));
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(rhino(&["check"]).status.code(), Some(2));
    assert_eq!(rhino(&["check", "examples/pins.rpl", "--emit", "bogus"]).status.code(), Some(2));
    assert_eq!(rhino(&["frobnicate"]).status.code(), Some(2));
}

/// The help of `rhino` and of every subcommand, as `rhino … --help` prints it.
fn every_help() -> Vec<(String, String)> {
    let help = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_rhino")).args(args).arg("--help").output().unwrap();
        assert!(o.status.success(), "{args:?}");
        String::from_utf8(o.stdout).unwrap()
    };
    let mut out = vec![("rhino".to_string(), help(&[]))];
    let mut queue: Vec<Vec<String>> = vec![vec![]];
    while let Some(path) = queue.pop() {
        let args: Vec<&str> = path.iter().map(String::as_str).collect();
        let text = help(&args);
        let commands = text.lines().skip_while(|l| !l.starts_with("Commands:")).skip(1);
        for l in commands.take_while(|l| l.starts_with("  ")) {
            let name = l.split_whitespace().next().unwrap();
            if name != "help" {
                let mut p = path.clone();
                p.push(name.to_string());
                out.push((p.join(" "), help(&p.iter().map(String::as_str).collect::<Vec<_>>())));
                queue.push(p);
            }
        }
    }
    out
}

#[test]
fn every_argument_of_every_command_is_described() {
    let helps = every_help();
    assert!(helps.len() >= 10, "{:?}", helps.iter().map(|h| &h.0).collect::<Vec<_>>());
    for (command, text) in helps {
        let lines: Vec<&str> = text.lines().collect();
        for (i, line) in lines.iter().enumerate() {
            let t = line.trim_start();
            // Entries are indented 2 (arguments, `-x`) or 6 (`--long`)
            // columns; descriptions and `[default: …]` further.
            let indent = line.len() - t.len();
            let is_entry =
                (2..=6).contains(&indent) && (t.starts_with('-') || t.starts_with('<') || t.starts_with('['));
            if !is_entry {
                continue;
            }
            // Either `--flag <V>  Description` on one line, or clap's
            // long form: the description on the next, indented line.
            let same_line = t.split("  ").skip(1).any(|w| !w.trim().is_empty());
            let next_line = lines.get(i + 1).is_some_and(|n| {
                let nt = n.trim_start();
                n.len() - nt.len() > line.len() - t.len() && !nt.is_empty() && !nt.starts_with('-')
            });
            assert!(same_line || next_line, "`{command}`: {line:?} has no description\n{text}");
        }
    }
}

#[test]
fn a_flood_of_errors_is_cut_at_a_hundred_and_the_rest_counted() {
    let dir = tempfile::tempdir().unwrap();
    let program = dir.path().join("flood.rpl");
    std::fs::write(&program, "@\n".repeat(150)).unwrap();
    std::fs::write(dir.path().join("flood.world.toml"), "").unwrap();
    let p = program.to_str().unwrap();
    let out = rhino(&["check", p]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.matches("[E0101]").count(), 100, "{err}");
    assert!(err.contains("... and 50 more errors, not shown (the first 100 of 150 problems are)"), "{err}");
    // JSON keeps standard output to diagnostics, the count goes beside it.
    let out = rhino(&["check", p, "--message-format", "json"]);
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 100);
    assert!(String::from_utf8_lossy(&out.stderr).contains("50 more errors"));
}

/// `--robot xr4` compiles for the XR-4 on its Mark IV: the dump is the
/// Mark IV's own commands, and the player, as for a Mark III, refuses to
/// play it before it opens the port while where the arm is is not known.
#[test]
fn a_program_compiled_for_the_xr4_dumps_mark_iv_commands_and_is_played_only_from_a_known_place() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("pins.rhd");
    let o = rhino(&["compile", "examples/pins.rpl", "--robot", "xr4", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let o = rhino(&["dump", out.to_str().unwrap()]);
    let dump = String::from_utf8(o.stdout).unwrap();
    assert!(dump.contains("# controller mark4 9600 7O2"), "{dump}");
    assert!(dump.contains("\nPD,F,-19 PD,E,99 PD,D,118 PD,B,-14 MC\n"), "{dump}");
    assert!(dump.contains("\nGC\n") && dump.contains("\nGO\n") && !dump.contains(" >"), "{dump}");
    let player = std::path::Path::new(env!("CARGO_BIN_EXE_rhino")).with_file_name("rhino-play");
    let o = std::process::Command::new(&player)
        .args([out.to_str().unwrap(), "--port", "/dev/null", "--yes"])
        .env("XDG_STATE_HOME", dir.path().join("state"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("is not known") && err.contains("--home"), "{err}");
    // What it would send is shown all the same.
    let o = std::process::Command::new(&player).args([out.to_str().unwrap(), "--dry-run"]).output().unwrap();
    let shown = String::from_utf8(o.stdout).unwrap();
    assert!(o.status.success() && shown.starts_with(&dump), "{shown}");
    assert!(shown.contains("# estimated time: "), "{shown}");
}

/// `rhino sim PROGRAM -o page.html`, as `rhino compile -o` is written:
/// the same page as `--html`.
#[test]
fn the_simulator_page_is_written_with_dash_o_too() {
    let dir = tempfile::tempdir().unwrap();
    let (short, long) = (dir.path().join("short.html"), dir.path().join("long.html"));
    for (flag, out) in [("-o", &short), ("--html", &long)] {
        let o = rhino(&["sim", "examples/pins.rpl", flag, out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{flag}: {}", String::from_utf8_lossy(&o.stderr));
    }
    assert_eq!(std::fs::read(&short).unwrap(), std::fs::read(&long).unwrap());
}
