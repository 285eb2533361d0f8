//! The geometry the two views draw: the arm as bones (from its link
//! angles through [`Arm`], computed when it is drawn), the tip's executed
//! path and, as a ghost, the straight line from sample to sample, and the
//! part of the world each view shows.

use nalgebra::{Point3, Vector3};

use super::shown::Executed;
use crate::kin::{Arm, Links};
use crate::robot::Profile;
use crate::trace::{PartShape, Pose, Trace};
use rhino_drive::JOINTS;

/// Every path point is kept up to this many; beyond, every n-th.
const PATH_POINTS: usize = 4000;

/// The base's radius on the table, as the page draws it.
pub(super) const BASE_RADIUS_MM: f64 = 78.0;

/// The gripper's fingers: their length, and their opening when open (the
/// page's default; a profile does not give it).
const FINGER_MM: f64 = 42.0;
const OPEN_MM: f64 = 50.0;

/// The room around what a view must show.
const MARGIN_MM: f64 = 30.0;

/// A rectangle of a view's plane, mm.
#[derive(Clone, Copy, Debug)]
pub(super) struct Region {
    pub(super) x: [f64; 2],
    pub(super) y: [f64; 2],
    /// The room a canvas has beyond the region goes above it, not around:
    /// the side view keeps the table at its foot, as the paper's CRT did.
    pub(super) grounded: bool,
}

impl Region {
    fn around(points: impl IntoIterator<Item = (f64, f64)>) -> Region {
        let mut r =
            Region { x: [f64::INFINITY, f64::NEG_INFINITY], y: [f64::INFINITY, f64::NEG_INFINITY], grounded: false };
        for (x, y) in points.into_iter().filter(|(x, y)| x.is_finite() && y.is_finite()) {
            r.x = [r.x[0].min(x), r.x[1].max(x)];
            r.y = [r.y[0].min(y), r.y[1].max(y)];
        }
        if !r.x[0].is_finite() {
            r = Region { x: [-100.0, 100.0], y: [-100.0, 100.0], grounded: false };
        }
        Region {
            x: [r.x[0] - MARGIN_MM, r.x[1] + MARGIN_MM],
            y: [r.y[0] - MARGIN_MM, r.y[1] + MARGIN_MM],
            grounded: false,
        }
    }

    /// The bounds of a canvas of `cols` × `rows` cells that show this
    /// region at one scale across and up: a braille dot is half a cell
    /// wide and a quarter of one high, and a cell about twice as high as
    /// wide, so a dot is square. Returns the bounds and the mm per column.
    pub(super) fn fit(&self, cols: u16, rows: u16) -> ([f64; 2], [f64; 2], f64) {
        let (cols, rows) = (f64::from(cols.max(1)), f64::from(rows.max(1)));
        let (w, h) = (self.x[1] - self.x[0], self.y[1] - self.y[0]);
        let per_col = (w / cols).max(h / (2.0 * rows)).max(1e-6);
        let (cx, cy) = ((self.x[0] + self.x[1]) / 2.0, (self.y[0] + self.y[1]) / 2.0);
        let (hw, hh) = (per_col * cols / 2.0, per_col * rows);
        let y = if self.grounded { [self.y[0], self.y[0] + 2.0 * hh] } else { [cy - hh, cy + hh] };
        ([cx - hw, cx + hw], y, per_col)
    }
}

/// Which part of the arm a bone is, for its colour: the joint whose link
/// it is (`Link(i)`), or the gripper.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Part {
    Link(usize),
    Gripper,
}

/// The arm at one sample.
pub(super) struct Skeleton {
    pub(super) bones: Vec<(Point3<f64>, Point3<f64>, Part)>,
    /// The waist's angle (DH θ), which the side view's plane turns with.
    pub(super) waist: f64,
}

#[derive(Debug)]
pub(crate) struct Scene {
    arm: Arm,
    /// The waist link's d, a and offset (radians): where the shoulder is.
    waist: (f64, f64, f64),
    gripper: (f64, f64),
    /// The tip's executed path: (r, z) in the arm's plane at each of its
    /// corners (and samples), and (x, y).
    pub(super) side_path: Vec<(f64, f64)>,
    pub(super) top_path: Vec<(f64, f64)>,
    /// The straight line from sample to sample, the same two ways.
    pub(super) side_planned: Vec<(f64, f64)>,
    pub(super) top_planned: Vec<(f64, f64)>,
    pub(super) executed: Executed,
    pub(super) side: Region,
    pub(super) top: Region,
}

pub(super) fn origin(p: &Pose) -> Point3<f64> {
    Point3::new(p[0][3], p[1][3], p[2][3])
}

/// A point's distance from the waist axis and its height: where it shows
/// in the side view when the arm faces it.
pub(super) fn facing(p: &Point3<f64>) -> (f64, f64) {
    (p.x.hypot(p.y), p.z)
}

impl Scene {
    pub(super) fn new(trace: &Trace) -> Scene {
        let profile = Profile::from_drive(trace.robot.clone());
        let j = &profile.drive.joints[0];
        let g = &profile.drive.gripper;
        let mut scene = Scene {
            arm: Arm::new(&profile),
            waist: (j.d_mm, j.a_mm, j.offset_deg.to_radians()),
            gripper: (f64::from(g.open_counts), f64::from(g.max_close_counts)),
            side_path: Vec::new(),
            top_path: Vec::new(),
            side_planned: Vec::new(),
            top_planned: Vec::new(),
            executed: Executed::new(trace),
            side: Region { x: [0.0; 2], y: [0.0; 2], grounded: true },
            top: Region { x: [0.0; 2], y: [0.0; 2], grounded: false },
        };
        let step = trace.samples.len().div_ceil(PATH_POINTS).max(1);
        let kept = trace.samples.iter().step_by(step).chain(trace.samples.last());
        // Every part of the arm that a kept sample puts somewhere, so that
        // no pose of the program leaves either view.
        let (mut side_arm, mut top_arm) = (Vec::new(), Vec::new());
        for s in kept {
            let p = origin(&s.tip);
            let skeleton = scene.skeleton(&s.links_deg, s.gripper as f64);
            let (sin, cos) = skeleton.waist.sin_cos();
            scene.side_planned.push((p.x * cos + p.y * sin, p.z));
            scene.top_planned.push((p.x, p.y));
            for b in skeleton.bones.iter().flat_map(|b| [b.0, b.1]) {
                side_arm.push((b.x * cos + b.y * sin, b.z));
                top_arm.push((b.x, b.y));
            }
        }
        match crate::trace::executed(trace, 0.0) {
            Some(points) => {
                let step = points.len().div_ceil(PATH_POINTS).max(1);
                for e in points.iter().step_by(step).chain(points.last()) {
                    let p = origin(&e.tip);
                    let (sin, cos) = (e.links_deg[0].to_radians() + scene.waist.2).sin_cos();
                    scene.side_path.push((p.x * cos + p.y * sin, p.z));
                    scene.top_path.push((p.x, p.y));
                }
            }
            None => (scene.side_path, scene.top_path) = (scene.side_planned.clone(), scene.top_planned.clone()),
        }
        side_arm.extend(&scene.side_path);
        top_arm.extend(&scene.top_path);
        let mut places: Vec<Point3<f64>> = trace.frames.iter().map(|f| origin(&f.pose)).collect();
        places.extend(trace.failed_target.iter().map(|f| origin(&f.pose)));
        let base = [(-BASE_RADIUS_MM, 0.0), (BASE_RADIUS_MM, 0.0)];
        scene.side = Region { grounded: true, ..Region::around(places.iter().map(facing).chain(side_arm).chain(base)) };
        let base = [(-BASE_RADIUS_MM, -BASE_RADIUS_MM), (BASE_RADIUS_MM, BASE_RADIUS_MM)];
        scene.top = Region::around(places.iter().map(|p| (p.x, p.y)).chain(top_arm).chain(base));
        scene
    }

    /// How much of `width` × `height` cells the side view takes (borders
    /// included), the top view the rest: the split that draws both at the
    /// largest scale they can share.
    pub(super) fn side_width(&self, width: u16, height: u16) -> u16 {
        let rows = height.saturating_sub(2);
        let cols = width.saturating_sub(4);
        if cols < 20 {
            return width / 2;
        }
        let scale = |s: u16| self.side.fit(s, rows).2.max(self.top.fit(cols - s, rows).2);
        let best = (10..=cols - 10).min_by(|&a, &b| scale(a).total_cmp(&scale(b))).unwrap_or(cols / 2);
        best + 2
    }

    /// The gripper's opening, mm, at `counts` closed.
    fn opening(&self, counts: f64) -> f64 {
        let (open, closed) = self.gripper;
        let frac = if closed == open { 0.0 } else { ((counts - open) / (closed - open)).clamp(0.0, 1.0) };
        OPEN_MM * (1.0 - 0.9 * frac)
    }

    /// The arm at link angles `links_deg` with the gripper at `gripper`
    /// counts: the waist column, the links, the hand and the fingers.
    pub(super) fn skeleton(&self, links_deg: &[f64; JOINTS], gripper: f64) -> Skeleton {
        let q: Links = links_deg.map(f64::to_radians);
        let (d, a, offset) = self.waist;
        let waist = q[0] + offset;
        let shoulder = Point3::new(a * waist.cos(), a * waist.sin(), d);
        let p = self.arm.points(&q);
        let tip = self.arm.fk(&q);
        let r = tip.rotation.to_rotation_matrix();
        let (o, approach): (Vector3<f64>, Vector3<f64>) = (r.matrix().column(1).into(), r.matrix().column(2).into());
        let reach = (p.tcp - p.wrist).norm();
        let palm = p.tcp - approach * FINGER_MM.min(reach);
        let half = self.opening(gripper) / 2.0;
        let bones = vec![
            (Point3::origin(), shoulder, Part::Link(0)),
            (shoulder, p.elbow, Part::Link(1)),
            (p.elbow, p.wrist, Part::Link(2)),
            (p.wrist, palm, Part::Link(3)),
            (palm - o * (half + 7.0), palm + o * (half + 7.0), Part::Gripper),
            (palm - o * half, p.tcp - o * half, Part::Gripper),
            (palm + o * half, p.tcp + o * half, Part::Gripper),
        ];
        Skeleton { bones, waist }
    }
}

/// The edges of every object at sample `k`, in the base frame: its outline
/// and a box's openings (a box's twelve edges, a cylinder's rims and four
/// sides, a sphere's three great circles), and whether it is carried.
pub(super) fn object_edges(trace: &Trace, k: usize) -> Vec<(Point3<f64>, Point3<f64>, bool)> {
    let mut out = Vec::new();
    for (i, o) in trace.objects.iter().enumerate() {
        let Some(at) = trace.object_pose(i, k) else { continue };
        let carried = o.path.iter().rev().find(|p| p.from_sample <= k).is_some_and(|p| p.carried);
        for part in std::iter::once(&o.outline).chain(&o.openings) {
            let m = |p: &Pose| nalgebra::Matrix4::from_fn(|r, c| p[r][c]);
            let w = m(&at) * m(&part.pose);
            let h = part.size.map(|s| s / 2.0);
            let pt = |x: f64, y: f64, z: f64| {
                let v = w * nalgebra::Vector4::new(x, y, z, 1.0);
                Point3::new(v.x, v.y, v.z)
            };
            let mut edge = |a: Point3<f64>, b: Point3<f64>| out.push((a, b, carried));
            let cylinder = match part.shape {
                PartShape::Cylinder => true,
                PartShape::Sphere => false,
                PartShape::Box => {
                    box_edges(&pt, &h, &mut edge);
                    continue;
                }
            };
            let n = 24;
            let ring = |a: f64, axis: usize, at: f64| {
                let (u, v) = (h[0] * a.cos(), h[0] * a.sin());
                match axis {
                    2 => pt(u, v, at),
                    0 => pt(at, u, v),
                    _ => pt(u, at, v),
                }
            };
            let rings: &[(usize, f64)] =
                if cylinder { &[(2, -h[2]), (2, h[2])] } else { &[(2, 0.0), (0, 0.0), (1, 0.0)] };
            for &(axis, at) in rings {
                for s in 0..n {
                    let (a0, a1) = (
                        s as f64 / n as f64 * std::f64::consts::TAU,
                        (s + 1) as f64 / n as f64 * std::f64::consts::TAU,
                    );
                    edge(ring(a0, axis, at), ring(a1, axis, at));
                }
            }
            if cylinder {
                for q in 0..4 {
                    let a = q as f64 * std::f64::consts::FRAC_PI_2;
                    edge(ring(a, 2, -h[2]), ring(a, 2, h[2]));
                }
            }
        }
    }
    out
}

/// A box's twelve edges, its corners placed by `pt` from its half sides `h`.
fn box_edges(pt: &dyn Fn(f64, f64, f64) -> Point3<f64>, h: &[f64; 3], edge: &mut dyn FnMut(Point3<f64>, Point3<f64>)) {
    let c: Vec<Point3<f64>> = (0..8)
        .map(|k| {
            let s = |bit: usize, v: f64| if k & bit != 0 { v } else { -v };
            pt(s(1, h[0]), s(2, h[1]), s(4, h[2]))
        })
        .collect();
    for (a, b) in [(0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7), (0, 4), (1, 5), (2, 6), (3, 7)] {
        edge(c[a], c[b]);
    }
}
