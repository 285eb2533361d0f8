//! The samples' bits (`cell::ahead`): the box's reach, the link ranges
//! over a box, the bits of whole programs with the reuse and without it,
//! and an object beside the path.

use std::path::Path;

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use rhino_drive::{Ahead, MOTORS};

use super::bodies::{Arm3d, Kind};
use super::tests::{BACK_AND_FORTH, PASSING, planned_at};
use super::{Walk, ahead};
use crate::diag::Diagnostics;
use crate::geom::{self, V};
use crate::kin::{self, CountsToLinks, Links};
use crate::motion::Counts;
use crate::robot;

/// The links' turn per count of each motor (by index).
fn per_count(to_links: &CountsToLinks) -> [Links; MOTORS] {
    std::array::from_fn(|m| {
        let mut unit = [0.0; MOTORS];
        unit[m] = 1.0;
        to_links.links_f(&unit)
    })
}

/// Points fixed to body `i` where it is placed, each as its solid and its
/// place in the solid's frame: on each solid's bounding sphere along its
/// axes, and the solid's support points along them (its corners and
/// rims), and its centre.
fn material_points(a: &Arm3d<'_>, i: usize) -> Vec<(usize, V)> {
    let mut out = Vec::new();
    for (k, s) in a.bodies[i].solids.iter().enumerate() {
        let r = s.shape.bounding_radius();
        let axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 1.0, 1.0], [1.0, -1.0, 1.0]];
        out.push((k, [0.0; 3]));
        for d in axes {
            for sign in [1.0, -1.0] {
                let d = geom::scale(d, sign / geom::norm(d));
                out.push((k, geom::scale(d, r)));
                out.push((k, s.pose.local(s.support(s.pose.rotate(d)))));
            }
        }
    }
    out
}

fn world_of(a: &Arm3d<'_>, i: usize, points: &[(usize, V)]) -> Vec<V> {
    points.iter().map(|(k, p)| a.bodies[i].solids[*k].pose.apply(*p)).collect()
}

/// The law the bits stand on: no point of any body, with the links
/// anywhere in a box about a placement, is farther from where it was than
/// the box's reach says, nor farther along a direction than its reach
/// along it. Random placements and fingers' openings; boxes of
/// the XR-2's motors (their coupling) and of links turning freely; random
/// configurations inside each box and at its corners.
#[test]
fn no_point_leaves_the_box_reach() {
    let profile = robot::load_builtin("xr2").unwrap();
    let arm = kin::Arm::new(&profile);
    let per = per_count(&CountsToLinks::new(&profile).unwrap());
    let mut runner = TestRunner::new(Config { cases: 2000, ..Config::default() });
    let boxes = (prop::array::uniform6(0.0..300.0f64), prop::array::uniform6(prop::array::uniform5(-0.5..0.5f64)));
    let inside = prop::collection::vec(prop::array::uniform6(-1.0..1.0f64), 12);
    let corners = prop::collection::vec(prop::array::uniform6(prop::bool::ANY), 12);
    let direction = prop::array::uniform3(-1.0..1.0f64).prop_filter("a direction", |v| geom::norm(*v) > 0.1);
    let strategy =
        (prop::array::uniform5(-2.0..2.0f64), 0.0..80.0f64, boxes, prop::bool::ANY, inside, corners, direction);
    runner
        .run(&strategy, |(q0, closed, (half, free), coupled, inside, corners, n)| {
            let n = geom::scale(n, 1.0 / geom::norm(n));
            // The box: per motor, the links' turn over its half-width.
            let d: [Links; MOTORS] =
                std::array::from_fn(|m| if coupled { per[m].map(|k| k * half[m]) } else { free[m] });
            let signs = corners.iter().map(|c| c.map(|up| if up { 1.0 } else { -1.0 }));
            let configs: Vec<[f64; MOTORS]> = inside.iter().copied().chain(signs).collect();
            let mut a = Arm3d::new(&profile, &arm);
            a.set(&q0, closed);
            for i in 0..a.bodies.len() {
                a.set(&q0, closed);
                let Some(reach) = a.box_reach(i, &d) else { continue };
                let along = a.box_along(i, &d, n).expect("moved as the reach says");
                prop_assert!(along <= reach * (1.0 + 1e-9) + 1e-9, "along {along} > {reach}");
                let points = material_points(&a, i);
                let start = world_of(&a, i, &points);
                for t in &configs {
                    let q: Links = std::array::from_fn(|j| q0[j] + (0..MOTORS).map(|m| t[m] * d[m][j]).sum::<f64>());
                    a.set(&q, closed);
                    for (p0, p) in start.iter().zip(world_of(&a, i, &points)) {
                        let moved = geom::norm(geom::sub(p, *p0));
                        prop_assert!(
                            moved <= reach * (1.0 + 1e-9) + 1e-9,
                            "{} moved {moved} > {reach} at {t:?}",
                            a.bodies[i].name
                        );
                        let toward = geom::dot(n, geom::sub(p, *p0));
                        prop_assert!(
                            toward <= along * (1.0 + 1e-9) + 1e-9,
                            "{} moved {toward} along {n:?} > {along} at {t:?}",
                            a.bodies[i].name
                        );
                    }
                }
            }
            Ok(())
        })
        .unwrap();
}

/// Motors E and D both up 40 counts a sample: the elbow's link (D's
/// counts less E's) stays at 130° at all three samples, but with E a
/// sample ahead of D (or behind) it is 4.4° more or less: past its 135°.
#[test]
fn a_box_whose_corner_leaves_a_link_range_is_refused() {
    let profile = robot::load_builtin("xr2").unwrap();
    let arm = kin::Arm::new(&profile);
    let to_links = CountsToLinks::new(&profile).unwrap();
    let rule = ahead::Rule::new(&profile, &to_links);
    let (e, d) = (profile.drive.motors[1].motor.index(), profile.drive.motors[2].motor.index());
    let at = |elbow_deg: f64, step: i64| -> Counts {
        let mut c = [0; MOTORS];
        c[e] = step;
        c[d] = (elbow_deg * profile.drive.motors[2].counts_per_deg).round() as i64 + step;
        c
    };
    for (elbow, refused) in [(130.0, true), (120.0, false)] {
        let samples = [at(elbow, -40), at(elbow, 0), at(elbow, 40)];
        for c in &samples {
            let q = to_links.links(c);
            assert!(arm.within_limits(&q), "each sample is within the ranges: {q:?}");
            assert!((q[2].to_degrees() - elbow).abs() < 0.1, "the elbow stays at {elbow}°");
        }
        let within = rule.links_within([&samples[0], &samples[1], &samples[2]]);
        assert_eq!(within, !refused, "elbow at {elbow}°");
    }
}

/// The bits and the diagnostics of `program` in `world` (a path from the
/// crate's root, or absolute).
fn bits(program: &str, world: &str, reuse: bool) -> (Ahead, Diagnostics) {
    let (ir, m, w, p, arm) = planned_at(program, world, None);
    let (run, diags) = super::check_walk(&ir, &m, &w, &p, &arm, Walk { reuse, ahead: true, ..Walk::CHECK });
    (run.ahead.expect("asked for"), diags)
}

/// The body of the paper's program, its lines unnumbered, in a loop.
fn pins_loop(passes: usize) -> String {
    let pins = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/pins.rpl")).unwrap();
    let body: Vec<&str> =
        pins.lines().filter_map(|l| l.split_once(' ').map(|(_, s)| s)).filter(|s| *s != "END").collect();
    format!("REPEAT {passes}\n{}\nAGAIN\nEND\n", body.join("\n"))
}

/// Each pass takes pin1 into hole1 and back: the passes after the first
/// find the cell as it found it, and skip what they repeat.
const ROUND_TRIP: &str = "REPEAT 3\nMOVE PIN1 APPROACH\nMOVES PIN1 GRASP\nCLOSE 30\nMOVES PIN1 DEPART\n\
    MOVE HOLE1 APPROACH\nMOVES HOLE1 INSERT\nOPEN\nMOVES HOLE1 DEPART\nMOVES HOLE1 INSERT\nCLOSE 30\n\
    MOVES HOLE1 DEPART\nMOVE PIN1 APPROACH\nMOVES PIN1 GRASP\nOPEN\nMOVES PIN1 DEPART\nAGAIN\nEND\n";

/// A segment skipped as checked clean before copies the bits its walk
/// set: the bits are the same as walking every segment, and the check
/// finds what it finds without the bits.
#[test]
fn the_bits_are_the_same_with_the_reuse_and_without() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let world = std::fs::read_to_string(root.join("examples/pins.world.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut frames: toml_edit::DocumentMut = world.parse().unwrap();
    frames.remove("objects");
    let (bare, near) = (dir.path().join("frames.world.toml"), dir.path().join("near.world.toml"));
    std::fs::write(&bare, frames.to_string()).unwrap();
    std::fs::write(&near, format!("{world}\n[cell]\nclearance_mm = 15\n")).unwrap();
    // The wrist rolls 340° and back: segments of over 64 samples.
    let roll = dir.path().join("roll.world.toml");
    let (a, b) = ("position = [300, 0, 200]\nrpy = [180, 0, -170]", "position = [300, 0, 200]\nrpy = [180, 0, 170]");
    std::fs::write(&roll, format!("[frames.a]\n{a}\n\n[frames.b]\n{b}\n")).unwrap();
    let world = root.join("examples/pins.world.toml");
    let straight = root.join("examples/pins_straight.world.toml");
    let cases = [
        (ROUND_TRIP.to_string(), straight.as_path()),
        (pins_loop(5), bare.as_path()),
        (BACK_AND_FORTH.to_string(), near.as_path()),
        (BACK_AND_FORTH.to_string(), world.as_path()),
        (PASSING.to_string(), near.as_path()),
        ("REPEAT 3\nMOVE A\nMOVE B\nAGAIN\nEND\n".to_string(), roll.as_path()),
    ];
    for (program, world) in &cases {
        let world = world.to_str().unwrap();
        let (with, d_with) = bits(program, world, true);
        let (without, d_without) = bits(program, world, false);
        assert!(with.count() > 0, "{program}");
        assert_eq!(with, without, "{program}");
        let (ir, m, w, p, arm) = planned_at(program, world, None);
        let (run, plain) = super::check(&ir, &m, &w, &p, &arm);
        assert!(run.ahead.is_none(), "`rhino check` sets no bits");
        assert_eq!(format!("{:?}", d_with.0), format!("{:?}", plain.0), "{program}");
        assert_eq!(format!("{:?}", d_without.0), format!("{:?}", plain.0), "{program}");
    }
}

/// A world of two frames with the gripper down, 200 mm apart at the same
/// height (a move between them turns the waist and the wrist's roll
/// alone: the fingertips stay at 150 mm), and, if `ball`, a ball whose top
/// is 3 mm under their path halfway.
fn beside(ball: bool) -> String {
    let mut w = "[frames.a]\nposition = [300, -100, 150]\nrpy = [180, 0, 0]\n\n\
        [frames.b]\nposition = [300, 100, 150]\nrpy = [180, 0, 0]\n"
        .to_string();
    if ball {
        w.push_str("\n[objects.ball]\nshape = \"sphere\"\nradius = 10\nposition = [316.23, 0, 137]\nrpy = [0, 0, 0]\n");
    }
    w
}

/// The fingers pass 3 mm over the ball: the walk along the straight line
/// finds nothing, but a box about a sample near it reaches it, so the
/// samples near the ball get no bit, which they get without it.
#[test]
fn an_object_beside_the_path_takes_the_bits_near_it() {
    let dir = tempfile::tempdir().unwrap();
    let program = "MOVE A\nMOVE B\nEND\n";
    let mut got = Vec::new();
    for ball in [false, true] {
        let path = dir.path().join(format!("beside_{ball}.world.toml"));
        std::fs::write(&path, beside(ball)).unwrap();
        let (ir, m, w, p, arm) = planned_at(program, path.to_str().unwrap(), None);
        let first = m.segments[0].samples().len();
        let across = m.segments[1].samples().len();
        let (_, diags) = super::check(&ir, &m, &w, &p, &arm);
        assert!(diags.0.is_empty(), "the straight lines pass clear: {:?}", diags.0);
        let (run, _) = super::check_for_drive(&ir, &m, &w, &p, &arm);
        let ahead = run.ahead.unwrap();
        got.push((first..first + across - 1).map(|s| ahead.get(s as u64)).collect::<Vec<_>>());
    }
    let (clear, near) = (&got[0], &got[1]);
    assert!(clear.iter().all(|&b| b), "every sample of the move but its last, away from the ball: {clear:?}");
    let middle = near.len() / 2;
    assert!(!near[middle - 1] && !near[middle], "none halfway, over the ball: {near:?}");
    assert!(near[0] && near[near.len() - 1], "far from the ball, the bits stay: {near:?}");
}

/// An independent look at the bits of every example: at every corner of
/// every box with a bit, every body placed there (a carried part too) is
/// clear of the table and of every object where it stands (a link by its
/// clearance), by the exact distance.
#[test]
fn every_box_with_a_bit_is_clear_at_its_corners() {
    for name in ["pins", "pins_mid", "pins_straight", "cell", "shuttle"] {
        let corners = corners_clear(name);
        assert!(corners > 0, "{name}");
    }
}

/// [`every_box_with_a_bit_is_clear_at_its_corners`] for `examples/NAME`:
/// how many corners it looked at.
fn corners_clear(name: &str) -> usize {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let program = std::fs::read_to_string(root.join(format!("examples/{name}.rpl"))).unwrap();
    let (ir, m, w, p, arm) = planned_at(&program, &format!("examples/{name}.world.toml"), None);
    let (run, _) = super::check_for_drive(&ir, &m, &w, &p, &arm);
    let ahead = run.ahead.unwrap();
    let counts: Vec<Counts> =
        std::iter::once(m.start).chain(m.segments.iter().flat_map(|s| s.samples().iter().copied())).collect();
    let to_links = CountsToLinks::new(&p).unwrap();
    let gripper = p.drive.gripper.motor.index();
    let joint_motors: Vec<usize> = (0..MOTORS).filter(|&k| k != gripper).collect();
    let mut corners = 0;
    for s in (0..m.samples()).filter(|&s| ahead.get(s as u64)) {
        let c = &counts[s..s + 3];
        // Where each object is (no bit is set where a part is taken or let go).
        let placed: Vec<_> =
            run.paths.iter().map(|path| path.iter().rev().find(|pl| pl.from_sample <= s + 1).unwrap()).collect();
        for corner in 0..(1u32 << joint_motors.len()) {
            let mut at = c[1].map(|x| x as f64);
            for (bit, &k) in joint_motors.iter().enumerate() {
                let pick = if corner >> bit & 1 == 1 { Iterator::max } else { Iterator::min };
                at[k] = pick(c.iter().map(|c| c[k])).unwrap() as f64;
            }
            let q = to_links.links_f(&at);
            assert!(arm.within_limits(&q), "{name} sample {s}: corner {corner} is within the limits");
            let mut a = Arm3d::new(&p, &arm);
            for (oi, pl) in placed.iter().enumerate().filter(|(_, pl)| pl.carried) {
                a.carry(oi, &w.objects[oi], &geom::Pose::from_isometry(&pl.pose));
            }
            a.set(&q, (at[gripper] - f64::from(p.drive.gripper.open_counts)).abs());
            for b in &a.bodies {
                let margin = match b.kind {
                    Kind::Link { base: true, .. } => continue, // it stands on the table
                    Kind::Link { .. } => w.cell.clearance_mm,
                    _ => 0.0,
                };
                let low = b.solids.iter().map(geom::Solid::height).fold(f64::INFINITY, f64::min);
                assert!(low >= margin, "{name} sample {s}: {} at {low} mm over the table", b.name);
                for (o, pl) in w.objects.iter().zip(&placed).filter(|(_, pl)| !pl.carried) {
                    for t in o.solids_at(&geom::Pose::from_isometry(&pl.pose)) {
                        for sb in &b.solids {
                            let spheres = geom::norm(geom::sub(sb.centre(), t.centre()))
                                - sb.shape.bounding_radius()
                                - t.shape.bounding_radius();
                            let d = if spheres >= margin { spheres } else { geom::distance(sb, &t) };
                            assert!(d >= margin, "{name} sample {s}: {} {d} mm from `{}`", b.name, o.name);
                        }
                    }
                }
            }
            corners += 1;
        }
    }
    corners
}

/// The XR-2 with the elbow's range cut to -1..135°: the paper's program
/// keeps its elbow at 0° or more, but the first move starts at 0° with
/// motors E and D both climbing, and with E a sample ahead of D the elbow
/// is 4 to 9° below 0: those samples get no bit, which they get with the
/// full range.
#[test]
fn a_box_past_a_link_range_takes_the_bit() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let xr2 = std::fs::read_to_string(root.join("src/robot/xr2.toml")).unwrap();
    let elbow = xr2.find("name = \"elbow\"").unwrap();
    let at = elbow + xr2[elbow..].find("min_deg = -135.0").unwrap();
    // The first step's box (D 0..48, E 0..40) reaches the elbow -4.4°, in
    // range (every step's box is held to the ranges, E0615); the box of the
    // first three samples (E to 80 while D may still be at 0) -8.8°, past it.
    let cut = format!("{}min_deg = -6.0{}", &xr2[..at], &xr2[at + "min_deg = -135.0".len()..]);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("elbow.toml");
    std::fs::write(&path, cut).unwrap();
    let program = std::fs::read_to_string(root.join("examples/pins.rpl")).unwrap();
    let mut first = Vec::new();
    for profile in [None, Some(path.to_str().unwrap())] {
        let (ir, m, w, p, arm) = planned_at(&program, "examples/pins.world.toml", profile);
        let (run, diags) = super::check_for_drive(&ir, &m, &w, &p, &arm);
        assert!(diags.0.is_empty(), "{:?}", diags.0);
        first.push(run.ahead.unwrap().get(0));
    }
    assert_eq!(first, [true, false]);
}

/// A cycle's pass walked again in the cell the last left keeps a bit from
/// the sample before the cycle on only where it set it too; the bits
/// before stay as the first pass set them.
#[test]
fn a_pass_walked_again_keeps_only_the_bits_it_sets_too() {
    let profile = robot::load_builtin("xr2").unwrap();
    let to_links = CountsToLinks::new(&profile).unwrap();
    let mut b = ahead::Bits::new(ahead::Rule::new(&profile, &to_links));
    let first: Vec<usize> = vec![3, 10, 69, 70, 71, 130, 200];
    for &s in &first {
        b.set_for_test(s);
    }
    let kept = b.begin_pass();
    // The cycle from sample 70: the pass walked again sets 69 and 130, and
    // 140, which the first pass did not.
    for s in [69, 130, 140] {
        b.set_for_test(s);
    }
    b.end_pass(kept, 70);
    let got: Vec<usize> = (0..256).filter(|&s| b.get_for_test(s)).collect();
    assert_eq!(got, vec![3, 10, 69, 130]);
}
