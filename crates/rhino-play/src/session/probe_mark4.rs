//! The probe of a Mark IV: where the arm is, read back from the
//! controller's own positions (`PA`) before anything moves, against the
//! arm's state or the journal of the run resumed.

use super::{Prepared, Ready, Refused, Start};
use crate::host::Host;
use crate::journal::Record;
use crate::mark4::{self, Found};
use crate::plan::{Counts, Plan};
use crate::state::counts_text;

/// The joint motors' positions as read, A..F (`?` for the gripper's).
fn read_text(at: &[Option<i64>; rhino_drive::MOTORS]) -> String {
    let parts: Vec<String> = rhino_drive::Motor::ALL[..rhino_drive::MOTORS]
        .iter()
        .map(|m| at[m.index()].map_or(format!("{m}?"), |c| format!("{m}{c}")))
        .collect();
    parts.join(" ")
}

impl Prepared {
    pub(super) fn probe_mark4(self, host: &mut Host) -> Result<Ready, Refused> {
        if matches!(self.start, Start::Resume { .. }) {
            host.cancel_partial().map_err(|_| self.no_controller())?;
        }
        // That it answers at all, then control from the teach pendant.
        host.switches().map_err(|_| self.no_controller())?;
        mark4::take_control(host).map_err(|_| self.no_controller())?;
        let mut notes = Vec::new();
        if !host.line.strays().is_empty() {
            notes.push(format!(
                "while this run waited out replies still owed to an earlier process on {}, {} bytes came that answer no question of this run",
                self.port,
                host.line.strays().len()
            ));
        }
        let ready = |prepared, from, settle, notes| Ready {
            prepared,
            from,
            sent: Vec::new(),
            ahead: Vec::new(),
            settle,
            notes,
        };
        if matches!(self.start, Start::Home) {
            return Ok(ready(self, 0, None, notes));
        }
        let at = mark4::positions(host).map_err(|(m, e)| {
            Refused::Unsettled(format!("cannot read motor {m}'s position from the controller: {e}"))
        })?;
        let home = format!("{} --home", self.command_line());
        let (from, settle) = match &self.start {
            Start::Known(counts) => {
                if let Some(m) = mark4::joints().find(|m| at[m.index()] != Some(counts[m.index()])) {
                    return Err(Refused::Position(format!(
                        "the controller reads the arm at {}, but the arm's state records {} (motor {m} differs): the arm is not where it was left (moved by hand, the controller switched off, or another arm on this port). Home it: {home}",
                        read_text(&at),
                        counts_text(counts)
                    )));
                }
                (0, None)
            }
            Start::Resume { loaded, standing } => {
                let plan = Plan::new(&self.file, loaded.header.base, loaded.header.cycles)?;
                let g = standing.next;
                let before: Counts = plan.position_after(g);
                let mut after = before;
                crate::plan::add(&mut after, &plan.steps(g));
                let place = |s: &str| format!("sample {} ({}) {s}", g + 1, plan.describe(g));
                match (mark4::locate(&plan, g, &before, &at), standing.coordinated) {
                    _ if standing.ended => (g, None),
                    (Ok(Found::Start), _) => (g, None),
                    (Ok(Found::End), true) => {
                        notes.push(format!("{}: its move had ended", place("was done")));
                        (g + 1, Some(Record::Done { sample: g }))
                    }
                    (Ok(Found::Between), true) => {
                        notes.push(format!(
                            "the move of {}: the controller reads the arm at {}, on its way from {} to {}; it is finished first",
                            place("was cut short"),
                            read_text(&at),
                            counts_text(&before),
                            counts_text(&after)
                        ));
                        (g, None)
                    }
                    (Ok(_), false) | (Err(_), _) => {
                        return Err(Refused::Position(format!(
                            "the controller reads the arm at {}, which is not where the journal leaves it: at {} before {}, or on that sample's move to {}. Where the arm is, the controller says; the run cannot go on from there. Home it: {home}",
                            read_text(&at),
                            counts_text(&before),
                            place(""),
                            counts_text(&after)
                        )));
                    }
                }
            }
            Start::Home => (0, None),
        };
        Ok(ready(self, from, settle, notes))
    }
}
