//! The built-in robot profiles as values, for readers that parse no TOML:
//! a drive file whose profile calls itself by one of these names must be
//! this profile exactly, whatever else it says of itself. The compiler's
//! built-in (`src/robot/xr2.toml`) is tested to give exactly
//! [`xr2`] (`tests/builtin_profile.rs`), so the two cannot drift apart.
//!
//! Also the profile's encoding as the player keeps it beside an arm's
//! state ([`profile_encoding`], [`profile_from_encoding`]): the same bytes
//! [`crate::profile_sha256`] hashes.

use super::format::{Controller, ControllerKind, Gripper, Joint, JointMotor, Motor, Parity, Profile, Tool};

/// The names of the built-in profiles.
pub const BUILTIN_NAMES: &[&str] = &["xr2", "xr4"];

/// The built-in profile a name (in any case) calls for, if any.
pub fn builtin_profile(name: &str) -> Option<Profile> {
    if name.eq_ignore_ascii_case("xr2") {
        Some(xr2())
    } else if name.eq_ignore_ascii_case("xr4") {
        Some(xr4())
    } else {
        None
    }
}

fn joint(name: &str, d_mm: f64, a_mm: f64, alpha_deg: f64, offset_deg: f64, min_deg: f64, max_deg: f64) -> Joint {
    Joint { name: name.into(), d_mm, a_mm, alpha_deg, offset_deg, min_deg, max_deg }
}

fn motor(letter: char, counts_per_deg: f64, counts: Option<(i32, i32)>, coupling: [f64; 5]) -> JointMotor {
    let motor = Motor::from_letter(letter).expect("a motor letter");
    // Motors C..F have a switch, B has none the Mark III reports.
    let switch_counts = ('C'..='F').contains(&letter).then_some(-50);
    JointMotor {
        motor,
        counts_per_deg,
        min_counts: counts.map(|c| c.0),
        max_counts: counts.map(|c| c.1),
        coupling,
        switch_counts,
    }
}

/// The RHINO XR-2 with the Mark III controller: `src/robot/xr2.toml`, its
/// sources and reasoning given there.
pub fn xr2() -> Profile {
    Profile {
        name: "xr2".into(),
        joints: [
            joint("waist", 260.4, 0.0, -90.0, 0.0, -135.0, 135.0),
            joint("shoulder", 0.0, 228.6, 0.0, -90.0, -45.0, 135.0),
            joint("elbow", 0.0, 228.6, 0.0, 90.0, -135.0, 135.0),
            joint("wrist_pitch", 0.0, 9.5, -90.0, 0.0, -135.0, 135.0),
            joint("wrist_roll", 168.3, 0.0, 0.0, 0.0, -180.0, 180.0),
        ],
        motors: [
            motor('F', 7.14, Some((-964, 964)), [1.0, 0.0, 0.0, 0.0, 0.0]),
            motor('E', 9.09, Some((-409, 1227)), [0.0, 1.0, 0.0, 0.0, 0.0]),
            motor('D', 9.09, Some((-1639, 2455)), [0.0, 1.0, 1.0, 0.0, 0.0]),
            motor('C', 12.66, Some((-4557, 6835)), [0.0, 1.0, 1.0, 1.0, 0.0]),
            motor('B', 12.66, None, [0.0, 0.0, 0.0, 0.0, 1.0]),
        ],
        tool: Tool { translate_mm: [0.0; 3], rpy_deg: [0.0; 3] },
        gripper: Gripper { motor: Motor::from_letter('A').expect("A"), open_counts: 0, max_close_counts: 100 },
        controller: Controller {
            kind: ControllerKind::Mark3,
            baud: 9600,
            data_bits: 7,
            parity: Parity::Even,
            stop_bits: 2,
            max_counts_per_command: 50,
            counts_per_second: 150.0,
            motor_counts_per_second: [150.0; crate::MOTORS],
        },
    }
}

/// The RHINO XR-4 with the Mark IV controller: `src/robot/xr4.toml`, its
/// sources and reasoning given there. The XR-2's arm, link ranges and
/// coupling, at the Mark IV's counts a degree, with no switch the player
/// homes by (the Mark IV homes itself).
pub fn xr4() -> Profile {
    let mut p = xr2();
    p.name = "xr4".into();
    let counts_per_deg = [17.5, 34.9, 34.9, 34.9, 12.8];
    for (m, k) in p.motors.iter_mut().zip(counts_per_deg) {
        m.counts_per_deg = k;
        m.min_counts = None;
        m.max_counts = None;
        m.switch_counts = None;
    }
    p.controller = Controller {
        kind: ControllerKind::Mark4,
        baud: 9600,
        data_bits: 7,
        parity: Parity::Odd,
        stop_bits: 2,
        max_counts_per_command: 120,
        counts_per_second: 600.0,
        motor_counts_per_second: [600.0; crate::MOTORS],
    };
    p
}

/// A profile's encoding, as a drive file holds it and as
/// [`crate::profile_sha256`] hashes it.
pub fn profile_encoding(profile: &Profile) -> Vec<u8> {
    postcard::to_allocvec(profile).expect("postcard writes to a Vec")
}

/// A profile from its [`profile_encoding`]: the whole of `bytes`, and a
/// profile that passes every check a drive file's reader makes of one.
pub fn profile_from_encoding(bytes: &[u8]) -> Result<Profile, String> {
    let (profile, rest): (Profile, &[u8]) =
        postcard::take_from_bytes(bytes).map_err(|e| format!("not a robot profile's encoding ({e})"))?;
    if !rest.is_empty() {
        return Err(format!("{} bytes after the robot profile's encoding", rest.len()));
    }
    profile.check().map_err(|e| format!("the robot profile is not sound: {e}"))?;
    Ok(profile)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_xr2_is_sound_and_its_encoding_reads_back() {
        let p = xr2();
        p.check().unwrap();
        assert_eq!(profile_from_encoding(&profile_encoding(&p)).unwrap(), p);
        assert_eq!(crate::profile_sha256(&p), crate::sha256(&profile_encoding(&p)));
        assert_eq!(builtin_profile("XR2"), Some(p));
        assert_eq!(builtin_profile("xr2-lab"), None);
        let mut bytes = profile_encoding(&xr2());
        bytes.push(0);
        assert!(profile_from_encoding(&bytes).unwrap_err().contains("1 bytes after"));
        assert!(profile_from_encoding(&bytes[..10]).is_err());
    }

    #[test]
    fn the_built_in_xr4_is_sound_within_the_mark_ivs_positions() {
        let p = xr4();
        p.check().unwrap();
        assert_eq!(builtin_profile("XR4"), Some(p.clone()));
        let limits = p.limits();
        // The wrist pitch's motor turns with the shoulder and the elbow:
        // -315..405 degrees at 34.9 counts a degree.
        assert_eq!((limits[2].min, limits[2].max), (-10994, 14135));
        assert!(limits.iter().all(|l| l.min >= -32767 && l.max <= 32767));
        let mut moved = p.clone();
        moved.gripper.motor = Motor::from_letter('F').unwrap();
        moved.motors[0].motor = Motor::from_letter('A').unwrap();
        assert!(moved.check().unwrap_err().contains("drives motor A as its gripper"));
    }
}
