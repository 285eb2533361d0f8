//! What the compiler derives from a checked profile: the tool's transform
//! and the canonical TOML, re-serialized from the checked values.

use nalgebra::{Isometry3, Rotation3, Translation3};
use toml::Spanned;

use super::schema::{ControllerSpec, GripperSpec, JointSpec, MotionSpec, MotorSpec, ProfileFile, ToolSpec};
use rhino_drive as drive;

pub(super) fn tool(t: &drive::Tool) -> Isometry3<f64> {
    let (p, r) = (t.translate_mm, t.rpy_deg.map(f64::to_radians));
    Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), Rotation3::from_euler_angles(r[0], r[1], r[2]).into())
}

/// The profile re-serialized from its checked values: the same text for
/// files that differ only in comments, layout or key order.
pub(super) fn canonical(p: &drive::Profile, line_tolerance_mm: f64, body: &super::body::Body) -> String {
    let joints: Vec<String> = p.joints.iter().map(|j| j.name.clone()).collect();
    let (links, fingers) = super::body::specs(body, &joints);
    let s = |v| Spanned::new(0..0, v);
    let c = &p.controller;
    let parity = match c.parity {
        drive::Parity::None => "none",
        drive::Parity::Even => "even",
        drive::Parity::Odd => "odd",
    };
    let spec = ProfileFile {
        name: s(p.name.clone()),
        joints: Spanned::new(
            0..0,
            p.joints
                .iter()
                .zip(&p.motors)
                .map(|(j, m)| {
                    Spanned::new(
                        0..0,
                        JointSpec {
                            name: j.name.clone(),
                            motor: s(m.motor.to_string()),
                            d_mm: j.d_mm,
                            a_mm: j.a_mm,
                            alpha_deg: Spanned::new(0..0, j.alpha_deg),
                            offset_deg: j.offset_deg,
                            min_deg: Spanned::new(0..0, j.min_deg),
                            max_deg: Spanned::new(0..0, j.max_deg),
                        },
                    )
                })
                .collect(),
        ),
        motors: Spanned::new(
            0..0,
            p.motors
                .iter()
                .map(|m| {
                    let spec = MotorSpec {
                        counts_per_deg: Spanned::new(0..0, m.counts_per_deg),
                        min_counts: m.min_counts.map(|c| Spanned::new(0..0, c)),
                        max_counts: m.max_counts.map(|c| Spanned::new(0..0, c)),
                        coupling: Spanned::new(0..0, m.coupling.to_vec()),
                        switch_counts: m.switch_counts.map(|c| Spanned::new(0..0, c)),
                    };
                    (m.motor.to_string(), Spanned::new(0..0, spec))
                })
                .collect(),
        ),
        tool: ToolSpec { translate: p.tool.translate_mm, rpy: p.tool.rpy_deg },
        gripper: Spanned::new(
            0..0,
            GripperSpec {
                motor: s(p.gripper.motor.to_string()),
                open_counts: Spanned::new(0..0, p.gripper.open_counts),
                max_close_counts: Spanned::new(0..0, p.gripper.max_close_counts),
            },
        ),
        controller: Spanned::new(
            0..0,
            ControllerSpec {
                kind: s(c.kind.name().to_string()),
                baud: Spanned::new(0..0, c.baud),
                data_bits: Spanned::new(0..0, c.data_bits),
                parity: s(parity.to_string()),
                stop_bits: Spanned::new(0..0, c.stop_bits),
                max_counts_per_command: Spanned::new(0..0, i64::from(c.max_counts_per_command)),
                counts_per_second: Spanned::new(0..0, c.counts_per_second),
                motor_counts_per_second: rhino_drive::Motor::driven()
                    .filter(|m| c.motor_counts_per_second[m.index()] != c.counts_per_second)
                    .map(|m| (s(m.to_string()), Spanned::new(0..0, c.motor_counts_per_second[m.index()])))
                    .collect(),
            },
        ),
        motion: MotionSpec { line_tolerance_mm: Spanned::new(0..0, line_tolerance_mm) },
        links: Some(Spanned::new(0..0, links)),
        fingers: Some(Spanned::new(0..0, fingers)),
    };
    toml::to_string(&spec).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::super::{Profile, load_builtin};

    #[test]
    fn a_drive_files_profile_is_the_compilers() {
        let p = load_builtin("xr2").unwrap();
        let back = Profile::from_drive(p.drive.clone());
        assert_eq!(back.drive, p.drive);
        assert_eq!(back.tool, p.tool);
        assert_eq!(back.canonical, p.canonical);
        assert_eq!(back.line_tolerance_mm, p.line_tolerance_mm);
    }
}
