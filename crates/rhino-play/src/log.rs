//! What `-v` and `-vv` print while the arm moves. Writing the log never
//! stops playback: a closed pipe or a full disk drops the log, not the run.

use std::fmt::Arguments;
use std::io::Write;

pub struct Log {
    out: Option<Box<dyn Write>>,
    level: u8,
}

impl Log {
    /// Level 0 prints nothing; 1 commands, replies that change what is
    /// known, and a summary of each sample's polling; 2 every poll too.
    pub fn new(out: Box<dyn Write>, level: u8) -> Self {
        Log { out: (level > 0).then_some(out), level }
    }

    pub fn silent() -> Self {
        Log { out: None, level: 0 }
    }

    fn write(&mut self, level: u8, args: Arguments<'_>) {
        if self.level < level {
            return;
        }
        if let Some(out) = self.out.as_mut()
            && writeln!(out, "{args}").and_then(|()| out.flush()).is_err()
        {
            // The reader is gone: stop logging, keep playing.
            self.out = None;
        }
    }

    /// `-v`: commands, verdicts, per-sample summaries.
    pub fn info(&mut self, args: Arguments<'_>) {
        self.write(1, args);
    }

    /// `-vv`: every query and reply.
    pub fn detail(&mut self, args: Arguments<'_>) {
        self.write(2, args);
    }
}
