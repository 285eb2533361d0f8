//! `rhino diff A.rhd B.rhd`: do two drive files send the same motor
//! commands? If not, a report a reviewer can read: segments lined up by
//! their statements (a diff over the statement texts, so that one MOVE
//! added does not make every later segment "differ"), then each one
//! inserted, removed, or sending other commands.

use rhino_drive::dump::counts_text;
use rhino_drive::{DriveFile, MOTORS, Motor, Segment, counted};
use similar::{Algorithm, DiffOp, capture_diff_slices};

/// How many differences the report details.
const DETAILED: usize = 8;

enum Change<'a> {
    Inserted(&'a Segment),
    Removed(&'a Segment),
    Changed(&'a Segment, &'a Segment),
}

fn place(s: &Segment) -> String {
    format!("line {}: {} ({})", s.line, s.text, counted(s.steps.len() as u64, "sample"))
}

fn end_counts(a: &Segment, b: &Segment) -> String {
    let moved: Vec<String> = (0..MOTORS)
        .filter(|&m| a.end_counts[m] != b.end_counts[m])
        .map(|m| {
            format!(
                "{} {} -> {} ({:+})",
                Motor::ALL[m],
                a.end_counts[m],
                b.end_counts[m],
                b.end_counts[m] - a.end_counts[m]
            )
        })
        .collect();
    if moved.is_empty() {
        "same end counts, reached by other samples".to_string()
    } else {
        format!("end counts {}", moved.join(", "))
    }
}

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
    let cycle = |f: &DriveFile| {
        rhino_drive::dump::cycle_text(f).map_or("does not cycle".into(), |c| format!("cycles from {c}"))
    };
    if a.header.cycle_start != b.header.cycle_start {
        notes.push(format!("{} {}; {} {}", names.0, cycle(a), names.1, cycle(b)));
    }
    // Segments keyed by what they are, not where: the statement and kind.
    let key = |s: &Segment| (s.text.clone(), s.kind);
    let (ka, kb): (Vec<_>, Vec<_>) = (a.segments.iter().map(key).collect(), b.segments.iter().map(key).collect());
    let mut changes = Vec::new();
    for op in capture_diff_slices(Algorithm::Myers, &ka, &kb) {
        match op {
            DiffOp::Equal { old_index, new_index, len } => {
                for k in 0..len {
                    let (sa, sb) = (&a.segments[old_index + k], &b.segments[new_index + k]);
                    if sa.steps != sb.steps {
                        changes.push(Change::Changed(sa, sb));
                    }
                }
            }
            DiffOp::Delete { old_index, old_len, .. } => {
                changes.extend(a.segments[old_index..old_index + old_len].iter().map(Change::Removed));
            }
            DiffOp::Insert { new_index, new_len, .. } => {
                changes.extend(b.segments[new_index..new_index + new_len].iter().map(Change::Inserted));
            }
            DiffOp::Replace { old_index, old_len, new_index, new_len } => {
                changes.extend(a.segments[old_index..old_index + old_len].iter().map(Change::Removed));
                changes.extend(b.segments[new_index..new_index + new_len].iter().map(Change::Inserted));
            }
        }
    }
    if changes.is_empty() && notes.is_empty() {
        return None;
    }
    let count = |f: fn(&Change) -> bool| changes.iter().filter(|c| f(c)).count() as u64;
    let mut r = format!(
        "{} and {} send different motor commands: {} inserted, {} removed, {} changed ({} and {})\n",
        names.0,
        names.1,
        counted(count(|c| matches!(c, Change::Inserted(_))), "segment"),
        count(|c| matches!(c, Change::Removed(_))),
        count(|c| matches!(c, Change::Changed(..))),
        counted(a.segments.len() as u64, "segment"),
        counted(b.segments.len() as u64, "segment"),
    );
    for note in notes {
        r.push_str(&format!("  {note}\n"));
    }
    for c in changes.iter().take(DETAILED) {
        match c {
            Change::Inserted(s) => r.push_str(&format!("\n+ {} {}: only in {}\n", names.1, place(s), names.1)),
            Change::Removed(s) => r.push_str(&format!("\n- {} {}: only in {}\n", names.0, place(s), names.0)),
            Change::Changed(sa, sb) => r.push_str(&format!(
                "\n~ {} {}\n  {} {}\n  {}\n",
                names.0,
                place(sa),
                names.1,
                place(sb),
                end_counts(sa, sb)
            )),
        }
    }
    if changes.len() > DETAILED {
        r.push_str(&format!("\n... and {} more\n", changes.len() - DETAILED));
    }
    Some(r)
}
