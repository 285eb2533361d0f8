//! Why playback stopped, and what it knows of the arm when it did. Every
//! message is here, beside its case; sample numbers are the run's.

use rhino_drive::{Motor, command};

/// What is known of the command in flight when playback stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InFlight {
    /// Nothing: no command was between its announcement and its verdict.
    None,
    /// This command may or may not have reached the arm.
    Pending { motor: Motor, step: i8 },
}

#[derive(Debug, thiserror::Error)]
pub enum Failure {
    #[error("motor {motor} stalled with {remaining} counts of its move to go: nothing more was sent")]
    Stall { motor: Motor, sample: u64, remaining: u8 },
    #[error("motor {motor} gave no valid reply to {queries} queries")]
    NoReply { motor: Motor, sample: u64, queries: u32, in_flight: InFlight },
    #[error("the line to the controller failed ({error})")]
    Line { sample: u64, error: String, in_flight: InFlight },
    #[error(
        "`{}` did not reach the controller: motor {motor} reported 0 remaining before it could have moved, so it executed nothing",
        command(*motor, *step)
    )]
    NotExecuted { motor: Motor, sample: u64, step: i8 },
    #[error(
        "motor {motor} reported {remaining} remaining right after `{}`, which does not settle what it executed: {}",
        command(*motor, *step), fits_text(*motor, *step, fits)
    )]
    Uncertain { motor: Motor, sample: u64, step: i8, remaining: u8, fits: Vec<u8> },
    #[error("motor {motor}: {what}")]
    Inconsistent { motor: Motor, sample: u64, what: String },
    #[error("the next sample would take motor {motor} to {counts} counts, outside its limits: not sent")]
    Limit { motor: Motor, sample: u64, counts: i64 },
    #[error("cannot write the journal ({error}){}", unrecorded.map_or(String::new(), |(m, s)| format!(
        ": it does not record that `{}` was executed as sent", command(m, s))))]
    Journal { sample: u64, error: String, in_flight: InFlight, unrecorded: Option<(Motor, i8)> },
}

fn fits_text(motor: Motor, step: i8, fits: &[u8]) -> String {
    if fits.is_empty() {
        return "no single fault on the line explains it".into();
    }
    let sign = if step < 0 { '-' } else { '+' };
    let each: Vec<String> =
        fits.iter().map(|&h| if h == 0 { "nothing".to_string() } else { format!("`{motor}{sign}{h}`") }).collect();
    format!("it may have executed {}", each.join(" or "))
}

impl Failure {
    pub fn sample(&self) -> u64 {
        match self {
            Failure::Stall { sample, .. }
            | Failure::NoReply { sample, .. }
            | Failure::Line { sample, .. }
            | Failure::NotExecuted { sample, .. }
            | Failure::Uncertain { sample, .. }
            | Failure::Inconsistent { sample, .. }
            | Failure::Limit { sample, .. }
            | Failure::Journal { sample, .. } => *sample,
        }
    }

    /// The command whose fate is not known, if any.
    pub fn in_flight(&self) -> InFlight {
        match self {
            Failure::NoReply { in_flight, .. }
            | Failure::Line { in_flight, .. }
            | Failure::Journal { in_flight, .. } => *in_flight,
            Failure::Uncertain { motor, step, .. } => InFlight::Pending { motor: *motor, step: *step },
            _ => InFlight::None,
        }
    }
}
