//! `rhino check`.

use std::process::ExitCode;

use rhino::pipeline::{Stage, Summary};

use crate::Inputs;

pub fn run(inputs: &Inputs, emit: Option<Stage>) -> Result<ExitCode, ExitCode> {
    let outcome = super::run(inputs, emit, false)?;
    let stdout = match (&outcome.dump, &outcome.summary) {
        (Some(dump), _) => dump.clone(),
        (None, Some(summary)) => summary_text(&inputs.program_name().display().to_string(), summary),
        (None, None) => String::new(),
    };
    super::emit(&outcome, super::format(inputs.message_format), &stdout, emit.is_none());
    Ok(ExitCode::from(super::exit_code(&outcome)))
}

/// `checked pins.rpl: 17 statements, 12 motions, 59 samples for xr2, 0 warnings`.
fn summary_text(program: &str, s: &Summary) -> String {
    let plural = |n: usize, what: &str| rhino_drive::counted(n as u64, what);
    let mut text = format!(
        "checked {program}: {}, {}, {} for {}, {}",
        plural(s.statements, "statement"),
        plural(s.motions, "motion"),
        plural(s.samples, "sample"),
        s.robot,
        plural(s.warnings, "warning"),
    );
    if let Some((line, stmt)) = &s.cycle_from {
        text.push_str(&format!("; cycles forever from line {line}: {stmt}"));
    }
    text.push('\n');
    text
}
