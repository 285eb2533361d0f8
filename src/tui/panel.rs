//! The panel beside the views: the tip's pose, the link angles with their
//! range bars, the motor counts and the program's listing.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Paragraph};

use super::palette::{ARM, ERROR, NEAR};
use super::shown::Shown;
use crate::trace::{Pose, Sample, Trace};

const DIM: Color = Color::DarkGray;

fn section(title: String) -> Block<'static> {
    Block::bordered().title(title).border_style(Style::new().fg(DIM))
}

/// `v` to `decimals` places, without a minus sign on a zero.
fn fixed(v: f64, decimals: usize, width: usize) -> String {
    let s = format!("{v:.decimals$}");
    let s = if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        s.trim_start_matches('-').to_string()
    } else {
        s
    };
    format!("{s:>width$}")
}

/// The tip's position (mm) and its n, o, a vectors, in the base frame;
/// `compact`, the position alone on one row.
pub(super) fn tip(frame: &mut Frame<'_>, area: Rect, m: &Pose, compact: bool) {
    if compact {
        let spans: Vec<Span<'_>> = ["x", "y", "z"]
            .iter()
            .enumerate()
            .flat_map(|(r, axis)| {
                [Span::styled(format!(" {axis}"), Style::new().fg(DIM)), Span::raw(fixed(m[r][3], 2, 9))]
            })
            .collect();
        frame.render_widget(Paragraph::new(Line::from(spans)).block(section(" Tip, mm ".into())), area);
        return;
    }
    let lines: Vec<Line<'_>> = ["x", "y", "z"]
        .iter()
        .zip(["n", "o", "a"])
        .enumerate()
        .map(|(r, (axis, v))| {
            Line::from(vec![
                Span::styled(format!(" {axis}"), Style::new().fg(DIM)),
                Span::raw(fixed(m[r][3], 2, 9)),
                Span::styled(format!("   {v}"), Style::new().fg(DIM)),
                Span::raw([0, 1, 2].map(|c| fixed(m[c][r], 3, 8)).concat()),
            ])
        })
        .collect();
    frame.render_widget(Paragraph::new(lines).block(section(" Tip, mm ".into())), area);
}

/// A bar of `width` cells over [lo, hi]: the ends, the zero (┼), the link
/// (●) and what lies between them (━).
pub(super) fn range_bar(value: f64, lo: f64, hi: f64, width: usize) -> String {
    if width < 3 {
        return String::new();
    }
    let at = |v: f64| -> usize {
        let f = if hi > lo { ((v - lo) / (hi - lo)).clamp(0.0, 1.0) } else { 0.5 };
        (f * (width - 1) as f64).round() as usize
    };
    let (zero, knob) = (at(0.0), at(value));
    (0..width)
        .map(|i| match i {
            _ if i == knob => '●',
            _ if i == zero => '┼',
            0 => '├',
            _ if i == width - 1 => '┤',
            _ if (zero.min(knob)..zero.max(knob)).contains(&i) => '━',
            _ => '─',
        })
        .collect()
}

/// Each link's angle and where it is in its range; yellow near a limit
/// (as the sample is flagged).
pub(super) fn links(frame: &mut Frame<'_>, area: Rect, trace: &Trace, sample: &Sample, links_deg: &[f64]) {
    let joints = &trace.robot.joints;
    let name_w = joints.iter().map(|j| j.name.len()).max().unwrap_or(0);
    let bar_w = usize::from(area.width.saturating_sub(2)).saturating_sub(name_w + 11);
    let lines: Vec<Line<'_>> = joints
        .iter()
        .zip(links_deg)
        .map(|(j, &v)| {
            let near = sample.flags.near_limit.contains(&j.name);
            let tone = if near { NEAR } else { ARM };
            Line::from(vec![
                Span::styled(format!(" {:<name_w$}", j.name), if near { Style::new().fg(NEAR) } else { Style::new() }),
                Span::raw(format!("{}° ", fixed(v, 1, 8))),
                Span::styled(range_bar(v, j.min_deg, j.max_deg, bar_w), Style::new().fg(tone)),
            ])
        })
        .collect();
    frame.render_widget(Paragraph::new(lines).block(section(" Links, degrees ".into())), area);
}

/// The counts of motors A..F by letter, with the part each drives; red
/// beyond its limits. Then the gripper's closing: on a row of its own, or
/// (`compact`) in the title.
pub(super) fn motors(frame: &mut Frame<'_>, area: Rect, trace: &Trace, shown: &Shown, compact: bool) {
    let robot = &trace.robot;
    let role = |letter: &str| -> String {
        if robot.gripper.motor.to_string() == letter {
            return "gripper".into();
        }
        let i = robot.motors.iter().position(|m| m.motor.to_string() == letter);
        i.and_then(|i| robot.joints.get(i)).map_or(String::new(), |j| j.name.clone())
    };
    let cells: Vec<Span<'_>> = shown
        .counts
        .iter()
        .map(|(letter, &c)| {
            let out = trace.limits.get(letter).is_some_and(|l| !l.contains(c));
            let style = if out { Style::new().fg(ERROR).bold() } else { Style::new() };
            Span::styled(format!(" {letter} {:<11}{c:>5} ", role(letter)), style)
        })
        .collect();
    let mut lines: Vec<Line<'_>> = cells.chunks(2).map(|pair| Line::from(pair.to_vec())).collect();
    let g = &robot.gripper;
    let span = f64::from(g.max_close_counts - g.open_counts);
    let closed = if span > 0.0 { (shown.gripper - f64::from(g.open_counts)) / span } else { 0.0 };
    let state = if closed <= 0.0 { "open".to_string() } else { format!("{:.0}% closed", closed.min(1.0) * 100.0) };
    let gripper = format!("{} counts, {state}", shown.gripper.round());
    if compact {
        let title = format!(" Motors, counts · gripper {state} ");
        frame.render_widget(Paragraph::new(lines).block(section(title)), area);
        return;
    }
    lines.push(Line::from(vec![Span::styled(" gripper ", Style::new().fg(DIM)), Span::raw(gripper)]));
    frame.render_widget(Paragraph::new(lines).block(section(" Motors, counts ".into())), area);
}

/// What the listing marks on each line of the program: how often it ran,
/// and whether an error is reported at it.
#[derive(Debug)]
pub(crate) struct Listing {
    runs: Vec<usize>,
    error: Vec<bool>,
}

impl Listing {
    pub(super) fn new(trace: &Trace) -> Listing {
        let n = trace.source.lines.len();
        let mut l = Listing { runs: vec![0; n], error: vec![false; n] };
        let at = |line: u32| (line as usize).checked_sub(1).filter(|&i| i < n);
        for g in &trace.segments {
            if let Some(i) = at(g.line) {
                l.runs[i] += 1;
                l.error[i] |= g.error.is_some();
            }
        }
        for d in trace.diagnostics.iter().filter(|d| d.severity == "error") {
            if let Some(i) = d.line.and_then(at) {
                l.error[i] = true;
            }
        }
        l
    }
}

/// The program's lines, the current one marked and kept in view; the
/// lines with an error in red, those that never ran dimmed.
pub(super) fn listing(frame: &mut Frame<'_>, area: Rect, trace: &Trace, marks: &Listing, sample: &Sample) {
    let lines = &trace.source.lines;
    let height = usize::from(area.height.saturating_sub(2));
    let current = sample.line.map(|l| l as usize);
    let first = current.map_or(0, |c| c.saturating_sub(1 + height / 2)).min(lines.len().saturating_sub(height));
    let number_w = lines.len().to_string().len();
    let shown: Vec<Line<'_>> = lines
        .iter()
        .enumerate()
        .skip(first)
        .take(height)
        .map(|(i, text)| {
            let n = i + 1;
            let here = current == Some(n);
            let times = marks.runs[i];
            let mut style = match () {
                _ if marks.error[i] => Style::new().fg(ERROR),
                _ if times == 0 && !text.trim().is_empty() => Style::new().fg(DIM),
                _ => Style::new(),
            };
            if here {
                style = style.add_modifier(Modifier::REVERSED | Modifier::BOLD);
            }
            let mut spans = vec![
                Span::styled(if here { "▶" } else { " " }, Style::new().fg(ARM)),
                Span::styled(format!("{n:>number_w$} "), Style::new().fg(DIM)),
                Span::styled(text.clone(), style),
            ];
            if times > 1 {
                spans.push(Span::styled(format!("  ×{times}"), Style::new().fg(DIM)));
            }
            Line::from(spans)
        })
        .collect();
    let title = format!(
        " {}: {} statement{} run{} ",
        trace.source.name,
        trace.segments.len(),
        if trace.segments.len() == 1 { "" } else { "s" },
        trace.cycle_start.map_or(String::new(), |c| format!(", cycling from {c}")),
    );
    frame.render_widget(Paragraph::new(shown).block(section(title)), area);
}
