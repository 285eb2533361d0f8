//! The side view (the arm's vertical plane, as the paper's CRT shows it)
//! and the top view: braille canvases of the table, the base, the tip's
//! executed path (over the straight line from sample to sample, dim), the
//! world's frames and the wire-frame arm.

use nalgebra::Point3;
use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::widgets::Block;
use ratatui::widgets::canvas::{Canvas, Circle, Context, Line, Points, Rectangle};

use super::labels::{Grid, Label};
use super::palette::{ARM, CARRIED, ERROR, FRAME, NEAR, OBJECT, PATH, PLANNED, TABLE, TARGET};
use super::scene::{BASE_RADIUS_MM, Part, Skeleton, facing, object_edges, origin};
use super::shown::Shown;
use super::state::State;
use crate::trace::{Sample, Trace};

/// The base's height on the table, as the page draws it.
const BASE_HEIGHT_MM: f64 = 26.0;

/// The colour of each part of the arm at a sample: red at an error, yellow
/// for a link near its limit.
fn ink(trace: &Trace, sample: &Sample, part: Part) -> Color {
    if sample.flags.error.is_some() {
        return ERROR;
    }
    let joint = match part {
        Part::Link(i) => i,
        Part::Gripper => trace.robot.joints.len() - 1,
    };
    let near = trace.robot.joints.get(joint).is_some_and(|j| sample.flags.near_limit.contains(&j.name));
    if near { NEAR } else { ARM }
}

/// A "+" one cell across, at (x, y).
fn cross(ctx: &mut Context<'_>, (x, y): (f64, f64), half: f64, color: Color) {
    ctx.draw(&Line::new(x - half, y, x + half, y, color));
    ctx.draw(&Line::new(x, y - half, x, y + half, color));
}

/// An "×" at (x, y).
fn saltire(ctx: &mut Context<'_>, (x, y): (f64, f64), half: f64, color: Color) {
    ctx.draw(&Line::new(x - half, y - half, x + half, y + half, color));
    ctx.draw(&Line::new(x - half, y + half, x + half, y - half, color));
}

fn polyline(ctx: &mut Context<'_>, points: &[(f64, f64)], color: Color) {
    for w in points.windows(2) {
        ctx.draw(&Line::new(w[0].0, w[0].1, w[1].0, w[1].1, color));
    }
}

/// What both views draw over their own background, each through its own
/// projection of the world onto its plane.
struct Overlay<'a> {
    trace: &'a Trace,
    sample: &'a Sample,
    skeleton: &'a Skeleton,
    /// One column of the canvas, mm.
    cell: f64,
    /// The labels, placed by [`Grid::labels`].
    labels: Vec<Label>,
}

impl Overlay<'_> {
    /// The work cell's objects where they are at this sample.
    fn objects(&self, ctx: &mut Context<'_>, project: &dyn Fn(&Point3<f64>) -> (f64, f64)) {
        for (a, b, carried) in object_edges(self.trace, self.sample.index) {
            let (a, b) = (project(&a), project(&b));
            ctx.draw(&Line::new(a.0, a.1, b.0, b.1, if carried { CARRIED } else { OBJECT }));
        }
    }

    fn arm(&self, ctx: &mut Context<'_>, project: &dyn Fn(&Point3<f64>) -> (f64, f64)) {
        for (a, b, part) in &self.skeleton.bones {
            let (a, b) = (project(a), project(b));
            let colour = ink(self.trace, self.sample, *part);
            ctx.draw(&Line::new(a.0, a.1, b.0, b.1, colour));
            if let Part::Link(i) = part
                && *i > 0
            {
                ctx.draw(&Circle::new(a.0, a.1, self.cell * 0.6, colour));
            }
        }
    }

    /// The current segment's target, and the pose the program failed at.
    fn targets(&self, ctx: &mut Context<'_>, project: &dyn Fn(&Point3<f64>) -> (f64, f64)) {
        for label in &self.labels {
            ctx.print(label.x, label.y, label.text.clone());
        }
        let segment = self.sample.segment.and_then(|k| self.trace.segments.get(k));
        if let Some(target) = segment.and_then(|g| g.target.as_ref()) {
            let (x, y) = project(&origin(target));
            ctx.draw(&Circle::new(x, y, self.cell, TARGET));
        }
        if let Some(f) = &self.trace.failed_target {
            let at = project(&origin(&f.pose));
            saltire(ctx, at, self.cell, ERROR);
        }
    }
}

/// The failed target's code, to label its mark with.
fn failure<'a>(
    trace: &'a Trace,
    project: &'a dyn Fn(&Point3<f64>) -> (f64, f64),
) -> impl Iterator<Item = ((f64, f64), &'a str, Style)> + 'a {
    trace.failed_target.iter().map(move |f| (project(&origin(&f.pose)), f.code.code, Style::new().fg(ERROR).bold()))
}

/// The side view: the plane of the arm, which turns with the waist; r is
/// the distance from the waist axis along the arm, z the height. Frames
/// are shown where the arm meets them when it faces them.
pub(super) fn side(
    frame: &mut Frame<'_>,
    area: Rect,
    trace: &Trace,
    state: &State,
    shown: &Shown,
    skeleton: &Skeleton,
) {
    let sample = &trace.samples[state.sample()];
    let title = format!(" Side, waist {:.1}° ", shown.links_deg[0]);
    let block = Block::bordered().title(title).border_style(Style::new().fg(TABLE));
    let inner = block.inner(area);
    let scene = &state.scene;
    let (xb, yb, cell) = scene.side.fit(inner.width, inner.height);
    let (sin, cos) = skeleton.waist.sin_cos();
    let in_plane = move |p: &Point3<f64>| (p.x * cos + p.y * sin, p.z);
    let labels = Grid { xb, yb, cols: inner.width, rows: inner.height }.labels(failure(trace, &facing));
    let overlay = Overlay { trace, sample, skeleton, cell, labels };
    let canvas = Canvas::default().block(block).marker(Marker::Braille).x_bounds(xb).y_bounds(yb).paint(|ctx| {
        ctx.draw(&Line::new(xb[0], 0.0, xb[1], 0.0, TABLE));
        let first_tick = (xb[0] / 100.0).ceil() as i64;
        for k in first_tick..=(xb[1] / 100.0).floor() as i64 {
            let x = k as f64 * 100.0;
            ctx.draw(&Line::new(x, 0.0, x, -cell, TABLE));
        }
        ctx.draw(&Rectangle::new(-BASE_RADIUS_MM, 0.0, 2.0 * BASE_RADIUS_MM, BASE_HEIGHT_MM, TABLE));
        polyline(ctx, &scene.side_planned, PLANNED);
        ctx.layer();
        polyline(ctx, &scene.side_path, PATH);
        for f in &trace.frames {
            cross(ctx, facing(&origin(&f.pose)), cell / 2.0, FRAME);
        }
        ctx.layer();
        overlay.objects(ctx, &in_plane);
        overlay.arm(ctx, &in_plane);
        overlay.targets(ctx, &|p| facing(p));
    });
    frame.render_widget(canvas, area);
}

/// The top view: x to the right, y up, the table's grid every 100 mm.
pub(super) fn top(frame: &mut Frame<'_>, area: Rect, trace: &Trace, state: &State, skeleton: &Skeleton) {
    let sample = &trace.samples[state.sample()];
    let block = Block::bordered().title(" Top, x → y ↑ ").border_style(Style::new().fg(TABLE));
    let inner = block.inner(area);
    let scene = &state.scene;
    let (xb, yb, cell) = scene.top.fit(inner.width, inner.height);
    let plan = |p: &Point3<f64>| (p.x, p.y);
    let grid: Vec<(f64, f64)> = ((xb[0] / 100.0).ceil() as i64..=(xb[1] / 100.0).floor() as i64)
        .flat_map(|i| {
            ((yb[0] / 100.0).ceil() as i64..=(yb[1] / 100.0).floor() as i64)
                .map(move |j| (i as f64 * 100.0, j as f64 * 100.0))
        })
        .collect();
    let names = trace.frames.iter().map(|f| (plan(&origin(&f.pose)), f.name.as_str(), Style::new().fg(FRAME)));
    let labels = Grid { xb, yb, cols: inner.width, rows: inner.height }.labels(failure(trace, &plan).chain(names));
    let overlay = Overlay { trace, sample, skeleton, cell, labels };
    let canvas = Canvas::default().block(block).marker(Marker::Braille).x_bounds(xb).y_bounds(yb).paint(|ctx| {
        ctx.draw(&Points::new(&grid, TABLE));
        ctx.draw(&Circle::new(0.0, 0.0, BASE_RADIUS_MM, TABLE));
        ctx.draw(&Line::new(0.0, 0.0, 160.0_f64.min(xb[1]), 0.0, Color::Red));
        ctx.draw(&Line::new(0.0, 0.0, 0.0, 160.0_f64.min(yb[1]), Color::Green));
        polyline(ctx, &scene.top_planned, PLANNED);
        ctx.layer();
        polyline(ctx, &scene.top_path, PATH);
        for f in &trace.frames {
            cross(ctx, plan(&origin(&f.pose)), cell / 2.0, FRAME);
        }
        ctx.layer();
        overlay.objects(ctx, &plan);
        overlay.arm(ctx, &plan);
        overlay.targets(ctx, &plan);
    });
    frame.render_widget(canvas, area);
}
