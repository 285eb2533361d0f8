//! The program as written: a flat list of statements, one a line, as in
//! the paper's editor. Loop structure and jump targets are resolved later,
//! in [`crate::lower`], because JUMP may cross them.

pub use crate::name::Name;
use crate::span::Span;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Count {
    pub value: u32,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum PoseExpr {
    /// `a b c`: the transform a · b · c.
    Compose(Vec<Name>),
    /// `a MID b`: halfway between two frames.
    Mid(Name, Name),
}

#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    Number(Count),
    Label(Name),
}

impl Target {
    pub fn span(&self) -> Span {
        match self {
            Target::Number(c) => c.span,
            Target::Label(n) => n.span,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum StmtKind {
    Move(PoseExpr),
    /// A straight-line move of the tip.
    Moves(PoseExpr),
    Open,
    Close(Count),
    Jump(Target),
    Repeat(Count),
    Again,
    Reset,
    End,
}

impl StmtKind {
    pub fn keyword(&self) -> &'static str {
        match self {
            StmtKind::Move(_) => "MOVE",
            StmtKind::Moves(_) => "MOVES",
            StmtKind::Open => "OPEN",
            StmtKind::Close(_) => "CLOSE",
            StmtKind::Jump(_) => "JUMP",
            StmtKind::Repeat(_) => "REPEAT",
            StmtKind::Again => "AGAIN",
            StmtKind::Reset => "RESET",
            StmtKind::End => "END",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Stmt {
    /// The line number written before it, if any.
    pub number: Option<Count>,
    /// The line of the file it is on, 1-based.
    pub line: u32,
    pub labels: Vec<Name>,
    pub kind: StmtKind,
    /// From the keyword to the last argument.
    pub span: Span,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Program {
    pub stmts: Vec<Stmt>,
}

impl std::fmt::Display for PoseExpr {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PoseExpr::Compose(names) => {
                let keys: Vec<&str> = names.iter().map(|n| n.key.as_str()).collect();
                write!(f, "{}", keys.join(" "))
            }
            PoseExpr::Mid(a, b) => write!(f, "{} mid {}", a.key, b.key),
        }
    }
}

impl std::fmt::Display for StmtKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.keyword())?;
        match self {
            StmtKind::Move(p) | StmtKind::Moves(p) => write!(f, " {p}"),
            StmtKind::Close(c) | StmtKind::Repeat(c) => write!(f, " {}", c.value),
            StmtKind::Jump(Target::Number(c)) => write!(f, " {}", c.value),
            StmtKind::Jump(Target::Label(n)) => write!(f, " {}", n.key),
            _ => Ok(()),
        }
    }
}

/// `--emit ast`: one statement a line.
pub(crate) fn dump(program: &Program) -> String {
    let mut s = String::new();
    for (i, stmt) in program.stmts.iter().enumerate() {
        let number = stmt.number.map_or("-".to_string(), |n| n.value.to_string());
        let labels: String = stmt.labels.iter().map(|l| format!("{}: ", l.key)).collect();
        s.push_str(&format!(
            "stmt {} (number {number}, line {}, bytes {}..{}): {labels}{}\n",
            i + 1,
            stmt.line,
            stmt.span.start,
            stmt.span.end,
            stmt.kind
        ));
    }
    s
}
