//! The one limits check, against the limits written out: every link within
//! its range, every joint motor's rounded counts within the limits a drive
//! file's reader derives from the same profile.

use proptest::prelude::*;
use rhino::kin::{Arm, Links, Violation};
use rhino::robot::{self, Profile};
use rhino::source::SourceMap;

/// The XR-2 with motor E's counts cut to 300: a limit the links do not imply.
fn tight() -> Profile {
    let mut map = SourceMap::new();
    let text = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/ui/robot_tight.toml")).unwrap();
    let (file, _) = map.add("robot_tight.toml", text);
    robot::load(&map, file).0.unwrap()
}

/// What the limits say, computed here without the arm's shortcuts.
fn written_out(profile: &Profile, arm: &Arm, q: &Links) -> bool {
    let p = &profile.drive;
    let links = p.joints.iter().zip(q).all(|(j, x)| {
        let eps = 1e-9;
        j.min_deg.to_radians() - eps <= *x && *x <= j.max_deg.to_radians() + eps
    });
    let limits = p.limits();
    let counts = arm.motor_counts(q);
    links && p.motors.iter().zip(counts).all(|(m, c)| limits[m.motor.index()].contains(c.round() as i64))
}

fn links() -> impl Strategy<Value = Links> {
    let d = f64::to_radians;
    prop::array::uniform5(-200.0..200.0f64).prop_map(move |q| q.map(d))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn the_check_is_the_limits_written_out(q in links()) {
        for profile in [robot::load_builtin("xr2").unwrap(), tight()] {
            let arm = Arm::new(&profile);
            prop_assert_eq!(arm.violation(&q).is_none(), written_out(&profile, &arm, &q), "{:?}", arm.violation(&q));
            if let Some(Violation::Motor { motor, counts, limit, .. }) = arm.violation(&q) {
                prop_assert!(!limit.contains(counts));
                prop_assert_eq!(limit, profile.drive.limits()[motor.index()]);
            }
        }
    }
}
