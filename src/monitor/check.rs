//! Checking what is in memory: the program's text and the world file's,
//! through `pipeline::run` (a `Files` that serves the world from memory
//! and anything else, a robot profile, from the disk). Each diagnostic is
//! rendered as `rhino check` renders it, and kept with the program line
//! it is about, so a line can be shown its own.

use std::path::{Path, PathBuf};

use crate::diag::Diagnostic;
use crate::pipeline::{Options, Outcome, Source};
use crate::render;

use super::{Job, Monitor};

/// Why a check gave no answer.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Stop {
    /// Ctrl-C: the check was abandoned.
    Cancelled,
    /// A file it needed could not be read.
    Failed(String),
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stop::Cancelled => write!(f, "the check was stopped (Ctrl-C)"),
            Stop::Failed(why) => write!(f, "{why}"),
        }
    }
}

/// One diagnostic of a check.
#[derive(Clone, Debug)]
pub struct Finding {
    /// The program line it points at; `None` for the world file's.
    pub line: Option<u32>,
    pub error: bool,
    pub code: &'static str,
    pub message: String,
    /// As `rhino check` prints it.
    pub rendered: String,
}

pub struct Checked {
    pub findings: Vec<Finding>,
    /// The last run: its summary, drive file and trace.
    pub outcome: Outcome,
}

impl Checked {
    pub fn errors(&self) -> usize {
        self.findings.iter().filter(|f| f.error).count()
    }

    pub fn on_line(&self, n: u32) -> impl Iterator<Item = &Finding> {
        self.findings.iter().filter(move |f| f.line == Some(n))
    }
}

/// Diagnostics that stop the stages after the syntax: a line with one is
/// left out when the rest is checked for reach and limits.
fn blocks_planning(d: &Diagnostic) -> bool {
    d.is_error() && (d.code.starts_with("E01") || d.code.starts_with("E02"))
}

impl Monitor {
    /// `name.rpl`, or `untitled.rpl` for a program not named yet.
    pub fn program_path(&self) -> PathBuf {
        super::with_ext(self.name.as_deref().unwrap_or(Path::new("untitled")), "rpl")
    }

    /// One pipeline run on `text` and the world in memory, through the
    /// runner.
    pub(crate) fn pipeline(&mut self, text: String, drive: bool, trace: bool) -> Result<Outcome, Stop> {
        let opts = Options {
            world: Some(self.world.path.clone()),
            robot: self.config.robot.clone(),
            drive,
            trace,
            max_ops: self.config.max_ops,
            allow_robot_path: self.config.allow_robot_path,
            ..Options::default()
        };
        let program = Source { path: self.program_path(), bytes: text.into_bytes() };
        let world_path = self.world.path.clone();
        let world_text = self.world.text().into_bytes();
        let mut disk = self.disk_reader();
        let files = move |path: &Path| {
            if path == world_path { Ok(world_text.clone()) } else { disk(path) }
        };
        let job = Job { program, files: Box::new(files), opts };
        match self.runner.run(job) {
            Some(Ok(outcome)) => Ok(outcome),
            Some(Err(e)) => Err(Stop::Failed(e)),
            None => Err(Stop::Cancelled),
        }
    }

    /// Every diagnostic, as `rhino check` gives them (`CHECK`, `COMPILE`).
    pub(crate) fn check_whole(&mut self, drive: bool, trace: bool) -> Result<Checked, Stop> {
        let (text, rows) = self.program.text_without(&[]);
        let outcome = self.pipeline(text, drive, trace)?;
        let findings = self.findings(&outcome, &rows, &|_| true);
        Ok(Checked { findings, outcome })
    }

    /// Every line checked in context: lines whose syntax or structure is
    /// broken are reported, then left out, so that every other MOVE is
    /// still checked for reach and limits.
    pub(crate) fn check_lines(&mut self) -> Result<Checked, Stop> {
        let mut skip: Vec<u32> = Vec::new();
        let mut kept: Vec<Finding> = Vec::new();
        // A line left out can uncover another (an AGAIN whose REPEAT went).
        for _ in 0..3 {
            let (text, rows) = self.program.text_without(&skip);
            let outcome = self.pipeline(text, false, false)?;
            let broken: Vec<u32> = outcome
                .diags
                .iter()
                .filter(|d| blocks_planning(d))
                .filter_map(|d| row_of(&outcome, d).and_then(|r| rows.get(r - 1).copied()))
                .collect();
            if broken.is_empty() {
                let mut findings = self.findings(&outcome, &rows, &|_| true);
                kept.append(&mut findings);
                kept.sort_by_key(|f| f.line);
                return Ok(Checked { findings: kept, outcome });
            }
            kept.extend(self.findings(&outcome, &rows, &|d| blocks_planning(d)));
            skip.extend(broken);
        }
        let (text, rows) = self.program.text_without(&skip);
        let outcome = self.pipeline(text, false, false)?;
        kept.extend(self.findings(&outcome, &rows, &|d| !blocks_planning(d)));
        kept.sort_by_key(|f| f.line);
        Ok(Checked { findings: kept, outcome })
    }

    fn findings(&self, outcome: &Outcome, rows: &[u32], keep: &dyn Fn(&Diagnostic) -> bool) -> Vec<Finding> {
        outcome
            .diags
            .iter()
            .filter(|d| keep(d))
            .map(|d| {
                let mut out = Vec::new();
                // Rendering into memory cannot fail.
                let _ = render::render(&mut out, &outcome.map, std::slice::from_ref(d), self.config.format);
                Finding {
                    line: row_of(outcome, d).and_then(|r| rows.get(r - 1).copied()),
                    error: d.is_error(),
                    code: d.code,
                    message: d.message.clone(),
                    rendered: String::from_utf8_lossy(&out).into_owned(),
                }
            })
            .collect()
    }
}

/// The 1-based row of the program's text a diagnostic points at.
fn row_of(outcome: &Outcome, d: &Diagnostic) -> Option<usize> {
    let span = d.primary_span()?;
    let (program, _) = outcome.map.files().next()?;
    (span.file == program).then(|| outcome.map.line_col(span.file, span.start as usize).0)
}
