//! The compiler's driver: the stages in order, from a program's text to a
//! drive file. Entry: [`run`]. It is handed the program and a way to read
//! the other files (the world file, a robot profile), so a program held in
//! memory (the monitor's, the simulator's, a test's) runs the same path as
//! one on disk. It returns what happened as types (a [`Status`], the
//! diagnostics, a [`Summary`]); exit codes and text are the caller's.
//!
//! A stage whose input had errors is not run: errors are collected within
//! a stage (every bad line, every bad frame), not cascaded across stages.
//! The one exception is the motion's checks where some MOVE's frame did
//! not resolve: those that do not depend on it still run
//! (`motion::check_unresolved`), as a compiler reports independent errors.

mod inputs;

pub use inputs::builtin_named;

use std::io;
use std::path::{Path, PathBuf};

use crate::diag::{Diagnostic, Severity, codes};
use crate::lower::{self, ir};
use crate::source::SourceMap;
use crate::span::{FileId, Span};
use crate::syntax::{ast, parse, token};
use crate::trace::{ProgramRun, Trace};
use crate::{cell, emit, kin, motion, resolve, world};
use rhino_drive::{self as drive, DriveFile};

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
    /// With [`Options::emit`]: the stage's output, if the run got there.
    pub dump: Option<String>,
    /// Without [`Options::emit`], when every stage ran without errors.
    pub summary: Option<Summary>,
    /// With [`Options::drive`], when every stage ran without errors.
    pub drive: Option<DriveFile>,
    /// With [`Options::encode`], when every stage ran without errors.
    pub encoded: Option<emit::Encoded>,
    /// With [`Options::trace`], when the run got as far as the motion
    /// (and the window is within the limit).
    pub trace: Option<Trace>,
    /// With [`Options::trace_page`], where [`Outcome::trace`] would be.
    pub page: Option<crate::viewer::Page>,
    /// With [`Options::trace`], when the run got as far as the motion: how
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

/// `dir/pins.rpl` → `dir/pins.EXT`: where a program's files sit.
pub fn beside(program: &Path, ext: &str) -> PathBuf {
    let stem = program.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    program.with_file_name(format!("{stem}.{ext}"))
}

/// Runs the stages on `program`, reading the files `opts` names (or that
/// are found beside the program) through `files`.
pub fn run(program: Source, files: &mut dyn Files, opts: &Options) -> Result<Outcome, ReadError> {
    let inputs = inputs::read(&program.path, files, opts)?;
    let mut run = Run {
        out: Outcome {
            map: SourceMap::new(),
            diags: Vec::new(),
            status: Status::Clean,
            dump: None,
            summary: None,
            drive: None,
            encoded: None,
            trace: None,
            page: None,
            trace_samples: None,
            depends_on_later: Vec::new(),
        },
        no_world: false,
    };
    let summary = run.stages(program, inputs, files, opts);
    let mut out = run.out;
    if opts.emit.is_none() && out.errors() == 0 {
        out.summary = summary;
    }
    if out.summary.is_none() {
        out.drive = None;
        out.encoded = None;
    }
    out.status = if run.no_world {
        Status::NoWorld
    } else if out.errors() > 0 {
        Status::Errors
    } else {
        Status::Clean
    };
    out.diags.sort_by_key(|d| d.primary_span().map(|s| (s.file, s.start)));
    Ok(out)
}

struct Run {
    out: Outcome,
    no_world: bool,
}

impl Run {
    fn errors(&self) -> bool {
        self.out.diags.iter().any(Diagnostic::is_error)
    }

    /// Adds a file to the run; `None` (with the diagnostic) if it is not UTF-8.
    fn add_source(&mut self, name: String, bytes: Vec<u8>) -> Option<FileId> {
        let (file, bad) = self.out.map.add(name, bytes);
        match bad {
            Some(d) => {
                self.out.diags.push(d);
                None
            }
            None => Some(file),
        }
    }

    /// Stops the run after `stage` when it is the one to print.
    fn emitted(&mut self, opts: &Options, stage: Stage, dump: impl FnOnce(&SourceMap) -> String) -> bool {
        let stop = opts.emit == Some(stage);
        if stop {
            self.out.dump = Some(dump(&self.out.map));
        }
        stop
    }

    /// The world file, loaded and checked: `None` when it has errors (or
    /// is missing for a program that moves), `Some(None)` when there is
    /// none and none is needed.
    fn world(&mut self, input: inputs::World, ast: &ast::Program) -> Option<Option<(world::World, PathBuf, [u8; 32])>> {
        match input {
            inputs::World::File { path, bytes } => {
                let sha = drive::sha256(&bytes);
                let wfile = self.add_source(path.display().to_string(), bytes)?;
                let (w, diags) = world::load(&self.out.map, wfile);
                self.out.diags.extend(diags.0);
                Some(Some((w?, path, sha)))
            }
            inputs::World::Missing { looked } => {
                if let Some(first) =
                    ast.stmts.iter().find(|s| matches!(s.kind, ast::StmtKind::Move(_) | ast::StmtKind::Moves(_)))
                {
                    let (why, help) = match looked {
                        Some(path) => (
                            format!("looked for `{}`", path.display()),
                            format!("create `{}`, or name a world file with `--world FILE`", path.display()),
                        ),
                        None => (
                            "it is not read from a file, so none is beside it".to_string(),
                            "name a world file with `--world FILE`".to_string(),
                        ),
                    };
                    self.out.diags.push(
                        Diagnostic::error(
                            codes::NO_WORLD,
                            format!("this program moves the arm, but it has no world file: {why}"),
                        )
                        .with_label(first.span, "the first MOVE, whose frames need a world file")
                        .with_help(help),
                    );
                    self.no_world = true;
                    return None;
                }
                Some(None)
            }
        }
    }

    /// The stages in order; the summary when all of them ran.
    fn stages(
        &mut self,
        program: Source,
        inputs: inputs::Inputs,
        files: &mut dyn Files,
        opts: &Options,
    ) -> Option<Summary> {
        let program_name = program.path.display().to_string();
        // Hashed now for the drive file's header, rather than kept as a copy.
        let program_sha256 = drive::sha256(&program.bytes);
        let file = self.add_source(program_name.clone(), program.bytes)?;
        let text = self.out.map.get(file).text.clone();
        let tokens = token::lex(file, &text);
        if self.emitted(opts, Stage::Tokens, |_| token::dump(&tokens, &text)) {
            return None;
        }
        let (ast, diags) = parse::parse(file, &tokens);
        self.out.diags.extend(diags.0);
        if self.emitted(opts, Stage::Ast, |_| ast::dump(&ast)) {
            return None;
        }
        if self.errors() {
            // Every problem in one run: the world file is checked still,
            // and the frames of every statement that parsed.
            if let Some(Some((world, _, _))) = self.world(inputs.world, &ast) {
                let poses = ir::Ir { ops: Vec::new(), poses: lower::poses(&ast), end: ir::End::FellOff };
                self.out.diags.extend(resolve::resolve(&poses, &world).1.0);
            }
            return None;
        }
        let (ir, diags) = lower::lower(&ast, opts.max_ops);
        self.out.diags.extend(diags.0);
        let ir = ir?;
        if self.emitted(opts, Stage::Ir, |map| ir::dump(&ir, map)) {
            return None;
        }
        let (world, world_sha256) = match self.world(inputs.world, &ast)? {
            Some((w, path, sha)) => (Some((w, path)), Some(sha)),
            None => (None, None),
        };
        if self.emitted(opts, Stage::World, |_| world.as_ref().map(|(w, _)| world::dump(w)).unwrap_or_default()) {
            return None;
        }
        let targets = match &world {
            Some((world, _)) => {
                let (each, diags) = resolve::resolve_each(&ir, world);
                self.out.diags.extend(diags.0);
                each
            }
            None => Vec::new(),
        };
        let profile =
            self.profile(inputs.robot, world.as_ref().map(|(w, p)| (w, p.as_path())), files, opts.allow_robot_path)?;
        let arm = kin::Arm::new(&profile);
        if targets.iter().any(Option::is_none) {
            // What does not depend on the poses that failed is still checked.
            self.out.diags.extend(motion::check_unresolved(&ir, &targets, &profile, &arm).0);
            return None;
        }
        let targets: Vec<resolve::Target> = targets.into_iter().flatten().collect();
        let (motion, diags) = motion::plan(&ir, &targets, &profile, &arm);
        let mut unplayable = diags.has_errors();
        self.out.diags.extend(diags.0);
        // The cell is checked along a motion that was planned whole; the
        // samples' bits are worked out only for a drive file.
        let mut cell_run = match &world {
            Some((w, _)) if !unplayable => {
                // A trace is timed as the drive file will be played: with its bits.
                let check = if opts.drive || opts.encode || opts.trace { cell::check_for_drive } else { cell::check };
                let (run, diags) = check(&ir, &motion, w, &profile, &arm);
                self.out.depends_on_later = run.approaches.iter().map(|&i| ir.ops[i].span).collect();
                unplayable |= diags.has_errors();
                self.out.diags.extend(diags.0);
                Some(run)
            }
            _ => None,
        };
        if opts.trace {
            let run = ProgramRun {
                map: &self.out.map,
                program: file,
                ir: &ir,
                targets: &targets,
                world: world.as_ref().map(|(w, _)| w),
                profile: &profile,
                arm: &arm,
                motion: &motion,
                cell: cell_run.as_ref(),
                diags: &self.out.diags,
            };
            let total = run.samples();
            self.out.trace_samples = Some(total);
            let window = opts.trace_window;
            let fits = opts.trace_max_samples.is_none_or(|max| window.len_of(total) <= max);
            if window.from < total && fits {
                if opts.trace_page {
                    self.out.page = Some(crate::viewer::Page::of_motion(&run, window));
                } else {
                    self.out.trace = Some(Trace::from_motion(&run, window));
                }
            }
        }
        if unplayable {
            return None;
        }
        if self.emitted(opts, Stage::Motion, |map| motion::dump::dump(&motion, &ir, &arm, &profile, map)) {
            return None;
        }
        let src = emit::Sources { program_name: &program_name, program_sha256, world_sha256 };
        // No bit without a cell checked: nothing says a box is clear.
        let bits = cell_run.as_mut().and_then(|r| r.ahead.take());
        let ahead = || bits.clone().unwrap_or_else(|| drive::Ahead::none(motion.samples() as u64));
        if opts.drive {
            self.out.drive = Some(emit::build(&src, &ir, &targets, &motion, &profile, &self.out.map, ahead()));
        }
        if opts.encode {
            self.out.encoded = Some(emit::encode(&src, &ir, &targets, &motion, &profile, &self.out.map, ahead()));
        }
        Some(Summary {
            statements: ast.stmts.len(),
            motions: ir.motions(),
            samples: motion.samples(),
            robot: profile.name().to_string(),
            warnings: self.out.diags.iter().filter(|d| d.severity == Severity::Warning).count(),
            // From the motion, not the IR: a cycle that moves nothing
            // after its first pass does not cycle in the drive file.
            cycle_from: match ir.end {
                ir::End::Cycle { to, .. } if motion.cycle_from.is_some() => ir.ops.get(to).map(|op| {
                    let map = &self.out.map;
                    (map.line_col(op.span.file, op.span.start as usize).0 as u32, map.slice(op.span).to_string())
                }),
                _ => None,
            },
            moved: match (&cell_run, &world) {
                (Some(run), Some((w, _))) => ends(run, w),
                _ => Vec::new(),
            },
        })
    }
}

/// Where each moved object ends, and the place frame nearest it.
fn ends(run: &cell::CellRun, world: &world::World) -> Vec<ObjectEnd> {
    run.moved()
        .map(|(i, pose)| {
            let at = pose.translation.vector;
            let nearest = world
                .frames
                .iter()
                .filter(|f| !f.offset)
                .min_by(|a, b| {
                    let d = |f: &world::Frame| (f.transform.translation.vector - at).norm();
                    d(a).total_cmp(&d(b))
                })
                .map(|f| {
                    let off = f.transform.inverse() * nalgebra::Point3::from(at);
                    (f.name.clone(), [off.x, off.y, off.z])
                });
            ObjectEnd { name: world.objects[i].name.clone(), pose: *pose, nearest }
        })
        .collect()
}
