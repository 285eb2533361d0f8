//! The trace as the page carries it: a header in JSON (everything but the
//! samples and the segments, and how those are laid out), then the
//! samples and the segments as columns of integers, each the difference
//! from the one before (a long program repeats its small steps, so the
//! differences repeat too), compressed with zlib's deflate and written in
//! base64. The page inflates it with the browser's own
//! `DecompressionStream('deflate')` (`decode.js`). See `README.md` here for
//! the layout, field by field.
//!
//! Written as it goes: nothing here holds more than a buffer and the
//! tables of distinct flags and statements.

use std::collections::HashMap;
use std::io::{self, Write};

use serde::Serialize;

use crate::trace::{Error, Flags, Pose, Trace};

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
    letters: Vec<&'a str>,
    /// Link angles per sample, one column each.
    joints: usize,
    /// The distinct non-empty flags; a sample's column holds its index
    /// here plus one (0: no flags).
    flags: Vec<&'a Flags>,
    /// The distinct statements (a segment less its number and first
    /// sample); a segment's column holds its index here.
    statements: Vec<Statement<'a>>,
}

/// A segment less what tells it from another run of the same statement.
#[derive(Serialize)]
struct Statement<'a> {
    line: u32,
    text: &'a str,
    kind: &'static str,
    samples: usize,
    target: &'a Option<Pose>,
    error: &'a Option<Error>,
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

/// Integers into a writer: LEB128, signed ones zigzagged first.
struct Varints<W: Write> {
    out: W,
    buf: Vec<u8>,
}

impl<W: Write> Varints<W> {
    fn new(out: W) -> Self {
        Varints { out, buf: Vec::with_capacity(1 << 16) }
    }

    fn uint(&mut self, mut v: u64) -> io::Result<()> {
        while v >= 0x80 {
            self.buf.push((v as u8) | 0x80);
            v >>= 7;
        }
        self.buf.push(v as u8);
        if self.buf.len() >= (1 << 16) - 16 {
            self.out.write_all(&self.buf)?;
            self.buf.clear();
        }
        Ok(())
    }

    fn int(&mut self, v: i64) -> io::Result<()> {
        self.uint(((v << 1) ^ (v >> 63)) as u64)
    }

    /// Each value's difference from the one before (the first's from 0).
    fn deltas(&mut self, values: impl Iterator<Item = i64>) -> io::Result<()> {
        let mut last = 0i64;
        for v in values {
            self.int(v.wrapping_sub(last))?;
            last = v;
        }
        Ok(())
    }

    fn into_inner(mut self) -> io::Result<W> {
        self.out.write_all(&self.buf)?;
        Ok(self.out)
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

/// Writes the trace's payload (header, a zero byte, the columns),
/// uncompressed, into `out`, and gives it back.
pub(crate) fn payload<W: Write>(trace: &Trace, out: W) -> io::Result<W> {
    let samples = &trace.samples;
    let mut flags: Vec<&Flags> = Vec::new();
    let mut flag_of: HashMap<String, u32> = HashMap::new();
    let mut flag_column: Vec<u32> = Vec::with_capacity(samples.len());
    for s in samples {
        if no_flags(&s.flags) {
            flag_column.push(0);
            continue;
        }
        let key = serde_json::to_string(&s.flags).map_err(io::Error::other)?;
        let next = flags.len() as u32 + 1;
        let k = *flag_of.entry(key).or_insert_with(|| {
            flags.push(&s.flags);
            next
        });
        flag_column.push(k);
    }
    drop(flag_of);
    let mut statements: Vec<Statement> = Vec::new();
    let mut statement_of: HashMap<String, u32> = HashMap::new();
    let mut statement_column: Vec<u32> = Vec::with_capacity(trace.segments.len());
    for g in &trace.segments {
        let st = Statement {
            line: g.line,
            text: &g.text,
            kind: g.kind,
            samples: g.samples,
            target: &g.target,
            error: &g.error,
        };
        let key = serde_json::to_string(&st).map_err(io::Error::other)?;
        let next = statements.len() as u32;
        let k = *statement_of.entry(key).or_insert_with(|| {
            statements.push(st);
            next
        });
        statement_column.push(k);
    }
    drop(statement_of);
    let letters: Vec<&str> = samples.first().map(|s| s.counts.keys().map(String::as_str).collect()).unwrap_or_default();
    let joints = samples.first().map_or(0, |s| s.links_deg.len());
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
            samples: samples.len(),
            segments: trace.segments.len(),
            runs: samples.iter().map(|s| s.runs.len()).sum(),
            letters: letters.clone(),
            joints,
            flags,
            statements,
        },
    };
    let mut out = out;
    serde_json::to_writer(&mut out, &header).map_err(io::Error::other)?;
    out.write_all(&[0])?;
    let mut v = Varints::new(out);
    // The samples: one column per field.
    v.deltas(samples.iter().map(|s| micros(s.t)))?;
    for s in samples {
        v.uint(s.runs.len() as u64)?;
    }
    v.deltas(samples.iter().map(|s| s.segment.map_or(0, |k| k as i64 + 1)))?;
    v.deltas(samples.iter().map(|s| s.line.map_or(0, |l| i64::from(l) + 1)))?;
    v.deltas(samples.iter().map(|s| s.gripper))?;
    for k in flag_column {
        v.uint(u64::from(k))?;
    }
    for j in 0..joints {
        v.deltas(samples.iter().map(|s| micros(s.links_deg[j])))?;
    }
    for l in &letters {
        v.deltas(samples.iter().map(|s| s.counts.get(*l).copied().unwrap_or(0)))?;
    }
    // The runs, in order, sample by sample: the motor, the step, the start
    // from its sample's end, the length.
    let runs = || samples.iter().flat_map(|s| s.runs.iter().map(move |r| (micros(s.t), r)));
    for (_, r) in runs() {
        v.uint(motor_code(r.motor))?;
    }
    for (_, r) in runs() {
        v.int(i64::from(r.step))?;
    }
    for (t, r) in runs() {
        v.int(micros(r.start) - t)?;
    }
    for (_, r) in runs() {
        v.int(micros(r.end) - micros(r.start))?;
    }
    // The segments: the statement, then the number and the first sample,
    // each from what the one before gives.
    for k in statement_column {
        v.uint(u64::from(k))?;
    }
    let first = trace.part.map_or(0, |p| p.first_segment);
    for (k, g) in trace.segments.iter().enumerate() {
        v.int(g.index as i64 - (first + k) as i64)?;
    }
    let mut next = trace.part.map_or(0, |p| p.first_sample) as i64;
    for g in &trace.segments {
        v.int(g.first_sample as i64 - next)?;
        next = (g.first_sample + g.samples) as i64;
    }
    v.into_inner()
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
        let mut v = super::Varints::new(Vec::new());
        for x in values {
            v.int(x).unwrap();
        }
        let bytes = v.into_inner().unwrap();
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
