//! The parser: chumsky over the lexer's tokens, one line at a time. A
//! statement is one line, so recovery is exact: a bad line is reported and
//! the next line is parsed as if nothing happened.

use chumsky::error::{Rich, RichPattern, RichReason};
use chumsky::input::{Input, ValueInput};
use chumsky::prelude::*;

use super::ast::{Count, Name, PoseExpr, Program, Stmt, StmtKind, Target};
use super::diagnostics;
use super::token::{STATEMENT_KEYWORDS, Token};
use crate::diag::{Diagnostic, Diagnostics};
use crate::span::{FileId, Span};
use crate::suggest::did_you_mean;

/// One line as the grammar sees it, before numbers are checked.
#[derive(Clone, Debug)]
struct RawLine<'s> {
    number: Option<(&'s str, SimpleSpan)>,
    labels: Vec<(&'s str, SimpleSpan)>,
    stmt: Option<(RawKind<'s>, SimpleSpan)>,
}

#[derive(Clone, Debug)]
enum RawKind<'s> {
    Move(RawPose<'s>),
    Moves(RawPose<'s>),
    Open,
    Close((&'s str, SimpleSpan)),
    Jump(RawTarget<'s>),
    Repeat((&'s str, SimpleSpan)),
    Again,
    Reset,
    End,
}

#[derive(Clone, Debug)]
enum RawPose<'s> {
    Compose(Vec<(&'s str, SimpleSpan)>),
    Mid((&'s str, SimpleSpan), (&'s str, SimpleSpan)),
}

#[derive(Clone, Debug)]
enum RawTarget<'s> {
    Number((&'s str, SimpleSpan)),
    Label((&'s str, SimpleSpan)),
}

type Extra<'t, 's> = extra::Err<Rich<'t, Token<'s>, SimpleSpan>>;

fn line<'t, 's: 't, I>() -> impl Parser<'t, I, RawLine<'s>, Extra<'t, 's>>
where
    I: ValueInput<'t, Token = Token<'s>, Span = SimpleSpan>,
{
    let int = select! { Token::Int(s) => s }.map_with(|s, e| (s, e.span()));
    let ident = select! { Token::Ident(s) => s }.map_with(|s, e| (s, e.span()));
    let frame = ident.labelled("a frame name");

    let pose = frame.then_ignore(just(Token::Mid)).then(frame).map(|(a, b)| RawPose::Mid(a, b)).or(frame
        .repeated()
        .at_least(1)
        .collect()
        .map(RawPose::Compose));

    let stmt = choice((
        just(Token::Move).ignore_then(pose).map(RawKind::Move),
        just(Token::Moves).ignore_then(pose).map(RawKind::Moves),
        just(Token::Open).to(RawKind::Open),
        just(Token::Close).ignore_then(int.labelled("the closing amount (a number)")).map(RawKind::Close),
        just(Token::Jump)
            .ignore_then(
                int.map(RawTarget::Number).or(ident.map(RawTarget::Label)).labelled("a statement number or label"),
            )
            .map(RawKind::Jump),
        just(Token::Repeat).ignore_then(int.labelled("the repeat count (a number)")).map(RawKind::Repeat),
        just(Token::Again).to(RawKind::Again),
        just(Token::Reset).to(RawKind::Reset),
        just(Token::End).to(RawKind::End),
    ))
    .map_with(|kind, e| (kind, e.span()))
    .labelled("a statement");

    let label = ident.then_ignore(just(Token::Colon));

    int.or_not()
        .then(label.repeated().collect::<Vec<_>>())
        .then(stmt.or_not())
        .then_ignore(end())
        .map(|((number, labels), stmt)| RawLine { number, labels, stmt })
}

/// Parses a file's tokens into a program, reporting every bad line.
pub fn parse(file: FileId, tokens: &[(Token<'_>, Span)]) -> (Program, Diagnostics) {
    let mut diags = Diagnostics::default();
    let mut program = Program::default();
    let mut pending_labels: Vec<Name> = Vec::new();
    for (number, line_tokens) in (1..).zip(tokens.split(|(t, _)| *t == Token::Newline)) {
        if line_tokens.is_empty() {
            continue;
        }
        if let Some(d) = lex_errors(line_tokens) {
            diags.extend(d);
            continue;
        }
        if let Some(d) = unknown_statement(line_tokens) {
            diags.push(d);
            continue;
        }
        let simple: Vec<(Token<'_>, SimpleSpan)> =
            line_tokens.iter().map(|(t, s)| (*t, SimpleSpan::from(s.range()))).collect();
        let last = line_tokens.last().map_or(0, |(_, s)| s.end as usize);
        let input = simple.as_slice().map(SimpleSpan::from(last..last), |(t, s)| (t, s));
        match line().parse(input).into_result() {
            Ok(raw) => build(file, number, raw, &mut program, &mut pending_labels, &mut diags),
            Err(errs) => diags.extend(errs.into_iter().map(|e| syntax_error(file, e))),
        }
    }
    if let Some(first) = pending_labels.first() {
        diags.push(diagnostics::label_alone(&first.text, first.span));
    }
    (program, diags)
}

fn lex_errors(line: &[(Token<'_>, Span)]) -> Option<Vec<Diagnostic>> {
    let errors: Vec<Diagnostic> =
        line.iter().filter(|(t, _)| *t == Token::Error).map(|(_, span)| diagnostics::unexpected_char(*span)).collect();
    (!errors.is_empty()).then_some(errors)
}

/// A line whose first word (after its number) is a name that is not a
/// label: the most common slip is a misspelt keyword, so say so directly.
fn unknown_statement(line: &[(Token<'_>, Span)]) -> Option<Diagnostic> {
    let rest = match line {
        [(Token::Int(_), _), rest @ ..] => rest,
        rest => rest,
    };
    let [(Token::Ident(word), span), next @ ..] = rest else {
        return None;
    };
    if matches!(next.first(), Some((Token::Colon, _))) {
        return None;
    }
    let help = did_you_mean(word, STATEMENT_KEYWORDS.iter().copied());
    Some(diagnostics::not_a_statement(word, *span, STATEMENT_KEYWORDS, help))
}

fn pattern(p: &RichPattern<'_, Token<'_>>) -> String {
    match p {
        RichPattern::Token(t) => t.to_string(),
        RichPattern::Label(l) => l.to_string(),
        RichPattern::Identifier(i) => format!("`{i}`"),
        RichPattern::EndOfInput => "end of line".to_string(),
        RichPattern::Any | RichPattern::SomethingElse => "something else".to_string(),
        #[allow(unreachable_patterns)]
        _ => "something else".to_string(),
    }
}

/// "a", "a or b", "one of a, b or c".
pub(crate) fn one_of(mut items: Vec<String>) -> String {
    items.sort();
    items.dedup();
    match items.len() {
        0 => "something else".to_string(),
        1 => items.remove(0),
        n => format!("one of {} or {}", items[..n - 1].join(", "), items[n - 1]),
    }
}

fn syntax_error(file: FileId, e: Rich<'_, Token<'_>, SimpleSpan>) -> Diagnostic {
    let span = Span::new(file, e.span().into_range());
    let (expected, found) = match e.reason() {
        RichReason::ExpectedFound { expected, found } => (
            one_of(expected.iter().map(pattern).collect()),
            found.as_deref().map_or("the end of the line".to_string(), |t| t.to_string()),
        ),
        RichReason::Custom(msg) => (msg.to_string(), String::new()),
    };
    let keyword = expected.contains("a frame name") && super::token::is_keyword(&found);
    diagnostics::unexpected_token(span, &expected, &found, keyword)
}

fn count(file: FileId, (text, span): (&str, SimpleSpan), what: &str, diags: &mut Diagnostics) -> Count {
    let span = Span::new(file, span.into_range());
    let value = match text.parse::<i64>() {
        Ok(v) if v < 0 => {
            diags.push(diagnostics::negative(what, text, span));
            0
        }
        Ok(v) if v <= u32::MAX as i64 => v as u32,
        _ => {
            diags.push(diagnostics::number_range(what, text, span));
            u32::MAX
        }
    };
    Count { value, span }
}

fn build(
    file: FileId,
    line: u32,
    raw: RawLine<'_>,
    program: &mut Program,
    pending: &mut Vec<Name>,
    diags: &mut Diagnostics,
) {
    let name = |(text, span): (&str, SimpleSpan)| Name::new(text, Span::new(file, span.into_range()));
    let number = raw.number.map(|n| count(file, n, "a statement number", diags));
    pending.extend(raw.labels.into_iter().map(name));
    let Some((kind, span)) = raw.stmt else {
        if let Some(n) = number {
            diags.push(diagnostics::number_alone(n.value, n.span));
        }
        return;
    };
    let kind = match kind {
        RawKind::Move(RawPose::Compose(names)) => {
            StmtKind::Move(PoseExpr::Compose(names.into_iter().map(name).collect()))
        }
        RawKind::Move(RawPose::Mid(a, b)) => StmtKind::Move(PoseExpr::Mid(name(a), name(b))),
        RawKind::Moves(RawPose::Compose(names)) => {
            StmtKind::Moves(PoseExpr::Compose(names.into_iter().map(name).collect()))
        }
        RawKind::Moves(RawPose::Mid(a, b)) => StmtKind::Moves(PoseExpr::Mid(name(a), name(b))),
        RawKind::Open => StmtKind::Open,
        RawKind::Close(n) => StmtKind::Close(count(file, n, "the closing amount", diags)),
        RawKind::Jump(RawTarget::Number(n)) => {
            StmtKind::Jump(Target::Number(count(file, n, "a statement number", diags)))
        }
        RawKind::Jump(RawTarget::Label(l)) => StmtKind::Jump(Target::Label(name(l))),
        RawKind::Repeat(n) => StmtKind::Repeat(count(file, n, "the repeat count", diags)),
        RawKind::Again => StmtKind::Again,
        RawKind::Reset => StmtKind::Reset,
        RawKind::End => StmtKind::End,
    };
    program.stmts.push(Stmt {
        number,
        line,
        labels: std::mem::take(pending),
        kind,
        span: Span::new(file, span.into_range()),
    });
}
