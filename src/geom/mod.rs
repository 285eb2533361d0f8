//! Geometry, the ground floor that the world, the work cell, the trace
//! and the views stand on: convex solids placed in space, their exact
//! signed distance functions and support points, and the distance between
//! two of them. Plain `[f64; 3]` arithmetic: it runs in the inner loop of
//! the collision check, debug builds (the tests) included.
//!
//! Every solid is centred on its own origin: a box by its half extents, a
//! cylinder and a capsule along their z axis by half their height.
//! [`distance`] is exact for solids apart (the gap, in mm); for solids that
//! overlap it is negative, and its magnitude is how deep the deepest
//! corner, edge or surface point of one is inside the other: what the
//! collision check reports as the penetration depth.

mod distance;
#[cfg(test)]
mod tests;

pub(crate) use distance::*;

pub(crate) type V = [f64; 3];

pub(crate) fn add(a: V, b: V) -> V {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
pub(crate) fn sub(a: V, b: V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(crate) fn scale(a: V, k: f64) -> V {
    [a[0] * k, a[1] * k, a[2] * k]
}
pub(crate) fn dot(a: V, b: V) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub(crate) fn norm(a: V) -> f64 {
    dot(a, a).sqrt()
}
pub(crate) fn cross(a: V, b: V) -> V {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
pub(crate) fn lerp(a: V, b: V, t: f64) -> V {
    add(a, scale(sub(b, a), t))
}

/// A rigid placement: `p_world = r · p_local + t`; `r`'s rows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Pose {
    pub r: [V; 3],
    pub t: V,
}

impl Pose {
    pub(crate) const IDENTITY: Pose = Pose { r: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], t: [0.0; 3] };

    pub(crate) fn from_isometry(iso: &nalgebra::Isometry3<f64>) -> Pose {
        let m = iso.rotation.to_rotation_matrix();
        let r = std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]));
        let v = iso.translation.vector;
        Pose { r, t: [v.x, v.y, v.z] }
    }

    pub(crate) fn to_isometry(self) -> nalgebra::Isometry3<f64> {
        let m = nalgebra::Matrix3::from_fn(|i, j| self.r[i][j]);
        let rot = nalgebra::UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(m));
        nalgebra::Isometry3::from_parts(nalgebra::Translation3::new(self.t[0], self.t[1], self.t[2]), rot)
    }

    /// A direction from local to world.
    pub(crate) fn rotate(&self, v: V) -> V {
        [dot(self.r[0], v), dot(self.r[1], v), dot(self.r[2], v)]
    }
    /// The frame's axis `k` (a column of its rotation), world.
    pub(crate) fn axis(&self, k: usize) -> V {
        [self.r[0][k], self.r[1][k], self.r[2][k]]
    }
    /// A direction from world to local.
    pub(crate) fn unrotate(&self, v: V) -> V {
        let c = |j: usize| self.r[0][j] * v[0] + self.r[1][j] * v[1] + self.r[2][j] * v[2];
        [c(0), c(1), c(2)]
    }
    pub(crate) fn apply(&self, p: V) -> V {
        add(self.rotate(p), self.t)
    }
    pub(crate) fn local(&self, p: V) -> V {
        self.unrotate(sub(p, self.t))
    }
    /// `self ∘ other`: `other` given in this pose's frame.
    pub(crate) fn then(&self, other: &Pose) -> Pose {
        let cols: [V; 3] = std::array::from_fn(|j| self.rotate([other.r[0][j], other.r[1][j], other.r[2][j]]));
        let r = std::array::from_fn(|i| [cols[0][i], cols[1][i], cols[2][i]]);
        Pose { r, t: self.apply(other.t) }
    }
    pub(crate) fn inverse(&self) -> Pose {
        let r = std::array::from_fn(|i| std::array::from_fn(|j| self.r[j][i]));
        let inv = Pose { r, t: [0.0; 3] };
        Pose { t: scale(inv.rotate(self.t), -1.0), ..inv }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Shape {
    Box { half: V },
    Cylinder { radius: f64, half_height: f64 },
    Sphere { radius: f64 },
    Capsule { half_length: f64, radius: f64 },
}

impl Shape {
    /// The radius of the smallest sphere about the origin that holds it.
    pub(crate) fn bounding_radius(&self) -> f64 {
        match *self {
            Shape::Box { half } => norm(half),
            Shape::Cylinder { radius, half_height } => (radius * radius + half_height * half_height).sqrt(),
            Shape::Sphere { radius } => radius,
            Shape::Capsule { half_length, radius } => half_length + radius,
        }
    }

    /// The exact signed distance from local point `p` to the surface.
    pub(crate) fn sdf(&self, p: V) -> f64 {
        match *self {
            Shape::Box { half } => {
                let q: V = std::array::from_fn(|i| p[i].abs() - half[i]);
                let out = norm(q.map(|x| x.max(0.0)));
                out + q[0].max(q[1]).max(q[2]).min(0.0)
            }
            Shape::Cylinder { radius, half_height } => {
                // `sqrt` of the sum, not `hypot`: no overflow is possible
                // within the workspace bound, and it is several times faster.
                let d = [(p[0] * p[0] + p[1] * p[1]).sqrt() - radius, p[2].abs() - half_height];
                let (x, y) = (d[0].max(0.0), d[1].max(0.0));
                (x * x + y * y).sqrt() + d[0].max(d[1]).min(0.0)
            }
            Shape::Sphere { radius } => norm(p) - radius,
            Shape::Capsule { half_length, radius } => {
                norm([p[0], p[1], p[2] - p[2].clamp(-half_length, half_length)]) - radius
            }
        }
    }

    /// How far the solid reaches along local direction `d`: the most of
    /// `d · x` over its points (its support function, in closed form).
    pub(crate) fn extent(&self, d: V) -> f64 {
        match *self {
            Shape::Box { half } => half[0] * d[0].abs() + half[1] * d[1].abs() + half[2] * d[2].abs(),
            Shape::Cylinder { radius, half_height } => {
                radius * (d[0] * d[0] + d[1] * d[1]).sqrt() + half_height * d[2].abs()
            }
            Shape::Sphere { radius } => radius * norm(d),
            Shape::Capsule { half_length, radius } => half_length * d[2].abs() + radius * norm(d),
        }
    }

    /// A point of the solid farthest along local direction `d`.
    pub(crate) fn support(&self, d: V) -> V {
        let sign = |x: f64| if x < 0.0 { -1.0 } else { 1.0 };
        let round = |r: f64| {
            let n = norm(d);
            if n > 0.0 { scale(d, r / n) } else { [0.0; 3] }
        };
        match *self {
            Shape::Box { half } => std::array::from_fn(|i| sign(d[i]) * half[i]),
            Shape::Cylinder { radius, half_height } => {
                let n = (d[0] * d[0] + d[1] * d[1]).sqrt();
                let (x, y) = if n > 0.0 { (d[0] / n * radius, d[1] / n * radius) } else { (0.0, 0.0) };
                [x, y, sign(d[2]) * half_height]
            }
            Shape::Sphere { radius } => round(radius),
            Shape::Capsule { half_length, radius } => add([0.0, 0.0, sign(d[2]) * half_length], round(radius)),
        }
    }
}

/// The bits of `s` (its shape, its size and its pose), appended to `out`:
/// two solids with the same bits are the same solid.
pub(crate) fn solid_bits(s: &Solid, out: &mut Vec<u64>) {
    let (kind, size) = match s.shape {
        Shape::Box { half } => (0, half),
        Shape::Cylinder { radius, half_height } => (1, [radius, half_height, 0.0]),
        Shape::Sphere { radius } => (2, [radius, 0.0, 0.0]),
        Shape::Capsule { half_length, radius } => (3, [half_length, radius, 0.0]),
    };
    out.push(kind);
    out.extend(size.iter().chain(s.pose.r.iter().flatten()).chain(&s.pose.t).map(|x| x.to_bits()));
}

/// A solid where it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Solid {
    pub shape: Shape,
    pub pose: Pose,
}

impl Solid {
    pub(crate) fn sdf(&self, p: V) -> f64 {
        self.shape.sdf(self.pose.local(p))
    }
    pub(crate) fn support(&self, d: V) -> V {
        self.pose.apply(self.shape.support(self.pose.unrotate(d)))
    }
    pub(crate) fn centre(&self) -> V {
        self.pose.t
    }
    /// [`Shape::extent`], world.
    pub(crate) fn extent(&self, d: V) -> f64 {
        dot(d, self.pose.t) + self.shape.extent(self.pose.unrotate(d))
    }
    /// The lowest z of the solid: its signed distance to the table.
    pub(crate) fn height(&self) -> f64 {
        -self.extent([0.0, 0.0, -1.0])
    }
    /// A capsule's or cylinder's axis ends, world.
    fn axis(&self, half: f64) -> (V, V) {
        (self.pose.apply([0.0, 0.0, -half]), self.pose.apply([0.0, 0.0, half]))
    }
}
