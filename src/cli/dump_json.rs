//! `rhino dump --format json`: everything in the file, plus per segment
//! the tip pose from forward kinematics, with the file's own profile.
//! Serialized as it is written, a segment and a sample at a time: a large
//! file's JSON is many times its size and is never held whole.

use serde::ser::{Serialize, SerializeMap, Serializer};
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

/// Writes the dump of `file` to `out`, pretty-printed.
pub fn write(out: &mut dyn std::io::Write, file: &DriveFile) -> serde_json::Result<()> {
    // The profile the file was compiled for, as it carries it.
    let arm = Arm::new(&robot::Profile::from_drive(file.header.profile.clone()));
    serde_json::to_writer_pretty(&mut *out, &Dump { file, arm: &arm })?;
    writeln!(out).map_err(serde_json::Error::io)
}

struct Dump<'a> {
    file: &'a DriveFile,
    arm: &'a Arm,
}

// Keys in alphabetical order, as a JSON object of serde_json's prints them.
impl Serialize for Dump<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(3))?;
        m.serialize_entry("format_version", &VERSION)?;
        m.serialize_entry("header", &header(self.file))?;
        let segments = self.file.segments.iter().map(|seg| SegmentJson { seg, arm: self.arm });
        m.serialize_entry("segments", &Seq(std::cell::Cell::new(Some(segments))))?;
        m.end()
    }
}

fn header(file: &DriveFile) -> Value {
    let h = &file.header;
    let limits = file.limits();
    json!({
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
    })
}

struct SegmentJson<'a> {
    seg: &'a Segment,
    arm: &'a Arm,
}

impl Serialize for SegmentJson<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let seg = self.seg;
        let tcp = {
            let m = self.arm.fk(&seg.end_links_deg.map(f64::to_radians)).to_homogeneous();
            rows(&std::array::from_fn(|k| m[(k / 4, k % 4)]))
        };
        let mut m = s.serialize_map(Some(8))?;
        m.serialize_entry("counts", &per_motor(|i| json!(seg.end_counts[i])))?;
        m.serialize_entry("joints_deg", &seg.end_links_deg)?;
        m.serialize_entry("kind", &format!("{:?}", seg.kind).to_lowercase())?;
        m.serialize_entry("line", &seg.line)?;
        let steps = seg.steps.iter().map(|st| per_motor(|i| json!(st[i])));
        m.serialize_entry("steps", &Seq(std::cell::Cell::new(Some(steps))))?;
        m.serialize_entry("target", &seg.target.as_ref().map(rows))?;
        m.serialize_entry("tcp", &tcp)?;
        m.serialize_entry("text", &seg.text)?;
        m.end()
    }
}

/// A sequence serialized from an iterator as it goes (once).
struct Seq<I>(std::cell::Cell<Option<I>>);

impl<I: Iterator<Item = T>, T: Serialize> Serialize for Seq<I> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.0.take().into_iter().flatten())
    }
}
