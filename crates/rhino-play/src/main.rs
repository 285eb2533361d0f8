//! `rhino-play`: streams a drive file to a Mark III controller. It uses
//! the drive-file reader and the player only: no parser, no kinematics.
//! A thin shell over [`rhino_play::shell::run`], which the monitor's ROBOT
//! calls too. Exit status: 0 completed, 1 refused or stopped by a fault,
//! 2 usage, 130 stopped by Ctrl-C.

use std::process::ExitCode;

use clap::Parser;
use rhino_play::Args;
use rhino_play::shell::{self, Console};

fn main() -> ExitCode {
    ExitCode::from(shell::run(&Args::parse(), Console::terminal()))
}
