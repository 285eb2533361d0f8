//! What a command gives back: its text, whether it failed, and what the
//! caller must do next ([`Effect`]: what needs a person or the terminal).

use std::path::PathBuf;

use crate::trace::Trace;

/// What the caller must do after printing a reply.
pub enum Effect {
    None,
    Quit,
    /// Ask `question` (yes or no); on yes, [`Monitor::execute_confirmed`]
    /// with `then`.
    Confirm {
        question: String,
        then: String,
    },
    /// Ask for the frame's n, o, a and p, then execute the `NEW` they make.
    AskFrame {
        name: String,
    },
    /// Put line `n` into the line editor with `text`, then execute
    /// `MODIFY n EDITED`.
    EditLine {
        n: u32,
        text: String,
    },
    /// Show the terminal simulator on this trace.
    Sim(Box<Trace>),
    /// Jog the connected arm by keys (JOG's key sub-mode), each key a
    /// `JOG` line.
    JogKeys,
    /// Play this drive file as `rhino-play` would, with these arguments.
    Robot {
        drive: PathBuf,
        args: Vec<String>,
    },
}

pub struct Reply {
    pub text: String,
    /// `false`: the command failed (a script stops, its exit status is 1).
    pub ok: bool,
    pub effect: Effect,
}

impl Reply {
    pub(crate) fn ok(text: impl Into<String>) -> Reply {
        Reply { text: text.into(), ok: true, effect: Effect::None }
    }

    pub(crate) fn fail(text: impl AsRef<str>) -> Reply {
        Reply { text: format!("error: {}\n", text.as_ref()), ok: false, effect: Effect::None }
    }

    pub(crate) fn with(mut self, effect: Effect) -> Reply {
        self.effect = effect;
        self
    }
}
