//! `rhino trace`, and how every view gets its trace (or the page its
//! data): of a program (through the pipeline, errors and all) or of a
//! drive file.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use rhino::pipeline::Options;
use rhino::trace::{self, Trace, Window};
use rhino::viewer::Page;

use crate::Inputs;

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum TraceFormat {
    Json,
    Csv,
    JointTrajectory,
}

fn is_drive_file(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("rhd"))
}

/// The trace of `inputs.program` (a `.rhd` drive file or a program), with
/// the exit code its diagnostics give: 0 clean, 1 errors. `Err` when
/// nothing can be traced (an unreadable file: exit 2; errors before the
/// motion: exit 1), with the diagnostics already printed.
pub fn load(inputs: &Inputs) -> Result<(Trace, u8), ExitCode> {
    load_part(inputs, Window::ALL, None)
}

/// What a program or drive file is loaded as: its trace, or the
/// simulator's page of it (made with no sample kept).
pub(super) trait Loaded: Sized {
    const PAGE: bool;
    fn of_drive(name: &str, file: &rhino_drive::DriveFile, window: Window) -> Option<Self>;
    fn of_outcome(outcome: &mut rhino::pipeline::Outcome) -> Option<Self>;
}

impl Loaded for Trace {
    const PAGE: bool = false;
    fn of_drive(name: &str, file: &rhino_drive::DriveFile, window: Window) -> Option<Self> {
        Trace::from_drive_part(name, file, window)
    }
    fn of_outcome(outcome: &mut rhino::pipeline::Outcome) -> Option<Self> {
        outcome.trace.take()
    }
}

impl Loaded for Page {
    const PAGE: bool = true;
    fn of_drive(name: &str, file: &rhino_drive::DriveFile, window: Window) -> Option<Self> {
        Page::of_drive(name, file, window)
    }
    fn of_outcome(outcome: &mut rhino::pipeline::Outcome) -> Option<Self> {
        outcome.page.take()
    }
}

/// [`load`], of the samples `window` holds, refused (exit 2) when they
/// are more than `max`, or when the window starts past the end: each
/// counted before the trace is made.
pub(super) fn load_part<L: Loaded>(inputs: &Inputs, window: Window, max: Option<usize>) -> Result<(L, u8), ExitCode> {
    if is_drive_file(&inputs.program) {
        let bytes = super::read(&inputs.program, "drive file")?;
        let file = rhino_drive::read(&bytes).map_err(|e| {
            eprintln!("error: {} is refused: {e}", inputs.program.display());
            ExitCode::from(1)
        })?;
        drop(bytes);
        fits(inputs, window, max, trace::drive_samples(&file))?;
        let name = inputs.program.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned());
        let trace = L::of_drive(&name, &file, window).ok_or_else(|| {
            eprintln!("error: {}: its profile's coupling cannot be inverted", inputs.program.display());
            ExitCode::from(1)
        })?;
        return Ok((trace, 0));
    }
    let opts = Options {
        trace: true,
        trace_window: window,
        trace_max_samples: max,
        trace_page: L::PAGE,
        ..Options::default()
    };
    let mut outcome = super::run_with(inputs, opts)?;
    super::emit(&outcome, super::format(inputs.message_format), "", true);
    let code = super::exit_code(&outcome);
    if let Some(total) = outcome.trace_samples {
        fits(inputs, window, max, total)?;
    }
    match L::of_outcome(&mut outcome) {
        Some(t) => Ok((t, code)),
        None => {
            eprintln!(
                "error: {} has errors before its motion can be planned: there is nothing to trace yet",
                inputs.program_name().display()
            );
            Err(ExitCode::from(code.max(1)))
        }
    }
}

/// Refuses (exit 2) a window that starts past the trace's `total`
/// samples, or that holds more than `max` of them, with a diagnostic that
/// says how to make the page of a part.
fn fits(inputs: &Inputs, window: Window, max: Option<usize>, total: usize) -> Result<(), ExitCode> {
    use rhino::diag::input;
    let name = inputs.program_name().display().to_string();
    let last = total.saturating_sub(1);
    let refused = if window.from > last {
        Some(input::page_window_past(&name, window.from, last))
    } else if let Some(max) = max.filter(|max| window.len_of(total) > *max) {
        let part = (window != Window::ALL).then(|| (window.from, window.to.min(last), window.len_of(total)));
        Some(input::page_too_long(&name, part, total, max))
    } else {
        None
    };
    let Some(d) = refused else { return Ok(()) };
    let map = rhino::source::SourceMap::default();
    let _ = rhino::render::render(&mut std::io::stderr().lock(), &map, [&d], super::format(inputs.message_format));
    Err(ExitCode::from(2))
}

/// Writes `text` to `output` (atomically) or to standard output.
pub fn write(output: Option<&Path>, text: &str) -> Result<(), ExitCode> {
    match output {
        Some(path) => super::files::write(path, text.as_bytes()).map_err(|e| {
            eprintln!("error: cannot write `{}`: {e}", path.display());
            super::io_failure()
        }),
        None => {
            super::out(text);
            Ok(())
        }
    }
}

/// The most points `--executed` gives: beyond, a finer step than a
/// person reads (ask for a coarser one).
const MAX_EXECUTED_POINTS: f64 = 2e6;

pub fn run(
    inputs: &Inputs,
    format: TraceFormat,
    executed_ms: Option<f64>,
    output: Option<PathBuf>,
) -> Result<ExitCode, ExitCode> {
    if let Some(ms) = executed_ms.filter(|ms| !(ms.is_finite() && *ms >= 0.1)) {
        eprintln!("error: --executed {ms}: the step is in milliseconds, at least 0.1");
        return Err(ExitCode::from(2));
    }
    let (trace, code) = load(inputs)?;
    let executed = match executed_ms {
        Some(ms) => {
            let end = trace.samples.last().map_or(0.0, |s| s.t);
            if end / (ms / 1000.0) > MAX_EXECUTED_POINTS {
                eprintln!(
                    "error: --executed {ms}: the run's {end:.1} s would be more than {MAX_EXECUTED_POINTS} points; take a step of at least {:.1} ms",
                    (end * 1000.0 / MAX_EXECUTED_POINTS).max(0.1)
                );
                return Err(ExitCode::from(2));
            }
            let Some(points) = trace::executed(&trace, ms / 1000.0) else {
                eprintln!("error: the profile's coupling cannot be inverted: no executed path");
                return Err(ExitCode::from(1));
            };
            Some(points)
        }
        None => None,
    };
    let text = match (format, &executed) {
        (TraceFormat::Json, None) => serde_json::to_string_pretty(&trace).expect("a trace serializes") + "\n",
        (TraceFormat::Json, Some(points)) => {
            let mut value = serde_json::to_value(&trace).expect("a trace serializes");
            value["executed"] = serde_json::to_value(points).expect("points serialize");
            serde_json::to_string_pretty(&value).expect("a trace serializes") + "\n"
        }
        (TraceFormat::Csv, None) => trace::csv(&trace),
        (TraceFormat::Csv, Some(points)) => trace::executed_csv(&trace, points),
        (TraceFormat::JointTrajectory, points) => {
            let t = trace::joint_trajectory(&trace, points.as_deref());
            serde_json::to_string_pretty(&t).expect("a trajectory serializes") + "\n"
        }
    };
    write(output.as_deref(), &text)?;
    Ok(ExitCode::from(code))
}
