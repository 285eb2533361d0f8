//! `rhino check`.

use std::process::ExitCode;

use rhino::pipeline::Stage;
use rhino::render;

use crate::Inputs;

pub fn run(inputs: &Inputs, emit: Option<Stage>) -> Result<ExitCode, ExitCode> {
    let outcome = super::run(inputs, emit, false)?;
    let stdout = match (&outcome.dump, &outcome.summary) {
        (Some(dump), _) => dump.clone(),
        (None, Some(summary)) => render::summary(&inputs.program_name().display().to_string(), summary),
        (None, None) => String::new(),
    };
    super::emit(&outcome, super::format(inputs.message_format), &stdout, emit.is_none());
    Ok(ExitCode::from(super::exit_code(&outcome)))
}
