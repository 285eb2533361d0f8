//! The lexer. It never fails: a character outside the language becomes an
//! [`Token::Error`], and the parser reports it with the rest.

use logos::Logos;

use crate::span::{FileId, Span};

#[derive(Logos, Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[logos(skip r"[ \t\r\f]+")]
#[logos(skip(r";[^\n]*", allow_greedy = true))]
pub enum Token<'s> {
    #[token("move", ignore(case))]
    Move,
    /// A straight-line move; longest match keeps `MOVE` its own keyword.
    #[token("moves", ignore(case))]
    Moves,
    #[token("open", ignore(case))]
    Open,
    #[token("close", ignore(case))]
    Close,
    #[token("jump", ignore(case))]
    Jump,
    #[token("repeat", ignore(case))]
    Repeat,
    #[token("again", ignore(case))]
    Again,
    #[token("reset", ignore(case))]
    Reset,
    #[token("end", ignore(case))]
    End,
    #[token("mid", ignore(case))]
    Mid,
    /// Signed, so that `CLOSE -5` is told apart from a stray `-`.
    #[regex(r"[+-]?[0-9]+")]
    Int(&'s str),
    #[regex(r"[A-Za-z_][A-Za-z0-9_]*")]
    Ident(&'s str),
    #[token(":")]
    Colon,
    #[token("\n")]
    Newline,
    Error,
}

/// The keywords once, as `grammar/rpl.ebnf` spells them: those a
/// statement starts with, in the grammar's order, then those inside one.
macro_rules! keywords {
    (statements: [$($statement:literal),* $(,)?], inside: [$($inside:literal),* $(,)?] $(,)?) => {
        /// The keywords a statement starts with (`statement = move | moves
        /// | ...` in the grammar): what the parser expects first on a line,
        /// what the monitor takes as a program line and the editors offer.
        pub const STATEMENT_KEYWORDS: &[&str] = &[$($statement),*];
        /// Every keyword: the statements' and those inside a statement
        /// (`MID`). A test keeps the grammar, the editor grammar, this list
        /// and the lexer in step.
        pub const KEYWORDS: &[&str] = &[$($statement,)* $($inside),*];
    };
}

keywords!(
    statements: ["MOVE", "MOVES", "OPEN", "CLOSE", "JUMP", "REPEAT", "AGAIN", "RESET", "END"],
    inside: ["MID"],
);

pub fn is_keyword(word: &str) -> bool {
    KEYWORDS.iter().any(|k| k.eq_ignore_ascii_case(word))
}

/// Whether a statement starts with `word` (in any case).
pub fn is_statement_keyword(word: &str) -> bool {
    STATEMENT_KEYWORDS.iter().any(|k| k.eq_ignore_ascii_case(word))
}

/// Whether `word` can name a frame or a label in a program: the lexer
/// reads it, whole, as one name (so not as a keyword). The lexer's
/// pattern is the only definition of a name.
pub fn is_name(word: &str) -> bool {
    let mut tokens = Token::lexer(word);
    matches!(tokens.next(), Some(Ok(Token::Ident(s))) if s.len() == word.len()) && tokens.next().is_none()
}

impl std::fmt::Display for Token<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Token::Move => write!(f, "MOVE"),
            Token::Moves => write!(f, "MOVES"),
            Token::Open => write!(f, "OPEN"),
            Token::Close => write!(f, "CLOSE"),
            Token::Jump => write!(f, "JUMP"),
            Token::Repeat => write!(f, "REPEAT"),
            Token::Again => write!(f, "AGAIN"),
            Token::Reset => write!(f, "RESET"),
            Token::End => write!(f, "END"),
            Token::Mid => write!(f, "MID"),
            Token::Int(s) => write!(f, "number `{s}`"),
            Token::Ident(s) => write!(f, "name `{s}`"),
            Token::Colon => write!(f, "`:`"),
            Token::Newline => write!(f, "end of line"),
            Token::Error => write!(f, "invalid character"),
        }
    }
}

/// Lexes a whole file. Adjacent invalid characters merge into one
/// [`Token::Error`] so that `@@@` is one error, not three.
pub fn lex(file: FileId, text: &str) -> Vec<(Token<'_>, Span)> {
    let mut out: Vec<(Token<'_>, Span)> = Vec::new();
    for (tok, range) in Token::lexer(text).spanned() {
        let tok = tok.unwrap_or(Token::Error);
        let span = Span::new(file, range);
        match out.last_mut() {
            Some((Token::Error, last)) if tok == Token::Error && last.end == span.start => last.end = span.end,
            _ => out.push((tok, span)),
        }
    }
    out
}

/// `--emit tokens`: one token a line, `start..end KIND text`.
pub(crate) fn dump(tokens: &[(Token<'_>, Span)], text: &str) -> String {
    let mut s = String::new();
    for (tok, span) in tokens {
        let kind = match tok {
            Token::Int(_) => "INT",
            Token::Ident(_) => "IDENT",
            Token::Colon => "COLON",
            Token::Newline => "NEWLINE",
            Token::Error => "ERROR",
            _ => "KEYWORD",
        };
        let raw = text.get(span.range()).unwrap_or("");
        s.push_str(&format!("{}..{} {kind} {raw:?}\n", span.start, span.end));
    }
    s
}
