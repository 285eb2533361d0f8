//! The cell check on whole programs: what only the check between samples
//! finds, and where the paper's program leaves its pins.

use std::path::Path;

use crate::diag::codes;
use crate::lower::ir::Ir;
use crate::motion::Motion;
use crate::robot::{self, Profile};
use crate::source::SourceMap;
use crate::syntax::{parse, token};
use crate::world::World;
use crate::{kin, lower, motion, resolve, world};

/// A program, its world and a profile (a file, or the XR-2), planned.
fn planned(program: &str, world_file: &str, profile: Option<&str>) -> (Ir, Motion, World, Profile, kin::Arm) {
    planned_at(program, world_file, profile)
}

/// [`planned`], the world file by any path (one relative to the crate's root).
pub(super) fn planned_at(
    program: &str,
    world_file: &str,
    profile: Option<&str>,
) -> (Ir, Motion, World, Profile, kin::Arm) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut map = SourceMap::new();
    let (file, _) = map.add("program.rpl".to_string(), program.as_bytes().to_vec());
    let text = map.get(file).text.clone();
    let (ast, d) = parse::parse(file, &token::lex(file, &text));
    assert!(!d.has_errors(), "{d:?}");
    let ir = lower::lower(&ast, 10_000).0.expect("lowers");
    let (wfile, _) = map.add(world_file.to_string(), std::fs::read(root.join(world_file)).unwrap());
    let w = world::load(&map, wfile).0.expect("a valid world");
    let targets = resolve::resolve(&ir, &w).0.expect("resolves");
    let profile = match profile {
        Some(p) => {
            let (pf, _) = map.add(p.to_string(), std::fs::read(root.join(p)).unwrap());
            robot::load(&map, pf).0.expect("a valid profile")
        }
        None => robot::load_builtin("xr2").unwrap(),
    };
    let arm = kin::Arm::new(&profile);
    let (m, d) = motion::plan(&ir, &targets, &profile, &arm);
    assert!(!d.has_errors(), "{d:?}");
    (ir, m, w, profile, arm)
}

#[test]
fn only_the_check_between_samples_finds_the_fence() {
    let program = "MOVE UPLEFT\nMOVE LEFT\nMOVE RIGHT\nEND\n";
    let (ir, m, w, p, arm) =
        planned(program, "tests/ui/cell_between_samples.world.toml", Some("tests/ui/coarse_xr2.toml"));
    let (_, at_samples) =
        super::check_walk(&ir, &m, &w, &p, &arm, super::Walk { between: false, ..super::Walk::CHECK });
    // At the samples the forearm only passes near (4.3 mm: a warning).
    assert!(!at_samples.has_errors(), "every sample is clear: {:?}", at_samples.0);
    let (_, between) = super::check(&ir, &m, &w, &p, &arm);
    let errors: Vec<_> = between.0.iter().filter(|d| d.is_error()).collect();
    assert_eq!(errors.len(), 1, "{:?}", between.0);
    assert_eq!(errors[0].code, codes::COLLISION);
    assert!(errors[0].message.starts_with("the forearm runs into `fence`"), "{}", errors[0].message);
    assert!(errors[0].labels[0].message.contains("between samples"), "{:?}", errors[0].labels);
}

/// The distance from `p` to the line through `at` along `dir`.
fn off_axis(p: nalgebra::Vector3<f64>, at: nalgebra::Vector3<f64>, dir: nalgebra::Vector3<f64>) -> f64 {
    let v = p - at;
    (v - dir * v.dot(&dir)).norm()
}

#[test]
fn the_papers_program_puts_each_pin_in_its_hole() {
    let program = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/pins.rpl")).unwrap();
    let (ir, m, w, p, arm) = planned(&program, "examples/pins.world.toml", None);
    let (run, diags) = super::check(&ir, &m, &w, &p, &arm);
    assert!(diags.0.is_empty(), "{:?}", diags.0);
    let moved: Vec<_> = run.moved().collect();
    assert_eq!(moved.len(), 2);
    for (pin, hole) in [("pin1", "hole1"), ("pin2", "hole2")] {
        let i = w.objects.iter().position(|o| o.name == pin).unwrap();
        let (_, end) = moved.iter().find(|(k, _)| *k == i).expect("moved");
        let hole = w.get(hole).unwrap().transform;
        let axis = hole.rotation * nalgebra::Vector3::z();
        let d = off_axis(end.translation.vector, hole.translation.vector, axis);
        assert!(d <= 0.5, "{pin} ends {d:.3} mm from the axis of its hole");
        // Upright in it: its own axis along the hole's.
        let own = end.rotation * nalgebra::Vector3::z();
        assert!(own.dot(&axis) > (1.0f64).to_radians().cos(), "{pin} is tilted");
        // Down in it: its bottom 20 mm below the hole's mouth.
        let bottom = **end * nalgebra::Point3::new(0.0, 0.0, 40.0);
        let depth = (bottom.coords - hole.translation.vector).dot(&axis);
        assert!((depth - 20.0).abs() < 1.0, "{pin} is {depth:.2} mm into its hole");
    }
}

/// The law the walk stands on: over the advance it takes for a stride, no
/// point of any body moves more than the stride, nor more than the reach
/// says at each part of it, in all or along a direction, the fingers
/// opening or closing as they go. Checked on random
/// configurations and steps, at points on each solid's bounding sphere
/// along its own axes, at fine steps along the advance.
#[test]
fn no_point_moves_more_than_the_stride() {
    use proptest::prelude::*;
    use proptest::test_runner::{Config, TestRunner};
    let profile = robot::load_builtin("xr2").unwrap();
    let arm = kin::Arm::new(&profile);
    let mut runner = TestRunner::new(Config { cases: 1000, ..Config::default() });
    let q = prop::array::uniform5(-1.5..1.5f64);
    let dq = prop::array::uniform5(-0.3..0.3f64);
    runner
        .run(
            &(q, dq, 0.5..60.0f64, prop::array::uniform3(-1.0..1.0f64), (0.0..80.0f64, -1.0..1.0f64)),
            |(q, dq, stride, d, (c0, turn))| {
                // The gripper closed `c0` counts, closing or opening over the
                // step by up to 40 counts, never past open.
                let dc = if turn < 0.0 { turn * c0 } else { turn * 40.0 };
                let closed = |t: f64| c0 + dc * t;
                // Along the axes, and one direction drawn at random.
                let drawn = crate::geom::scale(d, 1.0 / crate::geom::norm(d).max(1e-9));
                let directions = [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, -1.0, 0.0], drawn];
                let mut a = super::bodies::Arm3d::new(&profile, &arm);
                let points = |a: &super::bodies::Arm3d<'_>, i: usize| -> Vec<crate::geom::V> {
                    a.bodies[i]
                        .solids
                        .iter()
                        .flat_map(|s| {
                            let r = s.shape.bounding_radius();
                            [
                                [0.0; 3],
                                [r, 0.0, 0.0],
                                [-r, 0.0, 0.0],
                                [0.0, r, 0.0],
                                [0.0, -r, 0.0],
                                [0.0, 0.0, r],
                                [0.0, 0.0, -r],
                            ]
                            .map(|p| s.pose.apply(p))
                        })
                        .collect()
                };
                for i in 0..a.bodies.len() {
                    a.set(&q, closed(0.0));
                    let dg = dc.abs() * a.finger_rate();
                    let Some(reach) = a.reach(i, &dq, dg, stride) else { continue };
                    let step = reach.within(stride);
                    let speeds = directions.map(|n| a.along(i, &dq, dg, n));
                    let start = points(&a, i);
                    for k in 1..=50 {
                        let t = step.min(1.0) * f64::from(k) / 50.0;
                        let qt: [f64; 5] = std::array::from_fn(|j| q[j] + dq[j] * t);
                        a.set(&qt, closed(t));
                        for (p0, p) in start.iter().zip(points(&a, i)) {
                            let moved = crate::geom::norm(crate::geom::sub(p, *p0));
                            prop_assert!(
                                moved <= stride * (1.0 + 1e-9),
                                "{} moved {moved} > {stride}",
                                a.bodies[i].name
                            );
                            prop_assert!(
                                moved <= reach.over(t) * (1.0 + 1e-9) + 1e-12,
                                "{} moved {moved} at {t}",
                                a.bodies[i].name
                            );
                            for (n, speed) in directions.iter().zip(speeds) {
                                let across = crate::geom::dot(*n, crate::geom::sub(p, *p0));
                                let most = reach.over_along(speed, t);
                                prop_assert!(
                                    across <= most + 1e-9 * (1.0 + most.abs()),
                                    "{} moved {across} along {n:?}",
                                    a.bodies[i].name
                                );
                            }
                        }
                    }
                }
                Ok(())
            },
        )
        .unwrap();
}

/// A loop that takes pin 1 to its hole and back.
pub(super) const BACK_AND_FORTH: &str = "REPEAT 3\nMOVE PIN1 APPROACH\nMOVE PIN1 GRASP\nCLOSE 30\nMOVE PIN1 DEPART\n\
    MOVE HOLE1 APPROACH\nMOVE HOLE1 INSERT\nOPEN\nMOVE HOLE1 DEPART\nMOVE HOLE1 INSERT\nCLOSE 30\n\
    MOVE HOLE1 DEPART\nMOVE PIN1 APPROACH\nMOVE PIN1 GRASP\nOPEN\nMOVE PIN1 DEPART\nAGAIN\nEND\n";

/// A loop that passes near the block, gripping nothing.
pub(super) const PASSING: &str =
    "REPEAT 4\nMOVE HOLE1 APPROACH\nMOVE HOLE2 APPROACH\nCLOSE 30\nMOVE BLOCK APPROACH\nOPEN\nAGAIN\nEND\n";

/// Closed fingers down onto a pin and up again, every pass: a contact
/// each way, each pass (a segment that meets something is walked once and
/// replayed, as a clean one is).
const CONTACT_EVERY_PASS: &str = "CLOSE 40\nREPEAT 30\nMOVE PIN1 GRASP\nMOVE PIN1 APPROACH\nAGAIN\nEND\n";

/// A contact in passes that alternate with clean moves near the block.
const CONTACT_SOME_PASSES: &str =
    "CLOSE 40\nREPEAT 6\nMOVE PIN1 GRASP\nMOVE BLOCK APPROACH\nMOVE PIN1 APPROACH\nMOVE HOLE2 APPROACH\nAGAIN\nEND\n";

/// Skipping a segment checked clean before changes nothing: the same
/// diagnostics, the same places for every object, on loops that take the
/// pin to its hole and back and pass near the block (a 15 mm clearance).
#[test]
fn skipping_clean_segments_is_exact() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let world = std::fs::read_to_string(root.join("examples/pins.world.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let near = dir.path().join("near.world.toml");
    std::fs::write(&near, format!("{world}\n[cell]\nclearance_mm = 15\n")).unwrap();
    let pins = root.join("examples/pins.world.toml");
    let pins = pins.to_str().unwrap();
    for (program, world) in [
        (BACK_AND_FORTH, near.to_str().unwrap()),
        (PASSING, near.to_str().unwrap()),
        (CONTACT_EVERY_PASS, pins),
        (CONTACT_SOME_PASSES, near.to_str().unwrap()),
    ] {
        let (ir, m, w, p, arm) = planned_at(program, world, None);
        let (a, da) = super::check_walk(&ir, &m, &w, &p, &arm, super::Walk::CHECK);
        let (b, db) = super::check_walk(&ir, &m, &w, &p, &arm, super::Walk { reuse: false, ..super::Walk::CHECK });
        assert_eq!(format!("{:?}", da.0), format!("{:?}", db.0), "{program}");
        assert_eq!(a.paths, b.paths, "{program}");
        assert!(!da.0.is_empty() || program == BACK_AND_FORTH, "the near passes are warned about: {program}");
        if program.starts_with("CLOSE 40") {
            let contacts = da.0.iter().filter(|d| d.code == crate::diag::codes::COLLISION).count();
            assert!(contacts >= 1, "the fingers run into the pin: {:?}", da.0);
        }
    }
    // The pin went and came back each time.
    let (ir, m, w, p, arm) = planned_at(BACK_AND_FORTH, near.to_str().unwrap(), None);
    let (run, _) = super::check(&ir, &m, &w, &p, &arm);
    assert_eq!(run.paths[0].len(), 1 + 3 * 4, "{:?}", run.paths[0]);
}
