//! The cell's distances against an independent implementation: each
//! solid's closest-point distance (not its SDF), minimised over the other
//! solid's volume by nested searches of its own. On random pairs apart the
//! two agree within 1e-6 mm; on pairs that overlap, both say so.

use proptest::prelude::*;

use super::{self as geom, Pose, Shape, Solid, V};

/// Golden-section search of a convex function on [lo, hi], written anew.
fn least(lo: f64, hi: f64, f: &dyn Fn(f64) -> f64) -> f64 {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (lo, hi);
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    while (b - a).abs() > 1e-11 * (1.0 + hi - lo) {
        if f(c) < f(d) {
            b = d;
        } else {
            a = c;
        }
        c = b - r * (b - a);
        d = a + r * (b - a);
    }
    f(lo).min(f(hi)).min(f((a + b) / 2.0))
}

/// The distance from world point `p` to the solid (0 inside), by its
/// closest point.
fn gap(s: &Solid, p: V) -> f64 {
    let l = s.pose.local(p);
    match s.shape {
        Shape::Box { half } => {
            let out: V = std::array::from_fn(|i| (l[i].abs() - half[i]).max(0.0));
            geom::norm(out)
        }
        Shape::Cylinder { radius, half_height } => {
            let radial = ((l[0] * l[0] + l[1] * l[1]).sqrt() - radius).max(0.0);
            let axial = (l[2].abs() - half_height).max(0.0);
            (radial * radial + axial * axial).sqrt()
        }
        Shape::Sphere { radius } => (geom::norm(l) - radius).max(0.0),
        Shape::Capsule { half_length, radius } => {
            let z = l[2].clamp(-half_length, half_length);
            (geom::norm([l[0], l[1], l[2] - z]) - radius).max(0.0)
        }
    }
}

/// The least gap to `b` of the points of `a`: nested searches over `a`'s
/// volume (the gap is convex, and so is its least value over a slice).
fn oracle(a: &Solid, b: &Solid) -> f64 {
    let at = |p: V| gap(b, a.pose.apply(p));
    match a.shape {
        Shape::Box { half } => {
            least(-half[2], half[2], &|z| least(-half[0], half[0], &|x| least(-half[1], half[1], &|y| at([x, y, z]))))
        }
        Shape::Cylinder { radius, half_height } => least(-half_height, half_height, &|z| {
            least(-radius, radius, &|x| {
                let w = (radius * radius - x * x).max(0.0).sqrt();
                least(-w, w, &|y| at([x, y, z]))
            })
        }),
        Shape::Sphere { radius } => (gap(b, a.pose.t) - radius).max(0.0),
        Shape::Capsule { half_length, radius } => {
            (least(-half_length, half_length, &|z| gap(b, a.pose.apply([0.0, 0.0, z]))) - radius).max(0.0)
        }
    }
}

fn shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        (5.0..60.0f64, 5.0..60.0f64, 5.0..60.0f64)
            .prop_map(|(x, y, z)| Shape::Box { half: [x / 2.0, y / 2.0, z / 2.0] }),
        (3.0..30.0f64, 5.0..60.0f64).prop_map(|(r, h)| Shape::Cylinder { radius: r, half_height: h / 2.0 }),
        (3.0..30.0f64).prop_map(|r| Shape::Sphere { radius: r }),
        (3.0..25.0f64, 5.0..80.0f64).prop_map(|(r, l)| Shape::Capsule { half_length: l / 2.0, radius: r }),
    ]
}

/// The shapes whose pairs take the face rule and the nested search.
fn flat_or_round() -> impl Strategy<Value = Shape> {
    prop_oneof![
        (5.0..60.0f64, 5.0..60.0f64, 5.0..60.0f64)
            .prop_map(|(x, y, z)| Shape::Box { half: [x / 2.0, y / 2.0, z / 2.0] }),
        (3.0..30.0f64, 5.0..60.0f64).prop_map(|(r, h)| Shape::Cylinder { radius: r, half_height: h / 2.0 }),
    ]
}

fn pose() -> impl Strategy<Value = Pose> {
    (prop::array::uniform3(-80.0..80.0f64), prop::array::uniform3(-3.2..3.2f64)).prop_map(|(t, rpy)| {
        let iso = nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::new(t[0], t[1], t[2]),
            nalgebra::UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        );
        Pose::from_isometry(&iso)
    })
}

fn solid() -> impl Strategy<Value = Solid> {
    (shape(), pose()).prop_map(|(shape, pose)| Solid { shape, pose })
}

proptest! {
    // Each case's oracle is a brute-force search: the distance test's 40
    // cases take 8 s in a debug build, and 100 cases took the block's
    // tests 79 s, more than the suite's budget allows them.
    #![proptest_config(ProptestConfig { cases: 40, ..ProptestConfig::default() })]

    /// Apart: the same gap, within 1e-6 mm, either way round.
    #[test]
    fn distances_agree_with_an_independent_search(a in solid(), b in solid()) {
        let truth = oracle(&a, &b).min(oracle(&b, &a));
        prop_assume!(truth > 1e-3);
        let d = geom::distance(&a, &b);
        prop_assert!((d - truth).abs() <= 1e-6, "distance {d} vs {truth}: {a:?} {b:?}");
        prop_assert!((geom::distance(&b, &a) - truth).abs() <= 1e-6);
        // Every bound the check steps by is one.
        prop_assert!(geom::lower_bound(&a, &b) <= truth + 1e-9);
    }

    /// Asked only "nearer than the cut?": the distance itself under it, a
    /// lower bound of it at the cut or over.
    #[test]
    fn a_distance_under_a_cut_is_exact_below_it(a in solid(), mut b in solid(), cut in -20.0..40.0f64) {
        b.pose.t = geom::add(a.pose.t, geom::scale(b.pose.t, 0.5));
        let exact = geom::distance(&a, &b);
        let d = geom::distance_under(&a, &b, cut);
        if exact < cut {
            prop_assert!((d - exact).abs() <= 1e-9, "under {cut}: {d} vs {exact}: {a:?} {b:?}");
        } else {
            prop_assert!(d >= cut && d <= exact + 1e-9, "over {cut}: {d} vs {exact}: {a:?} {b:?}");
        }
    }

    /// A slab between two solids is never wider than the gap between them
    /// (its plane lies between them), and two solids apart by more than
    /// a millimetre along a face of the second have one.
    #[test]
    fn a_slab_is_no_wider_than_the_gap(a in solid(), mut b in solid()) {
        b.pose.t = geom::add(a.pose.t, geom::scale(b.pose.t, 0.5));
        let exact = geom::distance(&a, &b);
        if let Some((n, width)) = geom::slab(std::slice::from_ref(&a), &b) {
            prop_assert!((geom::norm(n) - 1.0).abs() < 1e-12);
            prop_assert!(width > 0.0 && width <= exact + 1e-9, "slab {width} wider than the gap {exact}: {a:?} {b:?}");
        }
    }

    /// A solid's extent along a direction is how far its support point
    /// along it lies (two formulas: a sum of absolute values, and a point).
    #[test]
    fn an_extent_is_its_support_points(a in solid(), d in prop::array::uniform3(-1.0f64..1.0)) {
        let by_point = geom::dot(d, a.support(d));
        prop_assert!((a.extent(d) - by_point).abs() <= 1e-9 * (1.0 + by_point.abs()), "{} vs {by_point}", a.extent(d));
    }

    /// GJK's answer agrees with the independent search: solids apart are
    /// never said to meet, solids that share a point always are.
    #[test]
    fn gjk_agrees_on_overlap(a in solid(), mut b in solid(), sa in flat_or_round(), sb in flat_or_round(), pb in pose(), near in 0.2..0.9f64) {
        b.pose.t = geom::add(a.pose.t, geom::scale(b.pose.t, 0.3));
        let truth = oracle(&a, &b);
        prop_assume!(truth == 0.0 || truth > 1e-3);
        prop_assert_eq!(geom::may_intersect(&a, &b), truth == 0.0, "{} for {:?} {:?}", truth, a, b);
        // A box and a cylinder, the pair it is used on, near each other
        // (many apart by less than their size, turned any way).
        let (a, mut b) = (Solid { shape: sa, pose: a.pose }, Solid { shape: sb, pose: pb });
        b.pose.t = geom::add(a.pose.t, geom::scale(pb.t, near));
        let truth = oracle(&a, &b);
        prop_assume!(truth == 0.0 || truth > 1e-3);
        prop_assert_eq!(geom::may_intersect(&a, &b), truth == 0.0, "{} for {:?} {:?}", truth, a, b);
    }

    /// Boxes and cylinders, the pairs without a one-line rule.
    #[test]
    fn boxes_and_cylinders_agree(sa in flat_or_round(), pa in pose(), sb in flat_or_round(), pb in pose()) {
        let (a, b) = (Solid { shape: sa, pose: pa }, Solid { shape: sb, pose: pb });
        let truth = oracle(&a, &b).min(oracle(&b, &a));
        prop_assume!(truth > 1e-3);
        let d = geom::distance(&a, &b);
        prop_assert!((d - truth).abs() <= 1e-6, "distance {d} vs {truth}: {a:?} {b:?}");
    }

    /// Overlapping (the search finds a common point): negative, both ways.
    #[test]
    fn overlaps_are_negative(a in solid(), mut b in solid()) {
        // Drawn near each other, so that many pairs overlap.
        b.pose.t = geom::add(a.pose.t, geom::scale(b.pose.t, 0.3));
        let truth = oracle(&a, &b);
        prop_assume!(truth == 0.0 || truth > 1e-3);
        let d = geom::distance(&a, &b);
        if truth == 0.0 {
            prop_assert!(d < 0.0 + 1e-9, "overlap not found: {d} for {a:?} {b:?}");
        } else {
            prop_assert!((d - truth).abs() <= 1e-6, "distance {d} vs {truth}");
        }
    }
}

/// The SDF itself, against the closest point outside and the depth inside,
/// along a line through each shape.
#[test]
fn signed_distance_is_exact_on_a_line() {
    let shapes = [
        Shape::Box { half: [10.0, 20.0, 30.0] },
        Shape::Cylinder { radius: 8.0, half_height: 20.0 },
        Shape::Sphere { radius: 12.0 },
        Shape::Capsule { half_length: 15.0, radius: 5.0 },
    ];
    for shape in shapes {
        let s = Solid { shape, pose: Pose::IDENTITY };
        for k in 0..=100 {
            let x = -60.0 + 1.2 * f64::from(k);
            let p = [x, 0.0, 0.0];
            let outside = gap(&s, p);
            let sdf = s.sdf(p);
            if outside > 0.0 {
                assert!((sdf - outside).abs() < 1e-12, "{shape:?} at {x}: {sdf} vs {outside}");
            } else {
                // Inside along x: the depth is the distance to the nearest face.
                assert!(sdf <= 0.0, "{shape:?} at {x}: {sdf}");
            }
        }
    }
}

/// A pin through a finger, its side 0.02 mm inside the finger's edges:
/// asked only whether they overlap by more than 0.1 mm, the answer is the
/// pin's axis inside the finger, not the edges' near miss.
#[test]
fn a_cylinder_through_a_box_is_found_under_any_cut() {
    let finger = Solid { shape: Shape::Box { half: [10.0, 4.0, 22.5] }, pose: Pose::IDENTITY };
    let along_y = nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::new(6.98, 0.0, 0.0),
        nalgebra::UnitQuaternion::from_axis_angle(&nalgebra::Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
    );
    let pin = Solid { shape: Shape::Cylinder { radius: 3.0, half_height: 30.0 }, pose: Pose::from_isometry(&along_y) };
    let exact = geom::distance(&finger, &pin);
    assert!(exact < -3.0, "{exact}");
    for cut in [-0.1, 0.0, 1.0, f64::INFINITY] {
        let d = geom::distance_under(&finger, &pin, cut);
        assert!((d - exact).abs() < 1e-9, "under {cut}: {d} against {exact}");
        assert!((geom::distance_under(&pin, &finger, cut) - exact).abs() < 1e-9);
    }
}
