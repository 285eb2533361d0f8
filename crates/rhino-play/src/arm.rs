//! Whose limits a run keeps: the arm's, not the drive file's. A file's
//! profile that calls itself by a built-in name must be that built-in
//! exactly; and it must be the profile the arm on the port was homed with
//! (kept in the arm's state), unless the operator states the arm's
//! profile afresh at `--home`. Where two profiles differ, every differing
//! field is named.

use rhino_drive::{self as drive, Limit, Motor, Profile};

/// The profile's identity as the operator sees it: the first 16 hex
/// digits of its SHA-256 (`--arm-profile` takes these, or more).
pub fn short_hash(p: &Profile) -> String {
    drive::hex(&drive::profile_sha256(p))[..16].to_string()
}

/// `xr2` (built-in), sha256 1a2b…: how messages name a profile.
pub fn describe(p: &Profile) -> String {
    let builtin = if drive::builtin_profile(&p.name).as_ref() == Some(p) { " (built-in)" } else { "" };
    format!("`{}`{builtin}, sha256 {}", p.name, short_hash(p))
}

fn range(lo: impl std::fmt::Display, hi: impl std::fmt::Display) -> String {
    format!("{lo} to {hi}")
}

fn opt(c: Option<i32>) -> String {
    c.map_or("none".to_string(), |c| c.to_string())
}

fn limit(l: &Limit) -> String {
    range(l.min, l.max)
}

/// Every field in which `got` differs from `want`: `what: GOT (WANT)`,
/// the derived count limits of each motor first, since they are what the
/// player enforces.
pub fn differences(want: &Profile, got: &Profile) -> Vec<String> {
    let mut out = Vec::new();
    let mut cmp = |what: String, want: String, got: String| {
        if want != got {
            out.push(format!("{what} {got} ({want})"));
        }
    };
    let (wl, gl) = (want.limits(), got.limits());
    for m in Motor::driven() {
        cmp(format!("motor {m}'s count limits"), limit(&wl[m.index()]), limit(&gl[m.index()]));
    }
    cmp("the name".into(), format!("`{}`", want.name), format!("`{}`", got.name));
    for (w, g) in want.joints.iter().zip(&got.joints) {
        let j = format!("joint `{}`", w.name);
        cmp(format!("{j}'s name"), format!("`{}`", w.name), format!("`{}`", g.name));
        cmp(format!("{j}'s range (deg)"), range(w.min_deg, w.max_deg), range(g.min_deg, g.max_deg));
        cmp(format!("{j}'s d_mm"), w.d_mm.to_string(), g.d_mm.to_string());
        cmp(format!("{j}'s a_mm"), w.a_mm.to_string(), g.a_mm.to_string());
        cmp(format!("{j}'s alpha_deg"), w.alpha_deg.to_string(), g.alpha_deg.to_string());
        cmp(format!("{j}'s offset_deg"), w.offset_deg.to_string(), g.offset_deg.to_string());
    }
    for ((w, g), joint) in want.motors.iter().zip(&got.motors).zip(&want.joints) {
        let m = format!("joint `{}`'s motor", joint.name);
        cmp(m, w.motor.to_string(), g.motor.to_string());
        let m = format!("motor {}", w.motor);
        cmp(format!("{m}'s counts per degree"), w.counts_per_deg.to_string(), g.counts_per_deg.to_string());
        cmp(
            format!("{m}'s min_counts and max_counts"),
            range(opt(w.min_counts), opt(w.max_counts)),
            range(opt(g.min_counts), opt(g.max_counts)),
        );
        cmp(format!("{m}'s coupling"), format!("{:?}", w.coupling), format!("{:?}", g.coupling));
        cmp(format!("{m}'s switch (counts)"), opt(w.switch_counts), opt(g.switch_counts));
    }
    cmp(
        "the tool's translate_mm".into(),
        format!("{:?}", want.tool.translate_mm),
        format!("{:?}", got.tool.translate_mm),
    );
    cmp("the tool's rpy_deg".into(), format!("{:?}", want.tool.rpy_deg), format!("{:?}", got.tool.rpy_deg));
    let (w, g) = (&want.gripper, &got.gripper);
    cmp("the gripper's motor".into(), w.motor.to_string(), g.motor.to_string());
    cmp("the gripper's open_counts".into(), w.open_counts.to_string(), g.open_counts.to_string());
    cmp("the gripper's max_close_counts".into(), w.max_close_counts.to_string(), g.max_close_counts.to_string());
    let (w, g) = (&want.controller, &got.controller);
    cmp("the controller".into(), w.kind.name().into(), g.kind.name().into());
    cmp("the baud rate".into(), w.baud.to_string(), g.baud.to_string());
    let line = |c: &drive::Controller| format!("{}{}{}", c.data_bits, c.parity.letter(), c.stop_bits);
    cmp("the line's framing".into(), line(w), line(g));
    cmp("max_counts_per_command".into(), w.max_counts_per_command.to_string(), g.max_counts_per_command.to_string());
    cmp("counts_per_second".into(), w.counts_per_second.to_string(), g.counts_per_second.to_string());
    cmp("each motor's counts_per_second".into(), rhino_drive::dump::speeds_text(w), rhino_drive::dump::speeds_text(g));
    if out.is_empty() && want != got {
        // Every field printed alike, and still not equal (a -0 for a 0).
        out.push("a number that prints alike but is not the same".into());
    }
    out
}

/// The differences as one clause: `motor F's count limits -100000 to
/// 100000 (-964 to 964); …`.
pub fn differences_text(want: &Profile, got: &Profile) -> String {
    differences(want, got).join("; ")
}

/// A file's profile that calls itself by a built-in's name and is not it.
pub fn not_builtin(got: &Profile) -> Option<String> {
    let want = drive::builtin_profile(&got.name)?;
    (want != *got).then(|| {
        format!(
            "its robot profile calls itself `{}`, a built-in profile's name, but is not that profile (its sha256 is {}, the built-in's {}); the file's values, the built-in's in brackets: {}. The limits are the arm's, not the file's: compile it for the built-in, or for a profile of another name",
            got.name,
            short_hash(got),
            short_hash(&want),
            differences_text(&want, got)
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_widened_xr2_is_not_the_built_in_and_each_difference_is_named() {
        assert_eq!(not_builtin(&drive::xr2()), None);
        let mut p = drive::xr2();
        p.joints[0].min_deg = -720.0;
        p.joints[0].max_deg = 720.0;
        p.motors[0].min_counts = Some(-100_000);
        p.motors[0].max_counts = Some(100_000);
        p.motors[1].switch_counts = None;
        p.controller.baud = 115_200;
        let why = not_builtin(&p).unwrap();
        for says in [
            "motor F's count limits -5141 to 5141 (-964 to 964)",
            "joint `waist`'s range (deg) -720 to 720 (-135 to 135)",
            "motor F's min_counts and max_counts -100000 to 100000 (-964 to 964)",
            "motor E's switch (counts) none (-50)",
            "the baud rate 115200 (9600)",
        ] {
            assert!(why.contains(says), "{says}: {why}");
        }
        assert!(!why.contains("motor E's count limits"), "{why}");
        let mut q = drive::xr2();
        q.name = "XR2".into();
        assert!(not_builtin(&q).unwrap().contains("the name `XR2` (`xr2`)"));
        q.name = "xr2-lab".into();
        assert_eq!(not_builtin(&q), None);
    }
}
