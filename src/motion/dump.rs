//! `--emit motion`: per sample the link angles, the motor counts, the tip
//! position and the source line, in a stable text form.

use rhino_drive::Motor;

use super::Motion;
use crate::kin::Arm;
use crate::lower::ir::Ir;
use crate::robot::Profile;
use crate::source::SourceMap;

pub(crate) fn dump(motion: &Motion, ir: &Ir, arm: &Arm, profile: &Profile, map: &SourceMap) -> String {
    let p = &profile.drive;
    let motors: Vec<Motor> = p.motors.iter().map(|m| m.motor).chain([p.gripper.motor]).collect();
    let mut s = String::new();
    let names: Vec<&str> = p.joints.iter().map(|j| j.name.as_str()).collect();
    s.push_str(&format!(
        "# sample line | link angles (deg): {} | counts {} | tip x y z (mm)\n",
        names.join(" "),
        motors.iter().map(|m| m.letter()).collect::<String>()
    ));
    let mut n = 0;
    for (i, seg) in motion.segments.iter().enumerate() {
        if motion.cycle_from == Some(i) {
            s.push_str("cycle: from here on, forever\n");
        }
        let op = &ir.ops[seg.op];
        let line = map.line_col(op.span.file, op.span.start as usize).0;
        let kind = seg.kind.name();
        s.push_str(&format!("# segment {i}: line {line}, {kind}: {}\n", map.slice(op.span)));
        for (k, counts) in seg.samples().iter().enumerate() {
            n += 1;
            let q = seg.links_at(k);
            let tip = arm.points(&q).tcp;
            let angles: Vec<String> = q.iter().map(|x| num(x.to_degrees(), 3, 9)).collect();
            let c: Vec<String> = motors.iter().map(|m| format!("{m}{}", counts[m.index()])).collect();
            s.push_str(&format!(
                "{n:>7} {line:>4} |{} | {} |{}{}{}\n",
                angles.join(""),
                c.join(" "),
                num(tip.x, 2, 9),
                num(tip.y, 2, 9),
                num(tip.z, 2, 9)
            ));
        }
    }
    s
}

/// [`crate::text::fixed`], right-aligned in `width`.
fn num(x: f64, prec: usize, width: usize) -> String {
    format!("{:>width$}", crate::text::fixed(x, prec))
}
