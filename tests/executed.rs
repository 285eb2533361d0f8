//! The compiler's checks hold over the path the Mark III executes, held to
//! an oracle of this file's own: for random joint moves and straight lines
//! past a ball in the cell, compiled to a drive file, the samples are
//! replayed here as a Mark III runs them (each motor from its command's
//! carriage return, largest step first, at its speed; every 2 ms (under
//! a third of a count at the XR-2's speed), without the compiler's model) and wherever the compiler said the
//! move is clean, the fingertips (each finger's tip face, at its corners
//! and centre), the wrist and the elbow stay above the table and out of
//! the ball all along the way; along a `MOVES` the tip stays within the
//! profile's tolerance of its line.

use std::io;
use std::path::Path;

use nalgebra::Vector3;
use rhino::kin::{Arm, CountsToLinks};
use rhino::pipeline::{self, Options, Source};
use rhino::robot;
use rhino_drive::{DriveFile, MOTORS};

mod common;
use common::mark3::executed;

/// A small deterministic generator (xorshift64*): the same cases each run.
struct Rng(u64);

impl Rng {
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

/// The corners and centre of each finger's tip face, the gripper open, in
/// the tool frame: the fingers are boxes across its y axis, their tips in
/// its plane z = 0 (the profile's `[fingers]`).
fn fingertips(profile: &robot::Profile) -> [nalgebra::Point3<f64>; 10] {
    let f = &profile.body.fingers;
    let [w, t, _] = f.size_mm;
    let g = f.open_gap_mm / 2.0;
    let mut out = [nalgebra::Point3::origin(); 10];
    for (k, side) in [1.0, -1.0].into_iter().enumerate() {
        let face = [(-w / 2.0, g), (w / 2.0, g), (-w / 2.0, g + t), (w / 2.0, g + t), (0.0, g + t / 2.0)];
        for (i, (x, y)) in face.into_iter().enumerate() {
            out[k * 5 + i] = nalgebra::Point3::new(x, side * y, 0.0);
        }
    }
    out
}

fn off_segment(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let ab = b - a;
    let t = if ab.norm() == 0.0 { 0.0 } else { ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0) };
    (p - (a + ab * t)).norm()
}

fn compile(world: &str, program: &str) -> (Option<DriveFile>, Vec<&'static str>) {
    let world = world.as_bytes().to_vec();
    let mut files = |p: &Path| -> io::Result<Vec<u8>> {
        if p == Path::new("cell.world.toml") { Ok(world.clone()) } else { Err(io::ErrorKind::NotFound.into()) }
    };
    let opts = Options { world: Some("cell.world.toml".into()), drive: true, ..Options::default() };
    let src = Source { path: "case.rpl".into(), bytes: program.as_bytes().to_vec() };
    let out = pipeline::run(src, &mut files, &opts).expect("in memory");
    let errors = out.diags.iter().filter(|d| d.is_error()).map(|d| d.code.code).collect();
    (out.drive, errors)
}

#[test]
fn wherever_the_compiler_finds_a_joint_move_clean_its_executed_path_is() {
    cases(false);
}

#[test]
fn wherever_the_compiler_finds_a_straight_line_clean_its_executed_path_is() {
    cases(true);
}

/// 300 cases of joint moves (`line` false) or of `MOVES` (true).
fn cases(line: bool) {
    let profile = robot::load_builtin("xr2").unwrap();
    let arm = Arm::new(&profile);
    let to_links = CountsToLinks::new(&profile).unwrap();
    let c = &profile.drive.controller;
    let (char_s, speed) = (c.char_seconds(c.baud), c.counts_per_second);
    let tol = profile.line_tolerance_mm;
    let mut rng = Rng(0x005e_ed0f_ba11_ba11);
    let (mut clean, mut refused, mut points) = (0usize, 0usize, 0usize);
    let mut tried = 0;
    if line {
        rng.range(0.0, 1.0);
    }
    while clean + refused < 300 {
        tried += 1;
        assert!(tried < 2500, "only {clean} clean and {refused} refused of {tried}");
        let (r, th) = (rng.range(180.0, 380.0), rng.range(-1.2, 1.2));
        let a = [r * th.cos(), r * th.sin(), rng.range(40.0, 160.0)];
        let (r2, th2) = (r + rng.range(-60.0, 60.0), th + rng.range(-0.3, 0.3));
        let b = [r2 * th2.cos(), r2 * th2.sin(), a[2] + rng.range(-30.0, 30.0)];
        let frames = format!(
            "[frames.above]\nposition = [{}, {}, 220]\nrpy = [180, 0, 0]\n\
             [frames.a]\nposition = [{}, {}, {}]\nrpy = [180, 0, 0]\n\
             [frames.b]\nposition = [{}, {}, {}]\nrpy = [180, 0, 0]\n",
            a[0], a[1], a[0], a[1], a[2], b[0], b[1], b[2]
        );
        let how = if line { "MOVES" } else { "MOVE" };
        let program = format!("MOVE ABOVE\nMOVE A\n{how} B\nEND\n");
        // A ball under a fingertip halfway through the last move, as
        // planned: some just clear of the way the arm goes, some in it.
        let Some(free) = compile(&frames, &program).0 else { continue };
        let last = free.segments.last().unwrap();
        let mut counts = free.header.start_counts.map(i64::from);
        let before: usize = free.segments.iter().map(|s| s.steps.len()).sum::<usize>() - last.steps.len();
        for steps in free.segments.iter().flat_map(|s| &s.steps).take(before + last.steps.len() / 2) {
            for m in 0..MOTORS {
                counts[m] += i64::from(steps[m]);
            }
        }
        let q = to_links.links(&counts);
        let under = arm.fk(&q) * fingertips(&profile)[if tried % 4 < 2 { 4 } else { 9 }];
        let radius = rng.range(5.0, 20.0);
        let ball = [under.x, under.y, (under.z - radius - rng.range(0.0, 12.0)).max(radius + 1.0)];
        let world = format!(
            "{frames}[objects.ball]\nshape = \"sphere\"\nradius = {radius}\nposition = [{}, {}, {}]\nrpy = [0, 0, 0]\n",
            ball[0], ball[1], ball[2]
        );
        let (file, errors) = compile(&world, &program);
        let Some(file) = file else {
            // Refused: out of reach, into the ball or the table, beyond the
            // tolerance; nothing to hold to the oracle but that it said why.
            assert!(!errors.is_empty());
            refused += 1;
            continue;
        };
        clean += 1;
        let centre = Vector3::from(ball);
        let mut counts = file.header.start_counts.map(i64::from);
        for (si, seg) in file.segments.iter().enumerate() {
            for steps in &seg.steps {
                let steps = steps.map(i64::from);
                for at in executed(&counts, &steps, char_s, speed, 2e-3) {
                    let q = to_links.links_f(&at);
                    let p = arm.points(&q);
                    let tool = arm.fk(&q);
                    points += 1;
                    let tips = fingertips(&profile).map(|f| tool * f);
                    let named = [("wrist", p.wrist), ("elbow", p.elbow)].into_iter();
                    for (what, q) in named.chain(tips.iter().map(|t| ("fingertip", *t))) {
                        assert!(q.z >= -0.1, "case {tried}, segment {si}: the {what} is at z = {:.2} as executed", q.z);
                        let into = radius - (q.coords - centre).norm();
                        assert!(into <= 0.1, "case {tried}, segment {si}: the {what} is {into:.2} mm into the ball");
                    }
                    if line && si == file.segments.len() - 1 {
                        let (pa, pb) = (Vector3::from(a), Vector3::from(b));
                        let off = off_segment(&p.tcp.coords, &pa, &pb);
                        assert!(off <= tol + 1e-6, "case {tried}: as executed the tip is {off:.3} mm off its line");
                    }
                }
                for m in 0..MOTORS {
                    counts[m] += steps[m];
                }
            }
        }
    }
    eprintln!("clean {clean}, refused {refused} of {tried}; {points} points");
    assert!(clean >= 100, "too few clean cases to hold anything: {clean}");
    assert!(refused >= 30, "too few moves into the ball: {refused}");
}

/// The README's figures for `examples/pins_straight.rpl`: the worst
/// distance of the tip from its line on the executed path (this file's own
/// replay), and what the tolerance costs against the same lines planned at
/// the loosest tolerance a profile may give (10 mm: the lines bounded by
/// the controller's step alone), in the pins' frames. `cargo test --release
/// --test executed -- --ignored --nocapture`.
#[test]
#[ignore]
fn pins_straight_figures() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let program = std::fs::read(root.join("examples/pins_straight.rpl")).unwrap();
    // Its frames alone: at 10 mm the lines carry the pins into the block's
    // walls (the samples do not depend on the cell).
    let world = common::frames_only(&std::fs::read(root.join("examples/pins_straight.world.toml")).unwrap());
    let canonical = robot::load_builtin("xr2").unwrap().canonical.clone();
    let loose = canonical.replace("line_tolerance_mm = 1.0", "line_tolerance_mm = 10.0");
    assert_ne!(loose, canonical, "the built-in profile gives the tolerance");
    let run = |profile: &str| {
        let (world, profile) = (world.clone(), profile.as_bytes().to_vec());
        let mut files = |p: &Path| -> io::Result<Vec<u8>> {
            match p.to_str() {
                Some("cell.world.toml") => Ok(world.clone()),
                Some("robot.toml") => Ok(profile.clone()),
                _ => Err(io::ErrorKind::NotFound.into()),
            }
        };
        let opts = Options {
            world: Some("cell.world.toml".into()),
            robot: Some("robot.toml".into()),
            drive: true,
            ..Options::default()
        };
        let src = Source { path: "pins_straight.rpl".into(), bytes: program.clone() };
        let out = pipeline::run(src, &mut files, &opts).expect("in memory");
        out.drive.unwrap_or_else(|| panic!("{:?}", out.diags.iter().map(|d| &d.message).collect::<Vec<_>>()))
    };
    let (tight, free) = (run(&canonical), run(&loose));
    let profile = robot::load_builtin("xr2").unwrap();
    let arm = Arm::new(&profile);
    let to_links = CountsToLinks::new(&profile).unwrap();
    let c = &profile.drive.controller;
    let worst = |file: &DriveFile| {
        let mut counts = file.header.start_counts.map(i64::from);
        let mut worst: f64 = 0.0;
        for seg in &file.segments {
            let from = arm.fk(&to_links.links(&counts)).translation.vector;
            let to = seg.target.map(|m| Vector3::new(m[3], m[7], m[11]));
            for steps in &seg.steps {
                let steps = steps.map(i64::from);
                for at in executed(&counts, &steps, c.char_seconds(c.baud), c.counts_per_second, 1e-3) {
                    if let (rhino_drive::SegmentKind::Moves, Some(to)) = (seg.kind, to) {
                        let tip = arm.points(&to_links.links_f(&at)).tcp.coords;
                        worst = worst.max(off_segment(&tip, &from, &to));
                    }
                }
                for m in 0..MOTORS {
                    counts[m] += steps[m];
                }
            }
        }
        worst
    };
    let moves_samples = |f: &DriveFile| {
        f.segments.iter().filter(|s| s.kind == rhino_drive::SegmentKind::Moves).map(|s| s.steps.len()).sum::<usize>()
    };
    eprintln!(
        "pins_straight: worst executed deviation {:.2} mm at tolerance {} mm ({:.2} mm at 10 mm); MOVES samples {} against {}; estimated {:.1} s against {:.1} s",
        worst(&tight),
        profile.line_tolerance_mm,
        worst(&free),
        moves_samples(&tight),
        moves_samples(&free),
        rhino_drive::estimate_seconds(&tight),
        rhino_drive::estimate_seconds(&free),
    );
}
