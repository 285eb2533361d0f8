//! The trace as CSV: one row a sample, a header first. Statements are
//! quoted; times to the microsecond, angles and lengths to a millionth of
//! a degree or a millimetre (the JSON has every digit).

use super::Trace;
use crate::text::fixed;

fn quoted(s: &str) -> String {
    format!("\"{}\"", s.replace('"', "\"\""))
}

pub fn csv(t: &Trace) -> String {
    let joints: Vec<String> = t.robot.joints.iter().map(|j| format!("{}_deg", j.name)).collect();
    let letters: Vec<String> = t.samples.first().map(|s| s.counts.keys().cloned().collect()).unwrap_or_default();
    let mut header =
        vec!["sample", "t_s", "segment", "line", "statement"].into_iter().map(String::from).collect::<Vec<_>>();
    header.extend(joints);
    header.extend(letters.iter().cloned());
    header.push("gripper".into());
    for c in ["x_mm", "y_mm", "z_mm", "nx", "ny", "nz", "ox", "oy", "oz", "ax", "ay", "az"] {
        header.push(c.into());
    }
    header.extend(["near_limit".to_string(), "error".to_string()]);
    let mut out = header.join(",");
    out.push('\n');
    for s in &t.samples {
        let statement = s.segment.map_or(String::new(), |k| t.segments[k].text.clone());
        let mut row = vec![
            s.index.to_string(),
            fixed(s.t, 6),
            s.segment.map_or(String::new(), |k| k.to_string()),
            s.line.map_or(String::new(), |l| l.to_string()),
            quoted(&statement),
        ];
        row.extend(s.links_deg.iter().map(|x| fixed(*x, 6)));
        row.extend(letters.iter().map(|l| s.counts[l].to_string()));
        row.push(s.gripper.to_string());
        let p = &s.tip;
        row.extend([p[0][3], p[1][3], p[2][3]].iter().map(|x| fixed(*x, 6)));
        // N, O, A: the rotation's columns.
        row.extend((0..9).map(|k| fixed(p[k % 3][k / 3], 6)));
        row.push(quoted(&s.flags.near_limit.join(" ")));
        row.push(s.flags.error.as_ref().map_or(String::new(), |e| e.code.to_string()));
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// The executed path as CSV: one row a point, the sample under way, the
/// counts to a thousandth, the links and the tip as [`csv`] gives them.
pub fn executed_csv(t: &Trace, points: &[super::ExecutedPoint]) -> String {
    let joints = t.robot.joints.iter().map(|j| format!("{}_deg", j.name));
    let letters = rhino_drive::Motor::driven().map(|m| m.to_string());
    let mut header: Vec<String> = ["t_s", "sample", "line"].map(String::from).to_vec();
    header.extend(joints);
    header.extend(letters);
    header.extend(["x_mm", "y_mm", "z_mm"].map(String::from));
    let mut out = header.join(",");
    out.push('\n');
    for p in points {
        let line = t.samples.get(p.sample).and_then(|s| s.line).map_or(String::new(), |l| l.to_string());
        let mut row = vec![fixed(p.t, 6), p.sample.to_string(), line];
        row.extend(p.links_deg.iter().map(|x| fixed(*x, 6)));
        row.extend(p.counts.iter().map(|x| fixed(*x, 3)));
        row.extend([p.tip[0][3], p.tip[1][3], p.tip[2][3]].iter().map(|x| fixed(*x, 6)));
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}
