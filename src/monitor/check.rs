//! Checking what is in memory: the program's text and the world file's,
//! through `pipeline::run` (a `Files` that serves the world from memory
//! and anything else, a robot profile, from the disk). Each diagnostic is
//! rendered as `rhino check` renders it, and kept with the program line
//! it is about, so a line can be shown its own.

use std::path::{Path, PathBuf};

use crate::diag::{Code, Diagnostic};
use crate::pipeline::{Options, Outcome, Source};
use crate::render;
use crate::span::Span;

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
    pub code: &'static Code,
    pub message: String,
    /// As `rhino check` prints it; empty for one not shown (the check of
    /// an entered line renders that line's alone).
    pub rendered: String,
}

pub struct Checked {
    pub findings: Vec<Finding>,
    /// The last run: its summary, drive file and trace.
    pub outcome: Outcome,
    /// The lines whose findings depend on a line after them
    /// ([`Outcome::depends_on_later`]).
    pub later: Vec<u32>,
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
    d.is_error() && (d.code.is_in("E01") || d.code.is_in("E02"))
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
        let (text, rows) = self.program.text_without(&[], None);
        self.lines_checked += rows.len() as u64;
        let outcome = self.pipeline(text, drive, trace)?;
        let findings = self.findings(&outcome, &rows, &|_| true, None);
        let later = later_lines(&outcome, &rows);
        Ok(Checked { findings, outcome, later })
    }

    /// Every line checked in context: lines whose syntax or structure is
    /// broken are reported, then left out, so that every other MOVE is
    /// still checked for reach and limits.
    pub(crate) fn check_lines(&mut self) -> Result<Checked, Stop> {
        self.check_lines_of(None, None)
    }

    /// What the check says of line `n`, the line just entered, rendered
    /// for it alone. In a program where every statement runs once, in
    /// order (no REPEAT, AGAIN or JUMP), what is found at a line depends
    /// on the lines before it, so the program is checked up to line `n`:
    /// an edit costs the lines before it, not the whole program. But for
    /// one thing: a motion's fingers may touch the part the CLOSE after it
    /// takes, which without that CLOSE is a collision; so a line the check
    /// up to it finds an error at, with lines after it, is checked again
    /// with them.
    pub(crate) fn check_line(&mut self, n: u32) -> Result<Checked, Stop> {
        if !self.straight() {
            return self.check_lines_of(Some(n), None);
        }
        let checked = self.check_lines_of(Some(n), Some(n))?;
        let after = self.program.last_number().is_some_and(|last| last > n);
        if after && checked.on_line(n).any(|f| f.error) {
            return self.check_lines_of(Some(n), None);
        }
        Ok(checked)
    }

    /// How many program lines the checks have run through, all told: the
    /// work they did, which appending a line at a time keeps linear.
    pub fn lines_checked(&self) -> u64 {
        self.lines_checked
    }

    /// The lines up to `upto` (all of them with `None`) checked, the
    /// findings rendered for line `shown` alone if given.
    fn check_lines_of(&mut self, shown: Option<u32>, upto: Option<u32>) -> Result<Checked, Stop> {
        let mut skip: Vec<u32> = Vec::new();
        let mut kept: Vec<Finding> = Vec::new();
        // A line left out can uncover another (an AGAIN whose REPEAT went).
        for _ in 0..3 {
            let (text, rows) = self.program.text_without(&skip, upto);
            self.lines_checked += rows.len() as u64;
            let outcome = self.pipeline(text, false, false)?;
            let broken: Vec<u32> = outcome
                .diags
                .iter()
                .filter(|d| blocks_planning(d))
                .filter_map(|d| row_of(&outcome, d).and_then(|r| rows.get(r - 1).copied()))
                .collect();
            if broken.is_empty() {
                let mut findings = self.findings(&outcome, &rows, &|_| true, shown);
                kept.append(&mut findings);
                kept.sort_by_key(|f| f.line);
                let later = later_lines(&outcome, &rows);
                return Ok(Checked { findings: kept, outcome, later });
            }
            kept.extend(self.findings(&outcome, &rows, &|d| blocks_planning(d), shown));
            skip.extend(broken);
        }
        let (text, rows) = self.program.text_without(&skip, upto);
        self.lines_checked += rows.len() as u64;
        let outcome = self.pipeline(text, false, false)?;
        kept.extend(self.findings(&outcome, &rows, &|d| !blocks_planning(d), shown));
        kept.sort_by_key(|f| f.line);
        let later = later_lines(&outcome, &rows);
        Ok(Checked { findings: kept, outcome, later })
    }

    /// The diagnostics `keep` keeps, as findings; rendered only those on
    /// line `shown` when it is given (the rest are not shown).
    fn findings(
        &self,
        outcome: &Outcome,
        rows: &[u32],
        keep: &dyn Fn(&Diagnostic) -> bool,
        shown: Option<u32>,
    ) -> Vec<Finding> {
        let kept: Vec<(&Diagnostic, Option<u32>)> = outcome
            .diags
            .iter()
            .filter(|d| keep(d))
            .map(|d| (d, row_of(outcome, d).and_then(|r| rows.get(r - 1).copied())))
            .collect();
        let shown_here = |line: Option<u32>| shown.is_none_or(|n| line == Some(n));
        let to_render: Vec<&Diagnostic> = kept.iter().filter(|(_, l)| shown_here(*l)).map(|(d, _)| *d).collect();
        let mut rendered = render::render_each(&outcome.map, &to_render, self.config.format).into_iter();
        kept.into_iter()
            .map(|(d, line)| Finding {
                line,
                error: d.is_error(),
                code: d.code,
                message: d.message.clone(),
                rendered: if shown_here(line) { rendered.next().unwrap_or_default() } else { String::new() },
            })
            .collect()
    }
}

/// The 1-based row of the program's text a diagnostic points at.
fn row_of(outcome: &Outcome, d: &Diagnostic) -> Option<usize> {
    row_at(outcome, d.primary_span()?)
}

/// The 1-based row of the program's text at `span`.
fn row_at(outcome: &Outcome, span: Span) -> Option<usize> {
    let (program, _) = outcome.map.files().next()?;
    (span.file == program).then(|| outcome.map.line_col(span.file, span.start as usize).0)
}

/// The program lines of [`Outcome::depends_on_later`].
fn later_lines(outcome: &Outcome, rows: &[u32]) -> Vec<u32> {
    outcome.depends_on_later.iter().filter_map(|&s| row_at(outcome, s).and_then(|r| rows.get(r - 1).copied())).collect()
}
