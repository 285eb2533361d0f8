//! `rhino compile`: every check, then the drive file, written atomically.

use std::path::PathBuf;
use std::process::ExitCode;

use rhino::pipeline::{Options, beside};
use rhino_drive as drive;

use crate::Inputs;

pub fn run(inputs: &Inputs, output: Option<PathBuf>) -> Result<ExitCode, ExitCode> {
    let outcome = super::run_with(inputs, Options { encode: true, ..Options::default() })?;
    let format = super::format(inputs.message_format);
    let Some(file) = &outcome.encoded else {
        super::emit(&outcome, format, "", true);
        // Whatever stopped the drive file, it is not a success.
        return Ok(ExitCode::from(super::exit_code(&outcome).max(1)));
    };
    let out = match output {
        Some(out) => out,
        None if inputs.is_stdin() => {
            super::emit(&outcome, format, "", true);
            eprintln!(
                "error: a program from standard input has no folder to write its drive file beside: name it with -o FILE"
            );
            return Err(super::io_failure());
        }
        None => beside(&inputs.program, "rhd"),
    };
    // Encoded straight into the file: never whole in memory.
    if let Err(e) = super::files::write_with(&out, |f| file.write_to(f).map(drop)) {
        super::emit(&outcome, format, "", true);
        eprintln!("error: cannot write the drive file `{}`: {e}", out.display());
        return Err(super::io_failure());
    }
    let h = file.header();
    let summary = format!(
        "compiled {} -> {}: {}, {}, estimated run time {}{}\n",
        inputs.program_name().display(),
        out.display(),
        drive::counted(h.segment_count, "segment"),
        drive::counted(h.sample_count, "sample"),
        drive::duration_text(file.estimate_seconds()),
        file.cycle_text().map_or(String::new(), |c| format!(" a pass, cycling from {c}")),
    ) + &lines_text(&file.line_cost())
        + &outcome.summary.as_ref().map(rhino::render::moved).unwrap_or_default();
    // Written to standard output (`-o /dev/stdout`): the summary must not
    // run into the file's bytes.
    if super::files::is_stdout(&out) {
        // Diagnostics to standard error too, even as JSON.
        super::emit(&outcome, format, "", false);
        eprint!("{summary}");
    } else {
        super::emit(&outcome, format, &summary, true);
    }
    Ok(ExitCode::SUCCESS)
}

/// What the program's lines cost, if it has any: `  3 MOVES lines: 34
/// samples, 5.20 s; 8 samples, 2.10 s with no line to hold`.
fn lines_text(cost: &drive::lines::LineCost) -> String {
    if cost.lines == 0 {
        return String::new();
    }
    format!("  {} {}: {}\n", cost.lines, if cost.lines == 1 { "MOVES line" } else { "MOVES lines" }, cost.text())
}
