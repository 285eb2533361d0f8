//! The picture in space: the tip's executed path (the controller's
//! staircase in counts, corner to corner, over the straight line from
//! sample to sample, pale) and the arm at the end of each MOVE, projected
//! on a plane of the base frame, to scale (a millimetre is as long across
//! as up), with the world's places.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::{DrawResult, Pen, View, colour, plain, text_style, tick};
use crate::kin::Arm;
use crate::robot::Profile;
use crate::trace::Trace;
use rhino_drive::JOINTS;

pub(super) const KEY: &str = "Blue: the tip's executed path (pale: the line from sample to sample). Grey: the arm at \
     the end of each MOVE, labelled with its line (light grey: the start). +: the world's places. Red: what failed.";

type P3 = [f64; 3];

/// Base, shoulder, elbow, wrist and tip.
type Figure = [P3; 5];

fn project(view: View, p: P3) -> (f64, f64) {
    match view {
        View::Top => (p[0], p[1]),
        View::Side => (p[0], p[2]),
        View::Front => (p[1], p[2]),
    }
}

fn axes(view: View) -> (&'static str, &'static str) {
    match view {
        View::Top => ("x (mm)", "y (mm)"),
        View::Side => ("x (mm)", "z (mm)"),
        View::Front => ("y (mm)", "z (mm)"),
    }
}

/// The arm's points at link angles `links_deg`: the shoulder is the first
/// link's frame origin, the rest [`Arm::points`].
fn figure(arm: &Arm, robot: &rhino_drive::Profile, links_deg: &[f64; JOINTS]) -> Figure {
    let q: [f64; JOINTS] = links_deg.map(f64::to_radians);
    let waist = &robot.joints[0];
    let (s, c) = (q[0] + waist.offset_deg.to_radians()).sin_cos();
    let shoulder = [waist.a_mm * c, waist.a_mm * s, waist.d_mm];
    let p = arm.points(&q);
    let xyz = |p: nalgebra::Point3<f64>| [p.x, p.y, p.z];
    [[0.0; 3], shoulder, xyz(p.elbow), xyz(p.wrist), xyz(p.tcp)]
}

/// An arm to draw: where, its label (a line number, or `start`), and
/// whether its statement failed.
struct Pose {
    figure: Figure,
    label: String,
    failed: bool,
}

fn poses(trace: &Trace) -> Vec<Pose> {
    let arm = Arm::new(&Profile::from_drive(trace.robot.clone()));
    let mut out = Vec::new();
    if let Some(s) = trace.samples.first() {
        out.push(Pose { figure: figure(&arm, &trace.robot, &s.links_deg), label: "start".into(), failed: false });
    }
    for seg in trace.segments.iter().filter(|s| (s.kind == "move" || s.kind == "moves") && s.samples > 0) {
        let Some(s) = trace.samples.get(seg.first_sample + seg.samples - 1) else { continue };
        out.push(Pose {
            figure: figure(&arm, &trace.robot, &s.links_deg),
            label: seg.line.to_string(),
            failed: seg.error.is_some(),
        });
    }
    out
}

/// A failed MOVE's target further than this from the base is not drawn
/// (the picture would be all margin); the foot still tells of it.
const FAR_MM: f64 = 5000.0;

const MARGIN: u32 = 12;
const X_AXIS: u32 = 48;
const Y_AXIS: u32 = 70;

pub(super) fn draw<DB: DrawingBackend>(
    body: &DrawingArea<DB, Shift>,
    pen: Pen,
    trace: &Trace,
    view: View,
) -> DrawResult<DB> {
    let poses = poses(trace);
    let tips: Vec<(f64, f64)> =
        trace.samples.iter().map(|s| project(view, [s.tip[0][3], s.tip[1][3], s.tip[2][3]])).collect();
    let executed: Option<Vec<(f64, f64)>> = crate::trace::executed(trace, 0.0)
        .map(|points| points.iter().map(|e| project(view, [e.tip[0][3], e.tip[1][3], e.tip[2][3]])).collect());
    let places: Vec<(String, (f64, f64))> = trace
        .frames
        .iter()
        .map(|f| (f.name.clone(), project(view, [f.pose[0][3], f.pose[1][3], f.pose[2][3]])))
        .collect();
    let failed_target = trace.failed_target.as_ref().and_then(|f| {
        let p = [f.pose[0][3], f.pose[1][3], f.pose[2][3]];
        let near = p.iter().map(|v| v * v).sum::<f64>().sqrt() < FAR_MM;
        let line = trace.segments.get(f.segment).map_or(0, |s| s.line);
        near.then(|| (project(view, p), format!("line {line}: {}", f.code)))
    });

    let mut all: Vec<(f64, f64)> = vec![(0.0, 0.0)];
    all.extend(&tips);
    all.extend(executed.iter().flatten());
    all.extend(poses.iter().flat_map(|p| p.figure.iter().map(|&q| project(view, q))));
    all.extend(places.iter().map(|p| p.1));
    all.extend(failed_target.iter().map(|f| f.0));
    let (x0, x1, y0, y1) = all.iter().fold((f64::MAX, f64::MIN, f64::MAX, f64::MIN), |(a, b, c, d), &(x, y)| {
        (a.min(x), b.max(x), c.min(y), d.max(y))
    });

    // One scale on both axes: measure the plotting area, then widen the
    // shorter range to fill it.
    let builder = || {
        let mut b = ChartBuilder::on(body);
        b.margin(MARGIN).margin_right(3 * MARGIN).y_label_area_size(Y_AXIS).x_label_area_size(X_AXIS);
        b
    };
    let (pw, ph) = builder().build_cartesian_2d(0.0..1.0, 0.0..1.0)?.plotting_area().dim_in_pixel();
    let (pw, ph) = (f64::from(pw.max(1)), f64::from(ph.max(1)));
    let pad = 0.08 * (x1 - x0).max(y1 - y0).max(100.0);
    let (dx, dy) = (x1 - x0 + 2.0 * pad, y1 - y0 + 2.0 * pad);
    let mm_per_px = (dx / pw).max(dy / ph);
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let (hx, hy) = (mm_per_px * pw / 2.0, mm_per_px * ph / 2.0);
    let (xr, yr) = ((cx - hx)..(cx + hx), (cy - hy)..(cy + hy));
    let mut chart = builder().build_cartesian_2d(xr.clone(), yr.clone())?;
    // Text, written last, over every line.
    let mut labels: Vec<Label> = Vec::new();

    let (x_desc, y_desc) = axes(view);
    let fmt = |v: &f64| tick(*v, 0);
    chart
        .configure_mesh()
        .max_light_lines(0)
        .bold_line_style(colour::GRID)
        .axis_style(colour::MUTED)
        .label_style(plain(14.0, colour::INK))
        .axis_desc_style(plain(14.0, colour::INK))
        .x_labels(10)
        .y_labels(10)
        .x_label_formatter(&fmt)
        .y_label_formatter(&fmt)
        .x_desc(x_desc)
        .y_desc(y_desc)
        .draw()?;

    if view == View::Top {
        chart.draw_series(std::iter::once(Circle::new((0.0, 0.0), 9, colour::TABLE.filled())))?;
    } else if yr.start < 0.0 {
        chart.draw_series(std::iter::once(Rectangle::new(
            [(xr.start, yr.start), (xr.end, 0.0)],
            colour::TABLE.filled(),
        )))?;
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(xr.start, 0.0), (xr.end, 0.0)],
            colour::MUTED.stroke_width(2),
        )))?;
        labels.push(Label {
            text: "table".into(),
            at: (xr.start, 0.0),
            by: (8, 6),
            style: text_style(14.0, colour::MUTED, HPos::Left, VPos::Top),
        });
    }

    let px = |at: &(f64, f64)| chart.backend_coord(at);
    for (at, names) in clusters(places.iter().map(|(name, at)| (*at, name.as_str())), px) {
        chart.draw_series(std::iter::once(Cross::new(at, 5, colour::MUTED.stroke_width(2))))?;
        labels.push(Label {
            text: names.join(", "),
            at,
            by: (-8, 4),
            style: text_style(14.0, colour::MUTED, HPos::Right, VPos::Top),
        });
    }

    for (i, pose) in poses.iter().enumerate() {
        let c = match (i, pose.failed) {
            (_, true) => colour::ERROR,
            (0, _) => colour::START,
            _ => colour::ARM,
        };
        let points: Vec<(f64, f64)> = pose.figure.iter().map(|&q| project(view, q)).collect();
        chart.draw_series(pieces(&points, c.stroke_width(3)))?;
        chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, c.filled())))?;
    }

    match &executed {
        Some(path) => {
            chart.draw_series(pieces(&tips, colour::PLANNED.stroke_width(1)))?;
            chart.draw_series(pieces(path, colour::PATH.stroke_width(2)))?;
        }
        None => {
            chart.draw_series(pieces(&tips, colour::PATH.stroke_width(2)))?;
        }
    }
    let flagged: Vec<(f64, f64)> =
        trace.samples.iter().zip(&tips).filter(|(s, _)| s.flags.error.is_some()).map(|(_, &p)| p).collect();
    chart.draw_series(flagged.iter().map(|&p| Circle::new(p, 4, colour::ERROR.filled())))?;

    if let Some((at, label)) = &failed_target {
        chart.draw_series(std::iter::once(Cross::new(*at, 8, colour::ERROR.stroke_width(3))))?;
        labels.push(Label {
            text: label.clone(),
            at: *at,
            by: (10, -10),
            style: text_style(14.0, colour::ERROR, HPos::Left, VPos::Bottom),
        });
    }

    // Labels at the tips, one for arms whose tips fall within a few
    // pixels of each other (the same place approached and left).
    let px = |at: &(f64, f64)| chart.backend_coord(at);
    for (at, members) in clusters(poses.iter().map(|p| (project(view, p.figure[4]), p)), px) {
        let text = members.iter().map(|p| p.label.as_str()).collect::<Vec<_>>().join(", ");
        let c = if members.iter().any(|p| p.failed) { colour::ERROR } else { colour::INK };
        labels.push(Label { text, at, by: (8, -8), style: text_style(14.0, c, HPos::Left, VPos::Bottom) });
    }
    let base = body.get_base_pixel();
    for l in &labels {
        let (x, y) = chart.backend_coord(&l.at);
        pen.text(body, &l.text, (x - base.0 + l.by.0, y - base.1 + l.by.1), &l.style)?;
    }
    Ok(())
}

/// Text at a point of the picture, moved by pixels.
struct Label {
    text: String,
    at: (f64, f64),
    by: (i32, i32),
    style: TextStyle<'static>,
}

/// Points this close on the picture share one label.
const NEAR_PX: i32 = 14;

/// Items that share a label, and where it goes.
type Group<T> = ((f64, f64), Vec<T>);

/// `items` grouped by where they fall on the picture (`px`), each group at
/// its first's point, in the order they came.
fn clusters<T>(items: impl Iterator<Item = ((f64, f64), T)>, px: impl Fn(&(f64, f64)) -> (i32, i32)) -> Vec<Group<T>> {
    let mut pixels: Vec<(i32, i32)> = Vec::new();
    let mut out: Vec<Group<T>> = Vec::new();
    for (at, item) in items {
        let p = px(&at);
        match pixels.iter().position(|c| (c.0 - p.0).abs() <= NEAR_PX && (c.1 - p.1).abs() <= NEAR_PX) {
            Some(i) => out[i].1.push(item),
            None => {
                pixels.push(p);
                out.push((at, vec![item]));
            }
        }
    }
    out
}

/// A polyline as its segments, each drawn alone: the bitmap backend fills
/// a wide polyline as one polygon, which leaves holes where the line
/// doubles back on itself (down to a pin and up again).
fn pieces(points: &[(f64, f64)], style: ShapeStyle) -> impl Iterator<Item = PathElement<(f64, f64)>> + '_ {
    points.windows(2).filter(|w| w[0] != w[1]).map(move |w| PathElement::new(vec![w[0], w[1]], style))
}
