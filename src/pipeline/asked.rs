//! What a run is asked: the program, where its other files come from,
//! and the options (which stage to stop after, what to make).

use std::io;
use std::path::{Path, PathBuf};

use crate::lower;

/// Where the run's other files come from: the disk for the command line,
/// memory for the monitor, the simulator and tests. Any
/// `FnMut(&Path) -> io::Result<Vec<u8>>` is one.
pub trait Files {
    fn read(&mut self, path: &Path) -> io::Result<Vec<u8>>;
}

impl<F: FnMut(&Path) -> io::Result<Vec<u8>>> Files for F {
    fn read(&mut self, path: &Path) -> io::Result<Vec<u8>> {
        self(path)
    }
}

/// The program to run: its bytes, and the path it goes by, which names it
/// in diagnostics and beside which its world file is looked for.
pub struct Source {
    pub path: PathBuf,
    pub bytes: Vec<u8>,
}

/// A stage whose output can be printed, after which the run stops.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    Tokens,
    Ast,
    Ir,
    World,
    Motion,
}

impl Stage {
    pub const ALL: [Stage; 5] = [Stage::Tokens, Stage::Ast, Stage::Ir, Stage::World, Stage::Motion];

    /// As `--emit` names it.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Tokens => "tokens",
            Stage::Ast => "ast",
            Stage::Ir => "ir",
            Stage::World => "world",
            Stage::Motion => "motion",
        }
    }

    pub fn from_name(name: &str) -> Option<Stage> {
        Stage::ALL.into_iter().find(|s| s.name() == name)
    }
}

#[derive(Clone, Debug)]
pub struct Options {
    pub max_ops: usize,
    /// Stop after this stage, with its output in [`Outcome::dump`].
    pub emit: Option<Stage>,
    /// The world file; else `PROGRAM.world.toml` beside the program, if
    /// there is one.
    pub world: Option<PathBuf>,
    /// A robot profile file, or a built-in profile's name (`xr2`); else
    /// the one the world file names; else the built-in XR-2.
    pub robot: Option<PathBuf>,
    /// Build the drive file when every check passes.
    pub drive: bool,
    /// Encode the drive file when every check passes, for writing (what
    /// `rhino compile` writes): [`Outcome::encoded`], which holds each
    /// distinct segment once however long the file.
    pub encode: bool,
    /// Build the trace of the motion, errors and all, when the run gets
    /// as far as planning it.
    pub trace: bool,
    /// Which of the trace's samples to keep (a part of a long motion).
    pub trace_window: crate::trace::Window,
    /// Build no trace that would keep more samples than this, or none
    /// when the window starts past the end ([`Outcome::trace_samples`]
    /// says how many the whole trace has, to say why).
    pub trace_max_samples: Option<usize>,
    /// With [`Options::trace`]: make the simulator's page of the trace
    /// ([`Outcome::page`]) as it is made, keeping no sample, rather than
    /// the trace.
    pub trace_page: bool,
    /// Let the world file's `robot` name a profile outside the world
    /// file's folder (an absolute path, or one through `..`).
    pub allow_robot_path: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            max_ops: lower::DEFAULT_MAX_OPS,
            emit: None,
            world: None,
            robot: None,
            drive: false,
            encode: false,
            trace: false,
            trace_window: crate::trace::Window::ALL,
            trace_max_samples: None,
            trace_page: false,
            allow_robot_path: false,
        }
    }
}
