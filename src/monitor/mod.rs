//! The monitor (the paper's ROS): modes, commands, the program and the
//! world held in memory. Entry: [`Monitor::execute`], a typed line in, a
//! [`Reply`] out. No terminal here: what needs one (a question, a line to
//! edit in place, the simulator, the arm) comes back as an [`Effect`] for
//! the caller (`rhino ros`) to carry out, so every command is testable
//! with plain strings. Files go through a [`Disk`]; every pipeline run
//! through a [`Runner`] (`rhino ros` runs it on a thread that Ctrl-C
//! abandons); every change is written ahead to a recovery file
//! (`recovery`).

mod batch;
mod check;
mod commands;
mod doc;
mod edit;
mod jog;
mod program;
mod recovery;
mod reply;
mod session;
mod teach;
mod world;

use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex, MutexGuard};

use crate::pipeline::{self, Options, Outcome, Source};
use crate::render::Format;

pub use check::{Checked, Finding};
pub use commands::{STATEMENTS, completions};
pub use doc::WorldDoc;
pub use program::Program;
pub use reply::{Effect, Reply};

use commands::{Cmd, Lookup};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Monitor,
    World,
    Edit,
    Run,
}

impl Mode {
    /// As the prompt and messages name it.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Monitor => "ROS",
            Mode::World => "WORLD",
            Mode::Edit => "EDIT",
            Mode::Run => "RUN",
        }
    }

    pub fn prompt(self) -> String {
        format!("{}> ", self.name())
    }
}

/// Where the monitor's files are read and written: the disk for `rhino
/// ros` (atomic writes, bounded reads), memory for tests. `Send`: a check
/// reads the robot profile through it from the thread it runs on.
pub trait Disk: Send {
    fn read(&mut self, path: &Path) -> io::Result<Vec<u8>>;
    fn write(&mut self, path: &Path, bytes: &[u8]) -> io::Result<()>;
    fn exists(&mut self, path: &Path) -> bool;
    /// The names of the files in a folder.
    fn list(&mut self, dir: &Path) -> io::Result<Vec<String>>;
    /// Removes a file (the recovery file, once saved).
    fn remove(&mut self, _path: &Path) -> io::Result<()> {
        Err(io::ErrorKind::Unsupported.into())
    }
    /// Makes a folder and those above it (the recovery folder).
    fn make_dir(&mut self, _dir: &Path) -> io::Result<()> {
        Ok(())
    }
}

/// A reader of the files a run needs, that can go to another thread.
type JobFiles = Box<dyn FnMut(&Path) -> io::Result<Vec<u8>> + Send>;

/// One run of the pipeline, owning everything it reads (the program's
/// text, the world's, a reader for the rest), so that it can run on
/// another thread.
pub struct Job {
    program: Source,
    files: JobFiles,
    opts: Options,
}

impl Job {
    pub fn run(mut self) -> Result<Outcome, String> {
        pipeline::run(self.program, &mut self.files, &self.opts).map_err(|e| e.to_string())
    }
}

/// Runs the monitor's checks. `None`: the run was stopped (Ctrl-C) and
/// its result will not come; what the command changed before it stays.
pub trait Runner {
    fn run(&mut self, job: Job) -> Option<Result<Outcome, String>>;
}

/// Each check where it is asked for, to its end: tests, scripts, benchmarks.
pub struct Inline;

impl Runner for Inline {
    fn run(&mut self, job: Job) -> Option<Result<Outcome, String>> {
        Some(job.run())
    }
}

#[derive(Clone, Debug)]
pub struct Config {
    /// A person at a terminal: questions are asked. Off a terminal (a
    /// script) every confirmation is taken as yes and nothing is asked.
    pub interactive: bool,
    /// `--robot FILE`.
    pub robot: Option<PathBuf>,
    pub format: Format,
    pub max_ops: usize,
    pub allow_robot_path: bool,
    /// Where the recovery files are written (`$XDG_STATE_HOME/rhino/recovery`
    /// for `rhino ros`); `None`: none is written.
    pub recovery_dir: Option<PathBuf>,
    /// Set (by Ctrl-C) to stop the arm where the sample under way is
    /// done: a JOG's.
    pub arm_stop: Option<Arc<AtomicBool>>,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            interactive: false,
            robot: None,
            format: Format::Human { color: false, ascii: true },
            max_ops: crate::lower::DEFAULT_MAX_OPS,
            allow_robot_path: false,
            recovery_dir: None,
            arm_stop: None,
        }
    }
}

/// `examples/pins` + `rpl` → `examples/pins.rpl`.
pub(crate) fn with_ext(name: &Path, ext: &str) -> PathBuf {
    PathBuf::from(format!("{}.{ext}", name.display()))
}

pub struct Monitor {
    mode: Mode,
    program: Program,
    world: WorldDoc,
    /// The program's name: its path without `.rpl` (`examples/pins`).
    name: Option<PathBuf>,
    /// Changes since the last SAVE or LOAD.
    dirty: bool,
    config: Config,
    disk: Arc<Mutex<Box<dyn Disk>>>,
    runner: Box<dyn Runner>,
    /// A recovery file found when the program was opened, waiting for
    /// RECOVER or DISCARD.
    pending: Option<recovery::Pending>,
    /// [`Monitor::lines_checked`].
    lines_checked: u64,
    /// The arm, once CONNECTed.
    arm: Option<teach::Connected>,
}

impl Monitor {
    /// An empty program and world.
    pub fn new(config: Config, disk: Box<dyn Disk>) -> Monitor {
        Monitor {
            mode: Mode::Monitor,
            program: Program::default(),
            world: WorldDoc::empty(PathBuf::from("untitled.world.toml")),
            name: None,
            dirty: false,
            config,
            disk: Arc::new(Mutex::new(disk)),
            runner: Box::new(Inline),
            pending: None,
            lines_checked: 0,
            arm: None,
        }
    }

    /// How checks are run from now on.
    pub fn set_runner(&mut self, runner: Box<dyn Runner>) {
        self.runner = runner;
    }

    /// The disk, whoever used it last (a check abandoned while it read is
    /// no reason to stop).
    pub(crate) fn disk(&self) -> MutexGuard<'_, Box<dyn Disk>> {
        self.disk.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// A reader of the disk that can go to another thread.
    pub(crate) fn disk_reader(&self) -> impl FnMut(&Path) -> io::Result<Vec<u8>> + Send + 'static {
        let disk = Arc::clone(&self.disk);
        move |path: &Path| disk.lock().unwrap_or_else(|e| e.into_inner()).read(path)
    }

    /// A recovery file of this program waits for RECOVER or DISCARD.
    pub fn recovery_pending(&self) -> bool {
        self.pending.is_some()
    }

    pub fn mode(&self) -> Mode {
        self.mode
    }

    pub fn program(&self) -> &Program {
        &self.program
    }

    pub fn world(&self) -> &WorldDoc {
        &self.world
    }

    pub fn name(&self) -> Option<&Path> {
        self.name.as_deref()
    }

    pub fn unsaved(&self) -> bool {
        self.dirty
    }

    /// The frame names, for completion.
    pub fn frame_names(&self) -> Vec<String> {
        self.world.names()
    }

    /// Runs one typed line.
    pub fn execute(&mut self, line: &str) -> Reply {
        self.dispatch(line, false)
    }

    /// Runs a line whose confirmation the user has given.
    pub fn execute_confirmed(&mut self, line: &str) -> Reply {
        self.dispatch(line, true)
    }

    fn dispatch(&mut self, line: &str, confirmed: bool) -> Reply {
        let line = line.trim();
        if line.is_empty() {
            self.mode = Mode::Monitor;
            return Reply::ok("");
        }
        if self.mode == Mode::Edit
            && let Some(reply) = self.statement(line)
        {
            return reply;
        }
        let (word, rest) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
        let rest = rest.trim();
        match commands::lookup(word, self.mode) {
            Lookup::Found(spec) => self.command(spec.cmd, rest, confirmed),
            Lookup::Ambiguous(names) => Reply::fail(format!("`{word}` could be {}: type more of it", names.join(", "))),
            Lookup::Unknown(why) => Reply::fail(why),
        }
    }

    /// Asks `question` first when a person is there to answer it.
    pub(crate) fn confirm(&self, confirmed: bool, question: String, then: String) -> Option<Reply> {
        (self.config.interactive && !confirmed).then(|| Reply::ok("").with(Effect::Confirm { question, then }))
    }

    fn switch(&mut self, mode: Mode, rest: &str, confirmed: bool) -> Reply {
        self.mode = mode;
        if rest.is_empty() { Reply::ok("") } else { self.dispatch(rest, confirmed) }
    }

    fn command(&mut self, cmd: Cmd, rest: &str, confirmed: bool) -> Reply {
        let arg = (!rest.is_empty()).then_some(rest);
        if cmd.changes()
            && let Some(refused) = self.blocked_by_recovery()
        {
            return refused;
        }
        match cmd {
            Cmd::Help => match commands::help(self.mode, arg) {
                Ok(text) => Reply::ok(text),
                Err(why) => Reply::fail(why),
            },
            Cmd::Quit => {
                if self.dirty {
                    if let Some(ask) =
                        self.confirm(confirmed, "unsaved changes will be lost: quit anyway?".into(), "QUIT".into())
                    {
                        return ask;
                    }
                    return Reply::ok(self.kept_note()).with(Effect::Quit);
                }
                // Nothing unsaved: a recovery file of this program is stale,
                // unless it is one found at the start and not yet looked at.
                if self.pending.is_none() {
                    self.forget_recovery();
                }
                Reply::ok("").with(Effect::Quit)
            }
            Cmd::Recover => self.recover(),
            Cmd::Discard => self.discard(),
            Cmd::Monitor => self.switch(Mode::Monitor, rest, confirmed),
            Cmd::World => self.switch(Mode::World, rest, confirmed),
            Cmd::Edit => self.switch(Mode::Edit, rest, confirmed),
            Cmd::Run => self.switch(Mode::Run, rest, confirmed),
            Cmd::List => self.list(arg),
            Cmd::Save => self.save(arg, confirmed),
            Cmd::Load => self.load(arg, confirmed),
            Cmd::New => self.new_frame(rest),
            Cmd::Adjust => self.adjust(rest),
            Cmd::Define => self.define(rest),
            Cmd::DeleteFrame => self.delete_frame(rest),
            Cmd::Show => self.show(rest),
            Cmd::Frames => self.frames(),
            Cmd::Read => self.read_world(rest),
            Cmd::Store => self.store(arg),
            Cmd::Here => self.here(rest),
            Cmd::Modify => self.modify(rest),
            Cmd::DeleteLines => self.delete_lines(rest),
            Cmd::Renumber => self.renumber(rest),
            Cmd::Clear => self.clear(confirmed),
            Cmd::Check => self.check_command(),
            Cmd::Sim => self.sim(),
            Cmd::Compile => self.compile(arg),
            Cmd::Robot => self.robot(rest),
            Cmd::Dry => self.dry(),
            Cmd::Connect => self.connect(rest),
            Cmd::Home => self.home_arm(confirmed),
            Cmd::Jog => self.jog(rest),
            Cmd::Where => self.where_command(),
            Cmd::Disconnect => self.disconnect(),
        }
    }

    /// Starts with a program file (and its world) already loaded; a
    /// recovery file of it is offered.
    pub fn open(&mut self, name: &Path, world: Option<&Path>) -> Reply {
        let mut reply = self.load_files(name, world);
        if !reply.ok && !self.disk().exists(&with_ext(name, "rpl")) {
            // A name that is not there yet: a new program of that name.
            self.name = Some(name.to_path_buf());
            if let Some(w) = world {
                return self.open_world(w);
            }
            self.world = WorldDoc::empty(with_ext(name, "world.toml"));
            reply = Reply::ok(format!("new program {}\n", with_ext(name, "rpl").display()));
        }
        if reply.ok {
            reply.text.push_str(&self.find_recovery().unwrap_or_default());
        }
        reply
    }

    /// Starts with a world file and no program; a recovery file of the
    /// program is offered.
    pub fn open_world(&mut self, world: &Path) -> Reply {
        match self.read_doc(world) {
            Ok(doc) => {
                let frames = rhino_drive::counted(doc.names().len() as u64, "frame");
                self.world = doc;
                let found = self.find_recovery().unwrap_or_default();
                Reply::ok(format!(
                    "new program {}; world {} ({frames})\n{found}",
                    self.program_path().display(),
                    world.display()
                ))
            }
            Err(e) => Reply::fail(e),
        }
    }

    /// Starts with nothing loaded: what a recovery file of the untitled
    /// program holds, if there is one.
    pub fn start_empty(&mut self) -> Option<String> {
        self.find_recovery()
    }
}
