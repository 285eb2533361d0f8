//! `rhino sim FILE` on a terminal: the full-screen simulator.

use std::process::ExitCode;

use crate::Inputs;

pub fn run(inputs: &Inputs) -> Result<ExitCode, ExitCode> {
    let _ = inputs;
    eprintln!("error: the terminal view is not built yet: use --html OUT.html");
    Err(ExitCode::from(2))
}
