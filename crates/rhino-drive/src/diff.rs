//! `rhino diff A.rhd B.rhd`: do two drive files send the same motor
//! commands? If not, a report a reviewer can read.

use super::dump::counts_text;
use super::format::*;

/// How many differing segments the report details.
const DETAILED: usize = 5;

/// `None` when both send the same commands from the same start; else the
/// report.
pub fn diff(a: &DriveFile, b: &DriveFile, names: (&str, &str)) -> Option<String> {
    let mut notes = Vec::new();
    if a.header.start_counts != b.header.start_counts {
        notes.push(format!(
            "they start from different counts: {} in {}, {} in {}",
            counts_text(&a.header.start_counts),
            names.0,
            counts_text(&b.header.start_counts),
            names.1
        ));
    }
    if a.header.cycle_start != b.header.cycle_start {
        let c = |x: Option<u32>| x.map_or("does not cycle".to_string(), |k| format!("cycles from segment {k}"));
        notes.push(format!("{} {}; {} {}", names.0, c(a.header.cycle_start), names.1, c(b.header.cycle_start)));
    }
    let n = a.segments.len().max(b.segments.len());
    let differing: Vec<usize> =
        (0..n).filter(|&i| a.segments.get(i).map(|s| &s.steps) != b.segments.get(i).map(|s| &s.steps)).collect();
    if differing.is_empty() && notes.is_empty() {
        return None;
    }
    let mut r = format!(
        "{} and {} send different motor commands: {} of {n} segments differ\n",
        names.0,
        names.1,
        differing.len()
    );
    for note in notes {
        r.push_str(&format!("  {note}\n"));
    }
    for &i in differing.iter().take(DETAILED) {
        let (sa, sb) = (a.segments.get(i), b.segments.get(i));
        let place = |s: Option<&Segment>, name: &str| match s {
            Some(s) => {
                format!("{name} line {}: {} ({})", s.line, s.text, super::counted(s.steps.len() as u64, "sample"))
            }
            None => format!("{name}: no such segment"),
        };
        r.push_str(&format!("\nsegment {i}\n  {}\n  {}\n", place(sa, names.0), place(sb, names.1)));
        if let (Some(sa), Some(sb)) = (sa, sb) {
            let moved: Vec<String> = (0..MOTORS)
                .filter(|&m| sa.end_counts[m] != sb.end_counts[m])
                .map(|m| {
                    format!(
                        "{} {} -> {} ({:+})",
                        Motor::ALL[m],
                        sa.end_counts[m],
                        sb.end_counts[m],
                        sb.end_counts[m] - sa.end_counts[m]
                    )
                })
                .collect();
            if moved.is_empty() {
                r.push_str("  same end counts, reached by different samples\n");
            } else {
                r.push_str(&format!("  end counts: {}\n", moved.join(", ")));
            }
        }
    }
    if differing.len() > DETAILED {
        r.push_str(&format!("\n... and {} more differing segments\n", differing.len() - DETAILED));
    }
    Some(r)
}
