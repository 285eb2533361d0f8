//! `rhino dump --format json`: everything in the file, plus per segment
//! the tip pose from forward kinematics, with the file's own profile.

use serde_json::{Value, json};

use rhino::kin::Arm;
use rhino::robot;
use rhino_drive::*;

/// One entry per motor A..F, keyed by its letter; `value` takes its index.
fn per_motor(value: impl Fn(usize) -> Value) -> Value {
    Value::Object(Motor::driven().map(|m| (m.to_string(), value(m.index()))).collect())
}

fn rows(m: &[f64; 16]) -> Value {
    json!((0..4).map(|r| m[r * 4..r * 4 + 4].to_vec()).collect::<Vec<_>>())
}

pub fn json(file: &DriveFile) -> Value {
    let h = &file.header;
    // The profile the file was compiled for, as it carries it.
    let arm = Arm::new(&robot::Profile::from_drive(h.profile.clone()));
    let segments: Vec<Value> = file
        .segments
        .iter()
        .map(|s| {
            let counts = per_motor(|m| json!(s.end_counts[m]));
            let tcp = {
                let m = arm.fk(&s.end_links_deg.map(f64::to_radians)).to_homogeneous();
                rows(&std::array::from_fn(|k| m[(k / 4, k % 4)]))
            };
            json!({
                "line": s.line,
                "text": s.text,
                "kind": format!("{:?}", s.kind).to_lowercase(),
                "joints_deg": s.end_links_deg,
                "counts": counts,
                "tcp": tcp,
                "target": s.target.as_ref().map(rows),
                "steps": s.steps.iter().map(|st| per_motor(|m| json!(st[m]))).collect::<Vec<_>>(),
            })
        })
        .collect();
    let limits = file.limits();
    json!({
        "format_version": VERSION,
        "header": {
            "profile": h.profile,
            "profile_sha256": hex(&profile_sha256(&h.profile)),
            "program_name": h.program_name,
            "program_sha256": hex(&h.program_sha256),
            "world_sha256": h.world_sha256.map(|w| hex(&w)),
            "compiler_version": h.compiler_version,
            "limits": per_motor(|m| json!({"min": limits[m].min, "max": limits[m].max})),
            "start_counts": per_motor(|m| json!(h.start_counts[m])),
            "segment_count": h.segment_count,
            "sample_count": h.sample_count,
            "cycle_start": h.cycle_start,
            "estimated_seconds": (estimate_seconds(file) * 1000.0).round() / 1000.0,
        },
        "segments": segments,
    })
}
