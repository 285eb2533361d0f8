//! AST to linear IR: check the program's structure, then run its control
//! flow. Entry: [`lower`].

mod diagnostics;
pub mod ir;
mod run;
mod stack;
mod structure;

use crate::diag::Diagnostics;
use crate::syntax::ast::{Program, StmtKind};
use ir::{End, Ir};

pub const DEFAULT_MAX_OPS: usize = 1_000_000;

/// The pose of every MOVE that parsed, in order: what the frames of a
/// program can be checked on when its structure cannot be lowered.
pub fn poses(program: &Program) -> Vec<ir::Pose> {
    program
        .stmts
        .iter()
        .filter_map(|s| match &s.kind {
            StmtKind::Move(expr) | StmtKind::Moves(expr) => Some(run::pose(expr)),
            _ => None,
        })
        .collect()
}

pub fn lower(program: &Program, max_ops: usize) -> (Option<Ir>, Diagnostics) {
    let mut diags = Diagnostics::default();
    let s = structure::analyse(program, &mut diags);
    if diags.has_errors() {
        return (None, diags);
    }
    let Some(run) = run::run(program, &s, max_ops, &mut diags) else {
        return (None, diags);
    };
    if run.ir.end == End::FellOff {
        diags.push(diagnostics::missing_end(program.stmts.last().map(|s| s.span)));
    }
    unreachable(program, &run.visited, &mut diags);
    (Some(run.ir), diags)
}

/// One warning per run of consecutive statements that never ran. A last
/// END is exempt: ending the file with END is good form even in a program
/// that cycles forever.
fn unreachable(program: &Program, visited: &[bool], diags: &mut Diagnostics) {
    let n = program.stmts.len();
    let exempt = |i: usize| i + 1 == n && program.stmts[i].kind == StmtKind::End;
    let mut i = 0;
    while i < n {
        if visited[i] || exempt(i) {
            i += 1;
            continue;
        }
        let start = i;
        while i < n && !visited[i] && !exempt(i) {
            i += 1;
        }
        let (first, last) = (&program.stmts[start], &program.stmts[i - 1]);
        let count = i - start;
        diags.push(diagnostics::unreachable(count, first.kind.keyword(), first.span.to(last.span)));
    }
}
