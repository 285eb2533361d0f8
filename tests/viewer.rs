//! The simulator's page, in a real browser: headless Chromium opens the
//! page `rhino sim --html` wrote, at `#sample=K`, and the page's own state
//! must agree with the Rust forward kinematics; a screenshot must show the
//! arm. Run when `chromium` is on the PATH; skipped with a line saying so
//! otherwise, except under `CI=true`, where a missing browser fails.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

fn chromium() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    let found = std::env::split_paths(&path).map(|d| d.join("chromium")).find(|p| p.is_file());
    if found.is_none() {
        assert!(
            std::env::var("CI").ok().as_deref() != Some("true"),
            "chromium is not on the PATH, and CI=true: the browser tests must run (apt-get install -y chromium)"
        );
        eprintln!("skipped: the browser tests need `chromium` on the PATH (apt-get install -y chromium)");
    }
    found
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rhino-viewer-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn browser(chromium: &Path, dir: &Path, args: &[&str], url: &str) -> std::process::Output {
    let profile = dir.join(format!("profile-{}", rand_suffix()));
    Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .arg(url)
        .output()
        .unwrap()
}

fn rand_suffix() -> u128 {
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().as_nanos()
}

/// The page for `args` (a program and its flags, or a drive file).
fn page(dir: &Path, args: &[&str]) -> (PathBuf, Value) {
    let html = dir.join("page.html");
    let o = common::rhino(&[&["sim"], args, &["--html", html.to_str().unwrap()]].concat());
    assert!(html.exists(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = common::rhino(&[&["trace"], args].concat());
    let trace: Value = serde_json::from_slice(&o.stdout).unwrap();
    (html, trace)
}

/// `#state` as the page wrote it, once ready.
fn state(chromium: &Path, dir: &Path, html: &Path, sample: usize) -> Value {
    state_at(chromium, dir, html, &format!("sample={sample}"))
}

/// `#state` as the page wrote it, once ready, opened at `#FRAGMENT`.
fn state_at(chromium: &Path, dir: &Path, html: &Path, fragment: &str) -> Value {
    let url = format!("file://{}#{fragment}", html.display());
    let o = browser(chromium, dir, &["--dump-dom", "--virtual-time-budget=5000"], &url);
    let dom = String::from_utf8_lossy(&o.stdout);
    assert!(dom.contains("data-ready=\"1\""), "the page did not get ready at #{fragment}");
    let start = dom.find("<pre id=\"state\"").and_then(|i| dom[i..].find('>').map(|j| i + j + 1)).unwrap();
    let end = start + dom[start..].find("</pre>").unwrap();
    let text = dom[start..end].replace("&quot;", "\"").replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&");
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

/// The page's state at `sample` agrees with the trace (the Rust side):
/// the line, the link angles, and the tip by the page's own kinematics.
fn agrees(chromium: &Path, dir: &Path, html: &Path, trace: &Value, sample: usize) -> Value {
    let s = state(chromium, dir, html, sample);
    let samples = trace["samples"].as_array().unwrap();
    let k = sample.min(samples.len() - 1);
    let want = &samples[k];
    assert_eq!(s["sample"].as_u64(), Some(k as u64), "{s}");
    assert_eq!(s["line"], want["line"], "sample {k}: {s}");
    let tip = &want["tip"];
    for (axis, row) in [(0, 0), (1, 1), (2, 2)] {
        let page = s["tip_mm"][axis].as_f64().unwrap();
        let rust = tip[row][3].as_f64().unwrap();
        assert!((page - rust).abs() < 0.01, "sample {k}, axis {axis}: the page's tip {page}, ours {rust}");
    }
    for j in 0..5 {
        let (page, rust) = (s["links_deg"][j].as_f64().unwrap(), want["links_deg"][j].as_f64().unwrap());
        assert!((page - rust).abs() < 1e-6, "sample {k}, link {j}: {page} vs {rust}");
    }
    s
}

#[test]
fn the_page_of_pins_agrees_with_the_rust_kinematics() {
    let Some(chromium) = chromium() else { return };
    let dir = scratch("pins");
    let (html, trace) = page(&dir, &["examples/pins.rpl"]);
    let n = trace["samples"].as_array().unwrap().len();
    for k in [0, 1, 13, 30, 47, n - 1, n + 100] {
        let s = agrees(&chromium, &dir, &html, &trace, k);
        assert!(s["error"].is_null(), "{s}");
    }
    // A page of pins is small.
    assert!(std::fs::metadata(&html).unwrap().len() < 300_000);
}

/// The trace of `examples/pins.rpl` with its world, on the Rust side.
fn pins() -> rhino::trace::Trace {
    use rhino::pipeline::{self, Options, Source};
    let root = env!("CARGO_MANIFEST_DIR");
    let (program, world) = ("examples/pins.rpl", "examples/pins.world.toml");
    let bytes = std::fs::read(format!("{root}/{program}")).unwrap();
    let mut files = common::in_memory(vec![(world, std::fs::read(format!("{root}/{world}")).unwrap())]);
    let opts = Options { trace: true, world: Some(world.into()), ..Options::default() };
    pipeline::run(Source { path: program.into(), bytes }, &mut files, &opts).unwrap().trace.unwrap()
}

/// Between samples the page shows the executed path, not the line: at
/// times within samples of pins (where some motors are done and others
/// still run), `#t=T` gives the counts `Trace::counts_at(T)` gives, and
/// the page's tip at them is the Rust forward kinematics' of those counts.
#[test]
fn between_samples_the_page_is_on_the_executed_path() {
    use rhino::kin::{Arm, CountsToLinks};
    let Some(chromium) = chromium() else { return };
    let dir = scratch("executed");
    let (html, json) = page(&dir, &["examples/pins.rpl"]);
    let trace = pins();
    assert_eq!(json["samples"].as_array().unwrap().len(), trace.samples.len());
    let profile = rhino::robot::Profile::from_drive(trace.robot.clone());
    let (to_links, arm) = (CountsToLinks::new(&profile).unwrap(), Arm::new(&profile));
    let mut off_the_line = 0.0_f64;
    for k in [1, 13, 30, 47] {
        let s = &trace.samples[k];
        let ends = s.runs.iter().map(|r| r.end);
        // Between the first motor done and the last.
        let (first, last) = ends.fold((f64::MAX, f64::MIN), |(a, b), e| (a.min(e), b.max(e)));
        let t = (first + last) / 2.0;
        let state = state_at(&chromium, &dir, &html, &format!("t={t:.6}"));
        let t = state["t"].as_f64().unwrap();
        let want = trace.counts_at(t);
        let before = &trace.samples[k - 1];
        assert_eq!(state["sample"].as_u64(), Some(k as u64 - 1), "t {t}: the last sample done: {state}");
        for m in rhino_drive::Motor::driven() {
            let page = state["counts"][m.to_string()].as_f64().unwrap();
            assert!(
                (page - want[m.index()]).abs() < 1e-3,
                "t {t}, motor {m}: the page's {page}, ours {}",
                want[m.index()]
            );
            // How far the executed counts are from the line between the samples.
            let (a, b) = (before.counts[&m.to_string()] as f64, s.counts[&m.to_string()] as f64);
            let f = (t - before.t) / (s.t - before.t);
            off_the_line = off_the_line.max((want[m.index()] - (a + (b - a) * f)).abs());
        }
        let tip = arm.fk(&to_links.links_f(&want)).translation.vector;
        for axis in 0..3 {
            let page = state["tip"][axis].as_f64().unwrap();
            assert!((page - tip[axis]).abs() < 0.01, "t {t}, axis {axis}: the page's tip {page}, ours {}", tip[axis]);
        }
    }
    assert!(off_the_line > 5.0, "the times tried are off the straight line in counts: {off_the_line}");
    // At a sample's time, #state is the sample's, and its counts are it.
    let s = state(&chromium, &dir, &html, 13);
    assert!((s["t"].as_f64().unwrap() - trace.samples[13].t).abs() < 1e-6, "{s}");
    assert!((s["counts"]["D"].as_f64().unwrap() - trace.counts_at(trace.samples[13].t)[3]).abs() < 1e-3, "{s}");
}

/// The cell's objects on the page: where each is, by the page's own
/// kinematics for a carried one, is where the trace (the Rust side) puts
/// it: pin 1 travels with the gripper and ends in hole 1.
#[test]
fn the_page_draws_the_pins_where_the_trace_puts_them() {
    let Some(chromium) = chromium() else { return };
    let dir = scratch("objects");
    let (html, trace) = page(&dir, &["examples/pins.rpl"]);
    let objects = trace["objects"].as_array().unwrap();
    let names: Vec<&str> = objects.iter().map(|o| o["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["pin1", "pin2", "block"]);
    let n = trace["samples"].as_array().unwrap().len();
    // Sample 15: pin 1 in the gripper, on its way from its place.
    for k in [0, 15, n - 1] {
        let s = state(&chromium, &dir, &html, k);
        for (i, o) in objects.iter().enumerate() {
            let path = o["path"].as_array().unwrap();
            let at = path.iter().rev().find(|p| p["from_sample"].as_u64().unwrap() <= k as u64).unwrap();
            let place = &at["pose"];
            let want: Vec<f64> = if at["carried"].as_bool().unwrap() {
                let tip = &trace["samples"][k]["tip"];
                (0..3)
                    .map(|r| {
                        (0..3).map(|c| tip[r][c].as_f64().unwrap() * place[c][3].as_f64().unwrap()).sum::<f64>()
                            + tip[r][3].as_f64().unwrap()
                    })
                    .collect()
            } else {
                (0..3).map(|r| place[r][3].as_f64().unwrap()).collect()
            };
            for axis in 0..3 {
                let page = s["objects_mm"][i][axis].as_f64().unwrap();
                assert!((page - want[axis]).abs() < 0.01, "sample {k}, {}: {page} vs {}", names[i], want[axis]);
            }
        }
        if k == 15 {
            let (pin, start) = (&s["objects_mm"][0], [300.0, -80.0, 40.0]);
            assert!((pin[2].as_f64().unwrap() - start[2]).abs() > 20.0, "pin 1 is lifted at sample 15: {pin}");
        }
    }
    let end = state(&chromium, &dir, &html, n - 1);
    let pin1 = &end["objects_mm"][0];
    assert!(
        (pin1[0].as_f64().unwrap() - 220.0).abs() < 0.5 && (pin1[1].as_f64().unwrap() + 100.0).abs() < 0.5,
        "{pin1}"
    );
}

#[test]
fn the_page_of_a_drive_file_agrees_too() {
    let Some(chromium) = chromium() else { return };
    let dir = scratch("drive");
    let rhd = dir.join("pins.rhd");
    let o = common::rhino(&["compile", "examples/pins.rpl", "-o", rhd.to_str().unwrap()]);
    assert!(o.status.success());
    let (html, trace) = page(&dir, &[rhd.to_str().unwrap()]);
    for k in [0, 20, 59] {
        agrees(&chromium, &dir, &html, &trace, k);
    }
}

#[test]
fn a_failing_program_is_shown_up_to_its_error_with_the_target_it_could_not_reach() {
    let Some(chromium) = chromium() else { return };
    let dir = scratch("fail");
    let args = ["tests/ui/motion_out_of_reach.rpl", "--world", "tests/ui/motion.world.toml"];
    let html = dir.join("page.html");
    let o = common::rhino(&[&["sim"][..], &args, &["--html", html.to_str().unwrap()]].concat());
    assert_eq!(o.status.code(), Some(1), "errors: exit 1, page written anyway");
    let (html, trace) = page(&dir, &args);
    assert!(trace["failed_target"]["pose"].is_array(), "{}", trace["failed_target"]);
    let last = trace["samples"].as_array().unwrap().len() - 1;
    agrees(&chromium, &dir, &html, &trace, 3);
    let s = agrees(&chromium, &dir, &html, &trace, last);
    assert_eq!(s["error"]["code"], "E0601", "{s}");
}

#[test]
fn unreadable_inputs_write_no_page() {
    let dir = scratch("none");
    let html = dir.join("page.html");
    let o = common::rhino(&["sim", "no/such/program.rpl", "--html", html.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!html.exists());
}

/// Pixels that are not the page's background, in the 3D view's area, and
/// of them the arm's orange.
fn drawn_pixels(png: &Path) -> (usize, usize, usize) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(png).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let (w, h) = (info.width as usize, info.height as usize);
    let at = |x: usize, y: usize| &buf[(y * w + x) * channels..(y * w + x) * channels + 3];
    let background = at(w / 2, 60).to_vec();
    let (mut differ, mut all, mut orange) = (0, 0, 0);
    for y in (80..h * 7 / 10).step_by(2) {
        for x in (20..w * 7 / 10).step_by(2) {
            all += 1;
            let p = at(x, y);
            if p.iter().zip(&background).any(|(a, b)| a.abs_diff(*b) > 24) {
                differ += 1;
            }
            if p[0] > 200 && (110..210).contains(&p[1]) && p[2] < 110 {
                orange += 1;
            }
        }
    }
    (differ, all, orange)
}

#[test]
fn a_screenshot_of_the_page_shows_the_arm() {
    let Some(chromium) = chromium() else { return };
    let dir = scratch("shot");
    let (html, _) = page(&dir, &["examples/pins.rpl"]);
    let shot = dir.join("shot.png");
    let url = format!("file://{}#sample=30", html.display());
    let arg = format!("--screenshot={}", shot.display());
    browser(&chromium, &dir, &[&arg, "--window-size=1280,800", "--virtual-time-budget=5000"], &url);
    let (drawn, all, arm) = drawn_pixels(&shot);
    // The table, the frames, the path and the arm: a good part of the view;
    // and the arm's links, orange, in a few thousand pixels of it.
    assert!(drawn * 20 > all, "only {drawn} of {all} pixels of the view are drawn");
    assert!(arm > 1000, "only {arm} pixels of the arm's orange (of {all})");
    if common::blessing() {
        std::fs::copy(&shot, concat!(env!("CARGO_MANIFEST_DIR"), "/docs/simulator.png")).unwrap();
    }
}

/// The README's figures for a long program: the page of pins × 1000
/// (60,000 samples), its size and how long headless Chromium takes to
/// have it ready (median of five). Run with
/// `cargo test --release --test viewer -- --ignored --nocapture`.
#[test]
#[ignore]
fn a_long_programs_page_size_and_time_to_ready() {
    let Some(chromium) = chromium() else { return };
    let dir = scratch("long");
    let root = env!("CARGO_MANIFEST_DIR");
    let pins = std::fs::read_to_string(format!("{root}/examples/pins.rpl")).unwrap();
    let body: Vec<&str> = pins
        .lines()
        .map(|l| l.trim_start_matches(|c: char| c.is_ascii_digit()).trim())
        .filter(|l| *l != "END")
        .collect();
    let program = format!("REPEAT 1000\n{}\nAGAIN\nEND\n", body.join("\n"));
    std::fs::write(dir.join("long.rpl"), program).unwrap();
    std::fs::copy(format!("{root}/examples/pins.world.toml"), dir.join("long.world.toml")).unwrap();
    let (html, trace) = page(&dir, &[dir.join("long.rpl").to_str().unwrap()]);
    let samples = trace["samples"].as_array().unwrap().len();
    let bytes = std::fs::metadata(&html).unwrap().len();
    let mut times: Vec<f64> = (0..5)
        .map(|_| {
            let t = std::time::Instant::now();
            state(&chromium, &dir, &html, samples / 2);
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    eprintln!(
        "{samples} samples: page {:.1} MB, ready in {:.2} s (median of 5 --dump-dom runs)",
        bytes as f64 / 1e6,
        times[2]
    );
}
