//! The trace of a drive file: exactly what the controller will be told.
//! Link angles come from the counts, the profile's coupling inverted, and
//! the tip from the file's own profile's forward kinematics.

use super::{Builder, Parts, Segment, SourceText, Trace, kind};
use crate::kin::{Arm, CountsToLinks};
use crate::robot::Profile;
use rhino_drive::DriveFile;

impl Trace {
    /// `None` when the file's coupling cannot be inverted (no profile the
    /// compiler accepts has such a coupling).
    pub fn from_drive(name: &str, file: &DriveFile) -> Option<Trace> {
        let profile = Profile::from_drive(file.header.profile.clone());
        let arm = Arm::new(&profile);
        let to_links = CountsToLinks::new(&profile)?;
        let start = file.header.start_counts.map(i64::from);
        let mut b = Builder::new(&profile, &arm, start);
        let mut parts = Parts::default();
        let mut counts = start;
        let mut lines: Vec<String> = Vec::new();
        for (si, seg) in file.segments.iter().enumerate() {
            let first_sample = b.next_index();
            for steps in &seg.steps {
                for (c, s) in counts.iter_mut().zip(steps) {
                    *c += i64::from(*s);
                }
                b.sample(Some(si), Some(seg.line), &to_links.links(&counts), counts, None);
            }
            let target = seg.target.map(|m| std::array::from_fn(|r| std::array::from_fn(|c| m[r * 4 + c])));
            parts.segments.push(Segment {
                index: si,
                line: seg.line,
                text: seg.text.clone(),
                kind: kind(seg.kind),
                first_sample,
                samples: seg.steps.len(),
                target,
                error: None,
            });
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
        Some(b.finish(source, Vec::new(), parts, &|k| file.ahead.get(k)))
    }
}
