//! The straight line of a MOVES: the tip from the current pose to the
//! target along the segment between them, its orientation turned by slerp,
//! the arm kept in one configuration. Entry: [`plan`].
//!
//! Two passes. The scan solves the line at points no farther apart than
//! the tolerance (and a tolerance's worth of turn at the tip), each
//! continuing the one before: it finds where the line first leaves the
//! arm's reach, orientations or limits, or where the arm would spin about
//! its waist. Then the samples: from each sample, the farthest scanned
//! point whose step keeps every motor within the controller's step and the
//! tip within the tolerance of the line all along the step as the
//! controller executes it (each motor at its own speed: a staircase in
//! counts, [`super::executed`]), by the forward kinematics of the rounded
//! counts themselves; where even the next scanned point is too far, the
//! step is halved until it holds. A step of at most a count a motor that
//! still does not hold is as close as the arm's counts come to the line
//! there: [`Fault::Tolerance`].

use nalgebra::{Isometry3, Point3, UnitQuaternion};
use rhino_drive::{JOINTS, Motor};

use super::executed::StepPath;
use super::interp::Counts;
use crate::kin::{Arm, Config, IkError, Links, Violation, wrap};

/// The least distance (mm) from the waist axis at which a line may pass
/// the arm's waist point while its waist turns more than [`SPIN_DEG`].
pub const SPIN_MM: f64 = 10.0;
/// How far the waist may turn near the axis before it is a spin.
pub const SPIN_DEG: f64 = 30.0;
/// The most points the scan solves (a line within reach at the finest
/// tolerance needs a few hundred thousand at most).
const MAX_GRID: usize = 400_000;
/// A step this short (mm of line, or its turn at 200 mm) that still fails
/// is a jump of the arm, not a curve to follow.
const FINEST_MM: f64 = 1e-6;
/// A link turning more than this (radians, 45°) between two scanned
/// points, a tolerance apart, jumps.
const JUMP_RAD: f64 = std::f64::consts::FRAC_PI_4;
/// The lever (mm) that turns a rotation into a distance at the tip, for
/// spacing the scan of a line that mostly turns.
const LEVER_MM: f64 = 200.0;

/// The line: positions lerped, rotations slerped, by the fraction `s`.
pub struct Line {
    from: Isometry3<f64>,
    to: Isometry3<f64>,
    /// The turn from the start's rotation to the target's, radians.
    pub angle: f64,
    /// mm.
    pub length: f64,
}

impl Line {
    /// `None` when the rotations are half a turn apart: no unique turn
    /// leads from one to the other.
    pub fn new(from: &Isometry3<f64>, to: &Isometry3<f64>) -> Option<Line> {
        let angle = from.rotation.angle_to(&to.rotation);
        if angle > std::f64::consts::PI - 1e-6 {
            return None;
        }
        let length = (to.translation.vector - from.translation.vector).norm();
        Some(Line { from: *from, to: *to, angle, length })
    }

    /// The pose at fraction `s` along the line.
    pub fn at(&self, s: f64) -> Isometry3<f64> {
        if s <= 0.0 {
            return self.from;
        }
        if s >= 1.0 {
            return self.to;
        }
        let p = self.from.translation.vector.lerp(&self.to.translation.vector, s);
        let r: UnitQuaternion<f64> = if self.angle < 1e-12 {
            self.from.rotation
        } else {
            self.from.rotation.try_slerp(&self.to.rotation, s, 1e-15).unwrap_or(self.from.rotation)
        };
        Isometry3::from_parts(p.into(), r)
    }

    /// How far `p` is from the segment, mm.
    pub fn distance(&self, p: &Point3<f64>) -> f64 {
        let (a, b) = (self.from.translation.vector, self.to.translation.vector);
        let d = b - a;
        let len2 = d.norm_squared();
        let t = if len2 > 0.0 { ((p.coords - a).dot(&d) / len2).clamp(0.0, 1.0) } else { 0.0 };
        (p.coords - (a + d * t)).norm()
    }

    /// mm from the start at fraction `s`.
    pub fn mm(&self, s: f64) -> f64 {
        self.length * s
    }
}

/// Why a line cannot be made; positions are mm from its start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fault {
    /// Out of reach from `at_mm`, by up to `worst_mm`.
    Reach { at_mm: f64, worst_mm: f64 },
    /// The approach vector out of the arm's plane from `at_mm`, by up to
    /// `worst_deg` (at `worst_at_mm`).
    Orientation { at_mm: f64, worst_deg: f64, worst_at_mm: f64 },
    /// A limit broken from `at_mm`: `violation` there; `worst`, how far
    /// past the limit the line goes (degrees of the link, or counts).
    Limit { at_mm: f64, violation: Violation, worst: f64 },
    /// No solution in the arm's configuration from `at_mm` on.
    Branch { at_mm: f64 },
    /// The joint `joint` turns `turn_deg` between two points of the line
    /// closer than anything the arm can follow.
    Jump { at_mm: f64, joint: usize, turn_deg: f64 },
    /// Passing `from_axis_mm` from the waist axis, the waist turns
    /// `turn_deg`.
    Spin { at_mm: f64, from_axis_mm: f64, turn_deg: f64 },
    /// From `at_mm`, even a step of one count a motor takes the tip
    /// `achievable_mm` off the line: the arm's counts come no closer there.
    Tolerance { at_mm: f64, achievable_mm: f64 },
}

/// The samples of a line.
#[derive(Clone, Debug, Default)]
pub struct Planned {
    /// Per sample: the fraction along, the links, the counts.
    pub fractions: Vec<f64>,
    pub links: Vec<Links>,
    pub counts: Vec<Counts>,
}

/// What a line is planned with.
pub struct Setup<'a> {
    pub arm: &'a Arm,
    /// `motors[i]` is joint i's motor.
    pub motors: &'a [Motor; JOINTS],
    pub max_step: i64,
    pub tolerance_mm: f64,
    /// How a step is executed.
    pub path: &'a StepPath,
    /// The counts at the start: the rounded counts of its links, and the
    /// gripper's, which a line keeps.
    pub start: Counts,
}

/// A point of the line, solved.
#[derive(Clone, Copy)]
struct Point {
    s: f64,
    q: Links,
}

/// Why a point of the line has no solution.
enum Miss {
    Reach,
    Orientation,
    Limit(Violation, Links),
    Branch,
}

/// The samples of `line` from link angles `start` (whose counts are
/// `setup.start`) in configuration `config`.
pub fn plan(setup: &Setup<'_>, line: &Line, start: &Links, config: Config) -> Result<Planned, Fault> {
    let grid = scan(setup.arm, line, start, config, setup.tolerance_mm)?;
    spin(setup.arm, line, &grid)?;
    let mut out = Planned::default();
    let mut cur = grid[0];
    let mut i = 0;
    while i + 1 < grid.len() {
        if !setup.fits(line, &cur, &grid[i + 1]) {
            setup.refine(line, cur, grid[i + 1], config, 0, &mut out)?;
            cur = grid[i + 1];
            i += 1;
            continue;
        }
        // The farthest scanned point a step from `cur` reaches.
        let (mut good, mut bad) = (i + 1, None);
        let mut stride = 1;
        while good + 1 < grid.len() {
            let j = (good + stride).min(grid.len() - 1);
            if setup.fits(line, &cur, &grid[j]) {
                good = j;
                stride *= 2;
            } else {
                bad = Some(j);
                break;
            }
        }
        if let Some(mut bad) = bad {
            while bad - good > 1 {
                let mid = (good + bad) / 2;
                if setup.fits(line, &cur, &grid[mid]) { good = mid } else { bad = mid }
            }
        }
        setup.push(&grid[good], &mut out);
        cur = grid[good];
        i = good;
    }
    // A step that changes no count sends nothing.
    let mut kept = Planned::default();
    let mut prev = setup.start;
    for k in 0..out.counts.len() {
        if out.counts[k] != prev {
            prev = out.counts[k];
            kept.fractions.push(out.fractions[k]);
            kept.links.push(out.links[k]);
            kept.counts.push(out.counts[k]);
        }
    }
    Ok(kept)
}

impl Setup<'_> {
    fn counts(&self, q: &Links) -> Counts {
        let c = self.arm.motor_counts(q);
        let mut out = self.start;
        for i in 0..JOINTS {
            out[self.motors[i].index()] = c[i].round() as i64;
        }
        out
    }

    /// Whether one step from `a` to `b` keeps every motor within the
    /// controller's step and the tip, all along the step as executed,
    /// within the tolerance of the line.
    fn fits(&self, line: &Line, a: &Point, b: &Point) -> bool {
        let (ca, cb) = (self.counts(&a.q), self.counts(&b.q));
        if ca.iter().zip(&cb).any(|(x, y)| (x - y).abs() > self.max_step) {
            return false;
        }
        self.path.all(&ca, &cb, |c| self.off_line(line, c) <= self.tolerance_mm)
    }

    /// How far the tip is from the line at counts `c`, mm.
    fn off_line(&self, line: &Line, c: &[f64; rhino_drive::MOTORS]) -> f64 {
        line.distance(&self.arm.points(&self.path.links(c)).tcp)
    }

    /// The farthest the tip goes off the line over the step from `a` to
    /// `b` as executed.
    fn worst(&self, line: &Line, a: &Point, b: &Point) -> f64 {
        let mut worst: f64 = 0.0;
        self.path.all(&self.counts(&a.q), &self.counts(&b.q), |c| {
            worst = worst.max(self.off_line(line, c));
            true
        });
        worst
    }

    fn push(&self, b: &Point, out: &mut Planned) {
        out.fractions.push(b.s);
        out.links.push(b.q);
        out.counts.push(self.counts(&b.q));
    }

    /// The steps from `a` to `b`, halved until each fits.
    fn refine(
        &self,
        line: &Line,
        a: Point,
        b: Point,
        config: Config,
        depth: u32,
        out: &mut Planned,
    ) -> Result<(), Fault> {
        if self.fits(line, &a, &b) {
            self.push(&b, out);
            return Ok(());
        }
        let scale = line.length.max(line.angle * LEVER_MM);
        if depth >= 60 || (b.s - a.s) * scale < FINEST_MM {
            return Err(jump(self.arm, line, &a, &b));
        }
        let s = (a.s + b.s) / 2.0;
        let m = match solve(self.arm, line, s, &a.q, config) {
            Ok(q) => Point { s, q },
            Err(_) => return Err(jump(self.arm, line, &a, &b)),
        };
        // A step of a count a motor at most that no point between splits
        // (the midpoint's counts are one end's): as near as the counts come.
        let (ca, cb, cm) = (self.counts(&a.q), self.counts(&b.q), self.counts(&m.q));
        if ca.iter().zip(&cb).all(|(x, y)| (x - y).abs() <= 1) && (cm == ca || cm == cb) {
            return Err(Fault::Tolerance { at_mm: line.mm(a.s), achievable_mm: self.worst(line, &a, &b) });
        }
        self.refine(line, a, m, config, depth + 1, out)?;
        self.refine(line, m, b, config, depth + 1, out)
    }
}

/// The joint that turns most between `a` and `b`, which the arm cannot
/// follow: a spin when it is the waist near its axis.
fn jump(arm: &Arm, line: &Line, a: &Point, b: &Point) -> Fault {
    let (joint, turn) =
        (0..JOINTS).map(|i| (i, (b.q[i] - a.q[i]).abs())).fold((0, 0.0), |m, x| if x.1 > m.1 { x } else { m });
    let r = from_axis(arm, line, a.s);
    let at_mm = line.mm(a.s);
    if joint == 0 && r < SPIN_MM {
        return Fault::Spin { at_mm, from_axis_mm: r, turn_deg: turn.to_degrees() };
    }
    Fault::Jump { at_mm, joint, turn_deg: turn.to_degrees() }
}

/// The horizontal distance from the waist axis of the point whose
/// direction sets the waist, at fraction `s`.
fn from_axis(arm: &Arm, line: &Line, s: f64) -> f64 {
    let w = arm.waist_point(&line.at(s));
    w.x.hypot(w.y)
}

/// The link angles at fraction `s` in configuration `config`, continuing
/// `prev` (each angle the turn nearest it).
fn solve(arm: &Arm, line: &Line, s: f64, prev: &Links, config: Config) -> Result<Links, Miss> {
    let sols = match arm.ik(&line.at(s), prev) {
        Ok(sols) => sols,
        Err(IkError::OutOfReach { .. }) => return Err(Miss::Reach),
        Err(IkError::Orientation { .. }) => return Err(Miss::Orientation),
        Err(IkError::InvalidPose) => return Err(Miss::Reach),
    };
    let Some(sol) = sols.as_slice().iter().find(|x| x.config() == config) else {
        return Err(Miss::Branch);
    };
    let q: Links = std::array::from_fn(|i| prev[i] + wrap(sol.links[i] - prev[i]));
    match arm.violation(&q) {
        Some(v) => Err(Miss::Limit(v, q)),
        None => Ok(q),
    }
}

/// The line solved at evenly spaced fractions, from `start`.
fn scan(arm: &Arm, line: &Line, start: &Links, config: Config, tol: f64) -> Result<Vec<Point>, Fault> {
    let span = line.length.max(line.angle * LEVER_MM);
    let n = ((span / tol).ceil() as usize).clamp(4, MAX_GRID);
    let mut grid = Vec::with_capacity(n + 1);
    grid.push(Point { s: 0.0, q: *start });
    for k in 1..=n {
        let s = k as f64 / n as f64;
        let prev = grid[k - 1];
        let solved = solve(arm, line, s, &prev.q, config);
        // A turn no point this near can need: the arm would jump here
        // (across the waist axis, the waist by half a turn).
        if let Ok(q) | Err(Miss::Limit(_, q)) = solved
            && (0..JOINTS).any(|i| (q[i] - prev.q[i]).abs() > JUMP_RAD)
        {
            return Err(jump(arm, line, &prev, &Point { s, q }));
        }
        match solved {
            Ok(q) => grid.push(Point { s, q }),
            Err(miss) => return Err(fault(arm, line, config, prev, s, miss, n)),
        }
    }
    Ok(grid)
}

/// The fault of a line that first misses at fraction `s` (with `miss`),
/// having been solved up to `good`: where exactly, and how far at worst.
fn fault(arm: &Arm, line: &Line, config: Config, good: Point, s: f64, miss: Miss, n: usize) -> Fault {
    // Where it first fails, to a millionth of the step.
    let (mut lo, mut hi) = (good, s);
    for _ in 0..24 {
        let mid = (lo.s + hi) / 2.0;
        match solve(arm, line, mid, &lo.q, config) {
            Ok(q) => lo = Point { s: mid, q },
            Err(_) => hi = mid,
        }
    }
    let at_mm = line.mm(hi);
    let rest = (0..=n).map(|k| k as f64 / n as f64).filter(|&x| x >= s);
    match miss {
        Miss::Reach => {
            let worst = rest
                .filter_map(|x| match arm.ik(&line.at(x), &good.q) {
                    Err(IkError::OutOfReach { by_mm }) => Some(by_mm),
                    _ => None,
                })
                .fold(0.0, f64::max);
            Fault::Reach { at_mm, worst_mm: worst }
        }
        Miss::Orientation => {
            let (worst_at, worst) = rest
                .filter_map(|x| match arm.ik(&line.at(x), &good.q) {
                    Err(IkError::Orientation { deviation_deg, .. }) => Some((x, deviation_deg)),
                    _ => None,
                })
                .fold((s, 0.0), |m, x| if x.1 > m.1 { x } else { m });
            Fault::Orientation { at_mm, worst_deg: worst, worst_at_mm: line.mm(worst_at) }
        }
        Miss::Limit(violation, q) => {
            // Follow the line past the limit, as far as it stays solvable.
            let mut prev = q;
            let mut worst = overshoot(arm, &violation, &q);
            for x in rest.skip(1) {
                match solve(arm, line, x, &prev, config) {
                    Err(Miss::Limit(v, q2)) => {
                        worst = worst.max(overshoot(arm, &v, &q2));
                        prev = q2;
                    }
                    _ => break,
                }
            }
            Fault::Limit { at_mm, violation, worst }
        }
        Miss::Branch => Fault::Branch { at_mm },
    }
}

/// How far past its limit `v` is (degrees of the link, or counts).
fn overshoot(arm: &Arm, v: &Violation, q: &Links) -> f64 {
    match *v {
        Violation::Link { joint, .. } => {
            let (lo, hi) = arm.link_range(joint);
            (lo - q[joint]).max(q[joint] - hi).max(0.0).to_degrees()
        }
        Violation::Motor { counts, limit, .. } => {
            (i64::from(limit.min) - counts).max(counts - i64::from(limit.max)).max(0) as f64
        }
    }
}

/// A spin: the line's least distance from the waist axis under
/// [`SPIN_MM`], and the waist turning more than [`SPIN_DEG`] within ten
/// times that distance of it along the line.
fn spin(arm: &Arm, line: &Line, grid: &[Point]) -> Result<(), Fault> {
    let (k, r) = grid
        .iter()
        .enumerate()
        .map(|(k, p)| (k, from_axis(arm, line, p.s)))
        .fold((0, f64::INFINITY), |m, x| if x.1 < m.1 { x } else { m });
    if r >= SPIN_MM {
        return Ok(());
    }
    let at = line.mm(grid[k].s);
    let reach = (10.0 * r).max(1.0);
    let near = grid.iter().filter(|p| (line.mm(p.s) - at).abs() <= reach).map(|p| p.q[0]);
    let (lo, hi) = near.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), w| (lo.min(w), hi.max(w)));
    let turn = (hi - lo).to_degrees();
    if turn > SPIN_DEG {
        return Err(Fault::Spin { at_mm: at, from_axis_mm: r, turn_deg: turn });
    }
    Ok(())
}
