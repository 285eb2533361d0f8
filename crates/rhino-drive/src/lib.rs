//! Controller-drive files (`.rhd`): the checked motion, standalone,
//! versioned and checksummed, to run the arm with no compiler present.
//! [`encode`] writes one; [`read`] trusts one only after every check.
//! This crate uses nothing of the compiler: playback links no parser and
//! no kinematics. The compiler's side (motion to a drive file) is its
//! `emit` stage. DRIVE_FORMAT.md specifies the bytes.
//!
//! The public surface:
//! - the file: [`DriveFile`] = [`Header`] + [`Segment`]s ([`SegmentKind`]);
//!   [`encode`]; [`read`], which refuses with a [`ReadError`] anything
//!   unsound; [`verify::decode_unchecked`] for tools that inspect damage;
//!   [`verify::ahead_allowed`], every sample the reader lets a motor ahead;
//! - the robot it was compiled for: [`Profile`] ([`Joint`], [`JointMotor`],
//!   [`Tool`], [`Gripper`], [`Controller`], [`Parity`]) and the [`Limit`]s
//!   derived from it; [`Motor`], one of the controller's ports A..H;
//!   the built-in profiles as values ([`builtin_profile`], [`xr2`]), for
//!   readers that parse no TOML, and a profile's encoding
//!   ([`profile_encoding`], [`profile_from_encoding`]);
//! - [`controller`], the seam: a [`controller::Protocol`] per
//!   [`ControllerKind`];
//! - views: [`dump::text`] (the golden files),
//!   [`estimate_seconds`], [`lines::LineCost`] (what holding lines costs), [`command`], [`duration_text`], [`counted`],
//!   [`sha256`];
//! - [`Encoder`], which writes a file as it is made (what [`encode`] does
//!   into memory), a segment at a time ([`SegmentView`], [`EncodedSegment`]);
//! - [`write_atomically`] (and [`write_atomically_with`], for a writer),
//!   how every output of the toolchain is written, and [`read_regular`],
//!   how every input is read.

#![forbid(unsafe_code)]

mod builtin;
pub mod controller;
pub mod dump;
mod format;
pub mod joint_move;
mod legacy;
pub mod lines;
mod motor;
mod profile;
pub mod verify;

pub use builtin::{BUILTIN_NAMES, builtin_profile, profile_encoding, profile_from_encoding, xr2, xr4};
pub use format::*;
pub use verify::{ReadError, read};

/// The bytes of a drive file: magic, version, body, CRC-32 of all before.
pub fn encode(file: &DriveFile) -> Vec<u8> {
    let size = 64 + file.segments.iter().map(|s| 96 + s.steps.len() * MOTORS).sum::<usize>();
    let mut e = Encoder::new(Vec::with_capacity(size), &file.header).expect("writing to memory does not fail");
    for s in &file.segments {
        e.segment(&s.view()).expect("writing to memory does not fail");
    }
    e.finish(&file.ahead).expect("writing to memory does not fail")
}

/// Writes a drive file as it is made, the same bytes as [`encode`]: the
/// magic, the version and the header at [`Encoder::new`], then each
/// segment in order, then at [`Encoder::finish`] the samples' [`Ahead`]
/// bits and the CRC-32, computed on the way. Through a buffer of fixed size: a file of any length takes no
/// more memory to write, and a segment that recurs (a loop's) can be
/// encoded once and written again ([`EncodedSegment`]).
///
/// The header's counts are written as given: that they match the segments
/// is for the caller to ensure (the reader refuses a file where they do not).
pub struct Encoder<W: std::io::Write> {
    out: W,
    buf: Vec<u8>,
    crc: crc32fast::Hasher,
}

/// How much an [`Encoder`] holds before it writes.
const ENCODER_BUFFER: usize = 256 << 10;

impl<W: std::io::Write> Encoder<W> {
    pub fn new(out: W, header: &Header) -> std::io::Result<Encoder<W>> {
        let mut buf = Vec::with_capacity(ENCODER_BUFFER + 4096);
        buf.extend_from_slice(&MAGIC);
        buf.extend_from_slice(&VERSION.to_le_bytes());
        let buf = postcard::to_extend(header, buf).expect("postcard writes to a Vec");
        let mut e = Encoder { out, buf, crc: crc32fast::Hasher::new() };
        e.spill()?;
        Ok(e)
    }

    /// Encodes the next segment.
    pub fn segment(&mut self, segment: &SegmentView<'_>) -> std::io::Result<()> {
        self.buf = postcard::to_extend(segment, std::mem::take(&mut self.buf)).expect("postcard writes to a Vec");
        self.spill()
    }

    /// Writes the next segment, encoded before.
    pub fn encoded(&mut self, segment: &EncodedSegment) -> std::io::Result<()> {
        self.buf.extend_from_slice(&segment.bytes);
        self.spill()
    }

    /// Writes out the buffer once it is full.
    fn spill(&mut self) -> std::io::Result<()> {
        if self.buf.len() >= ENCODER_BUFFER { self.flush_buffer() } else { Ok(()) }
    }

    fn flush_buffer(&mut self) -> std::io::Result<()> {
        self.crc.update(&self.buf);
        self.out.write_all(&self.buf)?;
        self.buf.clear();
        Ok(())
    }

    /// Writes the samples' [`Ahead`] bits, the rest and the CRC-32,
    /// flushes, and gives back the writer.
    pub fn finish(mut self, ahead: &Ahead) -> std::io::Result<W> {
        self.buf = postcard::to_extend(ahead.bytes(), std::mem::take(&mut self.buf)).expect("postcard writes to a Vec");
        self.flush_buffer()?;
        let crc = self.crc.clone().finalize();
        self.out.write_all(&crc.to_le_bytes())?;
        self.out.flush()?;
        Ok(self.out)
    }
}

/// One segment's bytes, for an [`Encoder`] to write as often as the
/// segment recurs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EncodedSegment {
    bytes: Vec<u8>,
}

impl EncodedSegment {
    pub fn new(segment: &SegmentView<'_>) -> EncodedSegment {
        EncodedSegment { bytes: postcard::to_allocvec(segment).expect("postcard writes to a Vec") }
    }

    /// Its length in the file, bytes.
    pub fn len(&self) -> usize {
        self.bytes.len()
    }

    /// Never true: a segment's encoding has at least its line and kind.
    pub fn is_empty(&self) -> bool {
        self.bytes.is_empty()
    }
}

/// The estimated run time, seconds: the controller's execution of every
/// sample in order, motors going ahead where the file lets them
/// ([`controller::execution`]).
pub fn estimate_seconds(file: &DriveFile) -> f64 {
    let c = &file.header.profile.controller;
    let samples = file.segments.iter().flat_map(|s| s.steps.iter());
    controller::execution::total_seconds(
        c.kind.protocol(),
        controller::execution::Timing::of(c, c.baud),
        &file.header.start_counts,
        samples,
        |k| file.ahead.get(k),
    )
}

/// What the file's `MOVES` lines cost against the same motions with no
/// line to hold ([`lines`]).
pub fn line_cost(file: &DriveFile) -> lines::LineCost {
    let c = &file.header.profile.controller;
    let mut sum = lines::LineCost::default();
    for seg in &file.segments {
        if let Some(cost) = lines::LineCost::of_segment(seg.kind, &seg.steps, c) {
            sum.add(&cost, 1);
        }
    }
    sum
}

/// The time one sample takes played alone (no motor ahead into it or out
/// of it), at `baud`: from its first command to its last motor heard done.
pub fn sample_seconds(steps: &[i8; MOTORS], c: &Controller, baud: u32) -> f64 {
    controller::execution::alone(c.kind.protocol(), steps, controller::execution::Timing::of(c, baud)).done
}

/// `1 segment`, `2 segments`: a count and its noun, agreeing.
pub fn counted(n: impl Into<u64>, noun: &str) -> String {
    let n = n.into();
    format!("{n} {noun}{}", if n == 1 { "" } else { "s" })
}

/// A duration for people: `17.2 s`, `2 min 56 s`, `49 h 2 min`.
pub fn duration_text(seconds: f64) -> String {
    // An empty sum of floats is -0.0, which `max(0.0)` may keep.
    let s = if seconds.is_finite() && seconds > 0.0 { seconds } else { 0.0 };
    if s < 59.95 {
        return format!("{s:.1} s");
    }
    let whole = s.round() as u64;
    let (h, m, sec) = (whole / 3600, whole / 60 % 60, whole % 60);
    if h > 0 { format!("{h} h {m} min") } else { format!("{m} min {sec} s") }
}

/// One motor's step as dumps, journals and messages write it: `F+12`.
pub fn command(m: Motor, step: i8) -> String {
    format!("{}{step:+}", m.letter())
}

/// The largest drive file read: beyond it, a file is not one `rhino
/// compile` wrote (its `--max-ops` bounds a file to a few hundred MB).
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// Reads a whole input file: a regular file (following symbolic links) of
/// at most `max_bytes`. A device, a pipe or a directory is refused, not
/// read (`/dev/zero` would never end); the size is checked on what is
/// read, not only on what the file claimed when it was opened.
pub fn read_regular(path: &std::path::Path, max_bytes: u64) -> std::io::Result<Vec<u8>> {
    use std::io::{Error, ErrorKind, Read};
    let refuse = |meta: &std::fs::Metadata| {
        let what = if meta.is_dir() { "a directory" } else { "not a regular file (a device or a pipe)" };
        Err(Error::new(ErrorKind::InvalidInput, format!("it is {what}")))
    };
    // Looked at before it is opened: opening a pipe waits for a writer, and
    // opening a device can act on it. Looked at again once open, in case it
    // was replaced in between.
    let before = std::fs::metadata(path)?;
    if !before.is_file() {
        return refuse(&before);
    }
    let file = std::fs::File::open(path)?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        return refuse(&meta);
    }
    let too_big = || Error::new(ErrorKind::InvalidData, format!("it is larger than {}", size_text(max_bytes)));
    if meta.len() > max_bytes {
        return Err(too_big());
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(max_bytes + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_big());
    }
    Ok(bytes)
}

/// `64 MiB`, `1 GiB`.
fn size_text(bytes: u64) -> String {
    match bytes {
        b if b >= 1 << 30 && b % (1 << 30) == 0 => format!("{} GiB", b >> 30),
        b if b >= 1 << 20 && b % (1 << 20) == 0 => format!("{} MiB", b >> 20),
        b => format!("{b} bytes"),
    }
}

/// Writes `bytes` to a temporary file beside `path`, syncs it, renames it
/// over `path` and syncs the directory: a reader sees the old file or the
/// new one, never part of either, and a crash keeps one of them. The
/// temporary file is removed if anything fails before the rename.
pub fn write_atomically(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    write_atomically_with(path, |file| file.write_all(bytes))
}

/// [`write_atomically`], the content written by `write` into the
/// temporary file (a drive file encoded straight into it, never whole in
/// memory). When `write` fails, the temporary is removed and `path` is
/// left as it was.
pub fn write_atomically_with(
    path: &std::path::Path,
    write: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>,
) -> std::io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
    let name = path.file_name().ok_or_else(|| {
        std::io::Error::new(std::io::ErrorKind::InvalidInput, "the output has no file name (it ends in `..`)")
    })?;
    // `.NAME.PID.XXXXXX.rhino-tmp`: a run killed before its rename leaves
    // one, which a later write of NAME removes once its PID is gone. NAME
    // is cut to 100 bytes, so the temporary's name is never too long where
    // the output's is not.
    let name = name.to_string_lossy();
    let mut cut = name.len().min(100);
    while !name.is_char_boundary(cut) {
        cut -= 1;
    }
    let prefix = format!(".{}.", &name[..cut]);
    remove_stale_temporaries(dir, &prefix);
    // As a plain create would make it (0666 less the umask), or as the file
    // it replaces was: a temporary file's private 0600 is not the user's.
    let mut tmp = tempfile::Builder::new()
        .prefix(&format!("{prefix}{}.", std::process::id()))
        .suffix(TEMPORARY)
        .permissions(std::fs::Permissions::from_mode(0o666))
        .tempfile_in(dir)?;
    if let Ok(old) = std::fs::metadata(path) {
        tmp.as_file().set_permissions(old.permissions())?;
    }
    write(tmp.as_file_mut())?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    std::fs::File::open(dir)?.sync_all()
}

const TEMPORARY: &str = ".rhino-tmp";

/// A temporary younger than this is never removed: its writer may be alive
/// where `/proc` does not show it (another PID namespace, another host on
/// a shared folder, `hidepid`).
const STALE_AFTER_SECONDS: u64 = 600;

/// Removes `dir`'s temporaries of [`write_atomically`] for the file whose
/// names start with `prefix`, left by runs that no longer exist: older
/// than [`STALE_AFTER_SECONDS`], and (where `/proc` says which processes
/// exist) of a process that is gone; elsewhere, a day old. Best effort: a
/// temporary that cannot be removed stays.
fn remove_stale_temporaries(dir: &std::path::Path, prefix: &str) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    let proc = std::path::Path::new("/proc/self").exists();
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name
            .to_str()
            .and_then(|n| n.strip_prefix(prefix))
            .and_then(|rest| rest.strip_suffix(TEMPORARY))
            .and_then(|rest| rest.split_once('.'))
            // `PID.XXXXXX` exactly: `.pins.2.PID.XXXXXX` is `pins.2`'s.
            .filter(|(_, random)| !random.is_empty() && random.chars().all(|c| c.is_ascii_alphanumeric()))
            .and_then(|(pid, _)| pid.parse::<u32>().ok())
        else {
            continue;
        };
        let Ok(meta) = entry.path().symlink_metadata() else { continue };
        let age = meta.modified().ok().and_then(|t| t.elapsed().ok()).map_or(0, |a| a.as_secs());
        let gone = if proc {
            age > STALE_AFTER_SECONDS
                && pid != std::process::id()
                && !std::path::Path::new("/proc").join(pid.to_string()).exists()
        } else {
            age > 86_400
        };
        if meta.is_file() && gone {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

pub fn sha256(bytes: &[u8]) -> [u8; 32] {
    use sha2::{Digest, Sha256};
    Sha256::digest(bytes).into()
}

/// SHA-256 of a profile's encoding in the file: its identity.
pub fn profile_sha256(profile: &Profile) -> [u8; 32] {
    sha256(&postcard::to_allocvec(profile).expect("postcard writes to a Vec"))
}

pub fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_as_people_say_them() {
        let empty: f64 = std::iter::empty::<f64>().sum();
        for (s, text) in [
            (empty, "0.0 s"),
            (-0.0, "0.0 s"),
            (f64::NAN, "0.0 s"),
            (17.2, "17.2 s"),
            (59.9, "59.9 s"),
            (59.96, "1 min 0 s"),
            (176.0, "2 min 56 s"),
            (176_532.9, "49 h 2 min"),
        ] {
            assert_eq!(duration_text(s), text, "{s}");
        }
    }

    #[test]
    fn inputs_are_regular_files_of_bounded_size() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("p.rpl");
        std::fs::write(&f, "MOVE a\n").unwrap();
        assert_eq!(read_regular(&f, 7).unwrap(), b"MOVE a\n");
        assert!(read_regular(&f, 6).unwrap_err().to_string().contains("larger than 6 bytes"));
        assert!(read_regular(dir.path(), 1 << 20).unwrap_err().to_string().contains("a directory"));
        let zero = read_regular(std::path::Path::new("/dev/zero"), 1 << 20).unwrap_err();
        assert!(zero.to_string().contains("not a regular file"), "{zero}");
    }

    #[test]
    fn a_killed_write_leaves_a_temporary_the_next_write_removes() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("pins.rhd");
        // Past Linux's largest PID: a run that cannot still exist.
        let stale = dir.path().join(".pins.rhd.4194399.AbC123.rhino-tmp");
        let live = dir.path().join(format!(".pins.rhd.{}.XyZ.rhino-tmp", std::process::id()));
        let other = dir.path().join(".pins.rhd.notes");
        let young = dir.path().join(".pins.rhd.4194398.DeF456.rhino-tmp");
        let longer_name = dir.path().join(".pins.rhd.2.4194397.GhI789.rhino-tmp");
        let old = std::time::SystemTime::now() - std::time::Duration::from_secs(STALE_AFTER_SECONDS + 60);
        for p in [&stale, &live, &other, &young, &longer_name] {
            std::fs::write(p, "x").unwrap();
            if p != &young {
                std::fs::File::options().write(true).open(p).unwrap().set_modified(old).unwrap();
            }
        }
        write_atomically(&out, b"new").unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"new");
        assert!(!stale.exists(), "the dead run's temporary is removed");
        assert!(live.exists() && other.exists(), "a live run's temporary and other files stay");
        assert!(young.exists(), "a young temporary stays: its writer may be alive elsewhere");
        assert!(longer_name.exists(), "`pins.rhd.2`'s temporary is not `pins.rhd`'s");
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().flatten().map(|e| e.file_name()).collect();
        assert_eq!(left.len(), 5, "{left:?}");
        // An output name near the file system's limit still has room.
        let long = dir.path().join(format!("{}.rhd", "p".repeat(240)));
        write_atomically(&long, b"x").unwrap();
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temporary() {
        use std::io::Write;
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("pins.rhd");
        std::fs::write(&out, "old").unwrap();
        let failed = write_atomically_with(&out, |f| {
            f.write_all(b"part of the new")?;
            Err(std::io::Error::other("the disk is full"))
        });
        assert_eq!(failed.unwrap_err().to_string(), "the disk is full");
        assert_eq!(std::fs::read(&out).unwrap(), b"old");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "the temporary is removed");
        write_atomically_with(&out, |f| f.write_all(b"new")).unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"new");
    }

    #[test]
    fn counts_agree_with_their_nouns() {
        assert_eq!(counted(0u64, "segment"), "0 segments");
        assert_eq!(counted(1u64, "segment"), "1 segment");
        assert_eq!(counted(2u64, "sample"), "2 samples");
    }
}
