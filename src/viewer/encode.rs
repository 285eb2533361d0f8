//! The trace as the page carries it: a header in JSON (everything but the
//! samples and the segments, and how those are laid out), then the
//! samples and the segments as columns of integers, each the difference
//! from the one before (a long program repeats its small steps, so the
//! differences repeat too), compressed with zlib's deflate and written in
//! base64. The page inflates it with the browser's own
//! `DecompressionStream('deflate')` (`decode.js`). See `README.md` here for
//! the layout, field by field.
//!
//! Made as the trace is ([`Columns`] is a trace's sink): what a page of
//! a long motion holds in memory is its columns, a few bytes a sample,
//! and the tables of distinct flags and statements; never the samples.

use std::collections::HashMap;
use std::io::{self, Write};

use serde::Serialize;

use crate::trace::{Error, Flags, Pose, Sample, Segment, Sink, Trace};

/// The layout's name, which `decode.js` checks.
pub(crate) const ENCODING: &str = "rhino-page 1";

/// What the header says of the columns after it.
#[derive(Serialize)]
struct Layout<'a> {
    encoding: &'static str,
    samples: usize,
    segments: usize,
    runs: usize,
    /// The motors of each sample's `counts`, one column each, in order.
    letters: &'a [String],
    /// Link angles per sample, one column each.
    joints: usize,
    /// The distinct non-empty flags; a sample's column holds its index
    /// here plus one (0: no flags).
    flags: &'a [Flags],
    /// The distinct statements (a segment less its number and first
    /// sample); a segment's column holds its index here.
    statements: &'a [Statement],
}

/// A segment less what tells it from another run of the same statement.
#[derive(Serialize)]
struct Statement {
    line: u32,
    text: String,
    kind: &'static str,
    samples: usize,
    target: Option<Pose>,
    error: Option<Error>,
}

/// The trace's other fields, as `rhino trace` writes them.
#[derive(Serialize)]
struct Header<'a> {
    format: &'a str,
    source: &'a crate::trace::SourceText,
    robot: &'a rhino_drive::Profile,
    limits: &'a std::collections::BTreeMap<String, rhino_drive::Limit>,
    frames: &'a [crate::trace::Frame],
    diagnostics: &'a [crate::trace::Note],
    failed_target: &'a Option<crate::trace::FailedTarget>,
    cycle_start: Option<usize>,
    objects: &'a [crate::trace::Object],
    fingers: &'a crate::robot::body::Fingers,
    #[serde(skip_serializing_if = "Option::is_none")]
    part: Option<crate::trace::PartOf>,
    layout: Layout<'a>,
}

/// Millionths, as an integer: the page's times and angles are to a
/// millionth (of a second, of a degree).
fn micros(x: f64) -> i64 {
    (x * 1e6).round() as i64
}

fn no_flags(f: &Flags) -> bool {
    f.near_limit.is_empty() && f.error.is_none()
}

/// A run's motor as the column holds it: its letter's place from `A`.
fn motor_code(c: char) -> u64 {
    (c as u64).saturating_sub('A' as u64)
}

/// One column of integers: LEB128, signed ones zigzagged first.
#[derive(Default)]
struct Column {
    bytes: Vec<u8>,
    /// The value before, for [`Column::delta`].
    last: i64,
}

impl Column {
    fn uint(&mut self, mut v: u64) {
        while v >= 0x80 {
            self.bytes.push((v as u8) | 0x80);
            v >>= 7;
        }
        self.bytes.push(v as u8);
    }

    fn int(&mut self, v: i64) {
        self.uint(((v << 1) ^ (v >> 63)) as u64);
    }

    /// The value's difference from the one before (the first's from 0).
    fn delta(&mut self, v: i64) {
        self.int(v.wrapping_sub(self.last));
        self.last = v;
    }
}

/// A trace's samples and segments as the page carries them, column by
/// column, each column's integers encoded as they come.
pub struct Columns {
    samples: usize,
    segments: usize,
    runs: usize,
    letters: Vec<String>,
    joints: usize,
    flags: Vec<Flags>,
    flag_of: HashMap<String, u32>,
    statements: Vec<Statement>,
    statement_of: HashMap<String, u32>,
    // The samples' columns.
    t: Column,
    runs_of: Column,
    segment: Column,
    line: Column,
    gripper: Column,
    flag: Column,
    links: Vec<Column>,
    counts: Vec<Column>,
    // The runs', sample by sample.
    motor: Column,
    step: Column,
    start: Column,
    length: Column,
    // The segments'.
    statement: Column,
    index: Column,
    first_sample: Column,
    /// The number the next segment would have, were none left out; and
    /// the first sample it would start at.
    next_segment: Option<usize>,
    next_sample: usize,
}

impl Columns {
    /// The columns of a trace whose first sample is `first_sample`.
    pub fn new(first_sample: usize) -> Self {
        Columns {
            samples: 0,
            segments: 0,
            runs: 0,
            letters: Vec::new(),
            joints: 0,
            flags: Vec::new(),
            flag_of: HashMap::new(),
            statements: Vec::new(),
            statement_of: HashMap::new(),
            t: Column::default(),
            runs_of: Column::default(),
            segment: Column::default(),
            line: Column::default(),
            gripper: Column::default(),
            flag: Column::default(),
            links: Vec::new(),
            counts: Vec::new(),
            motor: Column::default(),
            step: Column::default(),
            start: Column::default(),
            length: Column::default(),
            statement: Column::default(),
            index: Column::default(),
            first_sample: Column::default(),
            next_segment: None,
            next_sample: first_sample,
        }
    }

    /// The columns of a trace's own samples and segments.
    pub fn of(trace: &Trace) -> Self {
        let mut c = Columns::new(trace.part.map_or(0, |p| p.first_sample));
        for s in &trace.samples {
            c.sample(s.clone());
        }
        for g in &trace.segments {
            c.segment(g.clone());
        }
        c
    }

    /// How many bytes the columns hold, before they are compressed.
    pub fn bytes(&self) -> usize {
        self.all().map(|c| c.bytes.len()).sum()
    }

    /// Every column, in the payload's order.
    fn all(&self) -> impl Iterator<Item = &Column> {
        let samples = [&self.t, &self.runs_of, &self.segment, &self.line, &self.gripper, &self.flag];
        let runs = [&self.motor, &self.step, &self.start, &self.length];
        let segments = [&self.statement, &self.index, &self.first_sample];
        samples.into_iter().chain(&self.links).chain(&self.counts).chain(runs).chain(segments)
    }
}

impl Sink for Columns {
    fn sample(&mut self, s: Sample) {
        if self.samples == 0 {
            self.letters = s.counts.keys().cloned().collect();
            self.joints = s.links_deg.len();
            self.links = (0..self.joints).map(|_| Column::default()).collect();
            self.counts = (0..self.letters.len()).map(|_| Column::default()).collect();
        }
        self.samples += 1;
        let t = micros(s.t);
        self.t.delta(t);
        self.runs_of.uint(s.runs.len() as u64);
        self.segment.delta(s.segment.map_or(0, |k| k as i64 + 1));
        self.line.delta(s.line.map_or(0, |l| i64::from(l) + 1));
        self.gripper.delta(s.gripper);
        let flag = if no_flags(&s.flags) {
            0
        } else {
            let key = serde_json::to_string(&s.flags).expect("flags serialize");
            let next = self.flags.len() as u32 + 1;
            *self.flag_of.entry(key).or_insert_with(|| {
                self.flags.push(s.flags);
                next
            })
        };
        self.flag.uint(u64::from(flag));
        for (column, q) in self.links.iter_mut().zip(&s.links_deg) {
            column.delta(micros(*q));
        }
        for (column, l) in self.counts.iter_mut().zip(&self.letters) {
            column.delta(s.counts.get(l).copied().unwrap_or(0));
        }
        self.runs += s.runs.len();
        for r in &s.runs {
            self.motor.uint(motor_code(r.motor));
            self.step.int(i64::from(r.step));
            self.start.int(micros(r.start) - t);
            self.length.int(micros(r.end) - micros(r.start));
        }
    }

    fn segment(&mut self, g: Segment) {
        self.segments += 1;
        let st = Statement {
            line: g.line,
            text: g.text,
            kind: g.kind,
            samples: g.samples,
            target: g.target,
            error: g.error,
        };
        let key = serde_json::to_string(&st).expect("a statement serializes");
        let next = self.statements.len() as u32;
        let k = *self.statement_of.entry(key).or_insert_with(|| {
            self.statements.push(st);
            next
        });
        self.statement.uint(u64::from(k));
        // The first segment kept is the part's first.
        let expected = *self.next_segment.get_or_insert(g.index);
        self.index.int(g.index as i64 - expected as i64);
        self.next_segment = Some(expected + 1);
        self.first_sample.int(g.first_sample as i64 - self.next_sample as i64);
        self.next_sample = g.first_sample + g.samples;
    }
}

/// Base64 (standard alphabet, padded, one line) of what is written to it.
pub(crate) struct Base64<W: Write> {
    out: W,
    carry: [u8; 3],
    carried: usize,
    buf: Vec<u8>,
}

const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

impl<W: Write> Base64<W> {
    pub(crate) fn new(out: W) -> Self {
        Base64 { out, carry: [0; 3], carried: 0, buf: Vec::with_capacity(1 << 16) }
    }

    fn quad(&mut self, b: [u8; 3], n: usize) {
        let v = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            let c = if k <= n { ALPHABET[((v >> (18 - 6 * k)) & 63) as usize] } else { b'=' };
            self.buf.push(c);
        }
    }

    /// Writes the last bytes, padded, and gives the writer back.
    pub(crate) fn finish(mut self) -> io::Result<W> {
        if self.carried > 0 {
            let mut b = [0u8; 3];
            b[..self.carried].copy_from_slice(&self.carry[..self.carried]);
            self.quad(b, self.carried);
        }
        self.out.write_all(&self.buf)?;
        Ok(self.out)
    }
}

impl<W: Write> Write for Base64<W> {
    fn write(&mut self, mut data: &[u8]) -> io::Result<usize> {
        let n = data.len();
        if self.carried > 0 {
            while self.carried < 3 && !data.is_empty() {
                self.carry[self.carried] = data[0];
                self.carried += 1;
                data = &data[1..];
            }
            if self.carried < 3 {
                // All of it carried, to be written with what comes next.
                return Ok(n);
            }
            self.quad(self.carry, 3);
            self.carried = 0;
        }
        let mut chunks = data.chunks_exact(3);
        for c in &mut chunks {
            self.quad([c[0], c[1], c[2]], 3);
            if self.buf.len() >= (1 << 16) - 4 {
                self.out.write_all(&self.buf)?;
                self.buf.clear();
            }
        }
        let rest = chunks.remainder();
        self.carry[..rest.len()].copy_from_slice(rest);
        self.carried = rest.len();
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

/// Writes the payload (header, a zero byte, the columns) of `trace`'s
/// other fields and `columns`, its samples and segments, uncompressed,
/// into `out`, and gives it back.
pub(crate) fn payload<W: Write>(trace: &Trace, columns: &Columns, mut out: W) -> io::Result<W> {
    let header = Header {
        format: trace.format,
        source: &trace.source,
        robot: &trace.robot,
        limits: &trace.limits,
        frames: &trace.frames,
        diagnostics: &trace.diagnostics,
        failed_target: &trace.failed_target,
        cycle_start: trace.cycle_start,
        objects: &trace.objects,
        fingers: &trace.fingers,
        part: trace.part,
        layout: Layout {
            encoding: ENCODING,
            samples: columns.samples,
            segments: columns.segments,
            runs: columns.runs,
            letters: &columns.letters,
            joints: columns.joints,
            flags: &columns.flags,
            statements: &columns.statements,
        },
    };
    serde_json::to_writer(&mut out, &header).map_err(io::Error::other)?;
    out.write_all(&[0])?;
    for column in columns.all() {
        out.write_all(&column.bytes)?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use std::io::Write;

    #[test]
    fn base64_is_the_standard_one_whatever_the_pieces() {
        let data: Vec<u8> = (0..=255u8).cycle().take(1000).collect();
        for len in [0usize, 1, 2, 3, 4, 5, 999, 1000] {
            for piece in [1usize, 2, 7, 64] {
                let mut b = super::Base64::new(Vec::new());
                for c in data[..len].chunks(piece) {
                    b.write_all(c).unwrap();
                }
                let got = String::from_utf8(b.finish().unwrap()).unwrap();
                assert_eq!(got, reference(&data[..len]), "{len} bytes in pieces of {piece}");
            }
        }
    }

    /// Base64 as RFC 4648 writes it, the simple way.
    fn reference(data: &[u8]) -> String {
        let a = super::ALPHABET;
        let mut out = String::new();
        for c in data.chunks(3) {
            let b = [c[0], *c.get(1).unwrap_or(&0), *c.get(2).unwrap_or(&0)];
            let v = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
            for k in 0..4 {
                out.push(if k <= c.len() { a[((v >> (18 - 6 * k)) & 63) as usize] as char } else { '=' });
            }
        }
        out
    }

    #[test]
    fn varints_round_trip() {
        let values = [0i64, 1, -1, 63, -64, 64, 1 << 40, -(1 << 40), i64::from(i32::MAX), (1 << 52) - 1];
        let mut v = super::Column::default();
        for x in values {
            v.int(x);
        }
        let bytes = v.bytes;
        let (mut at, mut back) = (0, Vec::new());
        while at < bytes.len() {
            let (mut u, mut shift) = (0u64, 0);
            loop {
                let b = bytes[at];
                at += 1;
                u |= u64::from(b & 0x7f) << shift;
                shift += 7;
                if b < 0x80 {
                    break;
                }
            }
            back.push(((u >> 1) as i64) ^ -((u & 1) as i64));
        }
        assert_eq!(back, values);
    }
}
