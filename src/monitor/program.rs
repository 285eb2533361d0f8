//! The program in memory, as the paper's editor holds it: numbered lines,
//! one statement each, in number order. Its text for the pipeline (and for
//! `SAVE`) is every line written `n STATEMENT`, so the language's own rule
//! (every statement numbered, strictly increasing) always holds.

use std::collections::BTreeMap;
use std::ops::RangeInclusive;

use logos::Logos;

use crate::syntax::token::Token;

#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Program {
    lines: BTreeMap<u32, String>,
}

/// `12 MOVE PIN1` → `(Some(12), "MOVE PIN1")`; a number too large for a
/// statement number is an error.
pub(crate) fn split_number(line: &str) -> Result<(Option<u32>, &str), String> {
    let line = line.trim();
    let digits = line.len() - line.trim_start_matches(|c: char| c.is_ascii_digit()).len();
    if digits == 0 || !line[digits..].chars().next().is_none_or(char::is_whitespace) {
        return Ok((None, line));
    }
    let n = line[..digits].parse::<u32>().map_err(|_| format!("line number `{}` is too large", &line[..digits]))?;
    Ok((Some(n), line[digits..].trim()))
}

/// LIST's range: `n`, `n-m`, or `n m` as two numbers (which DELETE does
/// not take: there `4 6` may mean lines 4 and 6 alone).
pub(crate) fn parse_list_range(text: &str) -> Result<RangeInclusive<u32>, String> {
    match text.split_whitespace().collect::<Vec<_>>()[..] {
        [a, b] if !a.contains('-') && !b.contains('-') => {
            parse_range(&format!("{a}-{b}")).map_err(|e| e.replace(&format!("{a}-{b}"), text))
        }
        _ => parse_range(text),
    }
}

/// `n` or `n-m`, both at least 0.
pub(crate) fn parse_range(text: &str) -> Result<RangeInclusive<u32>, String> {
    let bad = || format!("`{text}` is not a line number or a range of them (`5` or `5-9`)");
    let (a, b) = text.split_once('-').unwrap_or((text, text));
    let a: u32 = a.trim().parse().map_err(|_| bad())?;
    let b: u32 = b.trim().parse().map_err(|_| bad())?;
    if a > b {
        return Err(format!("`{text}`: the range runs backwards; write the lower number first"));
    }
    Ok(a..=b)
}

impl Program {
    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }

    pub fn len(&self) -> usize {
        self.lines.len()
    }

    pub fn get(&self, n: u32) -> Option<&str> {
        self.lines.get(&n).map(String::as_str)
    }

    pub fn lines(&self) -> impl Iterator<Item = (u32, &str)> {
        self.lines.iter().map(|(n, s)| (*n, s.as_str()))
    }

    pub fn last_number(&self) -> Option<u32> {
        self.lines.keys().next_back().copied()
    }

    /// The number an unnumbered statement gets: one past the last.
    pub fn next_number(&self) -> Option<u32> {
        match self.lines.keys().next_back() {
            None => Some(1),
            Some(last) => last.checked_add(1),
        }
    }

    /// Inserts or replaces line `n`; the text it had.
    pub fn set(&mut self, n: u32, text: &str) -> Option<String> {
        self.lines.insert(n, text.trim().to_string())
    }

    pub fn remove(&mut self, range: RangeInclusive<u32>) -> usize {
        let doomed: Vec<u32> = self.lines.range(range).map(|(n, _)| *n).collect();
        for n in &doomed {
            self.lines.remove(n);
        }
        doomed.len()
    }

    pub fn clear(&mut self) {
        self.lines.clear();
    }

    /// The text the pipeline checks and `SAVE` writes: `n STATEMENT` a line.
    pub fn text(&self) -> String {
        self.lines.iter().map(|(n, s)| format!("{n} {s}\n")).collect()
    }

    /// The text without the lines in `skip` (lines whose syntax is broken,
    /// so the rest can still be checked for reach and limits), up to line
    /// `upto` if given; with the numbers of the lines it has.
    pub fn text_without(&self, skip: &[u32], upto: Option<u32>) -> (String, Vec<u32>) {
        let kept: Vec<(&u32, &String)> =
            self.lines.range(..=upto.unwrap_or(u32::MAX)).filter(|(n, _)| !skip.contains(n)).collect();
        (kept.iter().map(|(n, s)| format!("{n} {s}\n")).collect(), kept.iter().map(|(n, _)| **n).collect())
    }

    /// The inverse of [`Program::text`]: `n STATEMENT` a line, numbers
    /// increasing; `None` for any other text.
    pub fn from_text(text: &str) -> Option<Program> {
        let mut program = Program::default();
        for line in text.split_terminator('\n') {
            let (n, statement) = line.split_once(' ')?;
            let n: u32 = n.parse().ok()?;
            if program.lines.keys().next_back().is_some_and(|last| *last >= n) {
                return None;
            }
            program.lines.insert(n, statement.to_string());
        }
        Some(program)
    }

    pub fn listing(&self, range: RangeInclusive<u32>) -> String {
        self.lines.range(range).map(|(n, s)| format!("{n:>4} {s}\n")).collect()
    }

    /// Numbers the lines `start`, `start + step`, …, and rewrites every
    /// `JUMP n` to the new number of line n.
    pub fn renumber(&mut self, start: u32, step: u32) -> Result<(), String> {
        if step == 0 {
            return Err("RENUMBER's step must be at least 1".into());
        }
        let count = self.lines.len() as u64;
        let last = u64::from(start) + u64::from(step) * count.saturating_sub(1);
        if last > u64::from(u32::MAX) {
            return Err(format!("RENUMBER {start} {step} would take line numbers past {}", u32::MAX));
        }
        let map: BTreeMap<u32, u32> =
            self.lines.keys().enumerate().map(|(i, &old)| (old, start + step * i as u32)).collect();
        self.lines =
            std::mem::take(&mut self.lines).into_iter().map(|(old, text)| (map[&old], retarget(&text, &map))).collect();
        Ok(())
    }

    /// Reads a `.rpl` file: numbered lines keep their numbers, unnumbered
    /// ones are numbered 1, 2, 3… as the language numbers them; a
    /// label-only line joins the statement after it. Comment-only and
    /// blank lines are dropped: the count of them is returned.
    pub fn from_rpl(text: &str) -> Result<(Program, usize), String> {
        let mut program = Program::default();
        let mut dropped = 0;
        let mut labels = String::new();
        let (mut numbered, mut unnumbered) = (false, false);
        for (i, raw) in text.lines().enumerate() {
            let (n, rest) = split_number(raw).map_err(|e| format!("line {}: {e}", i + 1))?;
            let code = rest.split(';').next().unwrap_or("").trim();
            if code.is_empty() {
                if n.is_some() {
                    return Err(format!("line {}: a number with no statement", i + 1));
                }
                dropped += 1;
                continue;
            }
            if code.ends_with(':') && code.split_whitespace().all(|w| w.ends_with(':')) && n.is_none() {
                labels.push_str(rest.trim());
                labels.push(' ');
                continue;
            }
            let n = match n {
                Some(n) => {
                    numbered = true;
                    n
                }
                None => {
                    unnumbered = true;
                    program.next_number().ok_or_else(|| format!("line {}: too many statements", i + 1))?
                }
            };
            if numbered && unnumbered {
                return Err(format!("line {}: some statements are numbered and some are not", i + 1));
            }
            if let Some(last) = program.lines.keys().next_back()
                && n <= *last
            {
                return Err(format!("line {}: statement number {n} after {last}: numbers must increase", i + 1));
            }
            program.lines.insert(n, format!("{}{}", labels, rest.trim()));
            labels.clear();
        }
        if !labels.is_empty() {
            return Err(format!("the label `{}` at the end labels no statement", labels.trim()));
        }
        Ok((program, dropped))
    }
}

/// `JUMP 12` → `JUMP 120` when line 12 becomes 120; anything else as it was.
fn retarget(text: &str, map: &BTreeMap<u32, u32>) -> String {
    let tokens: Vec<(Token<'_>, std::ops::Range<usize>)> =
        Token::lexer(text).spanned().map(|(t, r)| (t.unwrap_or(Token::Error), r)).collect();
    let mut out = text.to_string();
    // From the end, so earlier spans stay valid as the text changes length.
    for w in tokens.windows(2).rev() {
        if let [(Token::Jump, _), (Token::Int(n), range)] = w
            && let Some(new) = n.parse::<u32>().ok().and_then(|n| map.get(&n))
        {
            out.replace_range(range.clone(), &new.to_string());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_reads_back_as_it_was_written() {
        let mut p = Program::default();
        p.set(3, "MOVE A ; a note");
        p.set(7, "; only a comment");
        p.set(9, "top: END");
        assert_eq!(Program::from_text(&p.text()), Some(p));
        assert_eq!(Program::from_text("2 END\n1 END\n"), None);
        assert_eq!(Program::from_text("x END\n"), None);
    }

    #[test]
    fn list_takes_a_range_as_two_numbers() {
        assert_eq!(parse_list_range("4 6"), Ok(4..=6));
        assert_eq!(parse_list_range(" 4-6 "), Ok(4..=6));
        assert_eq!(parse_list_range("4"), Ok(4..=4));
        assert!(parse_list_range("6 4").unwrap_err().contains("`6 4`: the range runs backwards"));
        assert!(parse_list_range("4 6 8").is_err());
        assert!(parse_range("4 6").is_err(), "DELETE 4 6 is not a range");
    }

    #[test]
    fn renumbering_moves_jump_targets_with_their_lines() {
        let (mut p, _) = Program::from_rpl("5 MOVE A\n7 JUMP 5\n9 END\n").unwrap();
        p.renumber(10, 10).unwrap();
        assert_eq!(p.text(), "10 MOVE A\n20 JUMP 10\n30 END\n");
    }

    #[test]
    fn unnumbered_files_are_numbered_as_the_language_numbers_them() {
        let (p, dropped) = Program::from_rpl("; a comment\nloop:\nMOVE A\n\nJUMP 1\n").unwrap();
        assert_eq!(p.text(), "1 loop: MOVE A\n2 JUMP 1\n");
        assert_eq!(dropped, 2);
    }
}
