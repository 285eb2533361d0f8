//! The trace of a program, from the pipeline's stages: the motion as
//! planned, up to and including the first statement that fails, with the
//! pose it asked for.

use super::{
    Builder, Error, FailedTarget, Frame, Kept, Note, Parts, Segment, Sink, SourceText, Trace, Window, kind, pose,
};
use crate::diag::{Diagnostic, Severity};
use crate::kin::Arm;
use crate::lower::ir::Ir;
use crate::motion::Motion;
use crate::resolve::Target;
use crate::robot::Profile;
use crate::source::SourceMap;
use crate::span::FileId;
use crate::world::World;

/// What the pipeline hands the trace.
pub(crate) struct ProgramRun<'a> {
    pub map: &'a SourceMap,
    pub program: FileId,
    pub ir: &'a Ir,
    pub targets: &'a [Target],
    pub world: Option<&'a World>,
    pub profile: &'a Profile,
    pub arm: &'a Arm,
    pub motion: &'a Motion,
    /// The work cell's check, when it ran: where the objects are.
    pub cell: Option<&'a crate::cell::CellRun>,
    pub diags: &'a [Diagnostic],
}

/// The world frames that stand for places: the first frame of some MOVE's
/// pose (`PIN1` of `PIN1 APPROACH`), or a frame no MOVE uses that is not
/// given as a bare translation. The others are offsets (`APPROACH`), which
/// drawn at the base would mislead.
fn places(world: &World, targets: &[Target]) -> Vec<Frame> {
    let key = |n: &str| crate::name::key(n);
    let first: Vec<String> = targets.iter().filter_map(|t| t.frames.first()).map(|f| key(&f.name)).collect();
    let used: Vec<String> = targets.iter().flat_map(|t| &t.frames).map(|f| key(&f.name)).collect();
    world
        .frames
        .iter()
        .filter(|f| first.contains(&f.key) || (!used.contains(&f.key) && !f.offset))
        .map(|f| Frame { name: f.name.clone(), pose: pose(&f.transform) })
        .collect()
}

impl ProgramRun<'_> {
    /// How many samples its trace has (the start, and the samples up to
    /// and including the failing statement's), counted without making it.
    pub(crate) fn samples(&self) -> usize {
        let first = self.motion.failures.first();
        let mut n = 1;
        for (si, seg) in self.motion.segments.iter().enumerate() {
            if first.is_some_and(|f| (f.sample.is_none() && si == f.segment) || si > f.segment) {
                break;
            }
            n += seg.samples().len();
        }
        n
    }
}

impl Trace {
    /// The trace of the samples of `run` that `window` holds.
    pub(crate) fn from_motion(run: &ProgramRun, window: Window) -> Trace {
        let (trace, kept) = Trace::from_motion_into(run, window, Kept::default());
        trace.with(kept)
    }

    /// [`Trace::from_motion`], its samples and segments given to `sink`
    /// as they are made (the trace returned has none).
    pub(crate) fn from_motion_into<S: Sink>(run: &ProgramRun, window: Window, sink: S) -> (Trace, S) {
        let (map, motion, ir) = (run.map, run.motion, run.ir);
        let ahead = run.cell.and_then(|c| c.ahead.as_ref());
        let ahead = |k| ahead.is_some_and(|a| a.get(k));
        let mut b = Builder::new(run.profile, run.arm, motion.start, window, &ahead, sink);
        let mut parts = Parts::default();
        let first = motion.failures.first();
        let line_of = |op: usize| map.line_col(ir.ops[op].span.file, ir.ops[op].span.start as usize).0 as u32;
        let text_of = |op: usize| map.slice(ir.ops[op].span).to_string();
        let target_of = |op: usize| ir.ops[op].kind.pose().map(|pid| pose(&run.targets[pid.0 as usize].transform));
        // Where each failure's sample falls in the trace, for the notes.
        let mut at: Option<usize> = None;
        let unplanned = |parts: &mut Parts, b: &mut Builder<S>, f: &crate::motion::Failure| {
            let index = parts.total_segments;
            parts.total_segments += 1;
            let error = Error { code: f.diagnostic.code, message: f.diagnostic.message.clone() };
            b.flag_last(error.clone());
            if let Some(pose) = target_of(f.op) {
                parts.failed_target = Some(FailedTarget {
                    segment: index,
                    pose,
                    code: f.diagnostic.code,
                    message: f.diagnostic.message.clone(),
                });
            }
            if !b.keeps_segment(b.next_index(), 0) {
                return;
            }
            b.segment(Segment {
                index,
                line: line_of(f.op),
                text: text_of(f.op),
                kind: kind(rhino_drive::SegmentKind::Move),
                first_sample: b.next_index(),
                samples: 0,
                target: target_of(f.op),
                error: Some(error),
            });
        };
        for (si, seg) in motion.segments.iter().enumerate() {
            if let Some(f) = first {
                if f.sample.is_none() && si == f.segment {
                    at = Some(b.next_index().saturating_sub(1));
                    unplanned(&mut parts, &mut b, f);
                    break;
                }
                if si > f.segment {
                    break;
                }
            }
            let failing = first.filter(|f| f.segment == si && f.sample.is_some());
            let error = failing.map(|f| Error { code: f.diagnostic.code, message: f.diagnostic.message.clone() });
            let (line, first_sample) = (line_of(seg.op), b.next_index());
            parts.total_segments += 1;
            for (k, counts) in seg.samples().iter().enumerate() {
                if failing.is_some_and(|f| f.sample == Some(k)) {
                    at = Some(b.next_index());
                }
                if !b.keeps_next() {
                    b.skip(*counts);
                    continue;
                }
                let q = seg.links_at(k);
                let flag =
                    failing.filter(|f| f.sample.is_some_and(|s| k >= s)).map(|_| error.clone().expect("failing"));
                b.sample(Some(si), Some(line), &q, *counts, flag);
            }
            if !b.keeps_segment(first_sample, seg.samples().len()) {
                continue;
            }
            b.segment(Segment {
                index: si,
                line,
                text: text_of(seg.op),
                kind: kind(seg.kind),
                first_sample,
                samples: seg.samples().len(),
                target: target_of(seg.op),
                error,
            });
        }
        if let Some(f) = first.filter(|f| f.sample.is_none() && f.segment >= motion.segments.len()) {
            at = Some(b.next_index().saturating_sub(1));
            unplanned(&mut parts, &mut b, f);
        }
        let program_file = run.program;
        parts.diagnostics = run
            .diags
            .iter()
            .map(|d| {
                let span = d.primary_span().filter(|s| s.file == program_file);
                let is_first = first.is_some_and(|f| f.diagnostic.code == d.code && f.diagnostic.message == d.message);
                Note {
                    code: d.code,
                    severity: if d.severity == Severity::Error { "error" } else { "warning" },
                    message: d.message.clone(),
                    line: span.map(|s| map.line_col(s.file, s.start as usize).0 as u32),
                    sample: if is_first { at } else { None },
                }
            })
            .collect();
        parts.cycle_start = motion.cycle_from.filter(|_| first.is_none());
        let source = SourceText {
            kind: "program",
            name: map.get(program_file).name.clone(),
            lines: map.get(program_file).text.lines().map(String::from).collect(),
        };
        let frames = run.world.map(|w| places(w, run.targets)).unwrap_or_default();
        parts.objects = run.world.map(|w| super::objects::objects(w, run.cell)).unwrap_or_default();
        b.finish(source, frames, parts)
    }
}
