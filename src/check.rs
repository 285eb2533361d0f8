//! The driver of `rhino check`: runs the stages in order on bytes already
//! read, collecting diagnostics, and stops before a stage whose input had
//! errors. No file system here, so every path through it can be tested.

use crate::diag::{Diagnostic, Severity, codes};
use crate::lower::{self, ir};
use crate::source::SourceMap;
use crate::syntax::{ast, parse, token};
use crate::{emit, kin, motion, resolve, robot, world};
use rhino_drive as drive;

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Emit {
    Tokens,
    Ast,
    Ir,
    World,
    Motion,
}

#[derive(Clone, Debug)]
pub struct Options {
    pub max_ops: usize,
    /// Print this stage's output and stop after it.
    pub emit: Option<Emit>,
    /// A robot profile file given on the command line; else the world
    /// file's `robot` names a built-in one; else the XR-2's.
    pub robot: Option<(String, Vec<u8>)>,
    /// Build the drive file when every check passes.
    pub drive: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options { max_ops: lower::DEFAULT_MAX_OPS, emit: None, robot: None, drive: false }
    }
}

pub enum WorldInput {
    File {
        name: String,
        bytes: Vec<u8>,
    },
    /// No world file was found; `looked` says where.
    Missing {
        looked: String,
    },
}

pub struct Outcome {
    pub map: SourceMap,
    pub diags: Vec<Diagnostic>,
    /// What goes to standard output: the emitted stage or the summary.
    pub stdout: String,
    /// With [`Options::drive`], and no errors: the drive file.
    pub drive: Option<drive::DriveFile>,
}

impl Outcome {
    pub fn errors(&self) -> usize {
        self.diags.iter().filter(|d| d.is_error()).count()
    }

    /// 0 clean, 1 errors in the user's files, 2 a file that is missing.
    pub fn exit_code(&self) -> i32 {
        if self.diags.iter().any(|d| d.code == codes::NO_WORLD) {
            2
        } else if self.errors() > 0 {
            1
        } else {
            0
        }
    }
}

pub fn check(program_name: &str, program: Vec<u8>, world: WorldInput, opts: &Options) -> Outcome {
    let mut out = Outcome { map: SourceMap::new(), diags: Vec::new(), stdout: String::new(), drive: None };
    let parsed = front(program_name, program, world, opts, &mut out);
    if let Some(summary) = parsed.filter(|_| opts.emit.is_none() && out.errors() == 0) {
        out.stdout = summary;
    } else {
        out.drive = None;
    }
    // Position order, program before world: the order a reader fixes them.
    out.diags.sort_by_key(|d| d.primary_span().map(|s| (s.file, s.start)));
    out
}

/// Runs the stages; returns the summary line when all of them ran.
fn front(program_name: &str, bytes: Vec<u8>, world: WorldInput, opts: &Options, out: &mut Outcome) -> Option<String> {
    // Hashed now for the drive file's header, rather than kept as a copy.
    let program_sha256 = drive::sha256(&bytes);
    let file = add_source(out, program_name.to_string(), bytes)?;
    let text = out.map.get(file).text.clone();
    let tokens = token::lex(file, &text);
    if opts.emit == Some(Emit::Tokens) {
        out.stdout = token::dump(&tokens, &text);
        return None;
    }
    let (program, diags) = parse::parse(file, &tokens);
    out.diags.extend(diags.0);
    if opts.emit == Some(Emit::Ast) {
        out.stdout = ast::dump(&program);
        return None;
    }
    if out.errors() > 0 {
        return None;
    }
    let (ir, diags) = lower::lower(&program, opts.max_ops);
    out.diags.extend(diags.0);
    let ir = ir?;
    if opts.emit == Some(Emit::Ir) {
        out.stdout = ir::dump(&ir, &out.map);
        return None;
    }
    let mut world_sha256 = None;
    let world = match world {
        WorldInput::File { name, bytes } => {
            world_sha256 = Some(drive::sha256(&bytes));
            let wfile = add_source(out, name, bytes)?;
            let (w, diags) = world::load(&out.map, wfile);
            out.diags.extend(diags.0);
            Some(w?)
        }
        WorldInput::Missing { looked } => {
            if let Some(first) = program.stmts.iter().find(|s| matches!(s.kind, ast::StmtKind::Move(_))) {
                out.diags.push(
                    Diagnostic::error(
                        codes::NO_WORLD,
                        format!("this program moves the arm, but it has no world file: looked for `{looked}`"),
                    )
                    .with_label(first.span, "the first MOVE, whose frames need a world file")
                    .with_help(format!("create `{looked}`, or name a world file with `--world FILE`")),
                );
                return None;
            }
            None
        }
    };
    if opts.emit == Some(Emit::World) {
        out.stdout = world.as_ref().map(world::dump).unwrap_or_default();
        return None;
    }
    let targets = match &world {
        Some(world) => {
            let (targets, diags) = resolve::resolve(&ir, world);
            out.diags.extend(diags.0);
            targets?
        }
        None => Vec::new(),
    };
    let profile = load_profile(opts, world.as_ref(), out)?;
    let arm = kin::Arm::new(&profile);
    let (motion, diags) = motion::plan(&ir, &targets, &profile, &arm);
    out.diags.extend(diags.0);
    let motion = motion?;
    if opts.emit == Some(Emit::Motion) {
        out.stdout = motion::dump::dump(&motion, &ir, &arm, &profile, &out.map);
        return None;
    }
    if opts.drive {
        let src = emit::Sources { program_name, program_sha256, world_sha256 };
        out.drive = Some(emit::build(&src, &ir, &targets, &motion, &profile, &out.map));
    }
    let warnings = out.diags.iter().filter(|d| d.severity == Severity::Warning).count();
    let plural = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    let mut summary = format!(
        "checked {program_name}: {}, {}, {} for {}, {}",
        plural(program.stmts.len(), "statement"),
        plural(ir.motions(), "motion"),
        plural(motion.samples(), "sample"),
        profile.name(),
        plural(warnings, "warning"),
    );
    if let ir::End::Cycle { to, .. } = ir.end {
        summary.push_str(&format!("; cycles forever from op {to}"));
    }
    summary.push('\n');
    Some(summary)
}

/// Adds a file to the run; `None` (with the diagnostic) if it is not UTF-8.
fn add_source(out: &mut Outcome, name: String, bytes: Vec<u8>) -> Option<crate::span::FileId> {
    let (file, bad) = out.map.add(name, bytes);
    match bad {
        Some(d) => {
            out.diags.push(d);
            None
        }
        None => Some(file),
    }
}

/// The profile in force: `--robot FILE`, else the world's `robot`, else
/// the built-in XR-2. `None` (with diagnostics) when it is not valid.
fn load_profile(opts: &Options, world: Option<&world::World>, out: &mut Outcome) -> Option<robot::Profile> {
    let wanted = world.and_then(|w| w.robot.clone());
    let (name, bytes) = match (&opts.robot, &wanted) {
        (Some((name, bytes)), _) => (name.clone(), bytes.clone()),
        (None, Some((key, span))) => match robot::builtin(key) {
            Some(text) => (format!("<built-in {key}>"), text.as_bytes().to_vec()),
            // A profile file, relative to the world file that names it.
            None if key.ends_with(".toml") => {
                let world_name = &out.map.get(world.expect("a robot key comes from a world").file).name;
                let path = std::path::Path::new(world_name).parent().unwrap_or(std::path::Path::new("")).join(key);
                match std::fs::read(&path) {
                    Ok(bytes) => (path.display().to_string(), bytes),
                    Err(e) => {
                        out.diags.push(
                            Diagnostic::error(
                                codes::UNKNOWN_ROBOT,
                                format!("cannot read the robot profile `{key}` that the world file names: {e}"),
                            )
                            .with_label(*span, format!("looked for `{}`", path.display()))
                            .with_help("a profile file is named relative to the world file"),
                        );
                        return None;
                    }
                }
            }
            None => {
                let names: Vec<&str> = robot::builtin_names().collect();
                out.diags.push(
                    Diagnostic::error(codes::UNKNOWN_ROBOT, format!("the world file asks for robot `{key}`, which is not a built-in profile"))
                        .with_label(*span, format!("built in: {}", names.join(", ")))
                        .with_help("for a profile of your own, name its file (`robot = \"my_arm.toml\"`, beside the world file) or pass `--robot FILE`"),
                );
                return None;
            }
        },
        (None, None) => ("<built-in xr2>".to_string(), robot::builtin("xr2").expect("built in").as_bytes().to_vec()),
    };
    let file = add_source(out, name, bytes)?;
    let (profile, diags) = robot::load(&out.map, file);
    out.diags.extend(diags.0);
    let profile = profile?;
    if let (Some((key, span)), Some(_)) = (&wanted, &opts.robot)
        && !key.eq_ignore_ascii_case(profile.name())
    {
        out.diags.push(
            Diagnostic::warning(
                codes::ROBOT_MISMATCH,
                format!("the world file is for robot `{key}`, but the profile in use is `{}`", profile.name()),
            )
            .with_label(*span, "the world file's robot")
            .with_note("`--robot` takes precedence over the world file"),
        );
    }
    Some(profile)
}
