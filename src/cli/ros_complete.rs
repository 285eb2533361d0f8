//! Tab in `rhino ros`: the commands of the mode (and the statements in
//! edit mode) at the start of a line; file names after a command that
//! takes a file; frame names anywhere else.

use rustyline::Context;
use rustyline::completion::{Completer, FilenameCompleter, Pair};
use rustyline::highlight::Highlighter;
use rustyline::hint::Hinter;
use rustyline::validate::Validator;

use rhino::monitor::{Mode, STATEMENTS, completions};

/// The commands whose argument is a file.
const FILE_COMMANDS: &[&str] = &["READ", "STORE", "LOAD", "SAVE", "COMPILE"];

pub struct Helper {
    mode: Mode,
    frames: Vec<String>,
    files: FilenameCompleter,
}

impl Default for Helper {
    fn default() -> Self {
        Helper { mode: Mode::Monitor, frames: Vec::new(), files: FilenameCompleter::new() }
    }
}

impl Helper {
    /// What the monitor holds now: called before each prompt.
    pub fn update(&mut self, mode: Mode, frames: Vec<String>) {
        self.mode = mode;
        self.frames = frames;
    }
}

fn pairs<'a>(word: &str, words: impl Iterator<Item = &'a str>) -> Vec<Pair> {
    let lower = word.to_ascii_lowercase();
    let mut out: Vec<Pair> = words
        .filter(|w| w.to_ascii_lowercase().starts_with(&lower))
        .map(|w| Pair { display: w.to_string(), replacement: format!("{w} ") })
        .collect();
    out.dedup_by(|a, b| a.display == b.display);
    out
}

impl Completer for Helper {
    type Candidate = Pair;

    fn complete(&self, line: &str, pos: usize, ctx: &Context<'_>) -> rustyline::Result<(usize, Vec<Pair>)> {
        let before = &line[..pos];
        let start = before.rfind(char::is_whitespace).map_or(0, |i| i + 1);
        let word = &before[start..];
        let words: Vec<&str> = before[..start].split_whitespace().collect();
        let Some(first) = words.first() else {
            return Ok((start, pairs(word, completions(self.mode).into_iter())));
        };
        let upper = first.to_ascii_uppercase();
        let takes_file = (upper.len() >= 2 && FILE_COMMANDS.iter().any(|c| c.starts_with(&upper)))
            || (upper.starts_with("LI") && words.get(1).is_some_and(|w| w.eq_ignore_ascii_case("files")));
        if takes_file {
            return self.files.complete(line, pos, ctx);
        }
        if upper.starts_with("LI") && words.len() == 1 {
            return Ok((start, pairs(word, ["WORLD", "FILES"].into_iter())));
        }
        let mut names: Vec<&str> = self.frames.iter().map(String::as_str).collect();
        // `10 MOVE PIN1 APPROACH`: after a line number, the statements.
        if first.chars().all(|c| c.is_ascii_digit()) && words.len() == 1 {
            names = STATEMENTS.to_vec();
        }
        Ok((start, pairs(word, names.into_iter())))
    }
}

impl Hinter for Helper {
    type Hint = String;
}

impl Highlighter for Helper {}

impl Validator for Helper {}

impl rustyline::Helper for Helper {}
