//! The commands in a shell: completions (rhino-play's are tested in its
//! crate, which builds its binary) and man pages for both binaries,
//! a program on standard input, `--robot NAME`, `--version` everywhere.

mod common;

use common::rhino;

const SHELLS: [&str; 5] = ["bash", "zsh", "fish", "elvish", "powershell"];

/// The subcommands `rhino --help` lists (and theirs, as `robot show`).
fn subcommands() -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut queue: Vec<Vec<String>> = vec![vec![]];
    while let Some(path) = queue.pop() {
        let mut args: Vec<&str> = path.iter().map(String::as_str).collect();
        args.push("--help");
        let help = String::from_utf8(rhino(&args).stdout).unwrap();
        let listed = help.lines().skip_while(|l| !l.starts_with("Commands:")).skip(1);
        for l in listed.take_while(|l| l.starts_with("  ")) {
            let name = l.split_whitespace().next().unwrap();
            if name != "help" {
                let mut p = path.clone();
                p.push(name.to_string());
                out.push(p.clone());
                queue.push(p);
            }
        }
    }
    out
}

#[test]
fn completions_generate_for_every_shell_and_bash_names_every_subcommand() {
    for shell in SHELLS {
        let out = rhino(&["completions", shell]);
        assert_eq!(out.status.code(), Some(0), "{shell}: {}", String::from_utf8_lossy(&out.stderr));
        assert!(out.stdout.len() > 500, "{shell}: {} bytes", out.stdout.len());
    }
    let bash = String::from_utf8(rhino(&["completions", "bash"]).stdout).unwrap();
    let subs = subcommands();
    assert!(subs.len() >= 12, "{subs:?}");
    for path in subs {
        let name = path.last().unwrap();
        // bash's script offers each subcommand among its parent's words.
        assert!(bash.contains(&format!(" {name} ")) || bash.contains(&format!(" {name}\"")), "{path:?} in\n{bash}");
    }
    assert_eq!(rhino(&["completions", "tcsh"]).status.code(), Some(2));
}

#[test]
fn man_writes_a_page_for_both_binaries_and_every_subcommand() {
    let dir = tempfile::tempdir().unwrap();
    let man = dir.path().join("man1");
    let out = rhino(&["man", "-o", man.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let mut expected = vec!["rhino.1".to_string(), "rhino-play.1".to_string()];
    expected.extend(subcommands().iter().map(|p| format!("rhino-{}.1", p.join("-"))));
    for name in &expected {
        let page = std::fs::read_to_string(man.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(page.starts_with(".ie") || page.contains(".TH"), "{name}:\n{page}");
    }
    let written = std::fs::read_dir(&man).unwrap().count();
    assert_eq!(written, expected.len(), "{expected:?}");
    let check = std::fs::read_to_string(man.join("rhino-check.1")).unwrap();
    assert!(check.contains("message\\-format"), "{check}");
    // Written again over its own pages: they are not inputs.
    assert_eq!(rhino(&["man", "-o", man.to_str().unwrap()]).status.code(), Some(0));
}

fn with_stdin(args: &[&str], input: &[u8]) -> std::process::Output {
    common::rhino_with_stdin(std::path::Path::new(env!("CARGO_MANIFEST_DIR")), args, input)
}

#[test]
fn a_dash_reads_the_program_from_standard_input_named_stdin() {
    let program = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/pins.rpl")).unwrap();
    let out = with_stdin(&["check", "-", "--world", "examples/pins.world.toml"], &program);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("checked <stdin>: 17 statements"));
    let out = with_stdin(&["check", "-", "--world", "examples/pins.world.toml"], b"MOVE nowhere\nEND\n");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("<stdin>:1:6") && err.contains("E0401"), "{err}");
    // No folder, so no world file beside it.
    let out = with_stdin(&["check", "-"], b"MOVE pin1\nEND\n");
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    // A drive file needs somewhere to go.
    let out = with_stdin(&["compile", "-", "--world", "examples/pins.world.toml"], &program);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("-o FILE"));
}

#[test]
fn robot_takes_a_built_in_profiles_name() {
    let out = rhino(&["check", "examples/pins.rpl", "--robot", "xr2"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let out = rhino(&["robot", "show", "--robot", "XR2"]);
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("# the effective robot profile, from <built-in xr2>"));
    // Not a built-in's name: a file, which must exist.
    let out = rhino(&["check", "examples/pins.rpl", "--robot", "xr9"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read the robot profile `xr9`"));
}

#[test]
fn every_subcommand_accepts_version() {
    for path in subcommands() {
        let mut args: Vec<&str> = path.iter().map(String::as_str).collect();
        args.push("--version");
        let out = rhino(&args);
        assert_eq!(out.status.code(), Some(0), "{path:?}");
        assert!(String::from_utf8_lossy(&out.stdout).contains(env!("CARGO_PKG_VERSION")), "{path:?}");
    }
}
