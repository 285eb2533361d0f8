//! The last stage: checked motion to a drive file (the `rhino-drive`
//! crate's types). Playback never calls it.

use crate::lower::ir::Ir;
use crate::motion::Motion;
use crate::resolve::Target;
use crate::robot::Profile;
use crate::source::SourceMap;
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
) -> DriveFile {
    let mut prev = motion.start;
    let segments: Vec<Segment> = motion
        .segments
        .iter()
        .map(|seg| {
            let op = &ir.ops[seg.op];
            let steps = seg
                .samples()
                .iter()
                .map(|s| {
                    let step = std::array::from_fn(|m| {
                        i8::try_from(s[m] - prev[m]).expect("interpolation keeps steps within ±95")
                    });
                    prev = *s;
                    step
                })
                .collect();
            let target = op.kind.pose().map(|pid| {
                let m = targets[pid.0 as usize].transform.to_homogeneous();
                std::array::from_fn(|k| m[(k / 4, k % 4)])
            });
            Segment {
                line: map.line_col(op.span.file, op.span.start as usize).0 as u32,
                text: map.slice(op.span).to_string(),
                kind: seg.kind,
                end_links_deg: seg.end_links.map(f64::to_degrees),
                end_counts: seg.end_counts().map(|c| c as i32),
                target,
                steps,
            }
        })
        .collect();
    let header = Header {
        profile: profile.drive.clone(),
        program_name: std::path::Path::new(src.program_name)
            .file_name()
            .map_or_else(|| src.program_name.to_string(), |n| n.to_string_lossy().into_owned()),
        program_sha256: src.program_sha256,
        world_sha256: src.world_sha256,
        compiler_version: concat!("rhino ", env!("CARGO_PKG_VERSION")).to_string(),
        start_counts: motion.start.map(|c| c as i32),
        segment_count: segments.len() as u32,
        sample_count: segments.iter().map(|s| s.steps.len() as u64).sum(),
        cycle_start: motion.cycle_from.map(|c| c as u32),
    };
    DriveFile { header, segments }
}
