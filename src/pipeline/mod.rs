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

mod asked;
mod given;
mod inputs;

pub use asked::{Files, Options, Source, Stage};
pub use given::{ObjectEnd, Outcome, ReadError, Status, Summary};
pub use inputs::builtin_named;

use std::path::{Path, PathBuf};

use crate::diag::{Diagnostic, Severity};
use crate::lower::{self, ir};
use crate::source::SourceMap;
use crate::span::FileId;
use crate::syntax::{ast, parse, token};
use crate::trace::{ProgramRun, Trace};
use crate::{cell, emit, kin, motion, resolve, world};
use rhino_drive::{self as drive};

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
                    self.out.diags.push(crate::diag::input::no_world(looked.as_deref(), first.span));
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
