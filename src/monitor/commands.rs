//! The monitor's commands: which mode each belongs to, its usage and what
//! it does (for HELP), and how a typed word becomes one: any unique prefix
//! of a command of the current mode or of every mode, in any case.

use super::Mode;
use crate::suggest::closest;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Cmd {
    Help,
    Quit,
    Monitor,
    World,
    Edit,
    Run,
    List,
    Save,
    Load,
    New,
    Adjust,
    Define,
    DeleteFrame,
    Show,
    Frames,
    Read,
    Store,
    Here,
    Modify,
    DeleteLines,
    Renumber,
    Clear,
    Check,
    Sim,
    Compile,
    Robot,
    Dry,
    Recover,
    Discard,
    Connect,
    Home,
    Jog,
    Where,
    Disconnect,
}

impl Cmd {
    /// Whether the command may change the program or the world (or write
    /// over the files a recovery file would be taken against).
    pub(crate) fn changes(self) -> bool {
        matches!(
            self,
            Cmd::Save
                | Cmd::New
                | Cmd::Adjust
                | Cmd::Define
                | Cmd::DeleteFrame
                | Cmd::Read
                | Cmd::Here
                | Cmd::Modify
                | Cmd::DeleteLines
                | Cmd::Renumber
                | Cmd::Clear
        )
    }
}

/// Where a command can be typed: everywhere, or in one mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Scope {
    Every,
    In(Mode),
}

pub(crate) struct Spec {
    pub cmd: Cmd,
    pub name: &'static str,
    pub scope: Scope,
    pub usage: &'static str,
    pub what: &'static str,
    /// Taken only typed in full, never by a prefix: so it is never typed
    /// by accident, and `R` stays RUN, `D` DRY.
    pub whole: bool,
}

const fn spec(cmd: Cmd, name: &'static str, scope: Scope, usage: &'static str, what: &'static str) -> Spec {
    Spec { cmd, name, scope, usage, what, whole: false }
}

const fn whole(cmd: Cmd, name: &'static str, usage: &'static str, what: &'static str) -> Spec {
    Spec { cmd, name, scope: Scope::Every, usage, what, whole: true }
}

use Scope::{Every, In};

pub(crate) const COMMANDS: &[Spec] = &[
    spec(Cmd::Help, "HELP", Every, "HELP [command]", "the commands of this mode, or what one command does"),
    spec(Cmd::Quit, "QUIT", Every, "QUIT", "leave the monitor (asking first when there are unsaved changes)"),
    spec(Cmd::Monitor, "MONITOR", Every, "MONITOR  (or an empty line)", "back to the ROS> prompt"),
    spec(Cmd::World, "WORLD", Every, "WORLD", "world mode: the frames of the world model"),
    spec(Cmd::Edit, "EDIT", Every, "EDIT", "edit mode: the program, one numbered statement a line"),
    spec(Cmd::Run, "RUN", Every, "RUN", "run mode: check, simulate, compile, play"),
    spec(
        Cmd::List,
        "LIST",
        Every,
        "LIST [n[-m]] | LIST WORLD | LIST FILES [dir]",
        "the program (or lines n to m), the world file, or the programs, worlds and drive files in a folder",
    ),
    spec(
        Cmd::Save,
        "SAVE",
        Every,
        "SAVE [name]",
        "write name.rpl (numbered, as the paper's Table 3) and name.world.toml",
    ),
    spec(Cmd::Load, "LOAD", Every, "LOAD name", "read name.rpl and name.world.toml into memory"),
    whole(
        Cmd::Recover,
        "RECOVER",
        "RECOVER  (typed in full)",
        "take the unsaved changes an earlier session left in its recovery file (the difference shown first)",
    ),
    whole(Cmd::Discard, "DISCARD", "DISCARD  (typed in full)", "drop the unsaved changes an earlier session left"),
    spec(
        Cmd::New,
        "NEW",
        In(Mode::World),
        "NEW name FORM  e.g. NEW pin1 position = [300, -80, 40], rpy = [180, 0, 0]",
        "a new frame, in any form the world file takes (on a terminal, without FORM: asks for N, O, A, P)",
    ),
    spec(
        Cmd::Adjust,
        "ADJUST",
        In(Mode::World),
        "ADJUST name FORM  e.g. ADJUST pin1 position = [300, -90, 40]",
        "replace fields of a frame; shows it before and after, and what changed for each MOVE that uses it",
    ),
    spec(
        Cmd::Define,
        "DEFINE",
        In(Mode::World),
        "DEFINE name = A B ...",
        "a frame composed of others, left to right (the world file's `define`)",
    ),
    spec(Cmd::DeleteFrame, "DELETE", In(Mode::World), "DELETE name", "remove a frame"),
    spec(Cmd::Show, "SHOW", In(Mode::World), "SHOW name", "a frame's 4x4 transform, position and rpy"),
    spec(Cmd::Frames, "FRAMES", In(Mode::World), "FRAMES", "every frame, with the lines and frames that use it"),
    spec(Cmd::Read, "READ", In(Mode::World), "READ file", "load a world file (the one in memory is kept if it fails)"),
    spec(Cmd::Store, "STORE", In(Mode::World), "STORE [file]", "write the world file, its comments and layout kept"),
    spec(
        Cmd::Here,
        "HERE",
        In(Mode::World),
        "HERE name [RELATIVE frame]",
        "a frame at the connected arm's tip (relative to a frame if asked); not connected: where the program leaves the tip",
    ),
    spec(
        Cmd::Modify,
        "MODIFY",
        In(Mode::Edit),
        "MODIFY n [STATEMENT]",
        "replace line n (on a terminal, without STATEMENT: edit it in place)",
    ),
    spec(Cmd::DeleteLines, "DELETE", In(Mode::Edit), "DELETE n | DELETE n-m", "remove line n, or lines n to m"),
    spec(
        Cmd::Renumber,
        "RENUMBER",
        In(Mode::Edit),
        "RENUMBER [start [step]]",
        "number the lines start, start+step, ... (default 1 1); JUMP targets follow",
    ),
    spec(Cmd::Clear, "CLEAR", In(Mode::Edit), "CLEAR", "erase the program in memory"),
    spec(Cmd::Check, "CHECK", In(Mode::Run), "CHECK", "every diagnostic of the program and world, as `rhino check`"),
    spec(Cmd::Sim, "SIM", In(Mode::Run), "SIM", "the terminal simulator on the program in memory"),
    spec(Cmd::Compile, "COMPILE", In(Mode::Run), "COMPILE [file.rhd]", "write the drive file (default name.rhd)"),
    spec(
        Cmd::Robot,
        "ROBOT",
        In(Mode::Run),
        "ROBOT --port PATH [rhino-play options]",
        "compile to name.rhd and play it on the arm with rhino-play's checks",
    ),
    spec(Cmd::Dry, "DRY", In(Mode::Run), "DRY", "the command stream the arm would get, and the time it takes"),
    whole(
        Cmd::Connect,
        "CONNECT",
        "CONNECT PORT  (typed in full)",
        "teach from the arm: open the controller's port, with the player's checks (where the arm is must be known)",
    ),
    whole(
        Cmd::Home,
        "HOME",
        "HOME  (typed in full)",
        "home the connected arm as rhino-play --home does: motors C..F to their limit switches",
    ),
    whole(
        Cmd::Jog,
        "JOG",
        "JOG E +20 | JOG JOINT 3 +5 | JOG TOOL Z -5 | JOG alone at a terminal: arrow keys  (typed in full)",
        "move the connected arm by counts, by a joint's degrees or the tip's mm; checked against the limits and the work cell first",
    ),
    whole(Cmd::Where, "WHERE", "WHERE  (typed in full)", "the connected arm's counts, link angles and tip pose"),
    whole(
        Cmd::Disconnect,
        "DISCONNECT",
        "DISCONNECT  (typed in full)",
        "record where the arm is in the player's state for its port (rhino-play starts from it), and close the port",
    ),
];

/// The statements of the task language, typed as they are in edit mode:
/// the lexer's list, so a new statement is one here too.
pub use crate::syntax::token::STATEMENT_KEYWORDS as STATEMENTS;

pub(crate) use crate::syntax::token::is_statement_keyword as is_statement;

/// The commands that can be typed in `mode`.
pub(crate) fn available(mode: Mode) -> impl Iterator<Item = &'static Spec> {
    COMMANDS.iter().filter(move |s| s.scope == Every || s.scope == In(mode))
}

/// What a typed word is.
pub(crate) enum Lookup {
    Found(&'static Spec),
    /// A prefix of several: their names.
    Ambiguous(Vec<&'static str>),
    /// Not a command here: why, and what the user may have meant.
    Unknown(String),
}

fn scope_text(scope: Scope) -> String {
    match scope {
        Every => "every mode".into(),
        In(m) => format!("{} mode", m.name()),
    }
}

pub(crate) fn lookup(word: &str, mode: Mode) -> Lookup {
    let upper = word.to_ascii_uppercase();
    let here: Vec<&Spec> = available(mode).collect();
    if let Some(s) = here.iter().find(|s| s.name == upper) {
        return Lookup::Found(s);
    }
    let prefixed: Vec<&Spec> = here.iter().copied().filter(|s| !s.whole && s.name.starts_with(&upper)).collect();
    match prefixed[..] {
        [one] => return Lookup::Found(one),
        [_, _, ..] => return Lookup::Ambiguous(prefixed.iter().map(|s| s.name).collect()),
        [] => {}
    }
    // A command of another mode: say which, rather than "unknown".
    let elsewhere: Vec<&Spec> =
        COMMANDS.iter().filter(|s| s.scope != Every && s.scope != In(mode) && s.name.starts_with(&upper)).collect();
    if let Some(first) = elsewhere.first()
        && elsewhere.iter().all(|s| s.name == first.name)
    {
        let modes: Vec<String> = elsewhere.iter().map(|s| scope_text(s.scope)).collect();
        let switch: Vec<String> = elsewhere
            .iter()
            .filter_map(|s| if let In(m) = s.scope { Some(m.name().to_string()) } else { None })
            .collect();
        let what = if upper == first.name { String::new() } else { format!(" {},", first.name) };
        return Lookup::Unknown(format!(
            "`{word}` is{what} a command of {}: type {} first",
            modes.join(" and "),
            switch.join(" or ")
        ));
    }
    let names = COMMANDS.iter().map(|s| s.name).chain(STATEMENTS.iter().copied());
    let nearest = closest(&upper, names).map(|near| {
        let owner = COMMANDS.iter().find(|s| s.name == near).map_or_else(
            || "a statement of EDIT mode".to_string(),
            |s| if s.scope == Every { "in every mode".into() } else { format!("a command of {}", scope_text(s.scope)) },
        );
        format!("; the nearest is {near} ({owner})")
    });
    Lookup::Unknown(format!(
        "unknown command `{word}` in {} mode{}; HELP lists the commands",
        mode.name(),
        nearest.unwrap_or_default()
    ))
}

/// `HELP`: this mode's commands; `HELP word`: that command.
pub(crate) fn help(mode: Mode, word: Option<&str>) -> Result<String, String> {
    let Some(word) = word else {
        let mut text = format!("{} mode commands (any unique prefix will do):\n", mode.name());
        for s in available(mode) {
            text.push_str(&format!("  {:<10} {}\n", s.name, s.what));
        }
        if mode == Mode::Edit {
            text.push_str("  n STATEMENT   insert or replace line n; a statement without a number is appended\n");
            text.push_str(&format!("  statements: {}\n", STATEMENTS.join(" ")));
        }
        return Ok(text);
    };
    let upper = word.to_ascii_uppercase();
    if is_statement(&upper) {
        return Ok(format!("{upper} is a statement of the task language: type it in EDIT mode (grammar/rpl.ebnf)\n"));
    }
    // Help on a command of another mode too: the user is asking about it.
    let matches: Vec<&Spec> = match lookup(word, mode) {
        Lookup::Found(s) => vec![s],
        _ => COMMANDS.iter().filter(|s| if s.whole { s.name == upper } else { s.name.starts_with(&upper) }).collect(),
    };
    let Some(first) = matches.first() else {
        return match lookup(word, mode) {
            Lookup::Unknown(why) => Err(why),
            _ => Err(format!("no command `{word}`")),
        };
    };
    if matches.iter().any(|s| s.name != first.name) {
        let mut names: Vec<&str> = matches.iter().map(|s| s.name).collect();
        names.dedup();
        return Err(format!("`{word}` could be {}: type more of it", names.join(", ")));
    }
    let mut text = String::new();
    for s in matches {
        text.push_str(&format!("{}  ({})\n  {}\n", s.usage, scope_text(s.scope), s.what));
    }
    Ok(text)
}

/// The words Tab completes at the start of a line in `mode`.
pub fn completions(mode: Mode) -> Vec<&'static str> {
    let mut words: Vec<&str> = available(mode).map(|s| s.name).collect();
    if mode == Mode::Edit {
        words.extend(STATEMENTS);
    }
    words.dedup();
    words
}
