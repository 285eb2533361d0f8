//! IR to checked motion: every MOVE through the inverse kinematics and the
//! limit checks of the paper's Table 2, then joint-interpolated into
//! samples of motor counts. Entry: [`plan`].

mod arm;
pub(crate) mod diagnostics;
pub(crate) mod dump;
pub mod executed;
pub mod interp;
pub mod line;
mod report;
mod straight;
use report::frame_labels;
mod table;
mod unresolved;
pub use unresolved::check_unresolved;
mod unsolved;

use std::sync::Arc;

use rhino_drive::{JOINTS, MOTORS, Motor, SegmentKind};

use crate::diag::{Code, Diagnostic, Diagnostics};
use crate::hash::FastMap;
use crate::kin::{Arm, Config, Links};
use crate::lower::ir::{End, Ir, Op, OpKind, PoseId, StmtId};
use crate::resolve::Target;
use crate::robot::Profile;
pub use interp::Counts;

/// The motion of one executed op that moves something.
#[derive(Clone, Debug)]
pub struct Segment {
    /// The IR op that produced it.
    pub op: usize,
    pub kind: SegmentKind,
    pub start_links: Links,
    pub end_links: Links,
    /// The samples, shared by every segment copied from the same plan (a
    /// loop's passes), so a copy costs no allocation and no sample's
    /// memory is held twice.
    path: Arc<Path>,
}

/// A segment's samples.
#[derive(Debug)]
struct Path {
    samples: Vec<Counts>,
    fractions: Vec<f64>,
    links: Vec<Links>,
}

impl Segment {
    /// A segment of `samples` (absolute counts after each; the last is
    /// the segment's end), each `fractions` of the way from `start_links`
    /// to `end_links`; for a MOVES, `links` holds each sample's link
    /// angles (empty for the other kinds).
    pub fn new(
        op: usize,
        kind: SegmentKind,
        start_links: Links,
        end_links: Links,
        samples: Vec<Counts>,
        fractions: Vec<f64>,
        links: Vec<Links>,
    ) -> Segment {
        debug_assert_eq!(samples.len(), fractions.len());
        Segment { op, kind, start_links, end_links, path: Arc::new(Path { samples, fractions, links }) }
    }

    /// Absolute counts after each sample; the last is the segment's end.
    pub fn samples(&self) -> &[Counts] {
        &self.path.samples
    }

    /// Per sample, how far along the links are (1.0 from the first gripper
    /// sample on); for a MOVES, how far along its line.
    pub fn fractions(&self) -> &[f64] {
        &self.path.fractions
    }

    /// The link angles at sample `k`.
    pub fn links_at(&self, k: usize) -> Links {
        match self.path.links.get(k) {
            Some(q) => *q,
            None => interp::lerp(&self.start_links, &self.end_links, self.path.fractions[k]),
        }
    }

    pub fn end_counts(&self) -> Counts {
        *self.samples().last().expect("a segment has samples")
    }

    /// Whether the two segments hold the very same samples (one was copied
    /// from the other's plan): then they are equal without comparing them.
    pub fn shares_samples(&self, other: &Segment) -> bool {
        Arc::ptr_eq(&self.path, &other.path)
    }

    /// Identifies the samples held, while the segment lives: equal for
    /// segments that [share them](Segment::shares_samples).
    pub(crate) fn samples_id(&self) -> usize {
        Arc::as_ptr(&self.path) as usize
    }
}

#[derive(Clone, Debug)]
pub struct Motion {
    /// Counts at the start: the reference position, gripper open.
    pub start: Counts,
    pub segments: Vec<Segment>,
    /// For a program that cycles: the segments from this index on repeat
    /// forever, each repetition ending where it began.
    pub cycle_from: Option<usize>,
    /// Every error met, in the order the ops ran: with errors the motion
    /// holds what could be planned (for the simulator to show), and is
    /// not to be played.
    pub failures: Vec<Failure>,
}

/// An error at an op: where in the motion it falls.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// The IR op.
    pub op: usize,
    /// The index its segment has (a move along which the error was found)
    /// or would have had (a move that could not be planned at all).
    pub segment: usize,
    /// For an error found along a move: its sample.
    pub sample: Option<usize>,
    /// The error itself, as the diagnostics hold it: shared by the
    /// failures of a loop's passes that repeat it word for word.
    pub diagnostic: Arc<Diagnostic>,
}

impl Motion {
    pub fn samples(&self) -> usize {
        self.segments.iter().map(|s| s.samples().len()).sum()
    }
}

#[derive(Clone, Copy, PartialEq)]
struct State {
    links: Links,
    counts: Counts,
    config: Option<Config>,
}

/// A [`State`] as a hash key: the link angles by their bits.
type StateKey = ([u64; JOINTS], Counts, Option<Config>);

impl State {
    fn key(&self) -> StateKey {
        (self.links.map(f64::to_bits), self.counts, self.config)
    }
}

struct Planner<'a> {
    targets: &'a [Target],
    profile: &'a Profile,
    arm: &'a Arm,
    /// How the controller executes a step.
    path: executed::StepPath,
    motors: [Motor; JOINTS],
    gripper: Motor,
    open: i64,
    max_step: i64,
    segments: Vec<Segment>,
    /// One diagnostic per (statement, code); the count of repeats.
    shown: crate::repeats::PerStatement,
    /// Ops already planned cleanly from a state: the segments they made
    /// (a range of `segments`) and the state after. Planning is a function
    /// of the op and the state alone, so a loop whose passes start alike
    /// is planned once and copied: exact, not an approximation.
    planned: FastMap<(OpKind, StateKey), (std::ops::Range<usize>, State)>,
    /// Per pose, the first pose with the same transform: a plan depends on
    /// the target's transform alone (its frames only name it in
    /// diagnostics), so MOVEs of different statements to one place from
    /// one state are planned once, as a loop's passes are.
    alike: Vec<PoseId>,
    reuse: bool,
    /// Poses the world could not resolve, by index: checked around, not
    /// planned (see [`check_unresolved`]); empty when every one resolved.
    unresolved: &'a [bool],
    /// An unresolved MOVE left the arm where nothing says.
    lost: bool,
    /// Diagnostics reported so far, repeats included.
    reports: usize,
    failures: Vec<Failure>,
    /// The last error of each statement and code, for its repeats to share.
    failed: FastMap<(StmtId, &'static Code), Arc<Diagnostic>>,
}

/// How many extra passes over a cycle may pass before its motion repeats.
const CYCLE_PASSES: usize = 4;

/// `targets[k]` is where the MOVEs of pose k go (see [`crate::resolve`]).
/// The motion of the whole program; with errors (see
/// [`Motion::failures`]), what of it could be planned.
pub fn plan(ir: &Ir, targets: &[Target], profile: &Profile, arm: &Arm) -> (Motion, Diagnostics) {
    plan_with(ir, targets, &[], profile, arm, true)
}

/// [`plan`], with the reuse of earlier plans (`Planner::planned`) on or
/// off, and the poses left unresolved.
fn plan_with(
    ir: &Ir,
    targets: &[Target],
    unresolved: &[bool],
    profile: &Profile,
    arm: &Arm,
    reuse: bool,
) -> (Motion, Diagnostics) {
    let d = &profile.drive;
    let mut start = [0; MOTORS];
    let open = i64::from(d.gripper.open_counts);
    start[d.gripper.motor.index()] = open;
    let Some(path) = executed::StepPath::new(profile) else {
        // The profile's check refuses a coupling that cannot be inverted.
        let d = crate::robot::diagnostics::coupling_singular();
        return (Motion { start, segments: Vec::new(), cycle_from: None, failures: Vec::new() }, Diagnostics(vec![d]));
    };
    let mut p = Planner {
        targets,
        profile,
        arm,
        path,
        motors: std::array::from_fn(|i| d.motors[i].motor),
        gripper: d.gripper.motor,
        open,
        max_step: i64::from(d.controller.max_counts_per_command),
        // An op makes at most one segment each time it runs (a cycle's
        // passes run some again): the list rarely grows and is copied.
        segments: Vec::with_capacity(ir.ops.len()),
        shown: Default::default(),
        planned: FastMap::default(),
        alike: alike(targets),
        reuse,
        unresolved,
        lost: false,
        reports: 0,
        failures: Vec::new(),
        failed: FastMap::default(),
    };
    let mut state = State { links: [0.0; JOINTS], counts: start, config: None };
    let mut cycle_from = None;
    match ir.end {
        End::Cycle { to, jump } => {
            let mut entry = (state, 0);
            for (i, op) in ir.ops.iter().enumerate() {
                if i == to {
                    entry = (state, p.segments.len());
                }
                state = p.op(i, op, state);
            }
            for _ in 0..=CYCLE_PASSES {
                if same(&state, &entry.0) {
                    cycle_from = Some(entry.1);
                    break;
                }
                entry = (state, p.segments.len());
                for (i, op) in ir.ops.iter().enumerate().skip(to) {
                    state = p.op(i, op, state);
                }
            }
            // A cycle whose passes move nothing (the arm is already where
            // each of its statements puts it) repeats no segment: the arm
            // holds still, and so does a file that ends after the first pass.
            if cycle_from == Some(p.segments.len()) {
                cycle_from = None;
                p.shown.push_plain(diagnostics::idle_cycle(jump));
            } else if cycle_from.is_none() {
                p.shown.push_plain(diagnostics::cycle_unsettled(jump));
            }
        }
        _ => {
            for (i, op) in ir.ops.iter().enumerate() {
                state = p.op(i, op, state);
            }
        }
    }
    let diags = p.shown.finish();
    (Motion { start, segments: p.segments, cycle_from, failures: p.failures }, diags)
}

/// Per pose, the first pose whose target has the same transform, bit for bit.
fn alike(targets: &[Target]) -> Vec<PoseId> {
    let mut first: FastMap<[u64; 7], PoseId> = FastMap::default();
    targets
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let (p, r) = (t.transform.translation.vector, t.transform.rotation.coords);
            let bits = [p.x, p.y, p.z, r.x, r.y, r.z, r.w].map(f64::to_bits);
            *first.entry(bits).or_insert(PoseId(i as u32))
        })
        .collect()
}

fn same(a: &State, b: &State) -> bool {
    a.counts == b.counts && a.links == b.links
}

impl Planner<'_> {
    /// Plans op `index` from `state`, or copies what the same op planned
    /// from the same state before. Only a plan that reported nothing is
    /// reused, so every diagnostic and its count of repeats stays as if
    /// each op were planned anew.
    fn op(&mut self, index: usize, op: &Op, state: State) -> State {
        // Around an unresolved pose nothing is reused or kept: the state
        // does not say that the arm is lost.
        if self.around(op) {
            return self.plan_op(index, op, state);
        }
        let kind = match op.kind {
            OpKind::Move(p) => OpKind::Move(self.alike[p.0 as usize]),
            OpKind::Moves(p) => OpKind::Moves(self.alike[p.0 as usize]),
            ref other => other.clone(),
        };
        let key = (kind, state.key());
        if let Some((range, after)) = self.planned.get(&key).cloned() {
            for k in range {
                let seg = Segment { op: index, ..self.segments[k].clone() };
                self.segments.push(seg);
            }
            return after;
        }
        let (segments, reports) = (self.segments.len(), self.reports);
        let after = self.plan_op(index, op, state);
        if self.reuse && self.reports == reports {
            self.planned.insert(key, (segments..self.segments.len(), after));
        }
        after
    }

    fn plan_op(&mut self, index: usize, op: &Op, state: State) -> State {
        if self.around(op) {
            return self.around_unresolved(index, op, state);
        }
        match &op.kind {
            OpKind::Move(pid) => self.move_to(index, op, &self.targets[pid.0 as usize], state),
            OpKind::Moves(pid) => self.moves_to(index, op, &self.targets[pid.0 as usize], state),
            OpKind::Open => self.gripper(index, self.open, state),
            OpKind::Close(n) => {
                if !self.close_within(index, op, *n) {
                    return state;
                }
                self.gripper(index, self.open + i64::from(*n), state)
            }
            OpKind::Reset => {
                let home = [0.0; JOINTS];
                let (mut samples, mut fractions) = self.arm_samples(index, op, None, &state, &home);
                let after = samples.last().copied().unwrap_or(state.counts);
                for c in interp::single(self.gripper, self.open, &after, self.max_step) {
                    samples.push(c);
                    fractions.push(1.0);
                }
                let counts = samples.last().copied().unwrap_or(state.counts);
                if !samples.is_empty() {
                    let seg =
                        Segment::new(index, SegmentKind::Reset, state.links, home, samples, fractions, Vec::new());
                    self.segments.push(seg);
                }
                State { links: home, counts, config: None }
            }
        }
    }

    /// Whether `CLOSE n` is within the gripper's travel (E0606 if not).
    fn close_within(&mut self, index: usize, op: &Op, n: u32) -> bool {
        let max = i64::from(self.profile.drive.gripper.max_close_counts);
        if i64::from(n) <= max {
            return true;
        }
        let d = diagnostics::close_too_far(n, max, self.profile.name(), op.span);
        self.report(index, op, d, None);
        false
    }

    fn gripper(&mut self, index: usize, target: i64, state: State) -> State {
        let samples = interp::single(self.gripper, target, &state.counts, self.max_step);
        let Some(&counts) = samples.last() else { return state };
        let fractions = vec![1.0; samples.len()];
        let seg = Segment::new(index, SegmentKind::Gripper, state.links, state.links, samples, fractions, Vec::new());
        self.segments.push(seg);
        State { counts, ..state }
    }
}

#[cfg(test)]
mod tests;
