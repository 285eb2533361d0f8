//! The terminal simulator: snapshots of its screen (ratatui's
//! `TestBackend`, blessed under `tests/tui/`), its keys, and the binary
//! on a pseudo-terminal (in `tui/terminal.rs`).

mod common;
#[path = "tui/terminal.rs"]
mod terminal;

use std::path::Path;

use crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};
use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::style::Color;
use rhino::pipeline::{self, Options, Source};
use rhino::trace::Trace;
use rhino::tui::{self, Action, SPEEDS, State};

const SIZE: (u16, u16) = (120, 40);

/// The trace of `examples/NAME.rpl` (or of a program in `tests/ui/` with
/// its world), as `rhino sim` makes it.
fn trace_of(program: &str, world: &str) -> Trace {
    let root = env!("CARGO_MANIFEST_DIR");
    let bytes = std::fs::read(format!("{root}/{program}")).unwrap();
    let world_bytes = std::fs::read(format!("{root}/{world}")).unwrap();
    let mut files = common::in_memory(vec![(world, world_bytes)]);
    let opts = Options { trace: true, world: Some(world.into()), ..Options::default() };
    let outcome = pipeline::run(Source { path: program.into(), bytes }, &mut files, &opts).unwrap();
    outcome.trace.unwrap()
}

fn pins() -> Trace {
    trace_of("examples/pins.rpl", "examples/pins.world.toml")
}

fn draw(trace: &Trace, state: &State) -> Buffer {
    let mut terminal = Terminal::new(TestBackend::new(SIZE.0, SIZE.1)).unwrap();
    terminal.draw(|f| tui::render(f, trace, state)).unwrap();
    terminal.backend().buffer().clone()
}

/// The screen's text, a line a row, without trailing blanks.
fn text(buffer: &Buffer) -> String {
    let area = buffer.area;
    let mut out = String::new();
    for y in 0..area.height {
        let row: String = (0..area.width).map(|x| buffer[(x, y)].symbol()).collect();
        out.push_str(row.trim_end());
        out.push('\n');
    }
    out
}

fn key(code: KeyCode) -> KeyEvent {
    KeyEvent::new(code, KeyModifiers::NONE)
}

#[test]
fn the_first_a_middle_and_the_last_frame_of_pins() {
    let trace = pins();
    let last = trace.samples.len() - 1;
    let mut state = State::new(&trace);
    let mut failures = Vec::new();
    for (name, k) in [("first", 0), ("middle", last / 2), ("last", last)] {
        state.go(k);
        let screen = text(&draw(&trace, &state));
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/tui/pins_{name}.txt"));
        if let Some(f) = common::compare(&path, &screen) {
            failures.push(f);
        }
    }
    assert!(
        failures.is_empty(),
        "screens differ (RHINO_BLESS=1 cargo test --test tui rewrites them):\n{}",
        failures.join("\n")
    );
}

#[test]
fn a_frame_shows_the_sample_its_line_and_its_numbers() {
    let trace = pins();
    let mut state = State::new(&trace);
    let k = trace.segments[2].first_sample;
    state.go(k);
    let screen = text(&draw(&trace, &state));
    let sample = &trace.samples[k];
    assert!(screen.contains(&format!("sample {k} / {}", trace.samples.len() - 1)), "{screen}");
    let current = screen.lines().find(|l| l.contains('▶') && l.contains("CLOSE 30")).is_some();
    assert!(current, "line 3, CLOSE 30, is the current line:\n{screen}");
    assert!(screen.contains(&format!("{:.2}", sample.tip[0][3])), "the tip's x:\n{screen}");
    assert!(screen.contains(&format!("{:.1}°", sample.links_deg[1])), "the shoulder's angle:\n{screen}");
    assert!(screen.contains(&format!("{:>6}", sample.counts["E"])), "motor E's counts:\n{screen}");
    assert!(screen.contains("pins.rpl") && screen.contains("speed 1×") && screen.contains("paused"), "{screen}");
    assert!(screen.contains('⣿') || screen.chars().any(|c| ('\u{2801}'..='\u{28ff}').contains(&c)), "braille views");
}

#[test]
fn an_error_is_shown_in_red_with_its_message() {
    let trace = trace_of("tests/ui/motion_out_of_reach.rpl", "tests/ui/motion.world.toml");
    let mut state = State::new(&trace);
    state.go(trace.samples.len() - 1);
    let buffer = draw(&trace, &state);
    let screen = text(&buffer);
    let error = trace.samples.last().unwrap().flags.error.as_ref().unwrap();
    let row =
        screen.lines().position(|l| l.contains(error.code.code) && l.contains(&error.message[..20])).expect(&screen);
    let x = screen.lines().nth(row).unwrap().find(error.code.code).unwrap();
    // The column of a byte offset: the row is ASCII up to the code.
    assert_eq!(buffer[(x as u16, row as u16)].fg, Color::Red, "{screen}");
    assert!(screen.contains("1 error"), "{screen}");
    // Before the failure, the failed target is still said.
    state.go(0);
    let screen = text(&draw(&trace, &state));
    assert!(screen.contains(&format!("{} the program stops at line", error.code)), "{screen}");
}

#[test]
fn a_screen_too_small_says_so() {
    let trace = pins();
    let state = State::new(&trace);
    let mut terminal = Terminal::new(TestBackend::new(40, 10)).unwrap();
    terminal.draw(|f| tui::render(f, &trace, &state)).unwrap();
    assert!(text(terminal.backend().buffer()).contains("at least"));
}

#[test]
fn arrows_step_one_sample_within_the_trace() {
    let trace = pins();
    let last = trace.samples.len() - 1;
    let mut state = State::new(&trace);
    assert_eq!(state.key(key(KeyCode::Left)), Action::Nothing, "nothing before the first sample");
    assert_eq!(state.sample(), 0);
    assert_eq!(state.key(key(KeyCode::Right)), Action::Redraw);
    assert_eq!(state.sample(), 1);
    state.key(key(KeyCode::Left));
    assert_eq!(state.sample(), 0);
    state.key(key(KeyCode::End));
    assert_eq!(state.sample(), last);
    assert_eq!(state.key(key(KeyCode::Right)), Action::Nothing, "nothing after the last sample");
    assert_eq!(state.sample(), last);
    state.key(key(KeyCode::Home));
    assert_eq!(state.sample(), 0);
    let release = KeyEvent { kind: KeyEventKind::Release, ..key(KeyCode::Right) };
    assert_eq!(state.key(release), Action::Nothing, "a key's release is not a press");
}

#[test]
fn brackets_step_one_segment() {
    let trace = pins();
    let last = trace.samples.len() - 1;
    let end = |k: usize| trace.segments[k].first_sample + trace.segments[k].samples - 1;
    let mut state = State::new(&trace);
    assert_eq!(state.key(key(KeyCode::Char('['))), Action::Nothing, "nothing before the start");
    state.key(key(KeyCode::Char(']')));
    assert_eq!(state.sample(), end(0), "from the start to the end of the first MOVE");
    state.key(key(KeyCode::Char(']')));
    assert_eq!(state.sample(), end(1));
    state.key(key(KeyCode::Left));
    state.key(key(KeyCode::Char(']')));
    assert_eq!(state.sample(), end(1), "from within a segment to its end");
    state.key(key(KeyCode::Char('[')));
    assert_eq!(state.sample(), trace.segments[1].first_sample - 1, "back to the sample before it began");
    assert_eq!(state.sample(), end(0));
    let shift = |code| KeyEvent::new(code, KeyModifiers::SHIFT);
    state.key(shift(KeyCode::Right));
    assert_eq!(state.sample(), end(1), "Shift+→ as ]");
    state.key(shift(KeyCode::Left));
    assert_eq!(state.sample(), end(0), "Shift+← as [");
    state.go(last);
    assert_eq!(state.key(key(KeyCode::Char(']'))), Action::Nothing, "nothing after the end");
    state.go(1);
    state.key(key(KeyCode::Char('[')));
    assert_eq!(state.sample(), 0, "back from the first segment: the start");
}

#[test]
fn plus_and_minus_change_the_speed_within_its_range() {
    let trace = pins();
    let mut state = State::new(&trace);
    assert_eq!(state.speed(), 1.0);
    for _ in 0..SPEEDS.len() {
        state.key(key(KeyCode::Char('+')));
    }
    assert_eq!(state.speed(), 8.0);
    assert_eq!(state.key(key(KeyCode::Char('+'))), Action::Nothing, "8× is the fastest");
    for _ in 0..SPEEDS.len() {
        state.key(key(KeyCode::Char('-')));
    }
    assert_eq!(state.speed(), 0.25);
    assert_eq!(state.key(key(KeyCode::Char('-'))), Action::Nothing, "0.25× is the slowest");
    state.key(key(KeyCode::Char('=')));
    assert_eq!(state.speed(), 0.5, "= is + unshifted");
}

#[test]
fn space_plays_on_the_trace_clock_at_the_speed() {
    use std::time::Duration;
    let trace = pins();
    let last = trace.samples.len() - 1;
    let mut state = State::new(&trace);
    assert!(!state.tick(Duration::from_secs(1)), "paused, time does not move it");
    assert_eq!(state.key(key(KeyCode::Char(' '))), Action::Redraw);
    assert!(state.playing());
    // One real second at 1× is the samples up to t = 1 s.
    for _ in 0..8 {
        state.tick(Duration::from_millis(125));
    }
    let at_one = trace.samples.iter().rposition(|s| s.t <= 1.0 + 1e-9).unwrap();
    assert_eq!(state.sample(), at_one);
    state.key(key(KeyCode::Char('+')));
    state.key(key(KeyCode::Char('+')));
    for _ in 0..8 {
        state.tick(Duration::from_millis(125));
    }
    let at_five = trace.samples.iter().rposition(|s| s.t <= 5.0 + 1e-9).unwrap();
    assert_eq!(state.sample(), at_five, "then four seconds at 4×");
    // A step pauses; space again plays on; the end stops it.
    state.key(key(KeyCode::Right));
    assert!(!state.playing());
    state.key(key(KeyCode::Char(' ')));
    while state.playing() {
        state.tick(Duration::from_millis(250));
    }
    assert_eq!(state.sample(), last);
    state.key(key(KeyCode::Char(' ')));
    assert!(state.playing() && state.sample() == 0, "playing at the end starts again");
    state.key(key(KeyCode::Char(' ')));
    assert!(!state.playing());
}

#[test]
fn q_escape_and_ctrl_c_quit() {
    let trace = pins();
    let mut state = State::new(&trace);
    assert_eq!(state.key(key(KeyCode::Char('q'))), Action::Quit);
    assert_eq!(state.key(key(KeyCode::Esc)), Action::Quit);
    assert_eq!(state.key(KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL)), Action::Quit);
    assert_eq!(state.key(key(KeyCode::Char('c'))), Action::Nothing);
}

#[test]
fn e_goes_round_the_samples_with_an_error() {
    let trace = trace_of("tests/ui/motion_out_of_reach.rpl", "tests/ui/motion.world.toml");
    let errors: Vec<usize> = trace.samples.iter().filter(|s| s.flags.error.is_some()).map(|s| s.index).collect();
    assert!(!errors.is_empty());
    let mut state = State::new(&trace);
    assert_eq!(state.key(key(KeyCode::Char('e'))), Action::Redraw);
    assert_eq!(state.sample(), errors[0]);
    state.go(errors[errors.len() - 1]);
    state.key(key(KeyCode::Char('e')));
    assert_eq!(state.sample(), errors[0], "from the last error round to the first");
    let clean = pins();
    let mut state = State::new(&clean);
    assert_eq!(state.key(key(KeyCode::Char('e'))), Action::Nothing, "no error, nowhere to go");
}

/// The smallest screen drawn still lists the current line, between its
/// neighbours, and the tip's position.
#[test]
fn the_smallest_screen_keeps_the_listing() {
    let trace = pins();
    let mut state = State::new(&trace);
    let k = trace.segments[4].first_sample;
    state.go(k);
    let mut terminal = Terminal::new(TestBackend::new(tui::MIN_SIZE.0, tui::MIN_SIZE.1)).unwrap();
    terminal.draw(|f| tui::render(f, &trace, &state)).unwrap();
    let screen = text(terminal.backend().buffer());
    for line in ["4 MOVE PIN1 DEPART", "▶ 5 5 MOVE HOLE1 APPROACH", "6 MOVE HOLE1 INSERT"] {
        assert!(screen.contains(line), "{line}:\n{screen}");
    }
    assert!(screen.contains(&format!("x {:>8.2}", trace.samples[k].tip[0][3])), "{screen}");
}

/// Between samples the screen shows the executed pose, not the line
/// between the samples: paused at a time within a sample of pins where
/// some motors are done and others still run, the motors' counts are
/// `Trace::counts_at`'s (to the count), the tip is the Rust forward
/// kinematics' of them, and the clock is that time.
#[test]
fn between_samples_the_screen_shows_the_executed_pose() {
    use rhino::kin::{Arm, CountsToLinks};
    let trace = pins();
    let profile = rhino::robot::Profile::from_drive(trace.robot.clone());
    let (to_links, arm) = (CountsToLinks::new(&profile).unwrap(), Arm::new(&profile));
    let robot = &trace.robot;
    let role = |m: rhino_drive::Motor| -> String {
        if robot.gripper.motor == m {
            return "gripper".into();
        }
        let i = robot.motors.iter().position(|d| d.motor == m).unwrap();
        robot.joints[i].name.clone()
    };
    let mut state = State::new(&trace);
    let mut off_the_line = 0;
    for k in [1, 13, 30] {
        let s = &trace.samples[k];
        let (first, last) = s.runs.iter().fold((f64::MAX, f64::MIN), |(a, b), r| (a.min(r.end), b.max(r.end)));
        let t = (first + last) / 2.0;
        state.seek(t);
        assert_eq!((state.sample(), state.time()), (k - 1, t));
        let screen = text(&draw(&trace, &state));
        let counts = trace.counts_at(t);
        let before = &trace.samples[k - 1];
        for m in rhino_drive::Motor::driven() {
            let c = counts[m.index()].round() as i64;
            let cell = format!(" {m} {:<11}{c:>5} ", role(m));
            assert!(screen.contains(&cell), "t {t}: `{cell}`:\n{screen}");
            let (a, b) = (before.counts[&m.to_string()] as f64, s.counts[&m.to_string()] as f64);
            let line = (a + (b - a) * (t - before.t) / (s.t - before.t)).round() as i64;
            off_the_line += usize::from(line != c);
        }
        let tip = arm.fk(&to_links.links_f(&counts)).translation.vector;
        assert!(screen.contains(&format!("x {:>8.2}", tip.x)), "t {t}: the executed tip's x {:.2}:\n{screen}", tip.x);
        assert!(screen.contains(&format!("t {t:.2} s")), "t {t}:\n{screen}");
    }
    assert!(off_the_line > 0, "the times tried are off the straight line in counts");
    // ← goes back to the last sample done, → on to the one under way.
    state.key(key(KeyCode::Left));
    assert!(!state.between_samples() && state.sample() == 29);
    state.seek(trace.samples[30].t - 0.01);
    state.key(key(KeyCode::Right));
    assert!(!state.between_samples() && state.sample() == 30);
}

/// Playing moves the arm between samples too: every tick redraws, and a
/// pause keeps the time it was at.
#[test]
fn playback_runs_the_executed_path_and_pauses_where_it_is() {
    use std::time::Duration;
    let trace = pins();
    let mut state = State::new(&trace);
    state.key(key(KeyCode::Char(' ')));
    let dt = Duration::from_millis(20);
    assert!(state.tick(dt) && state.tick(dt), "each tick while playing redraws");
    assert_eq!(state.sample(), 0, "sample 1 is not done at 0.04 s");
    state.key(key(KeyCode::Char(' ')));
    assert!(!state.playing() && state.between_samples());
    let t = state.time();
    assert!((t - 0.04).abs() < 1e-9, "{t}");
    state.key(key(KeyCode::Char(' ')));
    state.tick(dt);
    assert!((state.time() - 0.06).abs() < 1e-9, "play goes on from the pause");
}
