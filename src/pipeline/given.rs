//! What a run gives: its status, diagnostics and summary, and whatever
//! it was asked to make (a dump, a drive file, a trace, a page).

use std::io;
use std::path::PathBuf;

use crate::diag::Diagnostic;
use crate::emit;
use crate::source::SourceMap;
use crate::span::Span;
use crate::trace::Trace;
use rhino_drive::DriveFile;

/// A file the run was told to use, or found, that could not be read:
/// nothing was checked.
#[derive(Debug, thiserror::Error)]
#[error("cannot read the {what} `{}`: {error}", path.display())]
pub struct ReadError {
    /// `world file` or `robot profile`.
    pub what: &'static str,
    pub path: PathBuf,
    #[source]
    pub error: io::Error,
}

/// What the diagnostics add up to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// No errors (there may be warnings).
    Clean,
    /// Errors in the program, the world file or the profile.
    Errors,
    /// The program moves the arm but has no world file (E0002): the input
    /// is missing rather than wrong.
    NoWorld,
}

/// What a run that passed every stage checked.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    pub statements: usize,
    /// MOVEs executed.
    pub motions: usize,
    pub samples: usize,
    /// The robot profile's name.
    pub robot: String,
    pub warnings: usize,
    /// For a program that cycles forever: the statement the cycle repeats
    /// from, as its line and text.
    pub cycle_from: Option<(u32, String)>,
    /// The work cell's objects the program moved, where they end.
    pub moved: Vec<ObjectEnd>,
}

/// Where a moved object ends: its pose, and the nearest place frame of the
/// world file with the object's offset from it in that frame's axes.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectEnd {
    pub name: String,
    pub pose: nalgebra::Isometry3<f64>,
    pub nearest: Option<(String, [f64; 3])>,
}

pub struct Outcome {
    /// Every file the run read, for rendering the diagnostics.
    pub map: SourceMap,
    /// In position order, program before world: the order a reader fixes them.
    pub diags: Vec<Diagnostic>,
    pub status: Status,
    /// With [`super::Options::emit`]: the stage's output, if the run got there.
    pub dump: Option<String>,
    /// Without [`super::Options::emit`], when every stage ran without errors.
    pub summary: Option<Summary>,
    /// With [`super::Options::drive`], when every stage ran without errors.
    pub drive: Option<DriveFile>,
    /// With [`super::Options::encode`], when every stage ran without errors.
    pub encoded: Option<emit::Encoded>,
    /// With [`super::Options::trace`], when the run got as far as the motion
    /// (and the window is within the limit).
    pub trace: Option<Trace>,
    /// With [`super::Options::trace_page`], where [`Outcome::trace`] would be.
    pub page: Option<crate::viewer::Page>,
    /// With [`super::Options::trace`], when the run got as far as the motion: how
    /// many samples the whole trace has (counted before it is made).
    pub trace_samples: Option<usize>,
    /// The statements whose findings depend on one after them: a motion
    /// whose fingers touch the part the CLOSE after it takes (its last
    /// approach, allowed for that CLOSE alone). Elsewhere what is found at
    /// a statement of a program that runs straight through (no loop, no
    /// jump) is what the program ending with it would give.
    pub depends_on_later: Vec<Span>,
}

impl Outcome {
    pub fn errors(&self) -> usize {
        self.diags.iter().filter(|d| d.is_error()).count()
    }
}
