//! The distance between two solids, exact for solids apart and the
//! depth of the deepest point for solids that overlap (see the module
//! above); the cheap bounds and slabs the collision check steps by.

use super::*;

/// Golden-section search for the minimum of a convex function on
/// `[lo, hi]`, to an interval of `tol`: the least value seen, where, and
/// the interval it ends with (which holds the minimum).
fn golden(f: &impl Fn(f64) -> f64, (lo, hi): (f64, f64), tol: f64) -> (f64, f64, (f64, f64)) {
    const G: f64 = 0.618_033_988_749_895;
    let (mut a, mut b) = (lo, hi);
    let (mut x1, mut x2) = (b - G * (b - a), a + G * (b - a));
    let (mut f1, mut f2) = (f(x1), f(x2));
    while b - a > tol {
        if f1 <= f2 {
            b = x2;
            (x2, f2) = (x1, f1);
            x1 = b - G * (b - a);
            f1 = f(x1);
        } else {
            a = x1;
            (x1, f1) = (x2, f2);
            x2 = a + G * (b - a);
            f2 = f(x2);
        }
    }
    let (v, x) = if f1 <= f2 { (f1, x1) } else { (f2, x2) };
    (v, x, (a, b))
}

/// The minimum of a convex function on [0, 1], and where, to an interval
/// of `tol`.
fn min_convex_to(f: impl Fn(f64) -> f64, tol: f64) -> (f64, f64) {
    let (v, x, _) = golden(&f, (0.0, 1.0), tol);
    // The ends too: a function least at an end is found there exactly.
    [(f(0.0), 0.0), (f(1.0), 1.0), (v, x)].into_iter().fold((f64::INFINITY, 0.0), |m, c| if c.0 < m.0 { c } else { m })
}

/// How finely [`segment_sdf_under`] looks before it knows whether a
/// segment can come under its cut.
const COARSE: f64 = 1e-3;

/// The least signed distance to `s` of the points of segment `a`–`b`,
/// where it is under `cut`; else a lower bound of it, at least `cut`.
/// Exact to 1e-8 of the segment: the distance is smooth at its minimum, or
/// least at an end (both ends are looked at), so the gap is exact to far
/// below a micrometre. The SDF changes along the segment by no more than
/// the segment's length times the change in the fraction: so the ends
/// alone bound the minimum, and then a coarse search's least value less
/// that over the interval it ends with; only a segment that may come under
/// `cut` is searched on, within that interval.
fn segment_sdf_under(s: &Solid, a: V, b: V, cut: f64) -> f64 {
    let f = |t: f64| s.sdf(lerp(a, b, t));
    let (f0, f1, len) = (f(0.0), f(1.0), norm(sub(b, a)));
    // From the ends alone: the SDF falls no faster than the segment runs.
    let quick = (f0 + f1 - len) / 2.0;
    if quick >= cut {
        return quick;
    }
    let ends = f0.min(f1);
    let (coarse, _, (lo, hi)) = golden(&f, (0.0, 1.0), COARSE);
    let bound = coarse.min(ends) - len * (hi - lo);
    if bound >= cut {
        return bound;
    }
    ends.min(golden(&f, (lo, hi), 1e-8).0).min(coarse)
}

/// A lower bound of the least SDF along a segment, from the coarse search
/// alone.
fn segment_bound(s: &Solid, a: V, b: V) -> f64 {
    let f = |t: f64| s.sdf(lerp(a, b, t));
    let (coarse, _, (lo, hi)) = golden(&f, (0.0, 1.0), COARSE);
    coarse.min(f(0.0)).min(f(1.0)) - norm(sub(b, a)) * (hi - lo)
}

/// The distance from point `p` to segment `a`–`b`.
pub(crate) fn point_segment(p: V, a: V, b: V) -> f64 {
    let ab = sub(b, a);
    let len2 = dot(ab, ab);
    let t = if len2 > 0.0 { (dot(sub(p, a), ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
    norm(sub(p, lerp(a, b, t)))
}

/// A cheap lower bound of [`distance`]: the solids' bounding spheres, a
/// capsule's axis against the other's sphere, or the capsule about a
/// cylinder against the other (a search along the axis: for the pair that
/// is costliest to measure exactly, and tight beside it).
pub(crate) fn lower_bound(a: &Solid, b: &Solid) -> f64 {
    let (ra, rb) = (a.shape.bounding_radius(), b.shape.bounding_radius());
    match (a.shape, b.shape) {
        (Shape::Capsule { half_length, radius }, _) => {
            let (p, q) = a.axis(half_length);
            point_segment(b.centre(), p, q) - radius - rb
        }
        (_, Shape::Capsule { half_length, radius }) => {
            let (p, q) = b.axis(half_length);
            point_segment(a.centre(), p, q) - radius - ra
        }
        (Shape::Cylinder { radius, half_height }, _) => {
            // The capsule about the cylinder's axis holds it.
            let (p, q) = a.axis(half_height);
            segment_bound(b, p, q) - radius
        }
        (_, Shape::Cylinder { radius, half_height }) => {
            let (p, q) = b.axis(half_height);
            segment_bound(a, p, q) - radius
        }
        _ => {
            // The gap along the line of centres, from the support points:
            // a separating axis, tight for boxes and cylinders side by side.
            let d = sub(b.centre(), a.centre());
            let n = norm(d);
            let spheres = n - ra - rb;
            if n <= 0.0 {
                return spheres;
            }
            let u = scale(d, 1.0 / n);
            let gap = -b.extent(scale(u, -1.0)) - a.extent(u);
            spheres.max(gap)
        }
    }
}

/// A plane between a body (`a`, its solids) and solid `b`: of a few
/// directions from `a` toward `b`, the one that leaves the widest slab
/// free between them, and its width. Tried: `b`'s faces toward `a` (a
/// box's three, a cylinder's end and its side; a sphere's centre line).
/// `None`: no slab of positive width.
/// While no point of `a` moves further along the direction than the width,
/// `a` cannot reach `b`, however far it moves across it.
pub(crate) fn slab(a: &[Solid], b: &Solid) -> Option<(V, f64)> {
    slabs(a, b).into_iter().flatten().fold(None, |best, (n, w)| match best {
        Some((_, x)) if x >= w => best,
        _ => Some((n, w)),
    })
}

/// Every slab [`slab`] tries, of positive width (at most three).
pub(crate) fn slabs(a: &[Solid], b: &Solid) -> [Option<(V, f64)>; 3] {
    let mut found = [None; 3];
    let Some(first) = a.first() else { return found };
    let c = first.centre();
    let width = |n: V| -b.extent(scale(n, -1.0)) - a.iter().map(|s| s.extent(n)).fold(f64::MIN, f64::max);
    let unit = |v: V| {
        let l = norm(v);
        (l > 1e-12).then(|| scale(v, 1.0 / l))
    };
    // Toward `b` along `e`, whichever way `b` lies from `a`.
    let toward = |e: V, from: V, to: V| if dot(e, sub(to, from)) < 0.0 { scale(e, -1.0) } else { e };
    let mut tried = [None; 3];
    match b.shape {
        Shape::Box { .. } => (0..3).for_each(|k| tried[k] = Some(toward(b.pose.axis(k), c, b.centre()))),
        Shape::Cylinder { .. } | Shape::Capsule { .. } => {
            let z = b.pose.axis(2);
            tried[0] = Some(toward(z, c, b.centre()));
            let off = sub(c, b.centre());
            tried[1] = unit(sub(off, scale(z, dot(off, z)))).map(|r| scale(r, -1.0));
        }
        Shape::Sphere { .. } => tried[0] = unit(sub(b.centre(), c)),
    }
    for (f, n) in found.iter_mut().zip(tried) {
        *f = n.map(|n| (n, width(n))).filter(|(_, w)| *w > 0.0);
    }
    found
}

/// The signed distance between two solids (see the module's note).
pub(crate) fn distance(a: &Solid, b: &Solid) -> f64 {
    distance_under(a, b, f64::INFINITY)
}

/// [`distance`] where it is under `cut`; else a lower bound of it, at
/// least `cut` (what a check that only asks "nearer than this?" needs,
/// for a fraction of the work).
pub(crate) fn distance_under(a: &Solid, b: &Solid, cut: f64) -> f64 {
    use Shape::*;
    match (a.shape, b.shape) {
        (Sphere { radius }, _) => b.sdf(a.centre()) - radius,
        (_, Sphere { radius }) => a.sdf(b.centre()) - radius,
        (Capsule { half_length, radius }, _) => {
            let (p, q) = a.axis(half_length);
            segment_sdf_under(b, p, q, cut + radius) - radius
        }
        (_, Capsule { half_length, radius }) => {
            let (p, q) = b.axis(half_length);
            segment_sdf_under(a, p, q, cut + radius) - radius
        }
        (Box { half: ha }, Box { half: hb }) => {
            let d = box_distance(a, ha, b, cut);
            d.min(box_distance(b, hb, a, cut.min(d)))
        }
        (Box { half }, Cylinder { half_height, .. }) => box_cylinder(a, half, b, half_height, cut),
        (Cylinder { half_height, .. }, Box { half }) => box_cylinder(b, half, a, half_height, cut),
        (Cylinder { .. }, Cylinder { .. }) => solid_min_sdf(a, b),
    }
}

/// A box and a cylinder: [`box_distance`]; for a cylinder that runs
/// through the box between two faces touching no edge of it, its axis
/// inside the box; and for a box through a cylinder clear of its axis and
/// of every edge, GJK and an exact measure (unless a plane separates them).
fn box_cylinder(bx: &Solid, half: V, cyl: &Solid, half_height: f64, cut: f64) -> f64 {
    let d = box_distance(bx, half, cyl, cut);
    // Only an exact overlap may skip the axis: a bound under 0 (at or over
    // a cut below 0) may hide a cylinder through the box.
    if d < cut.min(0.0) {
        return d;
    }
    let (p, q) = cyl.axis(half_height);
    let axis = segment_sdf_under(bx, p, q, 0.0);
    if axis < 0.0 {
        return axis.min(d);
    }
    // Neither the box's faces and edges nor the cylinder's axis meet the
    // other, yet a box can cut through a cylinder off its axis, clear of
    // every edge (a plate through a pin). Unless a plane of either
    // separates them, the support points decide, and only an overlap is
    // measured (exactly, and slowly: it is rare).
    let apart = d < 0.0
        || slab(std::slice::from_ref(cyl), bx).is_some()
        || slab(std::slice::from_ref(bx), cyl).is_some()
        || !may_intersect(bx, cyl);
    if apart {
        return d;
    }
    let inside = deepest(cyl, bx);
    if inside < 0.0 { inside } else { d }
}

/// Whether two convex solids may share a point, by GJK on their support
/// points: `false` only when a direction separates them; `true` when the
/// simplex holds the origin, or when the search does not settle.
pub(crate) fn may_intersect(a: &Solid, b: &Solid) -> bool {
    let support = |d: V| sub(a.support(d), b.support(scale(d, -1.0)));
    let neg = |u: V| scale(u, -1.0);
    let mut dir = sub(a.centre(), b.centre());
    if norm(dir) < 1e-12 {
        dir = [1.0, 0.0, 0.0];
    }
    // The simplex: `a` the newest point, then `b`, `c`, `d`.
    let mut c = support(dir);
    dir = neg(c);
    let mut bp = support(dir);
    if dot(bp, dir) < 0.0 {
        return false;
    }
    let cb = sub(c, bp);
    dir = cross(cross(cb, neg(bp)), cb);
    if norm(dir) < 1e-12 {
        dir = cross(cb, [1.0, 0.0, 0.0]);
        if norm(dir) < 1e-12 {
            dir = cross(cb, [0.0, 0.0, -1.0]);
        }
    }
    let mut d = [0.0; 3];
    let mut dim = 2;
    for _ in 0..64 {
        let ap = support(dir);
        if dot(ap, dir) < 0.0 {
            return false;
        }
        dim += 1;
        let ao = neg(ap);
        if dim == 3 {
            let (ab, ac) = (sub(bp, ap), sub(c, ap));
            let n = cross(ab, ac);
            dim = 2;
            if dot(cross(ab, n), ao) > 0.0 {
                c = ap;
                dir = cross(cross(ab, ao), ab);
            } else if dot(cross(n, ac), ao) > 0.0 {
                bp = ap;
                dir = cross(cross(ac, ao), ac);
            } else {
                dim = 3;
                if dot(n, ao) > 0.0 {
                    (d, c, bp) = (c, bp, ap);
                    dir = n;
                } else {
                    (d, bp) = (bp, ap);
                    dir = neg(n);
                }
            }
        } else {
            let (ab, ac, ad) = (sub(bp, ap), sub(c, ap), sub(d, ap));
            let (abc, acd, adb) = (cross(ab, ac), cross(ac, ad), cross(ad, ab));
            dim = 3;
            if dot(abc, ao) > 0.0 {
                (d, c, bp) = (c, bp, ap);
                dir = abc;
            } else if dot(acd, ao) > 0.0 {
                bp = ap;
                dir = acd;
            } else if dot(adb, ao) > 0.0 {
                (c, d, bp) = (d, bp, ap);
                dir = adb;
            } else {
                return true;
            }
        }
        if norm(dir) < 1e-12 {
            // The origin is on the simplex: touching.
            return true;
        }
    }
    true
}

/// A box against any convex solid with an exact SDF and support: the
/// nearest points of two convex solids apart lie on an edge of the box or
/// in a face of it, facing the other's support point. Within a face the
/// support point counts only when it lies in the box's slab, so a solid
/// beyond the far face is not taken for one inside. Exact for solids
/// apart (under `cut`; else a bound at least `cut`, as
/// [`distance_under`]); negative for every overlap but one that runs
/// through the box touching none of its edges, which the callers rule out
/// (a box's own edges; a cylinder's axis, a separating plane or GJK).
fn box_distance(bx: &Solid, half: V, other: &Solid, cut: f64) -> f64 {
    let corner = |s: [f64; 3]| bx.pose.apply(std::array::from_fn(|i| s[i] * half[i]));
    let mut best = f64::INFINITY;
    // The faces first: a support point each, and the nearest gives the
    // edges a cut to beat.
    for axis in 0..3 {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        for side in [-1.0, 1.0] {
            let mut n_local = [0.0; 3];
            n_local[axis] = side;
            let n = bx.pose.rotate(n_local);
            let s = bx.pose.local(other.support(scale(n, -1.0)));
            let depth = side * s[axis] - half[axis];
            let inside = s[u].abs() <= half[u] && s[v].abs() <= half[v] && depth >= -2.0 * half[axis];
            if inside {
                best = best.min(depth);
            }
        }
    }
    for axis in 0..3 {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        for (su, sv) in [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
            let mut lo = [0.0; 3];
            lo[u] = su;
            lo[v] = sv;
            let mut hi = lo;
            lo[axis] = -1.0;
            hi[axis] = 1.0;
            best = best.min(segment_sdf_under(other, corner(lo), corner(hi), best.min(cut)));
        }
    }
    best
}

/// How deep the deeper of two overlapping solids goes into the other (as
/// a negative number; 0 or more for solids that do not overlap): exact,
/// and slow ([`solid_min_sdf`] both ways).
pub(crate) fn deepest(a: &Solid, b: &Solid) -> f64 {
    solid_min_sdf(a, b).min(solid_min_sdf(b, a))
}

/// The least SDF of `b` over the whole of `a` (a cylinder): the SDF is
/// convex, so its minimum over slices of a convex solid is convex in the
/// slice, and nested golden-section searches find it. Slow (tens of
/// thousands of SDF calls), exact: for the rare pair no faster rule covers.
pub(crate) fn solid_min_sdf(a: &Solid, b: &Solid) -> f64 {
    // 1e-9 of a solid's size: far below a micrometre, in a third fewer calls.
    fn min_convex(f: impl Fn(f64) -> f64) -> (f64, f64) {
        min_convex_to(f, 1e-9)
    }
    match a.shape {
        Shape::Cylinder { radius, half_height } => {
            min_convex(|tz| {
                let z = (2.0 * tz - 1.0) * half_height;
                min_convex(|tu| {
                    let x = (2.0 * tu - 1.0) * radius;
                    let w = (radius * radius - x * x).max(0.0).sqrt();
                    min_convex(|tv| b.sdf(a.pose.apply([x, (2.0 * tv - 1.0) * w, z]))).0
                })
                .0
            })
            .0
        }
        Shape::Box { half } => {
            min_convex(|tz| {
                let z = (2.0 * tz - 1.0) * half[2];
                min_convex(|tx| {
                    let x = (2.0 * tx - 1.0) * half[0];
                    min_convex(|ty| b.sdf(a.pose.apply([x, (2.0 * ty - 1.0) * half[1], z]))).0
                })
                .0
            })
            .0
        }
        _ => distance(a, b),
    }
}
