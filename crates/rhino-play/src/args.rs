//! The `rhino-play` command's arguments, in the library so that `rhino
//! man` can write this command's page from the same definition (and
//! `rhino-play --completions` its completions) without the compiler
//! linking the player's binary.

use std::path::PathBuf;

use clap::{CommandFactory, Parser};

#[derive(Parser)]
#[command(
    name = "rhino-play",
    version,
    about = "Play a compiled drive file (.rhd) on a RHINO Mark III or Mark IV controller"
)]
pub struct Args {
    /// The drive file, from `rhino compile`.
    pub file: Option<PathBuf>,
    /// The serial port of the controller (e.g. /dev/ttyUSB0).
    #[arg(long)]
    pub port: Option<String>,
    /// Override the file's baud rate.
    #[arg(long, value_parser = clap::value_parser!(u32).range(50..=4_000_000))]
    pub baud: Option<u32>,
    /// Start without asking.
    #[arg(long)]
    pub yes: bool,
    /// The journal (default: FILE.journal).
    #[arg(long)]
    pub journal: Option<PathBuf>,
    /// Continue an interrupted run from its journal.
    #[arg(long, conflicts_with_all = ["home", "go_to_start"])]
    pub resume: bool,
    /// On resume: the command the journal leaves unsettled did reach the arm.
    #[arg(long, requires = "resume", conflicts_with = "assume_not_sent")]
    pub assume_sent: bool,
    /// On resume: the command the journal leaves unsettled did not reach the arm.
    #[arg(long, requires = "resume")]
    pub assume_not_sent: bool,
    /// On resume, with --assume-sent or --assume-not-sent: the word stands despite a reply on record that answered no question (shown when it is missing).
    #[arg(long, requires = "resume")]
    pub despite_reply: bool,
    /// First move the arm from where it is to the file's start (a joint move within the limits).
    #[arg(long)]
    pub go_to_start: bool,
    /// First home the arm: drive motors C..F to their limit switches, then go to the file's start.
    #[arg(long, conflicts_with = "go_to_start")]
    pub home: bool,
    /// With --home: the arm's robot profile is now the file's, named by its SHA-256 (16 to 64 hex digits, as shown); needed when another profile was recorded for the arm.
    #[arg(long, value_name = "SHA256", requires = "home")]
    pub arm_profile: Option<String>,
    /// For a cycling program: passes through the cycle (default: until Ctrl-C).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=crate::plan::MAX_CYCLES))]
    pub cycles: Option<u64>,
    /// Milliseconds to wait for a reply before asking again (default: from the baud rate).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=60_000))]
    pub reply_timeout: Option<u64>,
    /// Milliseconds after which a reply can no longer come: late replies are waited out this long.
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(1..=600_000))]
    pub reply_limit: u64,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
    /// Log commands and verdicts (-v), and every query (-vv), to standard error.
    #[arg(long, short, action = clap::ArgAction::Count)]
    pub verbose: u8,
    /// Open no port: print the command stream and the estimated time.
    #[arg(long)]
    pub dry_run: bool,
    /// List serial ports and exit.
    #[arg(long)]
    pub list_ports: bool,
    /// Print the completion script for this shell and exit.
    #[arg(long, value_name = "SHELL")]
    pub completions: Option<clap_complete::Shell>,
}

/// The command as clap sees it: for its man page and completions.
pub fn command() -> clap::Command {
    Args::command()
}
