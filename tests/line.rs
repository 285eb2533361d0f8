//! The straight lines of MOVES, held to the line by an oracle of their
//! own: for random reachable segments, every sample's tip (forward
//! kinematics of its link angles) lies on the segment, and the tip all
//! along every step as a Mark III executes it (each motor starting when
//! its command is through the line, largest step first, and running its
//! own count at its speed: modelled here, a millisecond at a time,
//! without the compiler's model of it) lies within the profile's
//! tolerance of the segment, computed here without the planner's code; no
//! motor steps more than the controller's chunk; the orientation at each
//! sample is the slerp's; the last sample is the target. A line the
//! planner refuses as beyond the tolerance at whole counts is refused with
//! a figure above the tolerance.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rhino::kin::{Arm, CountsToLinks};
use rhino::motion::executed::StepPath;
use rhino::motion::line::{self, Line};
use rhino::robot;
use rhino_drive::{MOTORS, Motor};

mod common;
use common::mark3::executed;

/// Distance from `p` to the segment `a`–`b`, by projection.
fn off_segment(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let ab = b - a;
    let t = if ab.norm() == 0.0 { 0.0 } else { ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0) };
    (p - (a + ab * t)).norm()
}

/// A small deterministic generator (xorshift64*): the same lines each run.
struct Rng(u64);

impl Rng {
    fn random_range(&mut self, r: std::ops::Range<f64>) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        r.start + (r.end - r.start) * u
    }
}

/// A pose with the gripper pointing straight down, turned `yaw` about the
/// vertical: the orientation the arm keeps anywhere along any line.
fn down(p: [f64; 3], yaw: f64) -> Isometry3<f64> {
    let r = UnitQuaternion::from_euler_angles(0.0, 0.0, yaw)
        * UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0);
    Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), r)
}

#[test]
fn every_sample_and_the_whole_executed_path_stay_within_the_tolerance_of_the_line() {
    let profile = robot::load_builtin("xr2").unwrap();
    let arm = Arm::new(&profile);
    let motors: [Motor; 5] = std::array::from_fn(|i| profile.drive.motors[i].motor);
    let max_step = i64::from(profile.drive.controller.max_counts_per_command);
    let path = StepPath::new(&profile).unwrap();
    let to_links = CountsToLinks::new(&profile).unwrap();
    let c = &profile.drive.controller;
    let (char_s, speed) = (11.0 / f64::from(c.baud), c.counts_per_second);
    assert_eq!(c.char_seconds(c.baud), char_s, "7E2: eleven bits a character");
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut planned, mut tried, mut samples, mut refused, mut worst) = (0, 0, 0, 0, 0.0f64);
    while planned < 300 {
        tried += 1;
        assert!(tried < 5000, "only {planned} of {tried} random lines could be planned");
        let tol = [1.0, 0.7, 2.0][tried % 3];
        let pos = |rng: &mut Rng| {
            let (r, th) = (rng.random_range(150.0..420.0), rng.random_range(-2.0..2.0f64));
            [r * th.cos(), r * th.sin(), rng.random_range(20.0..250.0)]
        };
        let from = down(pos(&mut rng), rng.random_range(-1.0..1.0));
        let to = if tried % 4 == 0 {
            // A short line with a turn of the roll.
            let p = from.translation.vector + Vector3::new(rng.random_range(-20.0..20.0), 0.0, 10.0);
            down(p.into(), from.rotation.euler_angles().2 + rng.random_range(-1.0..1.0))
        } else {
            down(pos(&mut rng), rng.random_range(-1.0..1.0))
        };
        let Ok(sols) = arm.ik(&from, &[0.0; 5]) else { continue };
        let Ok(start) = arm.nearest(&sols, &[0.0; 5]) else { continue };
        let start_links = start.links;
        let c = arm.motor_counts(&start_links);
        let mut counts = [0i64; MOTORS];
        for i in 0..5 {
            counts[motors[i].index()] = c[i].round() as i64;
        }
        let setup = line::Setup { arm: &arm, motors: &motors, max_step, tolerance_mm: tol, path: &path, start: counts };
        let line = Line::new(&arm.fk(&start_links), &to).expect("no half turns here");
        let p = match line::plan(&setup, &line, &start_links, start.config()) {
            Ok(p) => p,
            Err(line::Fault::Tolerance { achievable_mm, .. }) => {
                assert!(achievable_mm > tol, "line {tried}: refused at {achievable_mm} mm, within {tol}");
                refused += 1;
                continue;
            }
            Err(_) => continue,
        };
        planned += 1;
        samples += p.links.len();
        let (a, b) = (from.translation.vector, to.translation.vector);
        let mut prev = counts;
        for (k, q) in p.links.iter().enumerate() {
            let tip = arm.fk(q);
            let off = off_segment(&tip.translation.vector, &a, &b);
            assert!(off <= 1e-3, "line {tried}, sample {k}: the tip is {off} mm off the line");
            let steps: [i64; MOTORS] = std::array::from_fn(|m| p.counts[k][m] - prev[m]);
            for c in executed(&prev, &steps, char_s, speed, 1e-3) {
                let at = arm.fk(&to_links.links_f(&c)).translation.vector;
                let off = off_segment(&at, &a, &b);
                worst = worst.max(off);
                assert!(
                    off <= tol + 1e-6,
                    "line {tried}, step {k}: as executed the tip is {off} mm off (tolerance {tol})"
                );
            }
            let want = from.rotation.slerp(&to.rotation, p.fractions[k]);
            let turn = tip.rotation.angle_to(&want).to_degrees();
            assert!(turn <= 0.2, "line {tried}, sample {k}: the orientation is {turn}° from the slerp's");
            for (m, step) in steps.iter().enumerate() {
                assert!(step.abs() <= max_step, "line {tried}, sample {k}: motor {m} steps {step}");
            }
            prev = p.counts[k];
        }
        if let Some(last) = p.links.last() {
            let end = arm.fk(last).translation.vector;
            assert!((end - b).norm() < 1e-3, "line {tried} ends {} mm from its target", (end - b).norm());
        }
    }
    assert!(refused * 4 < planned, "{refused} lines refused as beyond the tolerance, {planned} planned");
    eprintln!("worst executed deviation {worst:.3} mm; {refused} refused at whole counts");
    eprintln!("{planned} lines of {tried} planned, {samples} samples");
    assert!(samples > 1000, "{samples} samples");
}

#[test]
fn a_line_near_the_waist_axis_is_a_spin_and_one_across_it_too() {
    let profile = robot::load_builtin("xr2").unwrap();
    let arm = Arm::new(&profile);
    let motors: [Motor; 5] = std::array::from_fn(|i| profile.drive.motors[i].motor);
    for (x, spin) in [(3.0, true), (0.0, true), (20.0, false)] {
        let from = down([x, -120.0, 450.0], 0.0);
        let to = down([x, 120.0, 450.0], 0.0);
        let sols = arm.ik(&from, &[0.0; 5]).unwrap();
        let start = arm.nearest(&sols, &[0.0; 5]).unwrap();
        let c = arm.motor_counts(&start.links);
        let mut counts = [0i64; MOTORS];
        for i in 0..5 {
            counts[motors[i].index()] = c[i].round() as i64;
        }
        let path = StepPath::new(&profile).unwrap();
        let setup =
            line::Setup { arm: &arm, motors: &motors, max_step: 50, tolerance_mm: 1.0, path: &path, start: counts };
        let line = Line::new(&from, &to).unwrap();
        let got = line::plan(&setup, &line, &start.links, start.config());
        match got {
            Err(line::Fault::Spin { at_mm, from_axis_mm, turn_deg }) if spin => {
                assert!((at_mm - 120.0).abs() < 1.0, "{at_mm}");
                assert!((from_axis_mm - x).abs() < 0.5, "{from_axis_mm}");
                assert!(turn_deg > 150.0, "{turn_deg}");
            }
            Ok(_) if !spin => {}
            other => panic!("x = {x}: {other:?}"),
        }
    }
}
