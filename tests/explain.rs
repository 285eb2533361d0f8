//! Every diagnostic code's documentation (`src/diag/codes/CODE.md`), held
//! to what it says: its failing example, run by the real `rhino` in a
//! folder of its own, reports the code; its fix, where the fix is a
//! change to the example's files, reports no error and not the code. And
//! `rhino explain`, which prints the documentation.
//!
//! A doc's `## Example` and `## Fix` hold fenced blocks: ```` ```LANG NAME ````
//! is the file NAME; ```` ```diff NAME ```` changes NAME (in the example, the
//! built-in profile as `rhino robot show` prints it; in the fix, the
//! example's file), `-` lines replaced by `+` lines; ```` ```console ````
//! holds the commands, each `$ ...` run by `sh` with `rhino` on the path
//! (default: `$ rhino check example.rpl`; a fix's own replace the
//! example's).

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

use rhino::diag::codes::{self, Code};

mod common;

/// Codes whose example this test does not run, and why.
const NOT_RUN: &[(&str, &str)] = &[(
    "E0607",
    "no program is known to produce it: the planner chooses each solution nearest the joints it comes from, \
     and every cycle tried repeats by its second pass; the check guards the drive file's loop",
)];

/// The fenced blocks of one section (`## NAME` up to the next `## `), as
/// (info string, text).
fn blocks<'a>(doc: &'a str, section: &str) -> Vec<(&'a str, String)> {
    let heading = format!("## {section}");
    let Some(start) = doc.lines().position(|l| l.trim_end() == heading) else { return Vec::new() };
    let mut out = Vec::new();
    let mut open: Option<(&str, String)> = None;
    for line in doc.lines().skip(start + 1) {
        if open.is_none() && line.starts_with("## ") {
            break;
        }
        match (&mut open, line.strip_prefix("```")) {
            (None, Some(info)) => open = Some((info.trim(), String::new())),
            (Some(_), Some("")) => out.push(open.take().unwrap()),
            (Some((_, text)), _) => {
                text.push_str(line);
                text.push('\n');
            }
            (None, None) => {}
        }
    }
    out
}

/// `base` with each hunk of `diff` applied: its ` ` and `-` lines, found
/// in `base`, become its ` ` and `+` lines. Hunks are parted by `@@` lines.
fn patch(base: &str, diff: &str, what: &str) -> String {
    let mut out = base.to_string();
    for hunk in diff.split("@@\n") {
        let (mut old, mut new) = (String::new(), String::new());
        for line in hunk.lines() {
            let text = format!("{}\n", line.get(1..).unwrap_or(""));
            match line.chars().next() {
                Some('-') => old.push_str(&text),
                Some('+') => new.push_str(&text),
                _ => {
                    old.push_str(&text);
                    new.push_str(&text);
                }
            }
        }
        assert!(out.contains(&old), "{what}: the diff's lines\n{old}are not in the file");
        out = out.replacen(&old, &new, 1);
    }
    out
}

fn robot_show() -> String {
    let o = common::rhino(&["robot", "show"]);
    String::from_utf8(o.stdout).unwrap()
}

/// The files a section gives: its own, and its diffs applied to `base`'s.
fn files(code: &Code, section: &str, base: &BTreeMap<String, String>) -> BTreeMap<String, String> {
    let mut files = base.clone();
    for (info, text) in blocks(code.doc, section) {
        let mut words = info.split_whitespace();
        let (Some(lang), Some(name)) = (words.next(), words.next()) else { continue };
        let what = format!("{} {section} {name}", code.code);
        let text = if lang == "diff" {
            let from = base.get(name).cloned().unwrap_or_else(robot_show);
            patch(&from, &text, &what)
        } else {
            text
        };
        files.insert(name.to_string(), text);
    }
    files
}

/// The section's `$ ` lines, if it has a `console` block.
fn given_commands(code: &Code, section: &str) -> Option<Vec<String>> {
    let lines: Vec<String> = blocks(code.doc, section)
        .into_iter()
        .filter(|(info, _)| *info == "console")
        .flat_map(|(_, text)| text.lines().filter_map(|l| l.strip_prefix("$ ")).map(String::from).collect::<Vec<_>>())
        .collect();
    (!lines.is_empty()).then_some(lines)
}

/// Writes `files` in a new folder and runs the commands there: what they
/// printed, and the last one's exit status.
fn run(files: &BTreeMap<String, String>, commands: &[String]) -> (String, Option<i32>) {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    let bin = Path::new(env!("CARGO_BIN_EXE_rhino")).parent().unwrap();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap_or_default());
    let (mut printed, mut status) = (String::new(), None);
    for command in commands {
        let o = Command::new("sh")
            .args(["-c", command])
            .current_dir(dir.path())
            .env("PATH", &path)
            .env("NO_COLOR", "1")
            .output()
            .unwrap();
        printed.push_str(&format!(
            "$ {command}\n{}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        ));
        status = o.status.code();
    }
    (printed, status)
}

#[test]
fn every_example_produces_its_code_and_every_fix_does_not() {
    let (mut failures, mut fixes) = (Vec::new(), 0);
    for code in codes::ALL.iter().filter(|c| !NOT_RUN.iter().any(|(n, _)| *n == c.code)) {
        let example = files(code, "Example", &BTreeMap::new());
        let commands = given_commands(code, "Example").unwrap_or_else(|| vec!["rhino check example.rpl".into()]);
        let (printed, _) = run(&example, &commands);
        if !printed.contains(&format!("[{}]", code.code)) {
            failures.push(format!("{}: the example does not report it:\n{printed}", code.code));
        }
        let fixed = files(code, "Fix", &example);
        let fix_commands = given_commands(code, "Fix");
        if fixed != example || fix_commands.is_some() {
            fixes += 1;
            let (printed, status) = run(&fixed, fix_commands.as_deref().unwrap_or(&commands));
            if printed.contains(&format!("[{}]", code.code)) || status != Some(0) {
                failures.push(format!("{}: the fix still fails (exit {status:?}):\n{printed}", code.code));
            }
        }
    }
    // Most fixes are files; fewer run means their blocks are no longer read.
    assert!(fixes >= 70, "only {fixes} fixes were run");
    assert!(failures.is_empty(), "{} code(s) not held to their docs:\n\n{}", failures.len(), failures.join("\n"));
}

/// Each code named in any doc (`E0605`, `W0201`) is a code of the table;
/// each doc has its example and its fix.
#[test]
fn every_code_has_its_doc_and_no_doc_names_a_code_that_is_not() {
    for code in codes::ALL {
        for section in ["## Example", "## Fix"] {
            assert!(code.doc.lines().any(|l| l.trim_end() == section), "{}: no `{section}`", code.code);
        }
        let runs = !NOT_RUN.iter().any(|(n, _)| *n == code.code);
        let named = blocks(code.doc, "Example").iter().any(|(info, _)| info.contains(' ') || *info == "console");
        assert!(named || !runs, "{}: the example has no file", code.code);
        let words = code.doc.split(|c: char| !c.is_ascii_alphanumeric());
        for word in words.filter(|w| w.len() == 5 && (w.starts_with('E') || w.starts_with('W'))) {
            if word[1..].bytes().all(|b| b.is_ascii_digit()) {
                assert!(codes::find(word).is_some(), "{}'s doc names {word}, which is no code", code.code);
            }
        }
    }
    for (name, _) in NOT_RUN {
        assert!(codes::find(name).is_some(), "NOT_RUN lists {name}, which is no code");
    }
}

#[test]
fn explain_prints_a_codes_doc() {
    let o = common::rhino(&["explain", "e0605"]);
    assert_eq!(o.status.code(), Some(0));
    let out = String::from_utf8(o.stdout).unwrap();
    let code = codes::find("E0605").unwrap();
    assert!(out.starts_with(&format!("# E0605: {}\n", code.meaning)), "{out}");
    assert!(out.contains(code.doc.trim_end()), "{out}");
}

#[test]
fn an_unknown_code_is_refused_with_the_nearest() {
    let o = common::rhino(&["explain", "E0650"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.contains("`E0650` is not a code") && err.contains("E0605"), "{err}");
    assert!(o.stdout.is_empty());
    let o = common::rhino(&["explain", "bogus"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.contains("`rhino explain` lists them"), "{err}");
}

#[test]
fn explain_alone_lists_every_code() {
    let o = common::rhino(&["explain"]);
    assert_eq!(o.status.code(), Some(0));
    let out = String::from_utf8(o.stdout).unwrap();
    for code in codes::ALL {
        assert!(out.contains(&format!("{}  {}\n", code.code, code.meaning)), "{}: {out}", code.code);
    }
}

/// The man page of `rhino explain` lists the codes.
#[test]
fn the_man_page_lists_the_codes() {
    let dir = tempfile::tempdir().unwrap();
    let o = common::rhino(&["man", "-o", dir.path().to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let page = std::fs::read_to_string(dir.path().join("rhino-explain.1")).unwrap();
    for code in codes::ALL {
        assert!(page.contains(code.code), "{} not in rhino-explain.1", code.code);
    }
}

/// The shells complete `rhino explain` with the codes (zsh with their
/// meanings); an unknown code still reaches `explain`, which names the nearest.
#[test]
fn completions_offer_the_codes() {
    let bash = String::from_utf8(common::rhino(&["completions", "bash"]).stdout).unwrap();
    let zsh = String::from_utf8(common::rhino(&["completions", "zsh"]).stdout).unwrap();
    for code in codes::ALL {
        assert!(bash.contains(code.code), "{} not in bash's completions", code.code);
        assert!(zsh.contains(&format!("{}\\:\"", code.code)), "{} not in zsh's completions", code.code);
    }
}
