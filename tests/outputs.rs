//! Files the user did not mean: an output that is an input, a directory, a
//! device, a pipe or a symbolic link; inputs that are not regular files.
//! Whatever is refused is left exactly as it was.

use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn rhino_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rhino")).current_dir(dir).args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A folder with the pins example in it.
fn pins() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    for f in ["pins.rpl", "pins.world.toml"] {
        std::fs::copy(root.join(f), dir.path().join(f)).unwrap();
    }
    let path = dir.path().to_path_buf();
    (dir, path)
}

#[test]
fn an_output_that_is_an_input_is_refused_and_the_input_kept() {
    let (_keep, dir) = pins();
    for (output, what) in [("pins.rpl", "program"), ("pins.world.toml", "world file"), ("./pins.rpl", "program")] {
        let before = std::fs::read(dir.join(output)).unwrap();
        let o = rhino_in(&dir, &["compile", "pins.rpl", "-o", output]);
        assert_eq!(o.status.code(), Some(2), "{output}");
        assert!(stderr(&o).contains(&format!("it is the {what} this run reads")), "{}", stderr(&o));
        assert_eq!(std::fs::read(dir.join(output)).unwrap(), before, "{output} was changed");
    }
    // The trace and the page refuse the same way.
    let o = rhino_in(&dir, &["trace", "pins.rpl", "-o", "pins.world.toml"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = rhino_in(&dir, &["sim", "pins.rpl", "--html", "pins.rpl"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn a_directory_or_a_missing_folder_is_named_plainly() {
    let (_keep, dir) = pins();
    let o = rhino_in(&dir, &["compile", "pins.rpl", "-o", "."]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("it is a directory"), "{}", stderr(&o));
    let o = rhino_in(&dir, &["compile", "pins.rpl", "-o", "out/pins.rhd"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("the folder `out` does not exist"), "{}", stderr(&o));
}

#[test]
fn a_symbolic_link_is_written_through_and_stays_a_link() {
    let (_keep, dir) = pins();
    std::fs::write(dir.join("real.rhd"), "old").unwrap();
    std::os::unix::fs::symlink("real.rhd", dir.join("link.rhd")).unwrap();
    let o = rhino_in(&dir, &["compile", "pins.rpl", "-o", "link.rhd"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::symlink_metadata(dir.join("link.rhd")).unwrap().file_type().is_symlink());
    assert!(std::fs::read(dir.join("real.rhd")).unwrap().starts_with(b"RHINODRV"));
    // A link to nothing is refused: the name would silently become a file.
    std::os::unix::fs::symlink("gone.rhd", dir.join("dangling.rhd")).unwrap();
    let o = rhino_in(&dir, &["compile", "pins.rpl", "-o", "dangling.rhd"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(std::fs::symlink_metadata(dir.join("dangling.rhd")).unwrap().file_type().is_symlink());
}

#[test]
fn a_pipe_is_written_into_not_replaced() {
    let (_keep, dir) = pins();
    let fifo = dir.join("out.fifo");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    let o = rhino_in(&dir, &["compile", "pins.rpl", "-o", "out.fifo"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(reader.join().unwrap().starts_with(b"RHINODRV"));
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
}

/// A named pipe that nothing reads is refused at once, not waited on
/// forever (opening it to write would block until a reader came).
#[test]
fn a_named_pipe_nothing_reads_is_refused_not_waited_on() {
    let (_keep, dir) = pins();
    assert!(Command::new("mkfifo").arg(dir.join("out.fifo")).status().unwrap().success());
    let o = Command::new("timeout")
        .current_dir(&dir)
        .args(["20", env!("CARGO_BIN_EXE_rhino"), "compile", "pins.rpl", "-o", "out.fifo"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("a named pipe that nothing reads"), "{}", stderr(&o));
}

/// A character device is written through, never replaced by a file. Made
/// in the test's folder (`mknod` needs root: elsewhere the test says it
/// did not run, and under `CI=true` fails), never the machine's own `/dev/null`.
#[test]
fn a_character_device_is_written_through() {
    let (_keep, dir) = pins();
    let dev = dir.join("null");
    let made = Command::new("mknod").arg(&dev).args(["c", "1", "3"]).output().unwrap();
    if !made.status.success() {
        let why = String::from_utf8_lossy(&made.stderr).trim().to_string();
        // CI runs as root: there the test must run.
        assert!(std::env::var("CI").ok().as_deref() != Some("true"), "mknod failed under CI=true: {why}");
        eprintln!("skipped: mknod needs root ({why})");
        return;
    }
    let o = rhino_in(&dir, &["compile", "pins.rpl", "-o", "null"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let kind = std::fs::symlink_metadata(&dev).unwrap().file_type();
    assert!(kind.is_char_device(), "the device was replaced");
}

#[test]
fn inputs_that_are_not_regular_files_are_refused_at_once() {
    let (_keep, dir) = pins();
    // `/dev/zero` would be read forever.
    let o = rhino_in(&dir, &["check", "/dev/zero"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
    let o = rhino_in(&dir, &["check", "pins.rpl", "--world", "/dev/zero"]);
    assert_eq!(o.status.code(), Some(2));
    // A profile the world file names, linked to a device.
    std::os::unix::fs::symlink("/dev/zero", dir.join("arm.toml")).unwrap();
    let world = std::fs::read_to_string(dir.join("pins.world.toml")).unwrap();
    std::fs::write(dir.join("pins.world.toml"), format!("robot = \"arm.toml\"\n{world}")).unwrap();
    // (Allowed out of the folder: the link leads to /dev.)
    let o = rhino_in(&dir, &["check", "pins.rpl", "--allow-robot-path"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("E0509") && stderr(&o).contains("not a regular file"), "{}", stderr(&o));
}

#[test]
fn a_drive_file_to_standard_output_is_the_file_alone() {
    let (_keep, dir) = pins();
    let o = rhino_in(&dir, &["compile", "pins.rpl", "-o", "/dev/stdout"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(rhino_drive::read(&o.stdout).is_ok(), "standard output is not just the drive file");
    assert!(stderr(&o).contains("compiled pins.rpl -> /dev/stdout"), "{}", stderr(&o));
}

#[test]
fn with_json_diagnostics_the_drive_file_is_still_alone_on_standard_output() {
    let (_keep, dir) = pins();
    // A program with a warning (W0603): its JSON line must not follow the bytes.
    std::fs::write(dir.join("idle.rpl"), "MOVE pin1 approach\nL: CLOSE 50\nJUMP L\n").unwrap();
    std::fs::copy(dir.join("pins.world.toml"), dir.join("idle.world.toml")).unwrap();
    let o = rhino_in(&dir, &["compile", "idle.rpl", "--message-format", "json", "-o", "/dev/stdout"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(rhino_drive::read(&o.stdout).is_ok(), "standard output is not just the drive file");
    assert!(stderr(&o).contains("\"W0603\""), "{}", stderr(&o));
}

#[test]
fn a_program_on_standard_input_is_an_input_too() {
    let (_keep, dir) = pins();
    let before = std::fs::read(dir.join("pins.rpl")).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_rhino"))
        .current_dir(&dir)
        .args(["compile", "-", "--world", "pins.world.toml", "-o", "pins.rpl"])
        .stdin(std::fs::File::open(dir.join("pins.rpl")).unwrap())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("it is the program this run reads"), "{}", stderr(&o));
    assert_eq!(std::fs::read(dir.join("pins.rpl")).unwrap(), before);
}

#[test]
fn a_pipe_as_an_input_is_refused_without_waiting_for_a_writer() {
    let (_keep, dir) = pins();
    assert!(Command::new("mkfifo").arg(dir.join("pipe.rpl")).status().unwrap().success());
    // `timeout` ends a hang, which is then a failure here, not a stuck test.
    let o = Command::new("timeout")
        .current_dir(&dir)
        .args(["20", env!("CARGO_BIN_EXE_rhino"), "check", "pipe.rpl"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("not a regular file"), "{}", stderr(&o));
}

#[test]
fn a_profile_linked_from_outside_the_world_files_folder_is_refused() {
    let (_keep, dir) = pins();
    let elsewhere = tempfile::tempdir().unwrap();
    let secret = elsewhere.path().join("secret.toml");
    std::fs::write(&secret, "password = 1\n").unwrap();
    std::os::unix::fs::symlink(&secret, dir.join("arm.toml")).unwrap();
    let world = std::fs::read_to_string(dir.join("pins.world.toml")).unwrap();
    std::fs::write(dir.join("pins.world.toml"), format!("robot = \"arm.toml\"\n{world}")).unwrap();
    let o = rhino_in(&dir, &["check", "pins.rpl"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("E0509") && err.contains("leads outside the world file's folder"), "{err}");
    assert!(!err.contains("password"), "the file's content is not shown: {err}");
    // Allowed, it is read (and is not a profile).
    let o = rhino_in(&dir, &["check", "pins.rpl", "--allow-robot-path"]);
    assert!(stderr(&o).contains("E0501"), "{}", stderr(&o));
}
