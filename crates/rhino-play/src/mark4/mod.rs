//! The Mark IV as the player drives it (its protocol: DRIVE_FORMAT.md, "The
//! Mark IV"). Its positions are absolute and can be read back, so nothing
//! is judged from a reply's timing as on a Mark III: a destination (`PD`)
//! moves nothing and is read back (`PW`) until it is the plan's, sent
//! again if not (a destination is the same whenever it is sent); `MC`
//! starts every motor of a sample, and the sample is done only once no
//! motor moves (`SA` 0) and each reads back (`PA`) at its destination. A
//! lost `MC` leaves every motor where it was: read back so, it is sent
//! again. A resume reads every motor's position and finds it at the
//! sample's start, at its end, or between (a move cut short), where `MC`
//! to the same destinations finishes the sample.
//!
//! The line is assumed to lose or garble bytes, not to invent them or turn
//! one motor's letter into another's (as on the Mark III).

mod play;

use std::time::{Duration, Instant};

pub(crate) use play::play;

use crate::host::{Host, HostError};
use crate::plan::{Counts, Plan};
use rhino_drive::controller::mark4::{GRIPPER, number};
use rhino_drive::{Limit, MOTORS, Motor, Profile};

/// How many times a destination, `MC` or a gripper command is sent before
/// the controller is taken to refuse it.
const TRIES: u32 = 3;

/// A question of the controller (`PW,E`, `SA`): its number, and the
/// earliest time it tells of.
pub(crate) fn ask(host: &mut Host, query: &str) -> Result<(i64, Instant), HostError> {
    host.ask_value(format!("{query}\r").as_bytes(), false, number)
}

/// A command that has no reply (`PD`, `MC`, `GC`, `TH`), after every reply
/// owed is waited out.
pub(crate) fn send(host: &mut Host, command: &str) -> Result<(), HostError> {
    host.settle()?;
    host.log.info(format_args!("  {command}"));
    Ok(host.line.send(format!("{command}\r").as_bytes())?)
}

/// The joint motors (all but the gripper's), in sending order.
pub(crate) fn joints() -> impl Iterator<Item = Motor> {
    rhino_drive::dump::SEND_ORDER.iter().map(|&i| Motor::ALL[i]).filter(|&m| m != GRIPPER)
}

/// Each joint motor's actual position (`PA`); the gripper's is not read.
pub(crate) fn positions(host: &mut Host) -> Result<[Option<i64>; MOTORS], (Motor, HostError)> {
    let all: Vec<Motor> = joints().collect();
    positions_of(host, &all)
}

/// The actual positions of `motors` alone (`None` for the others).
pub(crate) fn positions_of(host: &mut Host, motors: &[Motor]) -> Result<[Option<i64>; MOTORS], (Motor, HostError)> {
    let mut at = [None; MOTORS];
    for &m in motors {
        at[m.index()] = Some(ask(host, &format!("PA,{}", m.letter())).map_err(|e| (m, e))?.0);
    }
    Ok(at)
}

/// Takes control from the teach pendant (`TH`): at power-on the
/// controller refuses every move until it has.
pub(crate) fn take_control(host: &mut Host) -> Result<(), HostError> {
    send(host, "TH")
}

/// Polls `SA` until no motor moves, or `deadline` has passed (the motors
/// still moving, as a bitmask).
pub(crate) fn wait_still(host: &mut Host, first: Instant, deadline: Instant) -> Result<Result<(), i64>, HostError> {
    std::thread::sleep(first.saturating_duration_since(Instant::now()));
    loop {
        let (moving, asked) = ask(host, "SA")?;
        if moving == 0 {
            return Ok(Ok(()));
        }
        if asked > deadline {
            return Ok(Err(moving));
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Waits for a move of up to `counts` just started, which runs `run` at
/// the profile's speed: `SA` is asked from when it is due, until it reads
/// 0 or the stall deadline has passed (the motors still moving).
pub(crate) fn wait_move(host: &mut Host, run: Duration, counts: u8) -> Result<Result<(), i64>, HostError> {
    let started = Instant::now();
    let deadline = started + host.timing.deadline(counts);
    wait_still(host, started + run + crate::schedule::POLL_MARGIN, deadline)
}

/// Hard home (`HH`): each motor to its switch, there 0; the gripper
/// opened. The arm's counts then, as the controller reads them back.
pub fn home(host: &mut Host, profile: &Profile, limits: &[Limit; MOTORS]) -> Result<Counts, crate::home::HomeError> {
    use crate::home::HomeError;
    let line = |m: Motor| move |e: HostError| HomeError::Line { motor: m, error: e.to_string() };
    take_control(host).map_err(line(GRIPPER))?;
    send(host, "HH").map_err(line(GRIPPER))?;
    // A bound on the travel: every motor's whole range at the slowest
    // speed assumed, twice over (toward the switch, then to its centre).
    let range = limits.iter().map(|l| (i64::from(l.max) - i64::from(l.min)).unsigned_abs()).max().unwrap_or(0);
    let travel = Duration::from_secs_f64(2.0 * range as f64 * crate::host::SPEED_MARGIN / host.timing.slowest);
    let deadline = Instant::now() + travel + Duration::from_millis(500);
    match wait_still(host, Instant::now(), deadline).map_err(line(GRIPPER))? {
        Ok(()) => {}
        Err(moving) => {
            let m = Motor::ALL.into_iter().find(|m| moving & (1 << m.index()) != 0).unwrap_or(GRIPPER);
            return Err(HomeError::Stall { motor: m });
        }
    }
    // Opening from wherever it is: at most its whole travel.
    let travel = u8::try_from(profile.gripper.max_close_counts.unsigned_abs()).unwrap_or(u8::MAX);
    match gripper(host, false, travel).map_err(line(GRIPPER))? {
        Ok(true) => {}
        Ok(false) => {
            let error = "the gripper does not read back open (`GS`) after `GO`".to_string();
            return Err(HomeError::Line { motor: GRIPPER, error });
        }
        Err(_) => return Err(HomeError::Stall { motor: GRIPPER }),
    }
    let at = positions(host).map_err(|(m, e)| line(m)(e))?;
    let mut counts = [0i64; MOTORS];
    for m in joints() {
        counts[m.index()] = at[m.index()].unwrap_or(0);
    }
    counts[profile.gripper.motor.index()] = i64::from(profile.gripper.open_counts);
    host.log.info(format_args!("homed: the controller reads {}", crate::state::counts_text(&counts)));
    Ok(counts)
}

/// Opens or closes the gripper (`GO`, `GC`), a move of up to `counts`:
/// waited for (`SA` 0, from when it is due at the gripper's speed), then
/// read back by `GS` (1 closed); sent again if the status did not follow.
/// `Ok(Err(moving))`: still moving past its deadline; `Ok(Ok(false))`:
/// refused.
pub(crate) fn gripper(host: &mut Host, close: bool, counts: u8) -> Result<Result<bool, i64>, HostError> {
    let run = Duration::from_secs_f64(host.timing.model.run_seconds(GRIPPER, counts));
    for _ in 0..TRIES {
        send(host, if close { "GC" } else { "GO" })?;
        if let Err(moving) = wait_move(host, run, counts)? {
            return Ok(Err(moving));
        }
        if ask(host, "GS")?.0 == i64::from(close) {
            return Ok(Ok(true));
        }
    }
    Ok(Ok(false))
}

/// Where a sample leaves the arm, read back: at its start, at its end, or
/// between (each motor within the sample's own travel).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Found {
    Start,
    End,
    Between,
}

/// Which of those the positions `at` are for sample `g` from `before`,
/// or the first motor that is at none (and where).
pub(crate) fn locate(plan: &Plan, g: u64, before: &Counts, at: &[Option<i64>; MOTORS]) -> Result<Found, (Motor, i64)> {
    let steps = plan.steps(g);
    let (mut start, mut end) = (true, true);
    for m in joints() {
        let Some(a) = at[m.index()] else { continue };
        let (b, e) = (before[m.index()], before[m.index()] + i64::from(steps[m.index()]));
        if a < b.min(e) || a > b.max(e) {
            return Err((m, a));
        }
        start &= a == b;
        end &= a == e;
    }
    Ok(if start {
        Found::Start
    } else if end {
        Found::End
    } else {
        Found::Between
    })
}
