//! A Mark IV run's samples: each one's destinations read back, its move
//! announced in the journal and started by one `MC`, then done when no
//! motor moves and each reads back at its destination.

use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use super::{TRIES, ask, gripper, joints, positions_of, send};
use crate::failure::{Failure, InFlight};
use crate::host::{Host, HostError};
use crate::journal::Record;
use crate::plan::{self, Counts};
use crate::{Outcome, Player};
use rhino_drive::controller::mark4::GRIPPER;
use rhino_drive::{MOTORS, Motor};

fn on_line(sample: u64, motor: Motor) -> impl Fn(HostError) -> Failure {
    move |e| match e {
        HostError::Line(e) => Failure::Line { sample, error: e.to_string(), in_flight: InFlight::None },
        HostError::NoReply { queries } => Failure::NoReply { motor, sample, queries, in_flight: InFlight::None },
    }
}

/// Plays the plan from sample `from`: every sample before it is done, and
/// the arm stands at its start or on its way (a resume), which the
/// destinations and `MC` of the sample finish alike.
pub(crate) fn play(p: &mut Player, from: u64) -> Result<Outcome, Failure> {
    let mut g = from;
    let mut pos = p.plan.position_after(from);
    loop {
        if p.plan.total().is_some_and(|t| g >= t) {
            return p.completed();
        }
        if p.stop.load(Ordering::SeqCst) {
            return Ok(Outcome::Stopped { next: g, sent: Vec::new() });
        }
        let steps = p.plan.steps(g);
        if let Some((motor, counts)) = crate::beyond(p.plan, &pos, &steps) {
            return Err(Failure::Limit { motor, sample: g, counts });
        }
        let since = Instant::now();
        sample(p, g, &pos, &steps)?;
        p.host.log.info(format_args!("sample {}: done in {:.0?}", g + 1, since.elapsed()));
        plan::add(&mut pos, &steps);
        p.journal.defer(Record::Done { sample: g });
        (p.progress)(g);
        g += 1;
    }
}

/// One sample from `pos` (or from between it and its end).
fn sample(p: &mut Player, g: u64, pos: &Counts, steps: &[i8; MOTORS]) -> Result<(), Failure> {
    let mut to = *pos;
    plan::add(&mut to, steps);
    let moved: Vec<Motor> = joints().filter(|m| steps[m.index()] != 0).collect();
    for &m in &moved {
        destination(p.host, g, m, to[m.index()])?;
    }
    let grip = steps[GRIPPER.index()];
    if moved.is_empty() && grip == 0 {
        return Ok(());
    }
    // Announced before anything moves: from here the arm may be anywhere
    // on the sample's line, which a resume reads back.
    p.journal.record(Record::Move { sample: g }).map_err(|e| Failure::Journal {
        sample: g,
        error: e.to_string(),
        in_flight: InFlight::None,
        unrecorded: None,
    })?;
    if !moved.is_empty() {
        coordinated(p.host, g, &moved, pos, &to, steps)?;
    }
    if grip != 0 {
        match gripper(p.host, grip > 0, grip.unsigned_abs()).map_err(on_line(g, GRIPPER))? {
            Ok(true) => {}
            Ok(false) => {
                let state = if grip > 0 { "closed" } else { "open" };
                let what = format!("the gripper did not read back {state} after {TRIES} tries");
                return Err(Failure::Inconsistent { motor: GRIPPER, sample: g, what });
            }
            Err(_) => {
                let _ = send(p.host, "MA");
                let what = "the gripper was still moving past its deadline (blocked?): stopped".to_string();
                return Err(Failure::Inconsistent { motor: GRIPPER, sample: g, what });
            }
        }
    }
    Ok(())
}

/// Sets `m`'s destination to `n` and reads it back until it is.
fn destination(host: &mut Host, g: u64, m: Motor, n: i64) -> Result<(), Failure> {
    let mut read = None;
    for _ in 0..TRIES {
        send(host, &format!("PD,{},{n}", m.letter())).map_err(on_line(g, m))?;
        let (w, _) = ask(host, &format!("PW,{}", m.letter())).map_err(on_line(g, m))?;
        if w == n {
            return Ok(());
        }
        host.log.info(format_args!("  motor {m}'s destination reads {w}, not {n}: sent again"));
        read = Some(w);
    }
    let what = format!(
        "its destination read back as {} after {TRIES} tries of `PD,{},{n}`: the controller refuses it (is it under its teach pendant?); nothing of this sample moved",
        read.unwrap_or_default(),
        m.letter()
    );
    Err(Failure::Inconsistent { motor: m, sample: g, what })
}

/// Starts the sample's motors together (`MC`) and waits until every one
/// reads back at its destination; `MC` again if none moved.
fn coordinated(
    host: &mut Host,
    g: u64,
    moved: &[Motor],
    pos: &Counts,
    to: &Counts,
    steps: &[i8; MOTORS],
) -> Result<(), Failure> {
    let n = moved.iter().map(|m| steps[m.index()].unsigned_abs()).max().unwrap_or(0);
    let span =
        moved.iter().map(|&m| host.timing.model.run_seconds(m, steps[m.index()].unsigned_abs())).fold(0.0, f64::max);
    let first = moved[0];
    for attempt in 1..=TRIES {
        send(host, "MC").map_err(on_line(g, first))?;
        if let Err(moving) = super::wait_move(host, Duration::from_secs_f64(span), n).map_err(on_line(g, first))? {
            let m = moved.iter().copied().find(|m| moving & (1 << m.index()) != 0).unwrap_or(first);
            let at = ask(host, &format!("PA,{}", m.letter())).map(|a| a.0).ok();
            return Err(stalled(host, g, m, at, to));
        }
        // What moved, read back (the others' destinations are their
        // positions: nothing else was set).
        let at = positions_of(host, moved).map_err(|(m, e)| on_line(g, m)(e))?;
        if moved.iter().all(|m| at[m.index()] == Some(to[m.index()])) {
            return Ok(());
        }
        if moved.iter().all(|m| at[m.index()] == Some(pos[m.index()])) {
            host.log.info(format_args!("  no motor moved: `MC` was lost on the line (try {attempt} of {TRIES})"));
            continue;
        }
        let m = moved.iter().copied().find(|m| at[m.index()] != Some(to[m.index()])).unwrap_or(first);
        return Err(stalled(host, g, m, at[m.index()], to));
    }
    let what = format!("`MC` sent {TRIES} times and no motor moved: the controller does not start the move");
    Err(Failure::Inconsistent { motor: first, sample: g, what })
}

/// Motor `m` stopped short of its destination `to`, at `at` as read
/// (`None`: it could not be).
fn stalled(host: &mut Host, g: u64, m: Motor, at: Option<i64>, to: &Counts) -> Failure {
    let remaining = at.map_or(u8::MAX, |a| (to[m.index()] - a).unsigned_abs().min(u64::from(u8::MAX)) as u8);
    // What it holds is stopped: nothing more moves until the operator says.
    let _ = send(host, "MA");
    Failure::Stall { motor: m, sample: g, remaining }
}
