//! `rhino check`.

use std::process::ExitCode;

use rhino::check::{self, Emit};

use crate::Inputs;

pub fn run(inputs: &Inputs, emit: Option<Emit>) -> Result<ExitCode, ExitCode> {
    let (bytes, world, mut opts) = super::load(inputs)?;
    opts.emit = emit;
    let outcome = check::check(&inputs.program.display().to_string(), bytes, world, &opts);
    super::emit(&outcome, super::format(inputs.message_format), &outcome.stdout, emit.is_none());
    Ok(ExitCode::from(outcome.exit_code() as u8))
}
