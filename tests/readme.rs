//! The README's controller example, run as written: in a shell, the
//! virtual controller in the background with no terminal, then the
//! player on the port it printed.

use std::process::{Command, Stdio};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

#[test]
fn the_readmes_two_lines_work_as_written() {
    let readme = std::fs::read_to_string(format!("{ROOT}/README.md")).unwrap();
    let block = readme.split("```sh\nrhino virtual-mark3").nth(1).expect("the example block");
    let lines: Vec<&str> = block.split("```").next().unwrap().lines().collect();
    let vc_line = format!("rhino virtual-mark3{}", lines[0]);
    let play_line = lines[1];
    let strip = |l: &str| l.split('#').next().unwrap().trim().to_string();
    let (vc_line, play_line) = (strip(&vc_line), strip(play_line));
    assert!(vc_line.ends_with('&'), "{vc_line}");
    assert!(play_line.contains("/dev/pts/3"), "{play_line}");

    let dir = std::env::temp_dir().join(format!("rhino-readme-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("examples")).unwrap();
    for f in ["pins.rpl", "pins.world.toml"] {
        std::fs::copy(format!("{ROOT}/examples/{f}"), dir.join("examples").join(f)).unwrap();
    }
    let bin = std::path::Path::new(env!("CARGO_BIN_EXE_rhino")).parent().unwrap().display().to_string();
    let script = format!(
        "set -e\n\
         rhino compile examples/pins.rpl > /dev/null\n\
         {} > vc.out &\n\
         VC=$!\n\
         trap 'kill $VC 2>/dev/null || true' EXIT\n\
         for i in $(seq 100); do [ -s vc.out ] && break; sleep 0.05; done\n\
         PORT=$(head -n 1 vc.out)\n\
         {}\n\
         kill $VC\n\
         wait\n\
         cat vc.out\n",
        vc_line.trim_end_matches('&').trim(),
        play_line.replace("/dev/pts/3", "$PORT")
    );
    let o = Command::new("sh")
        .arg("-c")
        .arg(&script)
        .current_dir(&dir)
        .env("PATH", format!("{bin}:{}", std::env::var("PATH").unwrap_or_default()))
        .env("XDG_STATE_HOME", dir.join("state"))
        .stdin(Stdio::null())
        .output()
        .unwrap();
    let out = format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success(), "{script}\n{out}");
    assert!(out.contains("completed: 59 samples"), "{out}");
    // The controller's own last word agrees with the file's end.
    assert!(out.contains("final A0 B309 C0 D500 E238 F175 G0 H0"), "{out}");
}
