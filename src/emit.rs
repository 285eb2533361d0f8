//! The last stage: checked motion to a drive file (the `rhino-drive`
//! crate's types). Playback never calls it.
//!
//! Two forms of one file: [`build`] makes the [`DriveFile`] (for tools and
//! tests), [`encode`] the [`Encoded`] file that `rhino compile` writes,
//! which holds each distinct segment once. Both take every field from the
//! same functions here, and `rhino_drive` encodes both the same way.

use std::io::Write;

use crate::hash::FastMap;
use crate::lower::ir::{Ir, Op, PoseId};
use crate::motion::{self, Counts, Motion};
use crate::resolve::Target;
use crate::robot::Profile;
use crate::source::SourceMap;
use crate::span::Span;
use rhino_drive::*;

pub(crate) struct Sources<'a> {
    pub program_name: &'a str,
    pub program_sha256: [u8; 32],
    pub world_sha256: Option<[u8; 32]>,
}

pub(crate) fn build(
    src: &Sources<'_>,
    ir: &Ir,
    targets: &[Target],
    motion: &Motion,
    profile: &Profile,
    map: &SourceMap,
    ahead: Ahead,
) -> DriveFile {
    let mut prev = motion.start;
    let segments: Vec<Segment> = motion
        .segments
        .iter()
        .map(|seg| {
            let op = &ir.ops[seg.op];
            let steps = steps(seg.samples(), &prev);
            prev = seg.end_counts();
            Segment {
                line: line_of(map, op),
                text: map.slice(op.span).to_string(),
                kind: seg.kind,
                end_links_deg: end_links_deg(seg),
                end_counts: end_counts(seg),
                target: target_of(op, targets),
                steps,
            }
        })
        .collect();
    let samples = segments.iter().map(|s| s.steps.len() as u64).sum();
    DriveFile { header: header(src, motion, profile, samples), segments, ahead }
}

/// A drive file ready to be written: its header and, per segment, which
/// of its distinct segments it is, each encoded once. A loop's passes
/// repeat their segments exactly (the same plan from the same counts, at
/// the same statement), so however long the file, it takes the memory of
/// its distinct segments and four bytes a segment; [`Encoded::write_to`]
/// encodes it straight into its output.
pub struct Encoded {
    header: Header,
    distinct: Vec<Distinct>,
    /// Segment i of the file is `distinct[order[i]]`.
    order: Vec<u32>,
    ahead: Ahead,
}

struct Distinct {
    bytes: EncodedSegment,
    line: u32,
    text: String,
    kind: SegmentKind,
    /// Its samples' steps, for the estimated run time.
    steps: Vec<[i8; MOTORS]>,
}

/// What a segment's bytes are a function of: the statement (its line,
/// text and target), the samples and the counts they start from (the
/// steps), the kind and the end. The samples are known by identity: the
/// segments of a reused plan share them.
#[derive(PartialEq, Eq)]
struct DistinctKey {
    span: Span,
    pose: Option<PoseId>,
    samples: usize,
    start: Counts,
    kind: SegmentKind,
    end_links: [u64; JOINTS],
}

/// By the samples and the statement alone: the rest follows from them
/// (a plan is reused only from the same start, and its copies keep its
/// kind and end), so it is compared, not hashed.
impl std::hash::Hash for DistinctKey {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.samples.hash(state);
        self.span.hash(state);
    }
}

pub(crate) fn encode(
    src: &Sources<'_>,
    ir: &Ir,
    targets: &[Target],
    motion: &Motion,
    profile: &Profile,
    map: &SourceMap,
    ahead: Ahead,
) -> Encoded {
    let mut index: FastMap<DistinctKey, u32> = FastMap::default();
    let mut distinct: Vec<Distinct> = Vec::new();
    let mut order = Vec::with_capacity(motion.segments.len());
    let mut samples = 0u64;
    let mut prev = motion.start;
    for seg in &motion.segments {
        let op = &ir.ops[seg.op];
        let key = DistinctKey {
            span: op.span,
            pose: op.kind.pose(),
            samples: seg.samples_id(),
            start: prev,
            kind: seg.kind,
            end_links: seg.end_links.map(f64::to_bits),
        };
        let i = *index.entry(key).or_insert_with(|| {
            let steps = steps(seg.samples(), &prev);
            let (line, text) = (line_of(map, op), map.slice(op.span));
            let view = SegmentView {
                line,
                text,
                kind: seg.kind,
                end_links_deg: end_links_deg(seg),
                end_counts: end_counts(seg),
                target: target_of(op, targets),
                steps: &steps,
            };
            distinct.push(Distinct {
                bytes: EncodedSegment::new(&view),
                line,
                text: text.to_string(),
                kind: seg.kind,
                steps: steps.clone(),
            });
            (distinct.len() - 1) as u32
        });
        order.push(i);
        samples += seg.samples().len() as u64;
        prev = seg.end_counts();
    }
    Encoded { header: header(src, motion, profile, samples), distinct, order, ahead }
}

impl Encoded {
    pub fn header(&self) -> &Header {
        &self.header
    }

    /// Writes the file's bytes (those of [`rhino_drive::encode`] of the
    /// same file) into `out`, and gives it back.
    pub fn write_to<W: Write>(&self, out: W) -> std::io::Result<W> {
        let mut e = Encoder::new(out, &self.header)?;
        for &i in &self.order {
            e.encoded(&self.distinct[i as usize].bytes)?;
        }
        e.finish(&self.ahead)
    }

    /// The file's bytes, in memory.
    pub fn to_bytes(&self) -> Vec<u8> {
        let size = 1024 + self.order.iter().map(|&i| self.distinct[i as usize].bytes.len()).sum::<usize>();
        self.write_to(Vec::with_capacity(size)).expect("writing to memory does not fail")
    }

    /// [`rhino_drive::estimate_seconds`] of the file: the controller's
    /// execution of the same samples, with the same bits.
    pub fn estimate_seconds(&self) -> f64 {
        let c = &self.header.profile.controller;
        let timing = rhino_drive::controller::execution::Timing::of(c, c.baud);
        let samples = self.order.iter().flat_map(|&i| self.distinct[i as usize].steps.iter());
        let start = &self.header.start_counts;
        rhino_drive::controller::execution::total_seconds(c.kind.protocol(), timing, start, samples, |k| {
            self.ahead.get(k)
        })
    }

    /// [`rhino_drive::line_cost`] of the file: each distinct segment
    /// costed once, times its uses.
    pub fn line_cost(&self) -> lines::LineCost {
        let mut uses = vec![0u64; self.distinct.len()];
        for &i in &self.order {
            uses[i as usize] += 1;
        }
        let c = &self.header.profile.controller;
        let mut sum = lines::LineCost::default();
        for (d, n) in self.distinct.iter().zip(uses) {
            if let Some(cost) = lines::LineCost::of_segment(d.kind, &d.steps, c) {
                sum.add(&cost, n);
            }
        }
        sum
    }

    /// [`rhino_drive::dump::cycle_text`] of the file.
    pub fn cycle_text(&self) -> Option<String> {
        let k = self.header.cycle_start?;
        let d = &self.distinct[*self.order.get(k as usize)? as usize];
        Some(dump::cycle_segment_text(k, d.line, &d.text))
    }
}

fn header(src: &Sources<'_>, motion: &Motion, profile: &Profile, sample_count: u64) -> Header {
    Header {
        profile: profile.drive.clone(),
        program_name: std::path::Path::new(src.program_name)
            .file_name()
            .map_or_else(|| src.program_name.to_string(), |n| n.to_string_lossy().into_owned()),
        program_sha256: src.program_sha256,
        world_sha256: src.world_sha256,
        compiler_version: concat!("rhino ", env!("CARGO_PKG_VERSION")).to_string(),
        start_counts: motion.start.map(|c| c as i32),
        segment_count: motion.segments.len() as u32,
        sample_count,
        cycle_start: motion.cycle_from.map(|c| c as u32),
    }
}

/// Each sample's steps from the one before, the first's from `prev`.
fn steps(samples: &[Counts], prev: &Counts) -> Vec<[i8; MOTORS]> {
    let mut prev = *prev;
    samples
        .iter()
        .map(|s| {
            let step =
                std::array::from_fn(|m| i8::try_from(s[m] - prev[m]).expect("interpolation keeps steps within ±95"));
            prev = *s;
            step
        })
        .collect()
}

fn line_of(map: &SourceMap, op: &Op) -> u32 {
    map.line_col(op.span.file, op.span.start as usize).0 as u32
}

fn target_of(op: &Op, targets: &[Target]) -> Option<[f64; 16]> {
    op.kind.pose().map(|pid| {
        let m = targets[pid.0 as usize].transform.to_homogeneous();
        std::array::from_fn(|k| m[(k / 4, k % 4)])
    })
}

fn end_links_deg(seg: &motion::Segment) -> [f64; JOINTS] {
    seg.end_links.map(f64::to_degrees)
}

fn end_counts(seg: &motion::Segment) -> [i32; MOTORS] {
    seg.end_counts().map(|c| c as i32)
}
