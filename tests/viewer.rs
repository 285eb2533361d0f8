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

/// pins × `passes`: the pins body repeated, in a world of its frames
/// alone (after the first pass the pins would be in their holes), which
/// compiles: `rhino check` says so.
fn long_program(dir: &Path, passes: usize) -> PathBuf {
    let program = common::long_pins(dir, passes);
    let o = common::rhino(&["check", program.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "pins × {passes} must compile: {}", String::from_utf8_lossy(&o.stderr));
    program
}

/// `data-ready-ms` of the page opened at `#FRAGMENT`: the milliseconds
/// from navigation to the first drawing.
fn ready_ms(chromium: &Path, dir: &Path, html: &Path, fragment: &str) -> f64 {
    let url = format!("file://{}#{fragment}", html.display());
    let o = browser(chromium, dir, &["--dump-dom", "--virtual-time-budget=5000"], &url);
    let dom = String::from_utf8_lossy(&o.stdout);
    let at = dom.find("data-ready-ms=\"").expect("the page got ready") + "data-ready-ms=\"".len();
    dom[at..at + dom[at..].find('"').unwrap()].parse().unwrap()
}

/// The README's figures for a long program: the page of pins × 1000
/// (60,000 samples, a program that compiles), its size (held to 1 MB) and
/// how long headless Chromium takes to have it ready (medians of five:
/// the whole run of `--dump-dom`, and the page's own `data-ready-ms`),
/// printed. `cargo test --release --test viewer a_long -- --nocapture`.
#[test]
fn a_long_programs_page_size_and_time_to_ready() {
    let Some(chromium) = chromium() else { return };
    let dir = scratch("long");
    let program = long_program(&dir, 1000);
    let html = dir.join("page.html");
    let t = std::time::Instant::now();
    let o = common::rhino(&["sim", program.to_str().unwrap(), "--html", html.to_str().unwrap()]);
    let written = t.elapsed().as_secs_f64();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let last = state(&chromium, &dir, &html, usize::MAX >> 1);
    let samples = last["sample"].as_u64().unwrap() as usize + 1;
    assert!(samples > 50_000, "{samples} samples");
    let bytes = std::fs::metadata(&html).unwrap().len();
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let mut runs = Vec::new();
    let mut ready = Vec::new();
    for _ in 0..5 {
        let t = std::time::Instant::now();
        ready.push(ready_ms(&chromium, &dir, &html, &format!("sample={}", samples / 2)));
        runs.push(t.elapsed().as_secs_f64());
    }
    eprintln!(
        "pins × 1000, {samples} samples: page {:.2} MB (written in {written:.2} s), ready {:.0} ms after navigation, \
         {:.2} s the whole --dump-dom run (medians of 5)",
        bytes as f64 / 1e6,
        median(ready),
        median(runs),
    );
    assert!(bytes <= 1_000_000, "the page of pins × 1000 is {bytes} bytes");
    // The middle sample, where the trace has it.
    let s = state(&chromium, &dir, &html, samples / 2);
    assert_eq!(s["sample"].as_u64(), Some((samples / 2) as u64), "{s}");
}

/// `--from K --to L`: the page of samples K to L, numbered as in the whole
/// motion (`#sample=K` is the program's sample K, a sample before the part
/// opens its first), agreeing with the whole trace's samples.
#[test]
fn a_part_of_a_program_is_a_page_of_its_own() {
    let Some(chromium) = chromium() else { return };
    let dir = scratch("part");
    let program = long_program(&dir, 3);
    let program = program.to_str().unwrap();
    let html = dir.join("part.html");
    let o = common::rhino(&["sim", program, "--html", html.to_str().unwrap(), "--from", "70", "--to", "130"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let o = common::rhino(&["trace", program]);
    let trace: Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in [70, 100, 130] {
        agrees(&chromium, &dir, &html, &trace, k);
    }
    assert_eq!(state(&chromium, &dir, &html, 0)["sample"], 70);
    assert_eq!(state(&chromium, &dir, &html, 500)["sample"], 130);
}

/// A part that starts past the end, or ends before it starts, is refused
/// with its code and writes nothing.
#[test]
fn a_part_outside_the_motion_is_refused() {
    let dir = scratch("outside");
    let html = dir.join("page.html");
    let h = html.to_str().unwrap();
    for (args, code) in [(["--from", "5000", "--to", "6000"], "E0004"), (["--from", "30", "--to", "20"], "E0004")] {
        let o = common::rhino(&[&["sim", "examples/pins.rpl", "--html", h], &args[..]].concat());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(&format!("[{code}]")) && err.contains("Help:"), "{err}");
        assert!(!html.exists());
    }
}

/// Past a million samples the page is refused, before the trace is made
/// (no gigabytes spent), with a diagnostic that says how to make the page
/// of a part; an older page there is left as it was. The part it
/// suggests is made.
#[test]
fn a_page_past_a_million_samples_is_refused_and_a_part_is_made() {
    let dir = scratch("million");
    let program = long_program(&dir, 17_000);
    let program = program.to_str().unwrap();
    let html = dir.join("page.html");
    std::fs::write(&html, "an older page").unwrap();
    let o = common::rhino(&["sim", program, "--html", html.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("[E0003]") && err.contains("1,000,000") && err.contains("--from 0 --to 999999"), "{err}");
    assert_eq!(std::fs::read_to_string(&html).unwrap(), "an older page");
    let o = common::rhino(&["sim", program, "--html", html.to_str().unwrap(), "--from", "999000"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(page.starts_with("<!DOCTYPE html>") && page.len() < 1_000_000, "{} bytes", page.len());
}

/// Lays the page out in a window of `w` × `h` and reports, once it is
/// ready, what scrolls sideways or sticks out of the window and which of
/// the page's regions (and the controls in its bars) overlap: the page
/// with a script added that writes it into `<pre id="layout">`. Also
/// takes a screenshot, `shot-W×H.png` in `dir`, to look at.
fn layout(chromium: &Path, dir: &Path, html: &Path, w: u32, h: u32) -> (Vec<String>, PathBuf) {
    let page = std::fs::read_to_string(html).unwrap();
    let probe = r#"<pre id="layout"></pre><script>
(function () {
  function report() {
    if (document.body.getAttribute('data-ready') !== '1') return setTimeout(report, 20);
    var out = [], W = window.innerWidth;
    var name = function (e) { return e.id ? '#' + e.id : e.tagName.toLowerCase() + (e.className ? '.' + String(e.className).split(' ')[0] : ''); };
    if (document.documentElement.scrollWidth > W) out.push('the page is ' + document.documentElement.scrollWidth + ' px wide in a window of ' + W);
    document.querySelectorAll('#app *').forEach(function (e) {
      var cs = getComputedStyle(e);
      if ((cs.overflowX === 'auto' || cs.overflowX === 'scroll') && e.scrollWidth > e.clientWidth + 1 && e.offsetParent !== null)
        out.push(name(e) + ' scrolls sideways: ' + e.scrollWidth + ' px in ' + e.clientWidth);
    });
    var rect = function (e) { return e.getBoundingClientRect(); };
    var shown = function (e) { var r = rect(e); return r.width > 0 && r.height > 0 && getComputedStyle(e).visibility !== 'hidden'; };
    var meet = function (a, b) { return Math.min(a.right, b.right) - Math.max(a.left, b.left) > 0.5 && Math.min(a.bottom, b.bottom) - Math.max(a.top, b.top) > 0.5; };
    var groups = [['#bar', '#view-wrap', '#plot-wrap', '#timeline', '#panel'], ['#bar > *'], ['#timeline > *'], ['.transport > *'], ['#panel > *']];
    groups.forEach(function (g) {
      var els = [];
      g.forEach(function (q) { document.querySelectorAll(q).forEach(function (e) { if (shown(e)) els.push(e); }); });
      els.forEach(function (e, i) {
        var r = rect(e);
        if (r.right > W + 0.5 || r.left < -0.5) out.push(name(e) + ' sticks out of the window: ' + Math.round(r.left) + ' to ' + Math.round(r.right) + ' of ' + W);
        var p = e.parentElement, pr = rect(p);
        if (g[0].indexOf('>') > 0 && (r.right > pr.right + 0.5 || r.left < pr.left - 0.5)) out.push(name(e) + ' sticks out of ' + name(p));
        for (var j = i + 1; j < els.length; j++) if (meet(r, rect(els[j]))) out.push(name(e) + ' overlaps ' + name(els[j]));
      });
    });
    document.getElementById('layout').textContent = JSON.stringify(out);
  }
  report();
})();
</script>
</body>"#;
    let probed = dir.join(format!("probed-{w}x{h}.html"));
    std::fs::write(&probed, page.replacen("</body>", probe, 1)).unwrap();
    let url = format!("file://{}#sample=30", probed.display());
    let size = format!("--window-size={w},{h}");
    let o = browser(chromium, dir, &["--dump-dom", &size, "--virtual-time-budget=5000"], &url);
    let dom = String::from_utf8_lossy(&o.stdout);
    let start = dom.find("<pre id=\"layout\">").expect("the probe ran") + "<pre id=\"layout\">".len();
    let text = dom[start..start + dom[start..].find("</pre>").unwrap()].replace("&quot;", "\"").replace("&gt;", ">");
    let found: Vec<String> = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"));
    let shot = dir.join(format!("shot-{w}x{h}.png"));
    let arg = format!("--screenshot={}", shot.display());
    browser(chromium, dir, &[&arg, &size, "--virtual-time-budget=5000"], &url);
    (found, shot)
}

/// At 1280×800, 1920×1080 and in a narrow window (880×700) nothing of the
/// page overlaps, sticks out or scrolls sideways (the diagnostics list of
/// a program with none had a sideways scroll bar), and the screenshot
/// shows the arm.
#[test]
fn the_page_fits_large_and_narrow_windows() {
    let Some(chromium) = chromium() else { return };
    let dir = scratch("sizes");
    let (html, _) = page(&dir, &["examples/pins.rpl"]);
    let mut bad = Vec::new();
    for (w, h) in [(1280, 800), (1920, 1080), (880, 700)] {
        let (found, shot) = layout(&chromium, &dir, &html, w, h);
        eprintln!("{w}×{h}: {}", shot.display());
        bad.extend(found.into_iter().map(|f| format!("{w}×{h}: {f}")));
        let (drawn, all, arm) = drawn_pixels(&shot);
        assert!(drawn * 20 > all && arm > 300, "{w}×{h}: {drawn} of {all} pixels drawn, {arm} of the arm");
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// A page whose trace is damaged (cut short, or not base64) says so and
/// still gets ready, with the `TRACE` error in `#state`.
#[test]
fn a_damaged_trace_is_said_so() {
    let Some(chromium) = chromium() else { return };
    let dir = scratch("damaged");
    let (html, _) = page(&dir, &["examples/pins.rpl"]);
    let page = std::fs::read_to_string(&html).unwrap();
    let open = "<script id=\"trace\" type=\"application/octet-stream\">";
    let start = page.find(open).unwrap() + open.len();
    let end = start + page[start..].find("</script>").unwrap();
    for (name, data) in [("cut", &page[start..start + (end - start) / 2]), ("not-base64", "%%% not base64 %%%")] {
        let damaged = dir.join(format!("{name}.html"));
        std::fs::write(&damaged, format!("{}{data}{}", &page[..start], &page[end..])).unwrap();
        let s = state_at(&chromium, &dir, &damaged, "sample=3");
        assert_eq!(s["error"]["code"], "TRACE", "{name}: {s}");
        assert!(s["sample"].is_null(), "{name}: {s}");
    }
}
