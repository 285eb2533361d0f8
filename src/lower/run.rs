//! Runs the control flow of a structurally valid program, producing the
//! linear IR. The program has no conditions, so its run is deterministic:
//! a control state (statement, loop counters) seen twice at a JUMP target means
//! the program cycles forever from there, which is detected exactly, not
//! guessed from a step cap.

use std::collections::HashMap;
use std::sync::Arc;

use super::diagnostics::{self, LoopShare};
use super::ir::{End, Ir, LoopIter, Loops, Op, OpKind, Pose, PoseId, StmtId};
use super::stack::{Frame, LoopStack};
use super::structure::Structure;
use crate::diag::{Diagnostic, Diagnostics};
use crate::syntax::ast::{PoseExpr, Program, StmtKind};

/// Control statements may run this many times the op limit before the run
/// is stopped: loops that do nothing must still end in bounded time.
const CONTROL_FACTOR: u64 = 16;

pub(super) struct Run {
    pub ir: Ir,
    /// Which statements ran at least once.
    pub visited: Vec<bool>,
}

/// The IR's pose of a MOVE's pose expression.
pub(super) fn pose(expr: &PoseExpr) -> Pose {
    match expr {
        PoseExpr::Compose(names) => Pose::Compose(names.clone()),
        PoseExpr::Mid(a, b) => Pose::Mid([a.clone(), b.clone()]),
    }
}

pub(super) fn run(program: &Program, s: &Structure, max_ops: usize, diags: &mut Diagnostics) -> Option<Run> {
    let stmts = &program.stmts;
    let mut pose_of = vec![None; stmts.len()];
    let mut poses = Vec::new();
    for (i, stmt) in stmts.iter().enumerate() {
        if let StmtKind::Move(expr) | StmtKind::Moves(expr) = &stmt.kind {
            pose_of[i] = Some(PoseId(poses.len() as u32));
            poses.push(pose(expr));
        }
    }
    let count_of = |r: usize| match stmts[r].kind {
        StmtKind::Repeat(c) => c.value,
        _ => 0,
    };
    let mut ops: Vec<Op> = Vec::new();
    let mut visited = vec![false; stmts.len()];
    let mut stack = LoopStack::default();
    // The loop iterations the next op runs in, innermost first; kept in
    // step with `stack`.
    let mut ctx: Option<Arc<Loops>> = None;
    let level = |f: &Frame, outer: Option<Arc<Loops>>| {
        let iter = LoopIter {
            repeat: StmtId(f.repeat as u32),
            repeat_span: stmts[f.repeat].span,
            repeat_line: stmts[f.repeat].line,
            iteration: f.iteration,
            count: count_of(f.repeat),
        };
        Some(Arc::new(Loops { iter, outer }))
    };
    let mut seen: HashMap<(usize, u32), usize> = HashMap::new();
    let mut ops_in = vec![0u64; stmts.len()];
    let mut control: u64 = 0;
    let control_limit = (max_ops as u64).saturating_mul(CONTROL_FACTOR).max(1 << 16);
    // States are looked up at the targets of backward JUMPs only: a run
    // that never ends must take some backward JUMP again and again (loops
    // and forward jumps alone always end), so a state repeats there.
    let mut is_target = vec![false; stmts.len()];
    for (j, t) in s.target.iter().enumerate() {
        if let Some(t) = t.filter(|&t| t <= j) {
            is_target[t] = true;
        }
    }
    let mut last_jump = None;
    let mut pc = 0;
    let end = loop {
        let Some(stmt) = stmts.get(pc) else { break End::FellOff };
        if is_target[pc] {
            let jump = last_jump.unwrap_or(stmt.span);
            let state = (pc, stack.id());
            match seen.get(&state) {
                Some(&k) if k == ops.len() => {
                    diags.push(diagnostics::empty_cycle(jump, Some(stmt.span).filter(|s| *s != jump)));
                    return None;
                }
                Some(&k) => break End::Cycle { to: k, jump },
                None => {
                    seen.insert(state, ops.len());
                }
            }
        }
        visited[pc] = true;
        let kind = match &stmt.kind {
            StmtKind::Move(_) => Some(OpKind::Move(pose_of[pc].expect("every MOVE has a pose"))),
            StmtKind::Moves(_) => Some(OpKind::Moves(pose_of[pc].expect("every MOVES has a pose"))),
            StmtKind::Open => Some(OpKind::Open),
            StmtKind::Close(c) => Some(OpKind::Close(c.value)),
            StmtKind::Reset => Some(OpKind::Reset),
            _ => None,
        };
        if let Some(kind) = kind {
            if ops.len() >= max_ops {
                diags.push(too_long(
                    program,
                    s,
                    stack.frames(),
                    &mut ops_in,
                    (max_ops, max_ops),
                    "operations",
                    stmt.span,
                ));
                return None;
            }
            let loops = ctx.clone();
            // Counted in the innermost loop only (the outer ones' totals
            // are summed when needed), so an op costs the same at any depth.
            if let Some(f) = stack.last() {
                ops_in[f.repeat] += 1;
            }
            ops.push(Op { kind, stmt: StmtId(pc as u32), span: stmt.span, loops });
            pc += 1;
            continue;
        }
        control += 1;
        if control > control_limit {
            diags.push(too_long(
                program,
                s,
                stack.frames(),
                &mut ops_in,
                (control_limit as usize, max_ops),
                "control statements",
                stmt.span,
            ));
            return None;
        }
        match &stmt.kind {
            StmtKind::End => break End::Stop { span: stmt.span },
            StmtKind::Repeat(c) => {
                let again = s.partner[pc].expect("structure checked");
                if c.value == 0 {
                    pc = again + 1;
                } else {
                    let f = Frame { repeat: pc, iteration: 1 };
                    ctx = level(&f, ctx.take());
                    stack.push(f);
                    pc += 1;
                }
            }
            StmtKind::Again => {
                let repeat = s.partner[pc].expect("structure checked");
                let top =
                    *stack.last().filter(|f| f.repeat == repeat).expect("a body is only entered through its REPEAT");
                let outer = ctx.as_ref().and_then(|l| l.outer.clone());
                if top.iteration < count_of(repeat) {
                    stack.next_iteration();
                    ctx = level(&Frame { iteration: top.iteration + 1, ..top }, outer);
                    pc = repeat + 1;
                } else {
                    stack.pop();
                    ctx = outer;
                    pc += 1;
                }
            }
            StmtKind::Jump(_) => {
                let t = s.target[pc].expect("structure checked");
                while stack.last().is_some_and(|f| !s.body_contains(f.repeat, t)) {
                    stack.pop();
                    ctx = ctx.and_then(|l| l.outer.clone());
                }
                last_jump = Some(stmt.span);
                pc = t;
            }
            _ => unreachable!("actions handled above"),
        }
    };
    Some(Run { ir: Ir { ops, poses, end }, visited })
}

fn too_long(
    program: &Program,
    s: &Structure,
    stack: &[Frame],
    ops_in: &mut [u64],
    (limit, max_ops): (usize, usize),
    what: &str,
    at: crate::span::Span,
) -> Diagnostic {
    // Each loop's ops include its nested loops': a nested REPEAT comes
    // after the one around it, so one backward pass sums them.
    for r in (0..ops_in.len()).rev() {
        if let Some(outer) = s.inner[r] {
            ops_in[outer] += ops_in[r];
        }
    }
    // The loops responsible: those open now, then those that produced most.
    let mut blame: Vec<usize> = stack.iter().rev().map(|f| f.repeat).collect();
    let mut others: Vec<usize> = (0..ops_in.len()).filter(|r| ops_in[*r] > 0 && !blame.contains(r)).collect();
    others.sort_by_key(|r| std::cmp::Reverse(ops_in[*r]));
    blame.extend(others);
    let loops = blame.into_iter().take(4).map(|r| {
        let count = match program.stmts[r].kind {
            StmtKind::Repeat(c) => c.value,
            _ => 0,
        };
        let share = match stack.iter().find(|f| f.repeat == r) {
            Some(f) => LoopShare::Open { iteration: f.iteration },
            None => LoopShare::Produced { ops: ops_in[r] },
        };
        (program.stmts[r].span, count, share)
    });
    diagnostics::too_long(limit, what, at, loops, max_ops)
}
