//! The probe: the controller asked (queries only, no motion) before a
//! run, and what a killed run left pending settled from its answers.

use super::checks::check_switches;
use super::{Prepared, Ready, Refused, Start};
use crate::host::Host;
use crate::journal::{Journal, Pending, Record, Standing};
use crate::mark3::verdict::lost_digit_max;
use crate::plan::Plan;
use crate::report;
use rhino_drive::{self as drive, command};

impl Prepared {
    /// Asks the controller what it can tell before anything moves: that it
    /// answers, that its switches agree with where the arm is said to be,
    /// and what became of a command a killed run left pending.
    pub fn probe(mut self, host: &mut Host) -> Result<Ready, Refused> {
        if self.file.header.profile.controller.kind == drive::ControllerKind::Mark4 {
            return self.probe_mark4(host);
        }
        // A resume follows a stop that may have cut a command short on
        // the line: a controller holding half of it answers nothing until
        // it is ended. Only the journal's unsettled command can be held
        // (each one before it was confirmed), and the cancel never runs it.
        if matches!(self.start, Start::Resume { .. }) {
            host.cancel_partial().map_err(|_| self.no_controller())?;
        }
        let bits = host.switches().map_err(|_| self.no_controller())?;
        // The first question waited out the replies an earlier process
        // may have been owed: what came then answers nothing of this run.
        let strays = host.line.strays().to_vec();
        let mut notes = Vec::new();
        if let Start::Resume { loaded, standing } = &mut self.start
            && let Some(p) = standing.pending
            && !strays.is_empty()
        {
            // Evidence of the command left unsettled: kept in the journal,
            // so that a later resume weighs it too.
            let write = |e| Refused::JournalWrite { path: self.journal.clone(), error: e };
            let mut j = Journal::append(&self.journal, loaded.valid_len).map_err(write)?;
            for &byte in &strays {
                j.record(Record::Stray { sample: p.sample, motor: p.motor, step: p.step, byte }).map_err(write)?;
                standing.strays.push(byte);
            }
            drop(j);
            loaded.valid_len = std::fs::metadata(&self.journal).map_err(write)?.len();
        } else if !strays.is_empty() {
            notes.push(format!(
                "while this run waited out replies still owed to an earlier process on {}, {} came that {} no question of this run: {}",
                self.port,
                drive::counted(strays.len() as u64, "byte"),
                if strays.len() == 1 { "answers" } else { "answer" },
                report::strays_text(host.protocol, &strays, None)
            ));
        }
        let (from, sent, ahead, settle) = match &self.start {
            Start::Known(counts) => {
                check_switches(&self.file, counts, bits, &[])?;
                (0, Vec::new(), Vec::new(), None)
            }
            Start::Home => (0, Vec::new(), Vec::new(), None),
            Start::Resume { standing, loaded } => {
                let plan = Plan::new(&self.file, loaded.header.base, loaded.header.cycles)?;
                let mut st = standing.clone();
                let settle = match standing.pending {
                    Some(p) => Some(self.settle_pending(host, &plan, standing, p, &mut notes)?),
                    None => None,
                };
                if let Some(Record::Sent { sample, motor, .. }) = settle {
                    st.add_sent(sample, motor);
                }
                st.pending = None;
                if !standing.ended {
                    check_switches(&self.file, &st.counts(&plan), bits, &st.moving())?;
                }
                (st.next, st.sent, st.ahead, settle)
            }
        };
        Ok(Ready { prepared: self, from, sent, ahead, settle, notes })
    }

    /// A command announced and never settled: a motor still moving proves
    /// it arrived; otherwise the operator's word decides.
    ///
    /// Bytes on record that came, answering no question, while it was
    /// unsettled ([`Record::Stray`]: perhaps its own confirmation, from
    /// the process killed sending it) are evidence: the operator's word
    /// is not taken without them shown, and stated again with
    /// `--despite-reply`.
    fn settle_pending(
        &self,
        host: &mut Host,
        plan: &Plan,
        st: &Standing,
        p: Pending,
        notes: &mut Vec<String>,
    ) -> Result<Record, Refused> {
        let Pending { sample: g, motor: m, step } = p;
        let n = step.unsigned_abs();
        let cmd = command(m, step);
        let r = host.remaining(m, false).map_err(|e| Refused::Unsettled(format!("cannot ask motor {m}: {e}")))?.value;
        let evidence = (!st.strays.is_empty()).then(|| {
            format!(
                "while `{cmd}` was unsettled, a resume waiting out the replies owed to the run that sent it got {} that {} no question of its own (recorded in the journal `{}`): {}",
                drive::counted(st.strays.len() as u64, "byte"),
                if st.strays.len() == 1 { "answers" } else { "answer" },
                self.journal.display(),
                report::strays_text(host.protocol, &st.strays, Some(p))
            )
        });
        let refuse = |host: &mut Host, why: String| {
            // Replies still owed to this run must not reach the next one.
            let _ = host.settle();
            Err(Refused::Unsettled(why))
        };
        // The motor was idle when the command was announced: counts to go
        // now that no lost digit leaves prove the whole command arrived.
        if r > lost_digit_max(n) && r <= n {
            host.log.info(format_args!("motor {m} is still moving ({r} to go): `{cmd}` arrived as sent"));
            return Ok(Record::Sent { sample: g, motor: m, step });
        }
        let said = |sent: bool| if sent { "--assume-sent" } else { "--assume-not-sent" };
        match (self.assume_sent, &evidence) {
            (Some(sent), Some(ev)) if !self.despite_reply => refuse(
                host,
                format!(
                    "{} is not taken as it stands: {ev}. Look at motor {m} again. If it moved by {step:+} counts: {cmd_line} --resume --assume-sent --despite-reply; if it did not move: {cmd_line} --resume --assume-not-sent --despite-reply; otherwise home it and start over: {cmd_line} --home",
                    said(sent),
                    cmd_line = self.command_line()
                ),
            ),
            (Some(sent), ev) => {
                if let Some(ev) = ev {
                    notes.push(format!("{ev}; taken as the operator said: {} --despite-reply", said(sent)));
                }
                Ok(if sent {
                    Record::Sent { sample: g, motor: m, step }
                } else {
                    Record::Unsent { sample: g, motor: m, step }
                })
            }
            (None, ev) => refuse(
                host,
                format!(
                    "`{cmd}` of sample {} ({}) may not have reached the arm as sent, and motor {m} is at rest, so the controller cannot tell: whether motor {m} moved, and by how much, is not known. {}.{} {}",
                    g + 1,
                    plan.describe(g),
                    report::where_if(plan, st),
                    ev.as_ref().map_or(String::new(), |ev| format!(" Also, {ev}.")),
                    report::ask_operator(&self.command_line(), m, step)
                ),
            ),
        }
    }
}
