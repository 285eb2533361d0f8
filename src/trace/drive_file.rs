//! The trace of a drive file: exactly what the controller will be told.
//! Link angles come from the counts, the profile's coupling inverted, and
//! the tip from the file's own profile's forward kinematics.

use super::{Builder, Kept, Parts, Segment, Sink, SourceText, Trace, Window, kind};
use crate::kin::{Arm, CountsToLinks};
use crate::robot::Profile;
use rhino_drive::DriveFile;

/// How many samples the trace of `file` has: the start and every step.
pub fn drive_samples(file: &DriveFile) -> usize {
    1 + file.segments.iter().map(|s| s.steps.len()).sum::<usize>()
}

impl Trace {
    /// `None` when the file's coupling cannot be inverted (no profile the
    /// compiler accepts has such a coupling).
    pub fn from_drive(name: &str, file: &DriveFile) -> Option<Trace> {
        Trace::from_drive_part(name, file, Window::ALL)
    }

    /// The trace of the samples of `file` that `window` holds.
    pub fn from_drive_part(name: &str, file: &DriveFile, window: Window) -> Option<Trace> {
        let (trace, kept) = Trace::from_drive_into(name, file, window, Kept::default())?;
        Some(trace.with(kept))
    }

    /// [`Trace::from_drive_part`], its samples and segments given to
    /// `sink` as they are made (the trace returned has none).
    pub fn from_drive_into<S: Sink>(name: &str, file: &DriveFile, window: Window, sink: S) -> Option<(Trace, S)> {
        let profile = Profile::from_drive(file.header.profile.clone());
        let arm = Arm::new(&profile);
        let to_links = CountsToLinks::new(&profile)?;
        let start = file.header.start_counts.map(i64::from);
        let ahead = |k| file.ahead.get(k);
        let mut b = Builder::new(&profile, &arm, start, window, &ahead, sink);
        let mut parts = Parts::default();
        let mut counts = start;
        let mut lines: Vec<String> = Vec::new();
        for (si, seg) in file.segments.iter().enumerate() {
            let first_sample = b.next_index();
            for steps in &seg.steps {
                for (c, s) in counts.iter_mut().zip(steps) {
                    *c += i64::from(*s);
                }
                if b.keeps_next() {
                    b.sample(Some(si), Some(seg.line), &to_links.links(&counts), counts, None);
                } else {
                    b.skip(counts);
                }
            }
            parts.total_segments += 1;
            if b.keeps_segment(first_sample, seg.steps.len()) {
                let target = seg.target.map(|m| std::array::from_fn(|r| std::array::from_fn(|c| m[r * 4 + c])));
                b.segment(Segment {
                    index: si,
                    line: seg.line,
                    text: seg.text.clone(),
                    kind: kind(seg.kind),
                    first_sample,
                    samples: seg.steps.len(),
                    target,
                    error: None,
                });
            }
            let at = (seg.line as usize).saturating_sub(1);
            if at < 100_000 {
                if lines.len() <= at {
                    lines.resize(at + 1, String::new());
                }
                lines[at] = seg.text.clone();
            }
        }
        parts.cycle_start = file.header.cycle_start.map(|c| c as usize);
        let source = SourceText { kind: "drive", name: name.to_string(), lines };
        Some(b.finish(source, Vec::new(), parts))
    }
}
