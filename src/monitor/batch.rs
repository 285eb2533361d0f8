//! Program lines appended one after another (a script's, a paste's),
//! checked together where that says of each line exactly what checking
//! it as it came would have said: so typing 10,000 lines costs a few
//! checks of the whole, not one each.
//!
//! Why it is the same: in a program without REPEAT, AGAIN or JUMP every
//! statement runs once, in order, and what the checks find at a line
//! (its syntax, its frames, its reach and limits, the cell as the motion
//! has left it) depends on the lines before it, never on those after. So
//! when the program with every new line is free of errors (every stage
//! ran), each new line's findings are those of the program that ended
//! with it. When it is not, the longest run of new lines that leaves the
//! program free of errors is found by halving; the line after it is
//! entered as it would be alone, and the rest go on together. With a loop
//! or a jump anywhere, or an error in the program already, every line is
//! entered alone, as at a terminal.

use logos::Logos;

use super::check::Finding;
use super::program::{Program, split_number};
use super::{Checked, Mode, Monitor, Reply};
use crate::hash::FastMap;
use crate::syntax::token::{Token, is_statement_keyword};

/// A line to append: its number, its statement, and whether it was typed
/// without its number (its reply then shows the number it got).
struct Append {
    n: u32,
    text: String,
    unnumbered: bool,
}

impl Monitor {
    /// The program lines at the start of `lines` that would each be
    /// appended after the last line (EDIT mode, numbered past it or not
    /// numbered).
    fn leading_appends(&self, lines: &[String]) -> Vec<Append> {
        let mut out = Vec::new();
        if self.mode != Mode::Edit || self.pending.is_some() {
            return out;
        }
        let mut last = self.program.last_number();
        for line in lines {
            let Ok((n, text)) = split_number(line) else { break };
            if text.is_empty() {
                break;
            }
            let unnumbered = n.is_none();
            let n = match n {
                Some(n) if last.is_some_and(|l| n <= l) => break,
                Some(n) => n,
                None => {
                    let first = text.split_whitespace().next().unwrap_or("");
                    if !(is_statement_keyword(first) || first.contains(':')) {
                        break;
                    }
                    match last {
                        None => 1,
                        Some(l) => match l.checked_add(1) {
                            Some(n) => n,
                            None => break,
                        },
                    }
                }
            };
            out.push(Append { n, text: text.to_string(), unnumbered });
            last = Some(n);
        }
        out
    }

    /// How many of `lines`, from the first, append program lines: what
    /// [`Monitor::execute_appends`] takes.
    pub fn appends(&self, lines: &[String]) -> usize {
        self.leading_appends(lines).len()
    }

    /// Runs the appending lines at the start of `lines` (as many as
    /// [`Monitor::appends`] says), each reply what [`Monitor::execute`]
    /// would have given it; with `stop_at_failure`, none after the first
    /// that fails is run (nor stored).
    pub fn execute_appends(&mut self, lines: &[String], stop_at_failure: bool) -> Vec<Reply> {
        let appends = self.leading_appends(lines);
        let mut replies = Vec::with_capacity(appends.len());
        let mut rest = &appends[..];
        while !rest.is_empty() {
            let together = self.append_together(rest, &mut replies);
            rest = &rest[together..];
            let Some((one, after)) = rest.split_first() else { break };
            let mut reply = self.enter(one.n, &one.text);
            if one.unnumbered {
                reply.text = format!("{:>4} {}\n{}", one.n, one.text, reply.text);
            }
            let failed = !reply.ok;
            replies.push(reply);
            rest = after;
            if failed && stop_at_failure {
                break;
            }
        }
        replies
    }

    /// Whether every statement runs once, in order: no REPEAT, AGAIN or JUMP.
    pub(crate) fn straight(&self) -> bool {
        self.program
            .lines()
            .all(|(_, text)| !Token::lexer(text).any(|t| matches!(t, Ok(Token::Repeat | Token::Again | Token::Jump))))
    }

    /// The program checked: free of errors, and with nothing found at a
    /// line past `after` that depends on a line after it (the touch of a
    /// CLOSE's last approach, which without the CLOSE is a collision)?
    fn clean_check(&mut self, after: Option<u32>) -> Option<Checked> {
        self.check_lines().ok().filter(|c| c.errors() == 0 && !c.later.iter().any(|&l| after.is_none_or(|a| l > a)))
    }

    /// Appends the longest run of `appends` (from the first) that can be
    /// checked together, with their replies; how many. The program holds
    /// those lines after it, and no other.
    fn append_together(&mut self, appends: &[Append], replies: &mut Vec<Reply>) -> usize {
        if appends.len() < 2 {
            return 0;
        }
        let base = self.program.clone();
        let last = base.last_number();
        let with = |k: usize| -> Program {
            let mut p = base.clone();
            for a in &appends[..k] {
                p.set(a.n, &a.text);
            }
            p
        };
        self.program = with(appends.len());
        if !self.straight() {
            self.program = base;
            return 0;
        }
        let mut found = self.clean_check(last).map(|c| (appends.len(), c));
        if found.is_none() {
            // The longest clean run, by halving from a clean start.
            self.program = base.clone();
            let Some(start) = self.clean_check(last) else {
                self.program = base;
                return 0;
            };
            let (mut clean, mut dirty) = ((0, start), appends.len());
            while dirty - clean.0 > 1 {
                let mid = (clean.0 + dirty) / 2;
                self.program = with(mid);
                match self.clean_check(last) {
                    Some(c) => clean = (mid, c),
                    None => dirty = mid,
                }
            }
            found = Some(clean);
        }
        let Some((k, checked)) = found else { return 0 };
        self.program = with(k);
        if k == 0 {
            return 0;
        }
        let warning = self.changed().unwrap_or_default();
        let mut by_line: FastMap<u32, Vec<&Finding>> = FastMap::default();
        for f in &checked.findings {
            if let Some(n) = f.line {
                by_line.entry(n).or_default().push(f);
            }
        }
        for a in &appends[..k] {
            let mut out = if a.unnumbered { format!("{:>4} {}\n", a.n, a.text) } else { String::new() };
            out.push_str(&warning);
            let findings = by_line.get(&a.n).map(|f| f.as_slice()).unwrap_or_default();
            replies.push(Self::verdict(a.n, out, findings.iter().copied()));
        }
        k
    }
}
