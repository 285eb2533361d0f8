//! `rhino dump --format text`: the header, then per segment its source
//! line and statement, one line per sample with the Mark III commands it
//! sends (and ` >` where a motor may go on to the next sample while others
//! finish it: [`Ahead`]), and the segment's end counts. Golden files are
//! this text.

use super::format::*;
use super::lines::LineCost;
use super::{command, estimate_seconds, hex, line_cost, profile_sha256};

/// The order in which a sample's commands go to the controller: the waist
/// first, the gripper last.
pub const SEND_ORDER: [usize; MOTORS] = [5, 4, 3, 2, 1, 0];

/// The commands of one sample, in sending order: `F+12 E-7 D+3`.
pub fn sample_commands(steps: &[i8; MOTORS]) -> Vec<String> {
    SEND_ORDER.iter().filter(|&&m| steps[m] != 0).map(|&m| command(Motor::ALL[m], steps[m])).collect()
}

/// The motors' speeds: `150` when all run at the profile's one speed,
/// else each motor's, `F 120, E 150, D 150, C 200, B 200, A 300`.
pub fn speeds_text(c: &Controller) -> String {
    if c.motor_counts_per_second.iter().all(|&v| v == c.counts_per_second) {
        return c.counts_per_second.to_string();
    }
    let each: Vec<String> =
        SEND_ORDER.iter().map(|&m| format!("{} {}", Motor::ALL[m], c.motor_counts_per_second[m])).collect();
    each.join(", ")
}

pub fn counts_text(counts: &[i32; MOTORS]) -> String {
    let parts: Vec<String> = (0..MOTORS).map(|m| format!("{}{}", Motor::ALL[m], counts[m])).collect();
    parts.join(" ")
}

/// Where a cycling file's cycle starts, as a person finds it: `segment 8
/// (line 5: MOVE feeder approach)`.
pub fn cycle_text(file: &DriveFile) -> Option<String> {
    let k = file.header.cycle_start?;
    let seg = file.segments.get(k as usize)?;
    Some(cycle_segment_text(k, seg.line, &seg.text))
}

/// [`cycle_text`] of a cycle from segment `k`, of statement `text` on `line`.
pub fn cycle_segment_text(k: u32, line: u32, text: &str) -> String {
    format!("segment {k} (line {line}: {text})")
}

/// [`write_text`] into a string (the golden files, `--dry-run`'s tests).
pub fn text(file: &DriveFile) -> String {
    let mut out = Vec::new();
    write_text(&mut out, file).expect("writing to memory does not fail");
    String::from_utf8(out).expect("the dump is UTF-8")
}

/// The dump, a line at a time: its size is the file's times twenty or so,
/// so it is streamed, never built whole.
pub fn write_text(out: &mut dyn std::io::Write, file: &DriveFile) -> std::io::Result<()> {
    let h = &file.header;
    let c = &h.profile.controller;
    let parity = c.parity.letter();
    let limits: Vec<String> =
        file.limits().iter().zip(Motor::ALL).map(|(l, m)| format!("{m} {}..{}", l.min, l.max)).collect();
    let switches: Vec<String> =
        h.profile.motors.iter().filter_map(|m| Some(format!("{}{:+}", m.motor, m.switch_counts?))).collect();
    writeln!(out, "# rhino drive file, format {VERSION}")?;
    writeln!(out, "# program    {} sha256 {}", h.program_name, hex(&h.program_sha256))?;
    writeln!(out, "# world      sha256 {}", h.world_sha256.map_or("(none)".to_string(), |w| hex(&w)))?;
    writeln!(out, "# robot      {} sha256 {}", h.profile.name, hex(&profile_sha256(&h.profile)))?;
    writeln!(
        out,
        "# controller {} {} {}{parity}{}, at most {} counts a command, motors {} counts/s",
        c.kind.name(),
        c.baud,
        c.data_bits,
        c.stop_bits,
        c.max_counts_per_command,
        speeds_text(c)
    )?;
    writeln!(out, "# compiler   {}", h.compiler_version)?;
    writeln!(out, "# limits     {}", limits.join(", "))?;
    if !switches.is_empty() {
        writeln!(out, "# switches   {}", switches.join(" "))?;
    }
    writeln!(out, "# start      {}", counts_text(&h.start_counts))?;
    writeln!(
        out,
        "# {}, {}, estimated {}{}",
        super::counted(h.segment_count, "segment"),
        super::counted(h.sample_count, "sample"),
        super::duration_text(estimate_seconds(file)),
        cycle_text(file).map_or(String::new(), |c| format!(", cycling from {c}"))
    )?;
    let lines = line_cost(file);
    if lines.lines > 0 {
        writeln!(out, "# lines      {} MOVES: {}", lines.lines, lines.text())?;
    }
    let ahead = file.ahead.count();
    if ahead > 0 {
        writeln!(out, "# ahead      {} (>): a motor done may start the next sample", super::counted(ahead, "sample"))?;
    }
    let mut sample = 0u64;
    for (i, seg) in file.segments.iter().enumerate() {
        if h.cycle_start == Some(i as u32) {
            writeln!(out, "\n# cycle: from here to the end, repeated until stopped")?;
        }
        let kind = match LineCost::of_segment(seg.kind, &seg.steps, c) {
            Some(cost) => format!("{}: {}", seg.kind.name(), cost.text()),
            None => seg.kind.name().to_string(),
        };
        writeln!(out, "\n# segment {i}, line {}: {} ({kind})", seg.line, seg.text)?;
        for steps in &seg.steps {
            let mark = if file.ahead.get(sample) { " >" } else { "" };
            writeln!(out, "{}{mark}", sample_commands(steps).join(" "))?;
            sample += 1;
        }
        writeln!(out, "# end {}", counts_text(&seg.end_counts))?;
    }
    Ok(())
}
