//! What the operator is told when a run ends: exactly where the arm is (or
//! the two places it may be), and the command that continues. What the
//! journal on disk says is the ground truth; the failure adds what the
//! player knew but could not record.

use std::path::Path;

use super::Outcome;
use super::failure::{Failure, InFlight};
use super::journal::{self, Pending, Standing};
use super::plan::{Counts, Plan};
use super::state::counts_text;
use rhino_drive::{Motor, command};

/// How a run ended, for the caller to print.
pub struct Report {
    pub outcome: Result<Outcome, Failure>,
    /// Samples played in this run (of them `to_start` of the move to the
    /// file's start), and the least time they can take.
    pub played: u64,
    pub to_start: u64,
    pub lower_bound_seconds: f64,
    /// Where the arm is and how to go on, a line each.
    pub lines: Vec<String>,
}

/// The question for the operator about a command whose fate the
/// controller cannot tell.
pub fn ask_operator(command_line: &str, m: Motor, step: i8) -> String {
    format!(
        "Look at motor {m}. If it moved by {step:+} counts: {command_line} --resume --assume-sent. If it did not move: {command_line} --resume --assume-not-sent. Otherwise home it and start over: {command_line} --home"
    )
}

/// The arm's counts if it is at rest at a known place (for the state
/// file), and the lines to print.
pub fn after(
    plan: &Plan,
    outcome: &Result<Outcome, Failure>,
    journal: &Path,
    command_line: &str,
) -> (Option<Counts>, Vec<String>) {
    let resume = format!("{command_line} --resume");
    match outcome {
        Ok(Outcome::Completed) => {
            let end = plan.position_after(plan.total().unwrap_or(0));
            (Some(end), vec![format!("the arm is at {}", counts_text(&end))])
        }
        Ok(Outcome::Stopped { next, sent }) => {
            let at = Standing { sent: sent.clone(), ..Standing::at(*next) }.counts(plan);
            let when = match next {
                0 => "before the first sample".to_string(),
                n => format!("after sample {n} of {}, {}", total_text(plan), plan.describe(n - 1)),
            };
            let mut lines = vec![format!("stopped {when}")];
            if !sent.is_empty() {
                let motors: Vec<String> = sent.iter().map(|m| m.to_string()).collect();
                lines.push(format!(
                    "motor{} {} had gone ahead and made {} step of sample {}, {}",
                    if sent.len() == 1 { "" } else { "s" },
                    motors.join(", "),
                    if sent.len() == 1 { "its" } else { "their" },
                    next + 1,
                    plan.describe(*next)
                ));
            }
            lines.push(format!("the arm is at {}", counts_text(&at)));
            lines.push(format!("to resume: {resume}"));
            (Some(at), lines)
        }
        Err(f) => failed(plan, f, journal, command_line, &resume),
    }
}

fn total_text(plan: &Plan) -> String {
    plan.total().map_or("a run until stopped".to_string(), |t| t.to_string())
}

fn failed(plan: &Plan, f: &Failure, journal: &Path, command_line: &str, resume: &str) -> (Option<Counts>, Vec<String>) {
    let g = f.sample();
    let mut lines = vec![format!("in sample {} of {}, {}", g + 1, total_text(plan), plan.describe(g))];
    let standing = journal::load(journal).ok().and_then(|l| journal::standing(journal, &l, plan).ok());
    let Some(st) = standing else {
        lines.push(format!(
            "the journal `{}` cannot be read back, so where the arm is, is not known: home it: {command_line} --home",
            journal.display()
        ));
        return (None, lines);
    };
    // What the player knew of the command in flight, else the journal's.
    let mut st = st;
    if let InFlight::Pending { motor, step } = f.in_flight() {
        st.pending = Some(Pending { sample: g, motor, step });
    }
    if st.coordinated {
        // A Mark IV's move under way when it stopped: its positions tell.
        let before = Standing::at(g).counts(plan);
        lines.push(format!(
            "the arm is at {}, on the straight line from there to {}, or at its end: the controller reads where (`PA`), and a resume reads it and finishes the sample",
            counts_text(&before),
            counts_text(&st.counts(plan))
        ));
        lines.push(format!("{}to continue: {resume}", stall_note(f)));
        return (None, lines);
    }
    if let Failure::Stall { motor, remaining, .. } = f {
        let at = st.counts(plan);
        let mut now = at;
        now[motor.index()] -= i64::from(plan.steps(g)[motor.index()].signum()) * i64::from(*remaining);
        lines.push(format!(
            "the arm is at {}: motor {motor} is {remaining} counts short of its target, {}",
            counts_text(&now),
            counts_text(&at)
        ));
        lines.push(format!("clear what blocks motor {motor}, then: {resume}"));
        return (None, lines);
    }
    match (f, st.pending) {
        // What the player knew but the journal could not record.
        (Failure::Journal { unrecorded: Some((m, s)), .. }, _) => {
            let ran = Standing { pending: Some(Pending { sample: g, motor: *m, step: *s }), ..st.clone() };
            lines.push(format!(
                "`{}` was executed as sent; the arm is at {} once the motors sent finish",
                command(*m, *s),
                counts_text(&ran.counts_with_pending(plan))
            ));
            lines.push(format!("to continue: {resume} --assume-sent"));
            (None, lines)
        }
        (Failure::NotExecuted { motor, step, .. }, Some(_)) => {
            lines.push(format!("the arm is at {}{}", counts_text(&st.counts(plan)), moving(&st)));
            lines.push(format!(
                "`{}` was not executed, but the journal could not record it: to continue, {resume} --assume-not-sent",
                command(*motor, *step)
            ));
            (None, lines)
        }
        (_, Some(p)) => {
            lines.push(format!("{}{}", where_if(plan, &st), moving(&st)));
            lines.push(ask_operator(command_line, p.motor, p.step));
            (None, lines)
        }
        (_, None) => {
            let at = st.counts(plan);
            lines.push(format!("the arm is at {}{}", counts_text(&at), moving(&st)));
            lines.push(format!("to continue: {resume}"));
            (st.moving().is_empty().then_some(at), lines)
        }
    }
}

fn stall_note(f: &Failure) -> String {
    match f {
        Failure::Stall { motor, .. } => format!("clear what blocks motor {motor}, then "),
        _ => String::new(),
    }
}

/// The two places the arm may be, with `st`'s pending command run or not,
/// as a sentence.
pub fn where_if(plan: &Plan, st: &Standing) -> String {
    let Some(p) = st.pending else { return format!("the arm is at {}", counts_text(&st.counts(plan))) };
    format!(
        "the arm is at {} if `{}` did not run, or at {} if it ran as sent",
        counts_text(&st.counts(plan)),
        command(p.motor, p.step),
        counts_text(&st.counts_with_pending(plan))
    )
}

fn moving(st: &Standing) -> &'static str {
    if st.moving().is_empty() { "" } else { ", once the motors sent finish the moves they were sent" }
}

/// Bytes that answered no question of the run that got them, each with
/// what it would say as a reply; with the command left unsettled, what it
/// would say of that one if it is its confirmation.
pub fn strays_text(protocol: &dyn rhino_drive::controller::Protocol, bytes: &[u8], pending: Option<Pending>) -> String {
    let each: Vec<String> = bytes
        .iter()
        .map(|&b| match (protocol.remaining(&[b]), pending) {
            (None, _) => format!("0x{b:02x} (no reply the controller makes: noise on the line)"),
            (Some(0), Some(p)) => format!(
                "0x{b:02x} (0 counts to go: if it is the reply to `{}`'s query, motor {} was at rest when asked, as if the command was lost)",
                command(p.motor, p.step),
                p.motor
            ),
            (Some(r), Some(p)) => format!(
                "0x{b:02x} ({r} counts to go: if it is the reply to `{}`'s query, motor {} was moving when asked, and the command reached the arm)",
                command(p.motor, p.step),
                p.motor
            ),
            (Some(r), None) => format!("0x{b:02x} (a motor's {r} counts to go)"),
        })
        .collect();
    each.join(", ")
}
