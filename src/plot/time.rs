//! The picture over time: a panel a joint (link angles) or a motor
//! (counts), each over its limit band; the executed values (each motor at
//! its own speed, on the controller's time) over the straight line from
//! sample to sample, pale; a grey line where each statement's motion
//! starts, its line number above the panels.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::{DrawResult, Pen, colour, plain, span, text_style, text_width, tick};
use crate::trace::Trace;

pub(super) const KEY: &str = "Blue: as executed (pale: from sample to sample). Band: green within the limits, amber \
     the last 5% of the range, red beyond. Grey lines: where each statement's motion starts. Red: what failed.";

/// One panel: a joint's link angle or a motor's counts, and its range.
struct Panel {
    name: String,
    detail: String,
    lo: f64,
    hi: f64,
    /// At each sample.
    values: Vec<f64>,
    /// On the executed path: (t, value) at its corners.
    executed: Vec<(f64, f64)>,
}

fn panels(trace: &Trace, counts: bool) -> Vec<Panel> {
    let path = crate::trace::executed(trace, 0.0).unwrap_or_default();
    let robot = &trace.robot;
    let spoken = |name: &str| name.replace('_', " ");
    if !counts {
        return robot
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| Panel {
                name: spoken(&j.name),
                detail: format!("{} to {} degrees", tick(j.min_deg, 1), tick(j.max_deg, 1)),
                lo: j.min_deg,
                hi: j.max_deg,
                values: trace.samples.iter().map(|s| s.links_deg[i]).collect(),
                executed: path.iter().map(|e| (e.t, e.links_deg[i])).collect(),
            })
            .collect();
    }
    let mut motors: Vec<(rhino_drive::Motor, String)> =
        robot.motors.iter().zip(&robot.joints).map(|(m, j)| (m.motor, spoken(&j.name))).collect();
    motors.push((robot.gripper.motor, "gripper".to_string()));
    motors
        .into_iter()
        .map(|(motor, what)| {
            let letter = motor.to_string();
            let (lo, hi) = trace.limits.get(&letter).map_or((0.0, 0.0), |l| (f64::from(l.min), f64::from(l.max)));
            Panel {
                name: format!("motor {letter}"),
                detail: format!("{what}, {lo} to {hi}"),
                lo,
                hi,
                values: trace.samples.iter().map(|s| s.counts.get(&letter).copied().unwrap_or(0) as f64).collect(),
                executed: path.iter().map(|e| (e.t, e.counts[motor.index()])).collect(),
            }
        })
        .collect()
}

/// The line-number strip above the panels, the x axis below the last,
/// the panel names to the right, the tick labels to the left.
const STRIP: u32 = 24;
const X_AXIS: u32 = 44;
const NAMES: u32 = 170;
const Y_AXIS: u32 = 64;

pub(super) fn draw<DB: DrawingBackend>(
    body: &DrawingArea<DB, Shift>,
    pen: Pen,
    trace: &Trace,
    counts: bool,
) -> DrawResult<DB> {
    let panels = panels(trace, counts);
    let (w, h) = body.dim_in_pixel();
    let n = panels.len() as u32;
    let each = h.saturating_sub(STRIP + X_AXIS) / n;
    let t_end = trace.samples.last().map_or(0.0, |s| s.t);
    let t_end = if t_end > 0.0 { t_end } else { 1.0 };
    let spans: Vec<(f64, f64)> = trace.segments.iter().map(|s| span(trace, s)).collect();
    let flagged: Vec<bool> = trace.samples.iter().map(|s| s.flags.error.is_some()).collect();
    for (i, p) in panels.iter().enumerate() {
        let last = i as u32 == n - 1;
        let area = body.clone().shrink((0, STRIP + i as u32 * each), (w, each + if last { X_AXIS } else { 0 }));
        let values = p.values.iter().chain(p.executed.iter().map(|e| &e.1));
        let (data_lo, data_hi) = values.fold((p.lo, p.hi), |(a, b), &v| (a.min(v), b.max(v)));
        let (mut lo, mut hi) = (data_lo, data_hi);
        if hi - lo < 1e-9 {
            (lo, hi) = (lo - 1.0, hi + 1.0);
        }
        let pad = 0.06 * (hi - lo);
        let (lo, hi) = (lo - pad, hi + pad);
        let mut chart = ChartBuilder::on(&area)
            .margin_left(10)
            .margin_right(NAMES)
            .margin_top(3)
            .margin_bottom(3)
            .y_label_area_size(Y_AXIS)
            .x_label_area_size(if last { X_AXIS } else { 0 })
            .build_cartesian_2d(0.0..t_end, lo..hi)?;

        let rect = |a: f64, b: f64, c: RGBColor| Rectangle::new([(0.0, a), (t_end, b)], c.filled());
        let margin = 0.05 * (p.hi - p.lo);
        chart.draw_series([
            rect(lo, p.lo, colour::OUTSIDE),
            rect(p.hi, hi, colour::OUTSIDE),
            rect(p.lo, p.hi, colour::BAND),
            rect(p.lo, p.lo + margin, colour::NEAR),
            rect(p.hi - margin, p.hi, colour::NEAR),
        ])?;
        let (y_tick, x_tick) = (|v: &f64| tick(*v, 1), |v: &f64| tick(*v, 2));
        let mut mesh = chart.configure_mesh();
        mesh.disable_x_mesh()
            .max_light_lines(0)
            .bold_line_style(colour::GRID)
            .axis_style(colour::MUTED)
            .label_style(plain(14.0, colour::INK))
            .y_labels(5)
            .y_label_formatter(&y_tick)
            .x_labels(12)
            .x_label_formatter(&x_tick);
        if last {
            mesh.x_desc("time (s)").axis_desc_style(plain(14.0, colour::INK));
        }
        mesh.draw()?;
        for limit in [p.lo, p.hi] {
            chart.draw_series(std::iter::once(PathElement::new(vec![(0.0, limit), (t_end, limit)], colour::LIMIT)))?;
        }

        // Where each statement's motion starts, and the last one ends.
        let mut marks: Vec<f64> = spans.iter().map(|s| s.0).collect();
        marks.extend(spans.last().map(|s| s.1));
        marks.dedup();
        chart.draw_series(marks.iter().map(|&t| PathElement::new(vec![(t, lo), (t, hi)], colour::BOUNDARY)))?;
        for (seg, &(a, b)) in trace.segments.iter().zip(&spans) {
            if seg.error.is_none() {
                continue;
            }
            if b > a {
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(a, lo), (b, hi)],
                    colour::ERROR_SPAN.mix(0.35).filled(),
                )))?;
            }
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(a, lo), (a, hi)],
                colour::ERROR.stroke_width(2),
            )))?;
        }

        let points: Vec<(f64, f64)> = trace.samples.iter().zip(&p.values).map(|(s, &v)| (s.t, v)).collect();
        if p.executed.is_empty() {
            chart.draw_series(LineSeries::new(points.iter().copied(), colour::PATH.stroke_width(2)))?;
        } else {
            chart.draw_series(LineSeries::new(points.iter().copied(), colour::PLANNED.stroke_width(1)))?;
            chart.draw_series(LineSeries::new(p.executed.iter().copied(), colour::PATH.stroke_width(2)))?;
        }
        for run in runs(&flagged) {
            chart.draw_series(LineSeries::new(points[run].iter().copied(), colour::ERROR.stroke_width(3)))?;
        }
        chart.draw_series(
            points.iter().zip(&flagged).filter(|(_, f)| **f).map(|(&p, _)| Circle::new(p, 3, colour::ERROR.filled())),
        )?;

        let (right, top) = chart.backend_coord(&(t_end, hi));
        let base = body.get_base_pixel();
        let (x, y) = (right - base.0 + 12, top - base.1 + 2);
        pen.text(body, &p.name, (x, y), &text_style(18.0, colour::INK, HPos::Left, VPos::Top))?;
        pen.text(body, &p.detail, (x, y + 22), &text_style(14.0, colour::MUTED, HPos::Left, VPos::Top))?;
        if i == 0 {
            line_numbers(body, pen, &chart, trace, &spans, (t_end, hi))?;
        }
    }
    Ok(())
}

/// Runs of consecutive flagged samples, as index ranges.
fn runs(flags: &[bool]) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, &f) in flags.iter().chain(std::iter::once(&false)).enumerate() {
        match (f, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                out.push(s..i);
                start = None;
            }
            _ => {}
        }
    }
    out
}

/// Each statement's line number above the middle of its span, where it
/// fits: the failing ones first, then the others left to right, none
/// over another.
fn line_numbers<DB: DrawingBackend>(
    body: &DrawingArea<DB, Shift>,
    pen: Pen,
    chart: &ChartContext<
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    trace: &Trace,
    spans: &[(f64, f64)],
    top_right: (f64, f64),
) -> DrawResult<DB> {
    let base = body.get_base_pixel();
    let y = (STRIP / 2) as i32;
    let left = chart.backend_coord(&(0.0, top_right.1)).0 - base.0;
    let right = chart.backend_coord(&top_right).0 - base.0;
    pen.text(body, "line", (left - 8, y), &text_style(14.0, colour::MUTED, HPos::Right, VPos::Center))?;
    let mut order: Vec<usize> = (0..trace.segments.len()).collect();
    order.sort_by_key(|&i| trace.segments[i].error.is_none());
    let mut taken: Vec<(i32, i32)> = Vec::new();
    for i in order {
        let seg = &trace.segments[i];
        let (a, b) = spans[i];
        let x = chart.backend_coord(&((a + b) / 2.0, top_right.1)).0 - base.0;
        let c = if seg.error.is_some() { colour::ERROR } else { colour::INK };
        let style = text_style(14.0, c, HPos::Center, VPos::Center);
        let text = seg.line.to_string();
        let half = text_width(body, &text, &style) / 2 + 3;
        let (from, to) = ((x - half).max(left), (x + half).min(right));
        if taken.iter().any(|&(f, t)| from < t && f < to) {
            continue;
        }
        taken.push((from, to));
        pen.text(body, &text, (x, y), &style)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn runs_of_flags() {
        assert_eq!(super::runs(&[false, true, true, false, true]), vec![1..3, 4..5]);
        assert!(super::runs(&[]).is_empty());
    }
}
