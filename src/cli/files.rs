//! The files of a command, at the edge: every input read through [`read`],
//! which takes only regular files of bounded size and remembers each;
//! every output written through [`write`], which refuses to write over an
//! input of the same run, a directory or a special file, and writes
//! through a character device or a pipe (`-o /dev/null`, `-o /dev/stdout`)
//! instead of replacing it.

use std::io::{Error, ErrorKind, Write};
use std::os::unix::fs::{FileTypeExt, MetadataExt};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The largest program, world file or robot profile read.
pub const MAX_SOURCE_BYTES: u64 = 64 << 20;

/// A file read by this run: its identity on the disk, its path, and what
/// it was to the run.
struct Input {
    id: (u64, u64),
    path: PathBuf,
    what: &'static str,
}

/// One command runs per process: the inputs read so far, for [`write`].
static INPUTS: Mutex<Vec<Input>> = Mutex::new(Vec::new());

/// Reads `path` (`what`: "program", "world file", …) of at most
/// `max_bytes`, and remembers it as an input.
pub fn read(path: &Path, what: &'static str, max_bytes: u64) -> std::io::Result<Vec<u8>> {
    let bytes = rhino_drive::read_regular(path, max_bytes)?;
    remember_input(path, what);
    Ok(bytes)
}

/// Remembers `path` (e.g. `/dev/stdin`, whatever it is) as an input.
pub fn remember_input(path: &Path, what: &'static str) {
    if let Ok(m) = std::fs::metadata(path) {
        let input = Input { id: (m.dev(), m.ino()), path: path.to_path_buf(), what };
        INPUTS.lock().unwrap_or_else(|e| e.into_inner()).push(input);
    }
}

/// Refuses `path` if the file it leads to (through any link) is outside
/// the folder `dir`.
pub fn within(path: &Path, dir: &Path) -> std::io::Result<()> {
    let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir };
    let (Ok(file), Ok(dir)) = (std::fs::canonicalize(path), std::fs::canonicalize(dir)) else {
        return Ok(()); // a missing file: reading it says so
    };
    if file.starts_with(&dir) {
        Ok(())
    } else {
        Err(Error::new(
            ErrorKind::PermissionDenied,
            format!(
                "it leads outside the world file's folder, to `{}` (allow it with --allow-robot-path)",
                file.display()
            ),
        ))
    }
}

/// Writes `bytes` to `path`: atomically over a regular file (through a
/// symbolic link, to the file it names) or to a new one; straight into a
/// character device or a pipe (a named pipe only once something reads it:
/// see [`open_fifo`]). Whatever is refused is left as it was.
pub fn write(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_with(path, |file| file.write_all(bytes))
}

/// [`write`], the content written by `write` (a drive file encoded as it
/// goes): into the temporary file, or into the device or pipe.
pub fn write_with(path: &Path, write: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>) -> std::io::Result<()> {
    let refuse = |why: String| Err(Error::new(ErrorKind::InvalidInput, why));
    let meta = match std::fs::metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == ErrorKind::NotFound => {
            if path.symlink_metadata().is_ok() {
                return refuse("it is a symbolic link to a file that does not exist: name the file itself".into());
            }
            if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty() && !d.is_dir()) {
                return refuse(format!("the folder `{}` does not exist", dir.display()));
            }
            return rhino_drive::write_atomically_with(path, write);
        }
        Err(e) => return Err(e),
    };
    let inputs = INPUTS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(input) = inputs.iter().find(|i| i.id == (meta.dev(), meta.ino())) {
        return refuse(format!(
            "it is the {} this run reads (`{}`): writing it would destroy it; name another output",
            input.what,
            input.path.display()
        ));
    }
    drop(inputs);
    let kind = meta.file_type();
    if kind.is_dir() {
        refuse("it is a directory: name a file in it".into())
    } else if kind.is_fifo() && !is_stdout(path) {
        write(&mut open_fifo(path)?)
    } else if kind.is_char_device() || kind.is_fifo() {
        write(&mut std::fs::OpenOptions::new().write(true).open(path)?)
    } else if !kind.is_file() {
        refuse("it is not a regular file (a block device or a socket): name a file".into())
    } else if path.symlink_metadata()?.file_type().is_symlink() {
        rhino_drive::write_atomically_with(&std::fs::canonicalize(path)?, write)
    } else {
        rhino_drive::write_atomically_with(path, write)
    }
}

/// A named pipe, opened for writing once a reader has it open (waited for
/// half a second): opened plainly, its writer would wait for a reader
/// forever.
fn open_fifo(path: &Path) -> std::io::Result<std::fs::File> {
    use std::os::unix::fs::OpenOptionsExt;
    for _ in 0..50 {
        match std::fs::OpenOptions::new().write(true).custom_flags(libc::O_NONBLOCK).open(path) {
            Ok(probe) => {
                // A reader is there: the plain open returns at once (the
                // probe keeps the pipe open meanwhile; a reader that leaves
                // in between leaves it waiting for the next, as any writer).
                let file = std::fs::OpenOptions::new().write(true).open(path);
                drop(probe);
                return file;
            }
            Err(e) if e.raw_os_error() == Some(libc::ENXIO) => std::thread::sleep(std::time::Duration::from_millis(10)),
            Err(e) => return Err(e),
        }
    }
    Err(Error::new(
        ErrorKind::InvalidInput,
        "it is a named pipe that nothing reads: writing it would wait for a reader forever; start the reader first, or name a file",
    ))
}

/// Is `path` this process's standard output (`/dev/stdout`, `/proc/self/fd/1`,
/// or the terminal or pipe it is)?
pub fn is_stdout(path: &Path) -> bool {
    let id = |p: &Path| std::fs::metadata(p).ok().map(|m| (m.dev(), m.ino()));
    id(path).is_some_and(|a| Some(a) == id(Path::new("/dev/stdout")))
}
