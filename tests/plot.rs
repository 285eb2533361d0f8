//! `rhino plot`: golden SVGs of the pins program (its link angles, and
//! the side view), a PNG of the size asked for with something drawn in
//! it, and what the command writes, or not, for each kind of input.

mod common;

use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rhino-plot-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn plot(args: &[&str], out: &Path) -> std::process::Output {
    let mut all = vec!["plot"];
    all.extend(args);
    all.extend(["-o", out.to_str().unwrap()]);
    common::rhino(&all)
}

fn golden(args: &[&str], name: &str) {
    let dir = scratch(name);
    let out = dir.join("plot.svg");
    let o = plot(args, &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(&out).unwrap();
    let path = PathBuf::from(format!("{ROOT}/golden/{name}.svg"));
    if let Some(f) = common::compare(&path, &svg) {
        panic!("the plot changed (RHINO_BLESS=1 cargo test --test plot rewrites it):\n{f}");
    }
}

#[test]
fn the_link_angles_of_pins_match_the_golden_svg() {
    golden(&["examples/pins.rpl"], "pins.plot");
}

#[test]
fn the_side_view_of_pins_matches_the_golden_svg() {
    golden(&["examples/pins.rpl", "--view", "side"], "pins.side");
}

#[test]
fn the_same_trace_gives_the_same_svg() {
    let file = common::compile_example("pins");
    let trace = rhino::trace::Trace::from_drive("pins.rhd", &file).unwrap();
    for kind in [rhino::plot::Kind::Counts, rhino::plot::Kind::View(rhino::plot::View::Top)] {
        let opts = rhino::plot::Options { kind, ..rhino::plot::Options::default() };
        let a = rhino::plot::svg(&trace, &opts).unwrap();
        assert_eq!(a, rhino::plot::svg(&trace, &opts).unwrap());
        assert!(a.starts_with("<svg") && a.contains("pins.rhd"), "{}", &a[..200]);
    }
}

/// A PNG's size and its pixels (RGB), decoded.
fn decode(png: &Path) -> ((u32, u32), Vec<[u8; 3]>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(png).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    let pixels = buf[..info.buffer_size()].chunks(channels).map(|p| [p[0], p[1], p[2]]).collect();
    ((info.width, info.height), pixels)
}

/// The share of `pixels` that are not near white.
fn inked(pixels: &[[u8; 3]]) -> f64 {
    pixels.iter().filter(|p| p.iter().any(|&c| c < 235)).count() as f64 / pixels.len() as f64
}

/// The share of `pixels` of exactly `colour`.
fn share_of(pixels: &[[u8; 3]], colour: [u8; 3]) -> f64 {
    pixels.iter().filter(|&&p| p == colour).count() as f64 / pixels.len() as f64
}

/// The limit band's green (`plot::colour::BAND`), the tip's path's blue.
const BAND: [u8; 3] = [229, 242, 229];
const PATH: [u8; 3] = [31, 86, 170];

#[test]
fn a_png_has_the_size_asked_for_and_is_drawn() {
    let dir = scratch("png");
    // The bands fill most of a time plot; lines, arms and text a good
    // part of a view, the path in blue.
    for (args, ink, colour) in
        [(&[][..], 0.5, BAND), (&["--counts"][..], 0.5, BAND), (&["--view", "top"][..], 0.05, PATH)]
    {
        let out = dir.join("plot.png");
        let mut all = vec!["examples/pins.rpl", "--width", "900", "--height", "700"];
        all.extend(args);
        let o = plot(&all, &out);
        assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        let (size, pixels) = decode(&out);
        assert_eq!(size, (900, 700), "{args:?}");
        let share = inked(&pixels);
        assert!(share > ink, "{args:?}: only {:.1}% of the pixels are drawn", share * 100.0);
        assert!(share_of(&pixels, colour) > 0.002, "{args:?}: no {colour:?}");
    }
    // The pictures the README shows.
    if common::blessing() {
        for (args, name) in [(&[][..], "plot.png"), (&["--view", "side"][..], "plot-side.png")] {
            let mut all = vec!["examples/pins.rpl"];
            all.extend(args);
            assert!(plot(&all, &PathBuf::from(format!("{ROOT}/docs/{name}"))).status.success());
        }
    }
}

#[test]
fn an_output_of_another_format_is_refused() {
    let dir = scratch("ext");
    for name in ["plot.pdf", "plot"] {
        let out = dir.join(name);
        let o = plot(&["examples/pins.rpl"], &out);
        assert_eq!(o.status.code(), Some(2), "{name}");
        assert!(String::from_utf8_lossy(&o.stderr).contains(".svg or .png"), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(!out.exists(), "{name}");
    }
    let o = refused(&["examples/pins.rpl"], &dir.join("plot.jpg"));
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn a_program_with_errors_is_plotted_with_them_in_red() {
    let dir = scratch("errors");
    let out = dir.join("plot.svg");
    let o = plot(&["tests/ui/motion_link_limit.rpl", "--world", "tests/ui/motion.world.toml"], &out);
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.contains("line 3: E0603"), "the message at the foot");
    assert!(svg.contains("#C81919"), "something drawn red");
    let side = dir.join("side.png");
    let o =
        plot(&["tests/ui/motion_out_of_reach.rpl", "--world", "tests/ui/motion.world.toml", "--view", "side"], &side);
    assert_eq!(o.status.code(), Some(1));
    let (size, pixels) = decode(&side);
    assert_eq!(size, (1200, 900));
    assert!(share_of(&pixels, [200, 25, 25]) > 0.0001, "the failed target in red");
}

/// Runs `plot` over an old file at `out`, which it must leave as it was.
fn refused(args: &[&str], out: &Path) -> std::process::Output {
    std::fs::write(out, "old").unwrap();
    let o = plot(args, out);
    assert_eq!(std::fs::read_to_string(out).unwrap(), "old", "{args:?}");
    o
}

#[test]
fn unreadable_inputs_leave_the_old_output_untouched() {
    let dir = scratch("missing");
    let out = dir.join("plot.svg");
    let rhd = dir.join("bad.rhd");
    std::fs::write(&rhd, "not a drive file").unwrap();
    for args in [
        &["no/such/program.rpl"][..],
        &["examples/pins.rpl", "--world", "no/such.world.toml"],
        &["examples/pins.rpl", "--robot", "no/such.toml"],
        &["no/such/drive.rhd"],
    ] {
        let o = refused(args, &out);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(String::from_utf8_lossy(&o.stderr).contains("cannot read"), "{args:?}");
    }
    // A drive file that is not one: refused (exit 1), as `rhino trace` does.
    let o = refused(&[rhd.to_str().unwrap()], &out);
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn a_program_that_fails_before_its_motion_writes_nothing() {
    let dir = scratch("syntax");
    std::fs::write(dir.join("bad.rpl"), "MOVE home\nMOVE ((\nEND\n").unwrap();
    let world = dir.join("bad.world.toml");
    std::fs::copy(format!("{ROOT}/tests/ui/motion.world.toml"), &world).unwrap();
    let out = dir.join("plot.png");
    let o = refused(&[dir.join("bad.rpl").to_str().unwrap()], &out);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("E0101") && err.contains("nothing to trace"), "{err}");
}

#[test]
fn a_drive_file_is_plotted_too() {
    let dir = scratch("drive");
    let rhd = dir.join("pins.rhd");
    let o = common::rhino(&["compile", "examples/pins.rpl", "-o", rhd.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = dir.join("plot.svg");
    let o = plot(&[rhd.to_str().unwrap(), "--view", "front"], &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::read_to_string(&out).unwrap().contains("pins.rhd: the tip&apos;s path"));
}

#[test]
fn counts_and_a_view_are_one_or_the_other() {
    let dir = scratch("both");
    let out = dir.join("plot.svg");
    let o = refused(&["examples/pins.rpl", "--counts", "--view", "top"], &out);
    assert_eq!(o.status.code(), Some(2));
}

/// The segments of `svg` drawn in `stroke` (`#RRGGBB`), in pixels.
fn segments(svg: &str, stroke: &str) -> Vec<[(f64, f64); 2]> {
    let key = format!("stroke=\"{stroke}\"");
    svg.lines()
        .filter(|l| l.starts_with("<polyline") && l.contains(&key))
        .filter_map(|l| {
            let points = l.split("points=\"").nth(1)?.split('"').next()?;
            let p: Vec<(f64, f64)> = points
                .split_whitespace()
                .filter_map(|xy| xy.split_once(',').map(|(x, y)| (x.parse().unwrap(), y.parse().unwrap())))
                .collect();
            (p.len() == 2).then(|| [p[0], p[1]])
        })
        .collect()
}

/// The least-squares line `px = a * mm + b` through the pairs.
fn fit(pairs: &[(f64, f64)]) -> (f64, f64) {
    let n = pairs.len() as f64;
    let (sx, sy) = pairs.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (mx, my) = (sx / n, sy / n);
    let num: f64 = pairs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let den: f64 = pairs.iter().map(|p| (p.0 - mx).powi(2)).sum();
    (num / den, my - num / den * mx)
}

fn distance_to_segment(p: (f64, f64), [a, b]: [(f64, f64); 2]) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let f = if len2 > 0.0 { (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (p.0 - a.0 - f * dx).hypot(p.1 - a.1 - f * dy)
}

/// The side view draws the tip's executed path: every corner of the
/// controller's staircase (`trace::executed`) is a vertex of the blue
/// path, and many of them lie pixels away from the pale line from sample
/// to sample, which is drawn too.
#[test]
fn the_side_view_draws_the_executed_path_over_the_line_from_sample_to_sample() {
    let file = common::compile_example("pins");
    let trace = rhino::trace::Trace::from_drive("pins.rhd", &file).unwrap();
    let kind = rhino::plot::Kind::View(rhino::plot::View::Side);
    let svg = rhino::plot::svg(&trace, &rhino::plot::Options { kind, ..rhino::plot::Options::default() }).unwrap();
    let (path, planned) = (segments(&svg, "#1F56AA"), segments(&svg, "#A5BEE4"));
    // The pale line's segments are the samples' tips, in order, one for
    // each two in a row that differ: they give the picture's scale.
    let tips: Vec<(f64, f64)> = trace.samples.iter().map(|s| (s.tip[0][3], s.tip[2][3])).collect();
    let starts: Vec<(f64, f64)> = tips.windows(2).filter(|w| w[0] != w[1]).map(|w| w[0]).collect();
    assert_eq!(starts.len(), planned.len(), "one pale segment for each two samples in a row that differ");
    let x = fit(&starts.iter().zip(&planned).map(|(mm, px)| (mm.0, px[0].0)).collect::<Vec<_>>());
    let y = fit(&starts.iter().zip(&planned).map(|(mm, px)| (mm.1, px[0].1)).collect::<Vec<_>>());
    let at = |mm: (f64, f64)| (x.0 * mm.0 + x.1, y.0 * mm.1 + y.1);
    let vertices: Vec<(f64, f64)> = path.iter().flatten().copied().collect();
    let corners = rhino::trace::executed(&trace, 0.0).unwrap();
    assert!(corners.len() > 3 * trace.samples.len(), "{} corners", corners.len());
    let mut away = 0;
    for e in &corners {
        let p = at((e.tip[0][3], e.tip[2][3]));
        let near = vertices.iter().map(|v| (v.0 - p.0).hypot(v.1 - p.1)).fold(f64::MAX, f64::min);
        assert!(near < 1.5, "t {}: the executed tip at {p:?} is {near:.1} px from the drawn path", e.t);
        if planned.iter().map(|&s| distance_to_segment(p, s)).fold(f64::MAX, f64::min) > 3.0 {
            away += 1;
        }
    }
    assert!(
        away * 10 > corners.len(),
        "only {away} of {} corners are off the line from sample to sample",
        corners.len()
    );
}
