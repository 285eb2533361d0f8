//! Homing: each motor with a limit switch the Mark III reports (C..F on
//! the XR-2) is driven toward its switch in small steps, reading `I` after
//! each, until the switch closes; then back one count at a time until it
//! opens. There the motor is one count short of the switch's position, as
//! the profile gives it (`switch_counts`): its counts are known exactly.
//!
//! The edge, not a count of steps, fixes the position: every step is of at
//! most 9 counts (one digit, so a byte lost on the line can only make it
//! execute nothing, never another amount), and a lost step only costs one
//! more. The gripper (A) and the wrist roll (B) have no switch the
//! controller reports: the operator sets them at the reference position.

use crate::home::HomeError;
use crate::host::{Host, HostError};
use crate::plan::Counts;
use rhino_drive::{Limit, MOTORS, Motor, Profile};

/// The largest homing step: one digit.
const COARSE: i8 = 9;

/// The motors that home by their switch, in the order they are homed.
pub fn switched(profile: &Profile) -> Vec<(Motor, i32)> {
    let mut v: Vec<(Motor, i32)> = profile.motors.iter().filter_map(|m| Some((m.motor, m.switch_counts?))).collect();
    v.sort_by_key(|(m, _)| m.index());
    v
}

/// Motors C..F of the profile that have no switch position.
pub fn unswitched(profile: &Profile) -> Vec<Motor> {
    let reported = |m: Motor| profile.controller.kind.protocol().switch_bit(m).is_some();
    let mut v: Vec<Motor> =
        profile.motors.iter().filter(|m| reported(m.motor) && m.switch_counts.is_none()).map(|m| m.motor).collect();
    v.sort();
    v
}

/// Why the switches `bits` say the arm of `profile` is not at `counts`,
/// if they do.
pub(crate) fn switches_agree(profile: &Profile, counts: &Counts, bits: u8, moving: &[Motor]) -> Result<(), String> {
    for (m, s) in switched(profile) {
        if moving.contains(&m) {
            continue;
        }
        let c = counts[m.index()];
        let should_close = if s < 0 { c <= i64::from(s) } else { c >= i64::from(s) };
        let bit = profile.controller.kind.protocol().switch_bit(m);
        let closed = bits & bit.expect("switched motors have a bit") == 0;
        if closed != should_close {
            return Err(format!(
                "motor {m}'s limit switch reads {}, but the recorded position puts it at {c} counts, {} its switch at {s}: the arm is not where it was left (moved by hand, or another arm on this port)",
                if closed { "closed" } else { "open" },
                if should_close { "past" } else { "short of" }
            ));
        }
    }
    Ok(())
}

fn closed(host: &mut Host, m: Motor) -> Result<bool, HostError> {
    let bit = host.protocol.switch_bit(m).expect("only motors with a switch bit are homed");
    Ok(host.switches()? & bit == 0)
}

/// One step of `m`, waited for until the motor reports 0. What the
/// controller executed of it does not matter here: the switch says where
/// the motor is.
fn step(host: &mut Host, m: Motor, counts: i8) -> Result<(), HostError> {
    host.settle()?;
    let sent = host.command(m, counts)?;
    let deadline = sent.at + host.timing.deadline(counts.unsigned_abs());
    loop {
        let a = host.remaining(m, true)?;
        if a.value == 0 {
            return Ok(());
        }
        if a.asked > deadline {
            return Err(HostError::NoReply { queries: 0 });
        }
    }
}

/// Homes every switched motor; returns the arm's counts, with A open and
/// B at 0 as the operator set them.
pub fn home(host: &mut Host, profile: &Profile, limits: &[Limit; MOTORS]) -> Result<Counts, HomeError> {
    let missing = unswitched(profile);
    if !missing.is_empty() {
        return Err(HomeError::NoSwitch(missing));
    }
    let mut counts = [0i64; MOTORS];
    counts[profile.gripper.motor.index()] = i64::from(profile.gripper.open_counts);
    for (m, s) in switched(profile) {
        let fail = |e: HostError| match e {
            HostError::NoReply { queries: 0 } => HomeError::Stall { motor: m },
            e => HomeError::Line { motor: m, error: e.to_string() },
        };
        let toward = if s < 0 { -COARSE } else { COARSE };
        let l = limits[m.index()];
        // A bound on the travel: the motor's whole range, twice over.
        let most = 2 * (i64::from(l.max) - i64::from(l.min)).unsigned_abs() as u32 + 2 * COARSE as u32;
        let mut travelled = 0u32;
        host.log.info(format_args!("homing motor {m}: its switch closes at {s} counts"));
        // Past the switch already: back off until it opens.
        while closed(host, m).map_err(fail)? {
            step(host, m, -toward).map_err(fail)?;
            travelled += COARSE as u32;
            if travelled > most {
                return Err(HomeError::Switch { motor: m, what: "open", travelled });
            }
        }
        travelled = 0;
        while !closed(host, m).map_err(fail)? {
            step(host, m, toward).map_err(fail)?;
            travelled += COARSE as u32;
            if travelled > most {
                return Err(HomeError::Switch { motor: m, what: "close", travelled });
            }
        }
        // Within one step past the edge: back to it one count at a time.
        let back = -toward.signum();
        travelled = 0;
        while closed(host, m).map_err(fail)? {
            step(host, m, back).map_err(fail)?;
            travelled += 1;
            if travelled > 4 * COARSE as u32 {
                return Err(HomeError::Switch { motor: m, what: "open again", travelled });
            }
        }
        counts[m.index()] = i64::from(s) + i64::from(back);
        host.log.info(format_args!("  motor {m} is at {} counts", counts[m.index()]));
    }
    Ok(counts)
}
