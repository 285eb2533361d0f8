//! The linear motion IR: the exact sequence of actions the program
//! performs, loops and jumps already run. Every op keeps the span of the
//! statement that produced it and which iteration of which loop it is.

use std::sync::Arc;

use crate::name::Name;
use crate::source::SourceMap;
use crate::span::Span;

/// Index of a statement in [`crate::syntax::ast::Program::stmts`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct StmtId(pub u32);

/// Index of a pose in [`Ir::poses`]: one per MOVE statement, shared by
/// every op that statement produces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PoseId(pub u32);

/// One level of loop context: iteration `iteration` (1-based) of `count`
/// of the REPEAT statement `repeat`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct LoopIter {
    pub repeat: StmtId,
    pub repeat_span: Span,
    /// The REPEAT's line, for messages.
    pub repeat_line: u32,
    pub iteration: u32,
    pub count: u32,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum OpKind {
    Move(PoseId),
    /// A straight-line move of the tip to the pose.
    Moves(PoseId),
    Open,
    Close(u32),
    Reset,
}

impl OpKind {
    /// The pose a MOVE or MOVES goes to.
    pub fn pose(&self) -> Option<PoseId> {
        match self {
            OpKind::Move(p) | OpKind::Moves(p) => Some(*p),
            _ => None,
        }
    }
}

#[derive(Clone, Debug)]
pub struct Op {
    pub kind: OpKind,
    pub stmt: StmtId,
    pub span: Span,
    /// The innermost loop iteration the op runs in, if any.
    pub loops: Option<Arc<Loops>>,
}

impl Op {
    /// The loop iterations the op runs in, outermost first.
    pub fn loop_iters(&self) -> Vec<LoopIter> {
        let mut out = Vec::new();
        let mut at = self.loops.as_deref();
        while let Some(l) = at {
            out.push(l.iter);
            at = l.outer.as_deref();
        }
        out.reverse();
        out
    }
}

/// A loop iteration and the iterations around it: a list that shares its
/// tail, so a new iteration costs one node however deep the nesting, and
/// the IR's memory grows with the ops, not with ops × depth.
#[derive(Debug)]
pub struct Loops {
    pub iter: LoopIter,
    pub outer: Option<Arc<Loops>>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum End {
    /// END ran.
    Stop { span: Span },
    /// The last statement ran without an END (warned).
    FellOff,
    /// The program never ends: after the last op it goes on at op `to`
    /// forever. `jump` is the JUMP that closes the cycle.
    Cycle { to: usize, jump: Span },
}

/// The pose a MOVE statement names; its ops carry the statement's span.
#[derive(Clone, Debug)]
pub enum Pose {
    /// `a b c`: the transform a · b · c.
    Compose(Vec<Name>),
    /// `a MID b`: halfway between two frames.
    Mid([Name; 2]),
}

impl Pose {
    /// The frames named, in order.
    pub fn frames(&self) -> &[Name] {
        match self {
            Pose::Compose(names) => names,
            Pose::Mid(pair) => pair,
        }
    }

    /// As written: `PIN1 approach`, `a MID b`.
    pub fn text(&self) -> String {
        self.join(|n| &n.text, "MID")
    }

    fn join<'a>(&'a self, name: impl Fn(&'a Name) -> &'a str, mid: &str) -> String {
        let names: Vec<&str> = self.frames().iter().map(name).collect();
        match self {
            Pose::Compose(_) => names.join(" "),
            Pose::Mid(_) => names.join(&format!(" {mid} ")),
        }
    }
}

/// By key: `pin1 approach`, `a mid b`.
impl std::fmt::Display for Pose {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.join(|n| &n.key, "mid"))
    }
}

#[derive(Clone, Debug)]
pub struct Ir {
    pub ops: Vec<Op>,
    pub poses: Vec<Pose>,
    pub end: End,
}

impl Ir {
    pub fn pose(&self, id: PoseId) -> &Pose {
        &self.poses[id.0 as usize]
    }

    pub fn motions(&self) -> usize {
        self.ops.iter().filter(|op| op.kind.pose().is_some()).count()
    }
}

/// `--emit ir`: one op a line, then how the program ends.
pub(crate) fn dump(ir: &Ir, map: &SourceMap) -> String {
    let line = |span: Span| map.line_col(span.file, span.start as usize).0;
    let mut s = String::new();
    for (i, op) in ir.ops.iter().enumerate() {
        let what = match &op.kind {
            OpKind::Move(p) => format!("MOVE {}", ir.pose(*p)),
            OpKind::Moves(p) => format!("MOVES {}", ir.pose(*p)),
            OpKind::Open => "OPEN".to_string(),
            OpKind::Close(n) => format!("CLOSE {n}"),
            OpKind::Reset => "RESET".to_string(),
        };
        let mut ctx = format!("line {}", line(op.span));
        for l in op.loop_iters() {
            ctx.push_str(&format!(", loop@{} {}/{}", l.repeat_line, l.iteration, l.count));
        }
        s.push_str(&format!("{i:>6}  {what:<28} ; {ctx}\n"));
    }
    match &ir.end {
        End::Stop { span } => s.push_str(&format!("end: END at line {}\n", line(*span))),
        End::FellOff => s.push_str("end: past the last statement\n"),
        End::Cycle { to, jump } => {
            s.push_str(&format!("cycle: repeat from op {to} forever (JUMP at line {})\n", line(*jump)))
        }
    }
    s
}
