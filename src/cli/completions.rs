//! `rhino completions SHELL`: the shell's completion script, from the
//! command's own definition (so it cannot fall behind a new subcommand).

use std::process::ExitCode;

use clap_complete::Shell;

pub fn run(shell: Shell, command: &mut clap::Command) -> Result<ExitCode, ExitCode> {
    let mut script = Vec::new();
    clap_complete::generate(shell, command, "rhino", &mut script);
    super::out(&String::from_utf8_lossy(&script));
    Ok(ExitCode::SUCCESS)
}
