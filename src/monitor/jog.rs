//! JOG's grammar and where it takes the arm, in counts. Three forms:
//!
//! - `JOG E +20` (`JOG E +20 D -10`): motors by their letter and counts;
//! - `JOG JOINT 3 +5` (or `JOG JOINT elbow +5`): one link by degrees, its
//!   motors moved together so that the other links stay (the coupling);
//! - `JOG TOOL Z -5`: the gripper tip along a base-frame axis by mm, its
//!   orientation kept, through the inverse kinematics (the solution
//!   nearest where the arm is); the arm goes there by a joint move.
//!
//! The gripper (motor A) keeps its counts in the joint and tool forms.

use nalgebra::{Translation3, Vector3};
use rhino_drive::{MOTORS, Motor};

use crate::kin::{Arm, CountsToLinks};
use crate::robot::Profile;

pub(crate) const USAGE: &str = "JOG E +20 | JOG JOINT 3 +5 (degrees) | JOG TOOL Z -5 (mm)";

#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Jog {
    /// Motors and counts.
    Motors(Vec<(Motor, i64)>),
    /// A joint (0-based) and degrees.
    Joint(usize, f64),
    /// A base-frame axis (0 x, 1 y, 2 z) and mm.
    Tool(usize, f64),
}

fn number(word: &str, what: &str) -> Result<f64, String> {
    match word.trim_start_matches('+').parse::<f64>() {
        Ok(v) if v.is_finite() && !word.starts_with("+-") => Ok(v),
        _ => Err(format!("`{word}` is not {what}: {USAGE}")),
    }
}

pub(crate) fn parse(rest: &str, profile: &Profile) -> Result<Jog, String> {
    let words: Vec<&str> = rest.split_whitespace().collect();
    match words.as_slice() {
        [] => Err(format!("JOG needs what to move and by how much: {USAGE}")),
        [kind, joint, by] if kind.eq_ignore_ascii_case("JOINT") => {
            let joints = &profile.drive.joints;
            let j = match joint.parse::<usize>() {
                Ok(n) if (1..=joints.len()).contains(&n) => n - 1,
                _ => joints.iter().position(|j| j.name.eq_ignore_ascii_case(joint)).ok_or_else(|| {
                    let names: Vec<String> =
                        joints.iter().enumerate().map(|(i, j)| format!("{} {}", i + 1, j.name)).collect();
                    format!("there is no joint `{joint}`: the joints are {}", names.join(", "))
                })?,
            };
            Ok(Jog::Joint(j, number(by, "degrees")?))
        }
        [kind, axis, by] if kind.eq_ignore_ascii_case("TOOL") => {
            let a = match axis.to_ascii_uppercase().as_str() {
                "X" => 0,
                "Y" => 1,
                "Z" => 2,
                _ => return Err(format!("`{axis}` is not an axis: JOG TOOL takes X, Y or Z (the base frame's)")),
            };
            Ok(Jog::Tool(a, number(by, "millimetres")?))
        }
        [kind, ..] if kind.eq_ignore_ascii_case("JOINT") || kind.eq_ignore_ascii_case("TOOL") => {
            Err(format!("JOG {} takes one axis and one amount: {USAGE}", kind.to_ascii_uppercase()))
        }
        pairs if pairs.len() % 2 == 0 => {
            let mut out = Vec::new();
            for pair in pairs.chunks(2) {
                let mut chars = pair[0].chars();
                let motor = match (chars.next(), chars.next()) {
                    (Some(l), None) => {
                        Motor::ALL.iter().take(MOTORS).copied().find(|m| m.letter() == l.to_ascii_uppercase())
                    }
                    _ => None,
                }
                .ok_or_else(|| format!("`{}` is not a motor: the arm's are A to F ({USAGE})", pair[0]))?;
                let counts = number(pair[1], "a whole number of counts")?;
                if counts.fract() != 0.0 || counts.abs() > 1e6 {
                    return Err(format!("`{}` is not a whole number of counts: {USAGE}", pair[1]));
                }
                out.push((motor, counts as i64));
            }
            Ok(Jog::Motors(out))
        }
        _ => Err(format!("JOG takes a motor and its counts, or JOINT or TOOL: {USAGE}")),
    }
}

/// Where `jog` takes the arm from `from`, in counts.
pub(crate) fn target(jog: &Jog, profile: &Profile, arm: &Arm, from: &[i64; MOTORS]) -> Result<[i64; MOTORS], String> {
    let mut to = *from;
    let links = |to_links: &CountsToLinks| to_links.links(from);
    let to_links = CountsToLinks::new(profile).ok_or("the profile's coupling cannot be inverted")?;
    let q = match jog {
        Jog::Motors(pairs) => {
            for &(m, c) in pairs {
                to[m.index()] += c;
            }
            return Ok(to);
        }
        Jog::Joint(j, deg) => {
            let mut q = links(&to_links);
            q[*j] += deg.to_radians();
            q
        }
        Jog::Tool(axis, mm) => {
            let q = links(&to_links);
            let mut d = Vector3::zeros();
            d[*axis] = *mm;
            let pose = Translation3::from(d) * arm.fk(&q);
            let solutions = arm.ik(&pose, &q).map_err(|e| match e {
                crate::kin::IkError::OutOfReach { by_mm } => {
                    format!("the tip cannot go there: it is {by_mm:.1} mm out of the arm's reach; nothing was sent")
                }
                _ => "the tip cannot go there keeping its orientation; nothing was sent".to_string(),
            })?;
            match arm.nearest(&solutions, &q) {
                Ok(s) => s.links,
                Err(r) => r.nearest.links,
            }
        }
    };
    let counts = arm.motor_counts(&q);
    for (i, m) in profile.drive.motors.iter().enumerate() {
        to[m.motor.index()] = counts[i].round() as i64;
    }
    Ok(to)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_three_forms_parse_and_bad_input_is_told_not_panicked() {
        let p = crate::robot::load_builtin("xr2").unwrap();
        assert_eq!(parse("E +20", &p), Ok(Jog::Motors(vec![(Motor::ALL[4], 20)])));
        assert_eq!(parse("e -20 d 5", &p), Ok(Jog::Motors(vec![(Motor::ALL[4], -20), (Motor::ALL[3], 5)])));
        assert_eq!(parse("JOINT 3 +5", &p), Ok(Jog::Joint(2, 5.0)));
        assert_eq!(parse("joint elbow -2.5", &p), Ok(Jog::Joint(2, -2.5)));
        assert_eq!(parse("TOOL z -5", &p), Ok(Jog::Tool(2, -5.0)));
        for bad in ["", "E", "E +2.5", "G 5", "JOINT 9 1", "TOOL W 1", "E nan", "JOINT 1", "E +-3", "E 1e300"] {
            assert!(parse(bad, &p).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_joint_jog_moves_the_coupled_motors_and_keeps_the_other_links() {
        let p = crate::robot::load_builtin("xr2").unwrap();
        let arm = Arm::new(&p);
        let to_links = CountsToLinks::new(&p).unwrap();
        let from = [0, 0, 0, 0, 0, 0];
        let to = target(&Jog::Joint(1, 10.0), &p, &arm, &from).unwrap();
        let (a, b) = (to_links.links(&from), to_links.links(&to));
        assert!((b[1] - a[1] - 10f64.to_radians()).abs() < 0.01, "{a:?} {b:?}");
        assert!((b[2] - a[2]).abs() < 0.01 && (b[3] - a[3]).abs() < 0.01, "{a:?} {b:?}");
        let tool = target(&Jog::Tool(2, -5.0), &p, &arm, &from).unwrap();
        let dz = arm.fk(&to_links.links(&tool)).translation.z - arm.fk(&a).translation.z;
        assert!((dz + 5.0).abs() < 0.2, "{dz}");
    }
}
