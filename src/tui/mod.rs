//! The terminal simulator's screen: a side view (the arm's vertical
//! plane) and a top view of the wire-frame arm in braille, the tip's pose,
//! the links in their ranges, the motor counts, the listing with the
//! current line, and the time, sample and speed; a trace's errors in red.
//!
//! [`render`] draws a [`Trace`] as a [`State`] has it into any ratatui
//! frame (a terminal, or `TestBackend` in the tests); [`State::key`] says
//! what a key does and [`State::tick`] moves playback on. The terminal
//! itself (raw mode, the event loop, restoring it) is the CLI's.

mod labels;
mod palette;
mod panel;
mod scene;
mod shown;
mod state;
mod views;

use ratatui::Frame;
use ratatui::layout::{Alignment, Constraint, Layout, Rect};
use ratatui::style::{Color, Modifier, Style, Stylize};
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;

pub use state::{Action, SPEEDS, State};

use crate::trace::Trace;
use palette::{ARM, ERROR, NEAR};

/// The smallest screen the simulator draws on.
pub const MIN_SIZE: (u16, u16) = (80, 24);

const DIM: Color = Color::DarkGray;

/// The listing's rows (borders included) below which the panel is made
/// compact: the current line with two around it.
const LISTING_ROWS: u16 = 5;

/// The keys, said as fully as the header's room allows.
const KEYS: [&str; 3] = [
    "space play/pause  ←/→ sample  [/] statement  +/- speed  e error  q quit ",
    "space ▶/❚❚  ←/→ sample  [/] statement  +/- speed  q quit ",
    "space ←/→ [/] +/- q ",
];

/// Seconds as the page writes them: `3.21 s` in a program under a
/// minute, `m:ss.s` (or `h:mm:ss.s`) in a longer one.
fn time(t: f64, end: f64) -> String {
    if end < 60.0 {
        return format!("{t:.2} s");
    }
    let (h, m, s) = ((t / 3600.0).floor(), ((t / 60.0).floor() % 60.0), t % 60.0);
    if h > 0.0 { format!("{h}:{m:02}:{s:04.1}") } else { format!("{m}:{s:04.1}") }
}

/// Draws the whole screen.
pub fn render(frame: &mut Frame<'_>, trace: &Trace, state: &State) {
    let area = frame.area();
    let Some(sample) = trace.samples.get(state.sample()) else { return };
    if area.width < MIN_SIZE.0 || area.height < MIN_SIZE.1 {
        let text = format!("The simulator needs {}×{} at least (q quits).", MIN_SIZE.0, MIN_SIZE.1);
        frame.render_widget(Paragraph::new(text).wrap(ratatui::widgets::Wrap { trim: true }), area);
        return;
    }
    let [head, body, track, status, message] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Fill(1),
        Constraint::Length(1),
        Constraint::Length(1),
        Constraint::Length(1),
    ])
    .areas(area);
    let panel_w = (area.width / 3).clamp(42, 60);
    let [views, panel] = Layout::horizontal([Constraint::Fill(1), Constraint::Length(panel_w)]).areas(body);
    let side_w = state.scene.side_width(views.width, views.height);
    let [side, top] = Layout::horizontal([Constraint::Length(side_w), Constraint::Fill(1)]).areas(views);
    let joints = trace.robot.joints.len() as u16;
    let motor_rows = (sample.counts.len() as u16).div_ceil(2);
    // On a short screen the tip loses its n, o, a and the gripper its own
    // row, so that the listing keeps a few lines.
    let room = |tip: u16, gripper: u16| panel.height.saturating_sub(tip + joints + 2 + motor_rows + gripper + 2);
    let compact_tip = room(5, 1) < LISTING_ROWS;
    let compact_motors = compact_tip && room(3, 1) < LISTING_ROWS;
    let [tip, links, motors, listing] = Layout::vertical([
        Constraint::Length(if compact_tip { 3 } else { 5 }),
        Constraint::Length(joints + 2),
        Constraint::Length(motor_rows + u16::from(!compact_motors) + 2),
        Constraint::Fill(1),
    ])
    .areas(panel);

    header(frame, head, trace);
    let shown = state.shown(trace);
    let skeleton = state.scene.skeleton(&shown.links_deg, shown.gripper);
    views::side(frame, side, trace, state, &shown, &skeleton);
    views::top(frame, top, trace, state, &skeleton);
    panel::tip(frame, tip, &shown.tip, compact_tip);
    panel::links(frame, links, trace, sample, &shown.links_deg);
    panel::motors(frame, motors, trace, &shown, compact_motors);
    panel::listing(frame, listing, trace, &state.listing, sample);
    timeline(frame, track, trace, state);
    status_line(frame, status, trace, state);
    message_line(frame, message, trace, state);
}

/// The program, the robot, the diagnostics' count; the keys on the right.
fn header(frame: &mut Frame<'_>, area: Rect, trace: &Trace) {
    let count = |severity: &str| trace.diagnostics.iter().filter(|d| d.severity == severity).count();
    let (errors, warnings) = (count("error"), count("warning"));
    let plural = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    let chip = match (errors, warnings) {
        (0, 0) => Span::styled("✓ no errors", Style::new().fg(ARM)),
        (0, w) => Span::styled(plural(w, "warning"), Style::new().fg(NEAR)),
        (e, 0) => Span::styled(plural(e, "error"), Style::new().fg(ERROR).bold()),
        (e, w) => {
            Span::styled(format!("{}, {}", plural(e, "error"), plural(w, "warning")), Style::new().fg(ERROR).bold())
        }
    };
    let robot = &trace.robot;
    let left = Line::from(vec![
        Span::styled(" rhino sim ", Style::new().fg(Color::Black).bg(ARM)),
        Span::raw(format!(" {} ", trace.source.name)).bold(),
        Span::styled(format!(" {} · {}  ", robot.name, robot.controller.kind.name()), Style::new().fg(DIM)),
        chip,
        Span::raw(" "),
    ]);
    let room = usize::from(area.width).saturating_sub(left.width());
    if let Some(keys) = KEYS.iter().find(|k| Line::raw(**k).width() < room) {
        frame
            .render_widget(Paragraph::new(Span::styled(*keys, Style::new().fg(DIM))).alignment(Alignment::Right), area);
    }
    frame.render_widget(Paragraph::new(left), area);
}

/// The whole program in one row, by time: played (━), to come (─), the
/// clock (●), errors in red.
fn timeline(frame: &mut Frame<'_>, area: Rect, trace: &Trace, state: &State) {
    let w = usize::from(area.width);
    let end = trace.samples.last().map_or(0.0, |s| s.t);
    let col = |k: usize| -> usize {
        let t = trace.samples.get(k).map_or(0.0, |s| s.t);
        if end > 0.0 { ((t / end) * (w - 1) as f64).round() as usize } else { 0 }
    };
    let mut bad = vec![false; w];
    for &k in &state.errors {
        bad[col(k).min(w - 1)] = true;
    }
    let here = if end > 0.0 { ((state.time() / end).clamp(0.0, 1.0) * (w - 1) as f64).round() as usize } else { 0 };
    let spans: Vec<Span<'_>> = (0..w)
        .map(|c| {
            let (symbol, colour) = match c {
                _ if c == here => ("●", if bad[c] { ERROR } else { ARM }),
                _ if c < here => ("━", if bad[c] { ERROR } else { ARM }),
                _ => ("─", if bad[c] { ERROR } else { DIM }),
            };
            Span::styled(symbol, Style::new().fg(colour))
        })
        .collect();
    frame.render_widget(Paragraph::new(Line::from(spans)), area);
}

/// Playing or paused, the time, the sample, the speed, and the statement.
fn status_line(frame: &mut Frame<'_>, area: Rect, trace: &Trace, state: &State) {
    let k = state.sample();
    let sample = &trace.samples[k];
    let last = trace.samples.len() - 1;
    let end = trace.samples[last].t;
    let bar = Span::styled(" │ ", Style::new().fg(DIM));
    let mut spans = vec![
        if state.playing() {
            Span::styled(" ▶ playing ", Style::new().fg(ARM).bold())
        } else {
            Span::styled(" ❚❚ paused ", Style::new().add_modifier(Modifier::BOLD))
        },
        bar.clone(),
        Span::raw(format!("t {} / {}", time(state.time(), end), time(end, end))),
        bar.clone(),
        Span::raw(format!("sample {k} / {last}")),
        bar.clone(),
        Span::raw(format!("speed {}×", state.speed())),
        bar,
    ];
    match sample.segment.and_then(|s| trace.segments.get(s).map(|g| (s, g))) {
        Some((s, g)) => spans.push(Span::raw(format!(
            "statement {} of {}: {} {}, sample {} of {}",
            s + 1,
            trace.segments.len(),
            g.line,
            g.text,
            k + 1 - g.first_sample.min(k),
            g.samples
        ))),
        None => spans.push(Span::styled(
            format!("start pose: {} statements, {last} samples, {}", trace.segments.len(), time(end, end)),
            Style::new().fg(DIM),
        )),
    }
    frame.render_widget(Paragraph::new(Line::from(spans)), area);
}

/// The sample's error, else the target the program failed at, else the
/// first warning: in red (yellow for a warning), with its message.
fn message_line(frame: &mut Frame<'_>, area: Rect, trace: &Trace, state: &State) {
    let sample = &trace.samples[state.sample()];
    let red = Style::new().fg(ERROR);
    let line = if let Some(e) = &sample.flags.error {
        Line::from(vec![
            Span::styled(format!(" {} ", e.code), red.bold().reversed()),
            Span::styled(format!(" {}", e.message), red),
        ])
    } else if let Some(f) = &trace.failed_target {
        let at = trace.segments.get(f.segment).map_or(String::new(), |g| format!("line {} {}: ", g.line, g.text));
        Line::from(vec![
            Span::styled(format!(" {} ", f.code), red.bold()),
            Span::styled(format!("the program stops at {at}{}", f.message), red),
        ])
    } else if let Some(d) = trace.diagnostics.iter().find(|d| d.severity == "warning") {
        let at = d.line.map_or(String::new(), |l| format!("line {l}: "));
        Line::from(Span::styled(format!(" {} {at}{}", d.code, d.message), Style::new().fg(NEAR)))
    } else if trace.source.kind == "drive" {
        Line::from(Span::styled(" a drive file: what the controller will be told", Style::new().fg(DIM)))
    } else {
        Line::from(Span::styled(" no diagnostics: the program runs to its end", Style::new().fg(DIM)))
    };
    frame.render_widget(Paragraph::new(line), area);
}
