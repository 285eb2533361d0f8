//! The arm as solids at one configuration: the profile's link capsules,
//! the two fingers at the gripper's opening, and the part it carries; and
//! how far any point of each can move when the links turn, for the
//! conservative advancement of the check.

use super::geom::{self, Pose, Shape, Solid, V};
use crate::kin::{Arm, Links};
use crate::robot::Profile;
use crate::robot::body::{BodyFrame, joints_moving};
use crate::world::object::Object;
use rhino_drive::JOINTS;

/// What a body is, for the rules of what it may touch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Kind {
    /// A link of the profile (`index` into its links); the gripper's own
    /// housing holds a carried part, so `gripper` ones are not checked
    /// against it. A base link stands on the table.
    Link {
        index: usize,
        gripper: bool,
        base: bool,
    },
    Finger,
    /// The carried object (index into the world's objects).
    Carried(usize),
}

pub(super) struct Body {
    pub kind: Kind,
    pub name: String,
    /// The solids, world, at the configuration last set.
    pub solids: Vec<Solid>,
    /// The body's own solids in the frame it moves with.
    local: Vec<Solid>,
    frame: BodyFrame,
    /// A point of each joint's axis where the body was last placed, and
    /// the axis's direction.
    axes: [V; JOINTS],
    dirs: [V; JOINTS],
}

impl Body {
    /// How fast the body turns, its first `moving` joints turning by `dq`.
    fn spin(&self, moving: usize, dq: &[f64; JOINTS]) -> f64 {
        geom::norm(self.dirs[..moving].iter().zip(dq).fold([0.0; 3], |w, (z, d)| geom::add(w, geom::scale(*z, *d))))
    }

    /// The velocity of point `c` of the body (where it was placed), its
    /// first `moving` joints turning by `dq`.
    fn velocity(&self, moving: usize, dq: &[f64; JOINTS], c: V) -> V {
        (0..moving).fold([0.0; 3], |v, j| {
            geom::add(v, geom::scale(geom::cross(self.dirs[j], geom::sub(c, self.axes[j])), dq[j]))
        })
    }
}

/// A capsule from `a` to `b`, radius `r`, as a solid (z along the axis).
fn capsule(a: V, b: V, r: f64) -> Solid {
    let d = geom::sub(b, a);
    let len = geom::norm(d);
    let z = if len > 0.0 { geom::scale(d, 1.0 / len) } else { [0.0, 0.0, 1.0] };
    let helper = if z[0].abs() < 0.9 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
    let x = geom::cross(helper, z);
    let x = geom::scale(x, 1.0 / geom::norm(x));
    let y = geom::cross(z, x);
    let r_rows = [[x[0], y[0], z[0]], [x[1], y[1], z[1]], [x[2], y[2], z[2]]];
    let pose = Pose { r: r_rows, t: geom::scale(geom::add(a, b), 0.5) };
    Solid { shape: Shape::Capsule { half_length: len / 2.0, radius: r }, pose }
}

/// The arm's frames at one configuration: each joint's, and the tip's.
struct Frames {
    at: Links,
    joints: [Pose; JOINTS],
    tip: Pose,
}

/// How far a body's points can move over a fraction `μ` of a step: at
/// most `first·μ + second·μ²/2` (its speed where it was placed, and a bound
/// on how that changes), while that stays within the stride it was made
/// for.
#[derive(Clone, Copy, Debug)]
pub(super) struct Reach {
    first: f64,
    second: f64,
}

impl Reach {
    /// At most how far any point moves over fraction `mu` of the step.
    pub(super) fn over(&self, mu: f64) -> f64 {
        self.first * mu + 0.5 * self.second * mu * mu
    }

    /// The fraction of the step over which no point moves more than
    /// `stride` (where [`Reach::over`] reaches it); none for no stride.
    pub(super) fn within(&self, stride: f64) -> f64 {
        self.within_along(self.first, stride)
    }

    /// At most how far any point moves along a direction over fraction
    /// `mu`, `speed` being the most any point's velocity has along it
    /// ([`Arm3d::along`]).
    pub(super) fn over_along(&self, speed: f64, mu: f64) -> f64 {
        speed * mu + 0.5 * self.second * mu * mu
    }

    /// The fraction of the step over which no point moves further than
    /// `width` along a direction it has `speed` along.
    pub(super) fn within_along(&self, speed: f64, width: f64) -> f64 {
        if width <= 0.0 {
            return 0.0;
        }
        if width.is_infinite() {
            return f64::INFINITY;
        }
        let (f, c) = (speed, self.second);
        let root = (f * f + 2.0 * c * width).sqrt();
        // The root of f·μ + c·μ²/2 = width, in the form that keeps its digits.
        if f >= 0.0 {
            if f + root > 0.0 { 2.0 * width / (f + root) } else { f64::INFINITY }
        } else if c > 0.0 {
            (root - f) / c
        } else {
            f64::INFINITY
        }
    }
}

/// The arm's bodies and where their frames are.
pub(super) struct Arm3d<'a> {
    arm: &'a Arm,
    tool: Pose,
    /// Per joint, the length its link adds to the chain (√(a² + d²)).
    fingers: crate::robot::body::Fingers,
    pub bodies: Vec<Body>,
    /// The frames last computed, and for what link angles: every body
    /// placed at a step's end asks for the same ones.
    frames: Option<Frames>,
}

impl<'a> Arm3d<'a> {
    pub(super) fn new(profile: &Profile, arm: &'a Arm) -> Arm3d<'a> {
        let tool = Pose::from_isometry(&profile.tool);
        let mut a = Arm3d { arm, tool, fingers: profile.body.fingers, bodies: Vec::new(), frames: None };
        for (index, l) in profile.body.links.iter().enumerate() {
            let local = vec![capsule(l.from, l.to, l.radius_mm)];
            let kind = Kind::Link { index, gripper: l.is_gripper(), base: l.frame == BodyFrame::Base };
            a.add(kind, l.name.replace('_', " "), l.frame, local);
        }
        let f = profile.body.fingers;
        for side in ["left", "right"] {
            let half = f.size_mm.map(|x| x / 2.0);
            // Placed by `set` at each opening; here only their size.
            let local = vec![Solid { shape: Shape::Box { half }, pose: Pose::IDENTITY }];
            a.add(Kind::Finger, format!("{side} finger"), BodyFrame::Tool, local);
        }
        a
    }

    fn add(&mut self, kind: Kind, name: String, frame: BodyFrame, local: Vec<Solid>) {
        self.bodies.push(Body {
            kind,
            name,
            solids: local.clone(),
            local,
            frame,
            axes: [[0.0; 3]; JOINTS],
            dirs: [[0.0, 0.0, 1.0]; JOINTS],
        });
    }

    /// The carried part joins the arm (its solids in the tool frame).
    pub(super) fn carry(&mut self, index: usize, object: &Object, offset: &Pose) {
        let local: Vec<Solid> = object.solids_at(offset).collect();
        self.add(Kind::Carried(index), format!("carried `{}`", object.name), BodyFrame::Tool, local);
    }

    pub(super) fn release(&mut self) {
        self.bodies.retain(|b| !matches!(b.kind, Kind::Carried(_)));
    }

    /// Places every body at link angles `q` with the gripper `closed`
    /// counts closed from open; returns the tip's pose.
    pub(super) fn set(&mut self, q: &Links, closed: f64) -> Pose {
        self.update(q);
        for i in 0..self.bodies.len() {
            self.place(i, closed);
        }
        self.tip()
    }

    /// Places body `i` alone (the others keep their places).
    pub(super) fn set_one(&mut self, i: usize, q: &Links, closed: f64) -> Pose {
        self.update(q);
        self.place(i, closed);
        self.tip()
    }

    /// The tip's pose at link angles `q`, every body left where it is.
    pub(super) fn tip_at(&self, q: &Links) -> Pose {
        self.joints_at(q)[JOINTS - 1].then(&self.tool)
    }

    /// Every joint's frame at link angles `q`.
    fn joints_at(&self, q: &Links) -> [Pose; JOINTS] {
        let chain = self.arm.chain(q);
        std::array::from_fn(|i| Pose { r: chain[i].0, t: chain[i].1 })
    }

    fn tip(&self) -> Pose {
        self.frames.as_ref().map_or(Pose::IDENTITY, |f| f.tip)
    }

    /// The frames at link angles `q`.
    fn update(&mut self, q: &Links) {
        if self.frames.as_ref().is_some_and(|f| f.at == *q) {
            return;
        }
        let joints = self.joints_at(q);
        let tip = joints[JOINTS - 1].then(&self.tool);
        self.frames = Some(Frames { at: *q, joints, tip });
    }

    /// Body `i` where the frames put it.
    fn place(&mut self, i: usize, closed: f64) {
        let gap = self.fingers.half_gap(closed);
        let [_, thick, length] = self.fingers.size_mm;
        let Some(Frames { joints: frames, tip, .. }) = &self.frames else { return };
        let b = &mut self.bodies[i];
        b.axes = std::array::from_fn(|j| if j == 0 { [0.0; 3] } else { frames[j - 1].t });
        b.dirs = std::array::from_fn(|j| if j == 0 { [0.0, 0.0, 1.0] } else { frames[j - 1].axis(2) });
        let at = match b.frame {
            BodyFrame::Base => Pose::IDENTITY,
            BodyFrame::Joint(j) => frames[j],
            BodyFrame::Tool => *tip,
        };
        if b.kind == Kind::Finger {
            let side = if b.name.starts_with("left") { 1.0 } else { -1.0 };
            let place = Pose { t: [0.0, side * (gap + thick / 2.0), -length / 2.0], ..Pose::IDENTITY };
            b.solids[0] = Solid { shape: b.local[0].shape, pose: at.then(&place) };
            return;
        }
        for (s, l) in b.solids.iter_mut().zip(&b.local) {
            *s = Solid { shape: l.shape, pose: at.then(&l.pose) };
        }
    }

    /// How far any point of body `i` can move over a part of a step (up to
    /// `stride` mm: [`Reach`]), the links turning by `dq` over the
    /// step (signed, radians) and the fingers by `dg` mm. The first-order
    /// motion is exact where the body was last placed (the velocity of its
    /// centres and its turn, in which the joints' motions cancel as they do
    /// when the tip moves down); the second order is bounded by each joint's
    /// lever (the body's distance from a point of the axis, plus the
    /// stride). `None`: the step does not move the body.
    pub(super) fn reach(&self, i: usize, dq: &[f64; JOINTS], dg: f64, stride: f64) -> Option<Reach> {
        let b = &self.bodies[i];
        let moving = joints_moving(b.frame);
        let finger = if b.kind == Kind::Finger { dg } else { 0.0 };
        let turns: f64 = dq[..moving].iter().map(|d| d.abs()).sum();
        if turns == 0.0 && finger == 0.0 {
            return None;
        }
        let spin = b.spin(moving, dq);
        let mut first: f64 = 0.0;
        let mut lever_sum: f64 = 0.0;
        for s in &b.solids {
            let (c, r) = (s.centre(), s.shape.bounding_radius());
            let v = b.velocity(moving, dq, c);
            first = first.max(geom::norm(v) + spin * r);
            let levers: f64 =
                (0..moving).map(|j| dq[j].abs() * (geom::norm(geom::sub(c, b.axes[j])) + r + stride)).sum();
            lever_sum = lever_sum.max(levers);
        }
        // |p''| ≤ 2 Σ|dq| Σ|dq| lever: each axis turns with the joints before
        // it, and each lever arm with all of them.
        // A finger moving on a turning frame: its Coriolis term too.
        Some(Reach { first: first + finger, second: 2.0 * turns * lever_sum + 2.0 * spin * finger })
    }

    /// The most the velocity of any point of body `i` has along unit `n`,
    /// where the body was placed, over a step as for [`Arm3d::reach`]
    /// (whose second order bounds how that changes).
    pub(super) fn along(&self, i: usize, dq: &[f64; JOINTS], dg: f64, n: V) -> f64 {
        let b = &self.bodies[i];
        let moving = joints_moving(b.frame);
        // A finger slides along its own y (the jaw's axis): only that much
        // of its slide is along `n`.
        let finger = match (b.kind, b.solids.first()) {
            (Kind::Finger, Some(s)) => dg * geom::dot(n, s.pose.axis(1)).abs(),
            _ => 0.0,
        };
        let spin = b.spin(moving, dq);
        let most = b.solids.iter().fold(f64::NEG_INFINITY, |m, s| {
            m.max(geom::dot(n, b.velocity(moving, dq, s.centre())) + spin * s.shape.bounding_radius())
        });
        most + finger
    }

    /// How far the fingers move per gripper count.
    pub(super) fn finger_rate(&self) -> f64 {
        self.fingers.mm_per_count
    }
}
