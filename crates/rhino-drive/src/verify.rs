//! Reading a drive file, in the order the checks must go: magic, version,
//! checksum, structure, then that the motion it describes is sound. A file
//! is returned only when all of them pass: never partially trusted.

use super::format::*;

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReadError {
    #[error("too short to be a drive file: {len} bytes (at least {MIN_LEN} needed)")]
    TooShort { len: usize },
    #[error("not a rhino drive file: bytes 0..8 are {found:02x?}, not \"RHINODRV\"")]
    Magic { found: Vec<u8> },
    #[error(
        "drive file format version {found} at byte offset 8; this reader reads versions {VERSION_2} to {VERSION}: compile the program again with this rhino"
    )]
    Version { found: u16 },
    #[error(
        "checksum mismatch: the last 4 bytes say CRC-32 {stored:08x}, the contents give {computed:08x}: the file is damaged or truncated"
    )]
    Checksum { stored: u32, computed: u32 },
    #[error("malformed drive file at byte offset {offset}: {what}")]
    Malformed { offset: usize, what: String },
    #[error("inconsistent drive file: {what}")]
    Counts { what: String },
    /// The embedded robot profile has a number no arm can have.
    #[error("the drive file's robot profile is not sound: {what}")]
    Profile { what: String },
    #[error(
        "segment {segment} (line {line}), sample {sample}: motor {motor} steps {step:+} counts, beyond the ±{max} a command may carry"
    )]
    Step { segment: usize, line: u32, sample: usize, motor: char, step: i32, max: u8 },
    #[error(
        "segment {segment} (line {line}), sample {sample}: motor {motor} would reach {counts} counts, outside its limits {} to {}",
        limit.min, limit.max
    )]
    Limit { segment: usize, line: u32, sample: usize, motor: char, counts: i64, limit: Limit },
    #[error(
        "segment {segment} (line {line}): its samples bring motor {motor} to {running} counts, but the segment says it ends at {stored}"
    )]
    EndCounts { segment: usize, line: u32, motor: char, running: i64, stored: i32 },
    #[error("inconsistent cycle: {what}")]
    Cycle { what: String },
    #[error("sample {sample} of the file lets a motor start the next sample early, but {why}")]
    Ahead { sample: u64, why: String },
}

/// Magic, version and checksum.
const MIN_LEN: usize = 8 + 2 + 4;

pub fn read(bytes: &[u8]) -> Result<DriveFile, ReadError> {
    if bytes.len() < MIN_LEN {
        // A short file may still be announced by its magic: say which.
        if bytes.len() >= 8 && bytes[..8] != MAGIC {
            return Err(ReadError::Magic { found: bytes[..8].to_vec() });
        }
        return Err(ReadError::TooShort { len: bytes.len() });
    }
    if bytes[..8] != MAGIC {
        return Err(ReadError::Magic { found: bytes[..8].to_vec() });
    }
    let version = u16::from_le_bytes([bytes[8], bytes[9]]);
    if ![VERSION, VERSION_3, VERSION_2].contains(&version) {
        return Err(ReadError::Version { found: version });
    }
    let (content, trailer) = bytes.split_at(bytes.len() - 4);
    let stored = u32::from_le_bytes(trailer.try_into().expect("4 bytes"));
    let computed = crc32fast::hash(content);
    if stored != computed {
        return Err(ReadError::Checksum { stored, computed });
    }
    let file = decode(content)?;
    check_motion(&file)?;
    Ok(file)
}

/// Magic, version, checksum and structure, without the motion checks: for
/// tests of the encoding, and for tools that inspect damaged files.
pub fn decode_unchecked(bytes: &[u8]) -> Result<DriveFile, ReadError> {
    if bytes.len() < MIN_LEN {
        return Err(ReadError::TooShort { len: bytes.len() });
    }
    decode(&bytes[..bytes.len() - 4])
}

/// The body, one record at a time, so that an error can say where.
fn decode(content: &[u8]) -> Result<DriveFile, ReadError> {
    let start = 10;
    let malformed = |rest: &[u8], what: String| ReadError::Malformed { offset: content.len() - rest.len(), what };
    let rest = &content[start..];
    let version = u16::from_le_bytes([content[8], content[9]]);
    let header = |e: postcard::Error| malformed(rest, format!("the header does not decode ({e})"));
    let (header, mut rest): (Header, &[u8]) = if version == VERSION {
        postcard::take_from_bytes(rest).map_err(header)?
    } else {
        let (h, r): (super::legacy::HeaderV3, &[u8]) = postcard::take_from_bytes(rest).map_err(header)?;
        (h.into(), r)
    };
    let n = header.segment_count as usize;
    // Every segment takes at least one byte per field: a count beyond the
    // bytes left is false, and is refused before anything is allocated.
    if n > rest.len() {
        return Err(malformed(
            rest,
            format!("the header announces {n} segments, more than the {} bytes left could hold", rest.len()),
        ));
    }
    let mut segments = Vec::with_capacity(n);
    for i in 0..n {
        let (s, r): (Segment, &[u8]) = postcard::take_from_bytes(rest)
            .map_err(|e| malformed(rest, format!("segment {i} does not decode ({e})")))?;
        segments.push(s);
        rest = r;
    }
    let ahead = if version == VERSION_2 {
        Ahead::none(header.sample_count)
    } else {
        let (bits, r): (Vec<u8>, &[u8]) = postcard::take_from_bytes(rest)
            .map_err(|e| malformed(rest, format!("the samples' ahead bits do not decode ({e})")))?;
        let ahead = Ahead::from_bytes(bits, header.sample_count).map_err(|what| malformed(rest, what))?;
        rest = r;
        ahead
    };
    if !rest.is_empty() {
        return Err(malformed(rest, format!("{} bytes after the last segment", rest.len())));
    }
    Ok(DriveFile { header, segments, ahead })
}

/// Per sample of `file`, why it may not let a motor ahead: it is the
/// file's last (a cycle starts again whole), or it or the next moves the
/// gripper; `None` where it may.
fn ahead_refusals(file: &DriveFile) -> impl Iterator<Item = Option<&'static str>> + '_ {
    let g = file.header.profile.gripper.motor.index();
    let samples = file.segments.iter().flat_map(|s| s.steps.iter());
    samples.clone().zip(samples.skip(1).map(Some).chain([None])).map(move |(now, next)| match next {
        None => Some("it is the file's last"),
        Some(next) if now[g] != 0 || next[g] != 0 => Some("it or the next moves the gripper"),
        Some(_) => None,
    })
}

/// Every sample of `file` that the reader lets a motor ahead from: what a
/// file can say at most (the compiler sets fewer: where it proved the box
/// clear).
pub fn ahead_allowed(file: &DriveFile) -> Ahead {
    let mut ahead = Ahead::none(file.segments.iter().map(|s| s.steps.len() as u64).sum());
    for (i, why) in ahead_refusals(file).enumerate() {
        if why.is_none() {
            ahead.set(i as u64);
        }
    }
    ahead
}

/// No sample lets a motor ahead where [`ahead_refusals`] says it may not.
fn check_ahead(file: &DriveFile) -> Result<(), ReadError> {
    for (i, why) in ahead_refusals(file).enumerate() {
        if let Some(why) = why.filter(|_| file.ahead.get(i as u64)) {
            return Err(ReadError::Ahead { sample: i as u64, why: why.to_string() });
        }
    }
    Ok(())
}

fn check_motion(file: &DriveFile) -> Result<(), ReadError> {
    let h = &file.header;
    h.profile.check().map_err(|what| ReadError::Profile { what })?;
    let c = &h.profile.controller;
    let limits = h.profile.limits();
    let samples: u64 = file.segments.iter().map(|s| s.steps.len() as u64).sum();
    if samples != h.sample_count {
        return Err(ReadError::Counts {
            what: format!("the header announces {} samples, the segments hold {samples}", h.sample_count),
        });
    }
    let max = i32::from(c.max_counts_per_command);
    let mut pos: [i64; MOTORS] = h.start_counts.map(i64::from);
    let within = |pos: &[i64; MOTORS]| {
        (0..MOTORS).find(|&m| pos[m] < i64::from(limits[m].min) || pos[m] > i64::from(limits[m].max))
    };
    if let Some(m) = within(&pos) {
        return Err(ReadError::Counts {
            what: format!("the start counts put motor {} at {}, outside its limits", Motor::ALL[m].letter(), pos[m]),
        });
    }
    let mut at_cycle = None;
    for (si, seg) in file.segments.iter().enumerate() {
        if h.cycle_start == Some(si as u32) {
            at_cycle = Some(pos);
        }
        if seg.steps.is_empty() {
            return Err(ReadError::Counts { what: format!("segment {si} (line {}) has no samples", seg.line) });
        }
        for (k, steps) in seg.steps.iter().enumerate() {
            for m in 0..MOTORS {
                let step = i32::from(steps[m]);
                if step.abs() > max {
                    return Err(ReadError::Step {
                        segment: si,
                        line: seg.line,
                        sample: k,
                        motor: Motor::ALL[m].letter(),
                        step,
                        max: c.max_counts_per_command,
                    });
                }
                pos[m] += i64::from(step);
            }
            if let Some(m) = within(&pos) {
                return Err(ReadError::Limit {
                    segment: si,
                    line: seg.line,
                    sample: k,
                    motor: Motor::ALL[m].letter(),
                    counts: pos[m],
                    limit: limits[m],
                });
            }
        }
        if let Some(m) = (0..MOTORS).find(|&m| pos[m] != i64::from(seg.end_counts[m])) {
            return Err(ReadError::EndCounts {
                segment: si,
                line: seg.line,
                motor: Motor::ALL[m].letter(),
                running: pos[m],
                stored: seg.end_counts[m],
            });
        }
    }
    check_ahead(file)?;
    match (h.cycle_start, at_cycle) {
        (None, _) => Ok(()),
        (Some(k), None) => Err(ReadError::Cycle {
            what: format!(
                "the cycle starts at segment {k}, but there are {}",
                super::counted(file.segments.len() as u64, "segment")
            ),
        }),
        // Replaying the cycle must start where it began, or the arm drifts.
        (Some(k), Some(start)) if start != pos => Err(ReadError::Cycle {
            what: format!("the cycle from segment {k} ends at counts {pos:?}, not where it starts, {start:?}"),
        }),
        _ => Ok(()),
    }
}
