//! The simulator page's data is made as the trace is, with no sample
//! kept (`rhino sim --html`): the page so made is, byte for byte, the
//! page of the trace (`rhino::viewer::page`), for any part of any motion,
//! a failing one and a drive file's; and what it holds while it is made
//! is a few bytes a sample.

mod common;

use std::path::Path;

use proptest::prelude::*;
use rhino::pipeline::{self, Options, Source};
use rhino::trace::{Trace, Window};
use rhino::viewer::{self, Page};

/// The program at `path` through the pipeline, with its trace (or, with
/// `page`, its page made as the trace is) of the samples `window` holds.
fn run(path: &str, world: Option<&str>, window: Window, page: bool) -> pipeline::Outcome {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let bytes = std::fs::read(root.join(path)).unwrap();
    let mut files = |p: &Path| std::fs::read(root.join(p));
    let opts = Options {
        trace: true,
        trace_window: window,
        trace_page: page,
        world: world.map(Into::into),
        ..Options::default()
    };
    pipeline::run(Source { path: path.into(), bytes }, &mut files, &opts).unwrap()
}

fn written(page: &Page) -> String {
    let mut out = Vec::new();
    viewer::write_page(page, &mut out).unwrap();
    String::from_utf8(out).unwrap()
}

/// The page made as the trace is, and the page of the trace, of `path`.
fn both(path: &str, world: Option<&str>, window: Window) -> (String, String) {
    let trace = run(path, world, window, false).trace.expect("a trace");
    let page = run(path, world, window, true).page.expect("a page");
    (written(&page), viewer::page(&trace))
}

#[test]
fn the_page_of_every_example_is_the_page_of_its_trace() {
    for name in ["pins", "pins_mid", "pins_straight", "pins_xr4", "shuttle", "cell"] {
        let path = format!("examples/{name}.rpl");
        for window in
            [Window::ALL, Window { from: 7, to: 31 }, Window { from: 0, to: 0 }, Window { from: 40, to: usize::MAX }]
        {
            let (streamed, of_trace) = both(&path, None, window);
            assert!(streamed == of_trace, "{name} {window:?}: the pages differ");
        }
    }
}

#[test]
fn a_failing_programs_page_is_the_page_of_its_trace() {
    let (streamed, of_trace) =
        both("tests/ui/motion_out_of_reach.rpl", Some("tests/ui/motion.world.toml"), Window::ALL);
    assert!(streamed == of_trace, "the pages differ");
    let o = run("tests/ui/motion_out_of_reach.rpl", Some("tests/ui/motion.world.toml"), Window::ALL, false);
    let trace = o.trace.unwrap();
    assert!(trace.failed_target.is_some() && trace.samples.last().unwrap().flags.error.is_some());
}

#[test]
fn a_drive_files_page_is_the_page_of_its_trace() {
    let file = common::compile_example("pins");
    for window in [Window::ALL, Window { from: 3, to: 20 }] {
        let trace = Trace::from_drive_part("pins.rhd", &file, window).unwrap();
        let page = Page::of_drive("pins.rhd", &file, window).unwrap();
        assert!(written(&page) == viewer::page(&trace), "{window:?}: the pages differ");
    }
}

/// What a page holds while it is made: its columns, a few bytes a sample
/// (the motion's steps repeat), where the trace's samples are about a
/// kilobyte each.
#[test]
fn a_long_programs_page_holds_a_few_bytes_a_sample() {
    let dir = tempfile::tempdir().unwrap();
    let program = common::long_pins(dir.path(), 200);
    let bytes = std::fs::read(&program).unwrap();
    let mut files = |p: &Path| std::fs::read(p);
    let opts = Options { trace: true, trace_page: true, ..Options::default() };
    let o = pipeline::run(Source { path: program.clone(), bytes }, &mut files, &opts).unwrap();
    assert_eq!(o.errors(), 0);
    let samples = o.trace_samples.unwrap();
    let page = o.page.unwrap();
    let per_sample = page.columns_len() as f64 / samples as f64;
    assert!(samples > 10_000 && per_sample < 64.0, "{samples} samples, {per_sample:.1} bytes each");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Any part of a program that loops (its samples repeat, each timed
    /// with the one after it) makes the page of that part of its trace.
    #[test]
    fn any_part_makes_the_page_of_that_part(from in 0usize..190, len in 0usize..150) {
        let window = Window { from, to: from + len };
        let (streamed, of_trace) = both("tests/page_data/loop.rpl", Some("examples/pins_straight.world.toml"), window);
        prop_assert!(streamed == of_trace, "{:?}: the pages differ", window);
    }
}
