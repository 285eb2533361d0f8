//! One frame of the terminal simulator: the pins program at its middle
//! sample, drawn whole into a 160×50 `TestBackend` (a fresh buffer each
//! time, so every cell is drawn and compared).

use criterion::{Criterion, criterion_group, criterion_main};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use std::hint::black_box;
use std::path::Path;

use rhino::pipeline::{self, Options, Source};
use rhino::tui::{self, State};

fn bench(c: &mut Criterion) {
    let program = include_bytes!("../examples/pins.rpl");
    let world = include_bytes!("../examples/pins.world.toml");
    let mut files = |_: &Path| Ok(world.to_vec());
    let source = Source { path: "pins.rpl".into(), bytes: program.to_vec() };
    let opts = Options { trace: true, ..Options::default() };
    let trace = pipeline::run(source, &mut files, &opts).expect("in memory").trace.expect("a trace");
    let mut state = State::new(&trace);
    state.go(trace.samples.len() / 2);
    let mut terminal = Terminal::new(TestBackend::new(160, 50)).expect("a test backend");
    c.bench_function("tui_frame_pins_160x50", |b| {
        b.iter(|| {
            terminal.clear().expect("a test backend");
            terminal.draw(|f| tui::render(f, black_box(&trace), black_box(&state))).expect("a test backend");
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
