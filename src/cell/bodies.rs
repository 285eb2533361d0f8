//! The arm as solids at one configuration: the profile's link capsules,
//! the two fingers at the gripper's opening, and the part it carries; and
//! how far any point of each can move when the links turn, for the
//! conservative advancement of the check.

use crate::geom::{self, Pose, Shape, Solid, V};
use crate::kin::{Arm, Links};
use crate::robot::Profile;
use crate::robot::body::{BodyFrame, joints_moving};
use crate::world::object::Object;
use rhino_drive::{JOINTS, MOTORS};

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
    /// The last joint's frame's origin, where the body was last placed
    /// (the others' are the axes' points).
    end: V,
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

/// What [`Arm3d::box_reach`] needs of the frames' turns over a box:
/// `Σ_{k≤b} |ℓ_k|(D_k + Θ_k W_k)`, the body's frame's `D_b + Θ_b W_b`, and
/// per motor the body's turn under it.
struct BoxTurns {
    frames: f64,
    body: f64,
    spins: [V; MOTORS],
}

impl Body {
    /// The frames' turns over the box `d` (one row per motor), the body's
    /// first `moving` joints turning.
    fn box_turns(&self, moving: usize, d: &[Links]) -> BoxTurns {
        let mut t = BoxTurns { frames: 0.0, body: 0.0, spins: [[0.0; 3]; MOTORS] };
        let (mut w_before, mut drift, mut origin) = (0.0, 0.0, [0.0; 3]);
        for k in 0..moving {
            let w: f64 = d.iter().map(|dm| dm[k].abs()).sum();
            drift += w * w_before;
            let mut theta = 0.0;
            for (spin, dm) in t.spins.iter_mut().zip(d) {
                *spin = geom::add(*spin, geom::scale(self.dirs[k], dm[k]));
                theta += geom::norm(*spin);
            }
            let most = theta + drift;
            let next = if k + 1 < JOINTS { self.axes[k + 1] } else { self.end };
            t.body = drift + theta * most;
            t.frames += geom::norm(geom::sub(next, origin)) * t.body;
            (w_before, origin) = (most, next);
        }
        t
    }

    /// The most `|p'(0)|` over the box's corners for a point `p` within
    /// `r` of `c`: `|Σ ±v_m(c)| + |Σ ±spin_m|·r` (a sign and its opposite
    /// give the same, so the first motor's is fixed); along `n` only, if
    /// given: `|n·Σ ±v_m(c)| + |Σ ±spin_m|·r`.
    fn corner_speed(&self, moving: usize, d: &[Links], spins: &[V], c: V, r: f64, n: Option<V>) -> f64 {
        let v: [V; MOTORS] = std::array::from_fn(|m| d.get(m).map_or([0.0; 3], |dm| self.velocity(moving, dm, c)));
        let mut most: f64 = 0.0;
        for corner in 0..1u32 << (d.len() - 1) {
            let (mut at, mut spin) = (v[0], spins[0]);
            for m in 1..d.len() {
                let sign = if corner >> (m - 1) & 1 == 1 { -1.0 } else { 1.0 };
                at = geom::add(at, geom::scale(v[m], sign));
                spin = geom::add(spin, geom::scale(spins[m], sign));
            }
            let speed = n.map_or_else(|| geom::norm(at), |n| geom::dot(n, at).abs());
            most = most.max(speed + geom::norm(spin) * r);
        }
        most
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
            end: [0.0; 3],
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
        b.end = frames[JOINTS - 1].t;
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

    /// How far any point of body `i` can be from where it is placed, the
    /// links at any `q0 + Σ t_m·d[m]` with every `|t_m| ≤ 1` (a box of
    /// motor counts about the placement `q0`, `d[m]` the links' turn,
    /// radians, over motor `m`'s half-width), the fingers' opening fixed.
    /// `None`: the box does not move the body.
    ///
    /// Why it holds. Take such a `q`, `δ = q − q0` (`|δ_i| ≤ w_i = Σ_m
    /// |d[m]_i|`), the path `q0 + τδ` (τ in 0..1), and a point `p` fixed to
    /// the body, whose frame is joint `b`'s. Joint `i` turns about `ω_i`,
    /// the axis of frame `i − 1`; frame `k` turns at `Ω_k = Σ_{i≤k} δ_i ω_i`
    /// and its origin is frame `k − 1`'s plus `ℓ_k`, fixed in frame `k`:
    /// `p' = Σ_{k≤b} Ω_k × ℓ_k + Ω_b × ρ`, `ρ = p − o_b`.
    /// - At the placement, `p'(0) = Σ_m t_m v_m(p)` (`v_m` the velocity
    ///   `d[m]` gives, at most its value at a solid's centre `c` plus the
    ///   body's turn under `d[m]` times the solid's bounding radius `r`):
    ///   a convex function of `t`, largest at a corner of the cube.
    /// - `|Ω_k(0)| ≤ Θ_k = Σ_m |Σ_{i≤k} d[m]_i ω_i|`. Axis `i` turns with
    ///   frame `i − 1`, so `|ω_i(τ) − ω_i(0)| ≤ τ·W_{i−1}`, `W` bounding `|Ω|`
    ///   over the path: `|Ω_k(τ) − Ω_k(0)| ≤ τ·D_k`, `D_k = Σ_{i≤k} w_i
    ///   W_{i−1}`, and `W_k = Θ_k + D_k` (`W_{−1} = 0`: the waist's axis
    ///   is fixed).
    /// - `ℓ_k` and `ρ` keep their lengths and turn at `|Ω_k| ≤ W_k`, so
    ///   `Ω_k × ℓ_k` changes by at most `τ·|ℓ_k|·(D_k + Θ_k·W_k)`, and
    ///   `|p'(τ)| ≤ |p'(0)| + τ·S`, `S = Σ_{k≤b} |ℓ_k|(D_k + Θ_k W_k) +
    ///   |ρ|(D_b + Θ_b W_b)`, `|ρ| ≤ |c − o_b| + r`.
    ///
    /// So the point moves at most `max |p'(0)| + S/2`, for a box of any
    /// size: no stride is needed. Everything but the `w_i` is of the
    /// frames' real turns: a motor that drives two links, as the XR-2's
    /// elbow and wrist-pitch motors do (keeping the forearm's or the
    /// gripper's angle), counts once.
    ///
    /// Along a unit `n` ([`Arm3d::box_along`]): `n·(p(1) − p(0))` is at most
    /// `max |n·p'(0)| + S/2`, the same `S` bounding how `n·p'` changes.
    pub(super) fn box_reach(&self, i: usize, d: &[Links]) -> Option<f64> {
        self.box_bound(i, d, None)
    }

    /// How far any point of body `i` can move along unit `n` over the box
    /// `d` (see [`Arm3d::box_reach`]); `None`: the box does not move it.
    pub(super) fn box_along(&self, i: usize, d: &[Links], n: V) -> Option<f64> {
        self.box_bound(i, d, Some(n))
    }

    fn box_bound(&self, i: usize, d: &[Links], along: Option<V>) -> Option<f64> {
        let b = &self.bodies[i];
        let moving = joints_moving(b.frame);
        // The motors that turn a joint the body moves with.
        let mut turns = [[0.0; JOINTS]; MOTORS];
        let mut n = 0;
        for dm in d.iter().filter(|dm| dm[..moving].iter().any(|x| *x != 0.0)).take(MOTORS) {
            turns[n] = *dm;
            n += 1;
        }
        if n == 0 {
            return None;
        }
        let t = b.box_turns(moving, &turns[..n]);
        let o_b = if moving == JOINTS { b.end } else { b.axes[moving] };
        let bound = b.solids.iter().fold(0.0f64, |most, s| {
            let (c, r) = (s.centre(), s.shape.bounding_radius());
            let rho = geom::norm(geom::sub(c, o_b)) + r;
            let first = b.corner_speed(moving, &turns[..n], &t.spins[..n], c, r, along);
            most.max(first + 0.5 * (t.frames + rho * t.body))
        });
        Some(bound)
    }

    /// How far the fingers move per gripper count.
    pub(super) fn finger_rate(&self) -> f64 {
        self.fingers.mm_per_count
    }
}
