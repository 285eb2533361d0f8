//! Edit mode: program lines entered, replaced, deleted and renumbered;
//! each entered line checked at once, in the context of the whole
//! program, its diagnostics shown under it and the line kept either way.

use crate::diag::codes;

use super::check::{Finding, Stop};
use super::commands::is_statement;
use super::program::{parse_range, split_number};
use super::{Effect, Monitor, Reply};

impl Monitor {
    /// A program line typed in edit mode (`10 MOVE PIN1 APPROACH`, or a
    /// statement to append); `None` when the line is a command.
    pub(crate) fn statement(&mut self, line: &str) -> Option<Reply> {
        let (n, text) = match split_number(line) {
            Ok(x) => x,
            Err(e) => return Some(Reply::fail(e)),
        };
        if let Some(n) = n {
            if text.is_empty() {
                return Some(Reply::fail(format!(
                    "line {n} needs a statement, as in `{n} MOVE PIN1 APPROACH`; DELETE {n} removes a line"
                )));
            }
            if let Some(refused) = self.blocked_by_recovery() {
                return Some(refused);
            }
            return Some(self.enter(n, text));
        }
        let first = text.split_whitespace().next().unwrap_or("");
        if !(is_statement(first) || first.contains(':')) {
            return None;
        }
        if let Some(refused) = self.blocked_by_recovery() {
            return Some(refused);
        }
        Some(match self.program.next_number() {
            Some(n) => {
                let mut reply = self.enter(n, text);
                reply.text = format!("{n:>4} {text}\n{}", reply.text);
                reply
            }
            None => Reply::fail("the last line's number is the largest there is: RENUMBER first"),
        })
    }

    /// Stores line `n` (and the recovery file), then shows what the check
    /// says of it.
    pub(crate) fn enter(&mut self, n: u32, text: &str) -> Reply {
        let old = self.program.set(n, text);
        let mut out = match old {
            Some(old) if old != text => format!("replaced line {n} (was: {old})\n"),
            _ => String::new(),
        };
        out.push_str(&self.changed().unwrap_or_default());
        let checked = match self.check_line(n) {
            Ok(c) => c,
            Err(Stop::Cancelled) => {
                out.push_str(&format!("line {n} is kept, not checked: its check was stopped (Ctrl-C); CHECK in RUN mode checks the program\n"));
                return Reply { text: out, ok: false, effect: Effect::None };
            }
            Err(e) => return Reply::fail(format!("line {n} is kept, but could not be checked: {e}")),
        };
        Self::verdict(n, out, checked.on_line(n))
    }

    /// What the check says of line `n` (its `findings`), after `out`.
    pub(crate) fn verdict<'a>(n: u32, mut out: String, findings: impl Iterator<Item = &'a Finding>) -> Reply {
        let mut errors = 0;
        // A program being typed has no END yet: that warning is CHECK's.
        for f in findings.filter(|f| f.code != codes::MISSING_END) {
            errors += usize::from(f.error);
            out.push_str(&f.rendered);
        }
        if errors > 0 {
            out.push_str(&format!("line {n} is kept: fix it with `MODIFY {n}` or `{n} STATEMENT`\n"));
            return Reply { text: out, ok: false, effect: Effect::None };
        }
        Reply::ok(out)
    }

    fn line_number(&self, word: &str) -> Result<u32, String> {
        let n: u32 = word.parse().map_err(|_| format!("`{word}` is not a line number"))?;
        if self.program.get(n).is_none() {
            return Err(format!("there is no line {n}; LIST shows the lines"));
        }
        Ok(n)
    }

    pub(crate) fn modify(&mut self, rest: &str) -> Reply {
        let (word, text) = rest.split_once(char::is_whitespace).unwrap_or((rest, ""));
        if word.is_empty() {
            return Reply::fail("MODIFY needs a line number: MODIFY n [STATEMENT]");
        }
        let n = match self.line_number(word) {
            Ok(n) => n,
            Err(e) => return Reply::fail(e),
        };
        let text = text.trim();
        if !text.is_empty() {
            return self.enter(n, text);
        }
        if !self.config.interactive {
            return Reply::fail(format!("MODIFY {n} edits the line on a terminal; here give it: MODIFY {n} STATEMENT"));
        }
        let current = self.program.get(n).unwrap_or_default().to_string();
        Reply::ok("").with(Effect::EditLine { n, text: current })
    }

    pub(crate) fn delete_lines(&mut self, rest: &str) -> Reply {
        if rest.is_empty() {
            return Reply::fail("DELETE needs a line or a range: DELETE 5, DELETE 5-9");
        }
        let range = match parse_range(rest) {
            Ok(r) => r,
            Err(e) => return Reply::fail(e),
        };
        let label =
            if range.start() == range.end() { format!("line {}", range.start()) } else { format!("line in {rest}") };
        match self.program.remove(range) {
            0 => Reply::fail(format!("there is no {label}; LIST shows the lines")),
            k => {
                let warning = self.changed().unwrap_or_default();
                Reply::ok(format!("deleted {}\n{warning}", rhino_drive::counted(k as u64, "line")))
            }
        }
    }

    pub(crate) fn renumber(&mut self, rest: &str) -> Reply {
        let words: Vec<&str> = rest.split_whitespace().collect();
        if words.len() > 2 {
            return Reply::fail("RENUMBER takes at most a start and a step: RENUMBER 10 10");
        }
        let number = |i: usize| -> Result<u32, String> {
            words.get(i).map_or(Ok(1), |w| w.parse().map_err(|_| format!("`{w}` is not a number")))
        };
        let (start, step) = match (number(0), number(1)) {
            (Ok(a), Ok(b)) => (a, b),
            (Err(e), _) | (_, Err(e)) => return Reply::fail(e),
        };
        if self.program.is_empty() {
            return Reply::ok("no lines to renumber\n");
        }
        match self.program.renumber(start, step) {
            Ok(()) => {
                let warning = self.changed().unwrap_or_default();
                let last = self.program.lines().last().map_or(start, |(n, _)| n);
                Reply::ok(format!(
                    "renumbered {} from {start} to {last}\n{warning}",
                    rhino_drive::counted(self.program.len() as u64, "line")
                ))
            }
            Err(e) => Reply::fail(e),
        }
    }

    pub(crate) fn clear(&mut self, confirmed: bool) -> Reply {
        if self.program.is_empty() {
            return Reply::ok("the program is empty already\n");
        }
        let lines = rhino_drive::counted(self.program.len() as u64, "line");
        if let Some(ask) = self.confirm(confirmed, format!("erase the program's {lines}?"), "CLEAR".into()) {
            return ask;
        }
        self.program.clear();
        let warning = self.changed().unwrap_or_default();
        Reply::ok(format!("erased {lines}; the world is kept\n{warning}"))
    }
}
