//! The checked profile to and from the form a drive file carries. The
//! two must agree field for field: a file's profile is the compiler's.

use nalgebra::{Isometry3, Rotation3, Translation3};
use toml::Spanned;

use super::schema::{ControllerSpec, GripperSpec, JointSpec, MotorSpec, ProfileFile, ToolSpec};
use super::{Controller, Gripper, JOINTS, Joint, Motor, Profile};
use rhino_drive as drive;

fn motor(c: char) -> drive::Motor {
    drive::Motor::from_letter(c).expect("a checked profile names motors A..F")
}

/// Saturates: a count beyond ±2³¹ is refused by `drive::Profile::check`.
fn counts(c: i64) -> i32 {
    c.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32
}

pub(super) fn tool(t: &drive::Tool) -> Isometry3<f64> {
    let (p, r) = (t.translate_mm, t.rpy_deg.map(f64::to_radians));
    Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), Rotation3::from_euler_angles(r[0], r[1], r[2]).into())
}

impl Profile {
    /// The profile as a drive file carries it.
    pub fn to_drive(&self) -> drive::Profile {
        let c = &self.controller;
        drive::Profile {
            name: self.name.clone(),
            joints: std::array::from_fn(|i| {
                let j = &self.joints[i];
                drive::Joint {
                    name: j.name.clone(),
                    d_mm: j.d_mm,
                    a_mm: j.a_mm,
                    alpha_deg: j.alpha_deg,
                    offset_deg: j.offset_deg,
                    min_deg: j.min_deg,
                    max_deg: j.max_deg,
                }
            }),
            motors: std::array::from_fn(|i| {
                let m = &self.motors[i];
                drive::JointMotor {
                    motor: motor(m.letter),
                    counts_per_deg: m.counts_per_deg,
                    min_counts: m.min_counts.map(counts),
                    max_counts: m.max_counts.map(counts),
                    coupling: m.coupling,
                    switch_counts: m.switch_counts.map(counts),
                }
            }),
            tool: self.tool_spec.clone(),
            gripper: drive::Gripper {
                motor: motor(self.gripper.motor),
                open_counts: counts(self.gripper.open_counts),
                max_close_counts: counts(self.gripper.max_close_counts),
            },
            controller: drive::Controller {
                kind: c.kind,
                baud: c.baud,
                data_bits: c.data_bits,
                parity: c.parity,
                stop_bits: c.stop_bits,
                max_counts_per_command: c.max_counts_per_command.clamp(0, 255) as u8,
                counts_per_second: c.counts_per_second,
            },
        }
    }

    /// The profile a drive file carries, for the compiler's views of it
    /// (forward kinematics in `dump`). The file's reader has checked it.
    pub fn from_drive(d: &drive::Profile) -> Profile {
        let c = &d.controller;
        let mut p = Profile {
            name: d.name.clone(),
            joints: (0..JOINTS)
                .map(|i| {
                    let j = &d.joints[i];
                    Joint {
                        name: j.name.clone(),
                        motor: d.motors[i].motor.letter(),
                        d_mm: j.d_mm,
                        a_mm: j.a_mm,
                        alpha_deg: j.alpha_deg,
                        offset_deg: j.offset_deg,
                        min_deg: j.min_deg,
                        max_deg: j.max_deg,
                    }
                })
                .collect(),
            motors: d
                .motors
                .iter()
                .map(|m| Motor {
                    letter: m.motor.letter(),
                    counts_per_deg: m.counts_per_deg,
                    min_counts: m.min_counts.map(i64::from),
                    max_counts: m.max_counts.map(i64::from),
                    coupling: m.coupling,
                    switch_counts: m.switch_counts.map(i64::from),
                })
                .collect(),
            tool: tool(&d.tool),
            tool_spec: d.tool.clone(),
            gripper: Gripper {
                motor: d.gripper.motor.letter(),
                open_counts: i64::from(d.gripper.open_counts),
                max_close_counts: i64::from(d.gripper.max_close_counts),
            },
            controller: Controller {
                kind: c.kind,
                baud: c.baud,
                data_bits: c.data_bits,
                parity: c.parity,
                stop_bits: c.stop_bits,
                max_counts_per_command: i64::from(c.max_counts_per_command),
                counts_per_second: c.counts_per_second,
            },
            canonical: String::new(),
        };
        p.canonical = canonical(&p);
        p
    }
}

/// The profile re-serialized from its checked values: the same text for
/// files that differ only in comments, layout or key order.
pub(super) fn canonical(p: &Profile) -> String {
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
                .map(|j| {
                    Spanned::new(
                        0..0,
                        JointSpec {
                            name: j.name.clone(),
                            motor: s(j.motor.to_string()),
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
                    (m.letter.to_string(), Spanned::new(0..0, spec))
                })
                .collect(),
        ),
        tool: ToolSpec { translate: p.tool_spec.translate_mm, rpy: p.tool_spec.rpy_deg },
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
                max_counts_per_command: Spanned::new(0..0, c.max_counts_per_command),
                counts_per_second: Spanned::new(0..0, c.counts_per_second),
            },
        ),
    };
    toml::to_string(&spec).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_drive_form_round_trips_every_field() {
        let p = super::super::load_builtin("xr2").unwrap();
        let back = Profile::from_drive(&p.to_drive());
        assert_eq!(back.joints, p.joints);
        assert_eq!(back.motors, p.motors);
        assert_eq!(back.gripper, p.gripper);
        assert_eq!(back.controller, p.controller);
        assert_eq!(back.tool, p.tool);
        assert_eq!(back.canonical, p.canonical);
        assert_eq!(back.to_drive(), p.to_drive());
    }
}
