//! `rhino dump --format text`: the header, then per segment its source
//! line and statement, one line per sample with the Mark III commands it
//! sends, and the segment's end counts. Golden files are this text.

use super::format::*;
use super::{command, estimate_seconds, hex, profile_sha256};

/// The order in which a sample's commands go to the controller: the waist
/// first, the gripper last.
pub const SEND_ORDER: [usize; MOTORS] = [5, 4, 3, 2, 1, 0];

/// The commands of one sample, in sending order: `F+12 E-7 D+3`.
pub fn sample_commands(steps: &[i8; MOTORS]) -> Vec<String> {
    SEND_ORDER.iter().filter(|&&m| steps[m] != 0).map(|&m| command(Motor::ALL[m], steps[m])).collect()
}

pub fn counts_text(counts: &[i32; MOTORS]) -> String {
    let parts: Vec<String> = (0..MOTORS).map(|m| format!("{}{}", Motor::ALL[m], counts[m])).collect();
    parts.join(" ")
}

/// Where a cycling file's cycle starts, as a person finds it: `segment 8
/// (line 5: MOVE feeder approach)`.
pub fn cycle_text(file: &DriveFile) -> Option<String> {
    let k = file.header.cycle_start? as usize;
    let seg = file.segments.get(k)?;
    Some(format!("segment {k} (line {}: {})", seg.line, seg.text))
}

pub fn text(file: &DriveFile) -> String {
    let h = &file.header;
    let c = &h.profile.controller;
    let parity = c.parity.letter();
    let limits: Vec<String> =
        file.limits().iter().zip(Motor::ALL).map(|(l, m)| format!("{m} {}..{}", l.min, l.max)).collect();
    let switches: Vec<String> =
        h.profile.motors.iter().filter_map(|m| Some(format!("{}{:+}", m.motor, m.switch_counts?))).collect();
    let mut s = format!("# rhino drive file, format {VERSION}\n");
    s.push_str(&format!("# program    {} sha256 {}\n", h.program_name, hex(&h.program_sha256)));
    s.push_str(&format!("# world      sha256 {}\n", h.world_sha256.map_or("(none)".to_string(), |w| hex(&w))));
    s.push_str(&format!("# robot      {} sha256 {}\n", h.profile.name, hex(&profile_sha256(&h.profile))));
    s.push_str(&format!(
        "# controller {} {} {}{parity}{}, at most {} counts a command, motors {} counts/s\n",
        c.kind.name(),
        c.baud,
        c.data_bits,
        c.stop_bits,
        c.max_counts_per_command,
        c.counts_per_second
    ));
    s.push_str(&format!("# compiler   {}\n", h.compiler_version));
    s.push_str(&format!("# limits     {}\n", limits.join(", ")));
    if !switches.is_empty() {
        s.push_str(&format!("# switches   {}\n", switches.join(" ")));
    }
    s.push_str(&format!("# start      {}\n", counts_text(&h.start_counts)));
    s.push_str(&format!(
        "# {}, {}, estimated {}{}\n",
        super::counted(h.segment_count, "segment"),
        super::counted(h.sample_count, "sample"),
        super::duration_text(estimate_seconds(file)),
        cycle_text(file).map_or(String::new(), |c| format!(", cycling from {c}"))
    ));
    for (i, seg) in file.segments.iter().enumerate() {
        if h.cycle_start == Some(i as u32) {
            s.push_str("\n# cycle: from here to the end, repeated until stopped\n");
        }
        let kind = match seg.kind {
            SegmentKind::Move => "move",
            SegmentKind::Gripper => "gripper",
            SegmentKind::Reset => "reset",
        };
        s.push_str(&format!("\n# segment {i}, line {}: {} ({kind})\n", seg.line, seg.text));
        for steps in &seg.steps {
            s.push_str(&sample_commands(steps).join(" "));
            s.push('\n');
        }
        s.push_str(&format!("# end {}\n", counts_text(&seg.end_counts)));
    }
    s
}
