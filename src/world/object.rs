//! `[objects.NAME]`: the work cell's solids (the paper's "arrangement of
//! the robot and the objects"), and `[cell]`, the settings of the checks
//! against them. Read after the frames, which objects are placed at.
//!
//! An object's own frame is the centre of a box's or a cylinder's bottom
//! face (the solid extends along its +z) and a sphere's centre. A box may
//! have blind or through holes, each a square opening as wide as the hole,
//! running along the box's z from the face the hole's frame lies on: the
//! box is stored as the boxes around its openings.

use std::collections::HashMap;

use nalgebra::{Isometry3, Rotation3, Translation3};
use toml::Spanned;
use toml::de::{DeTable, DeValue};

use super::value::{self, span};
use super::{Frame, bound};
use crate::diag::{Diagnostic, Diagnostics, codes};
use crate::geom::{self, Pose, Shape, Solid};
use crate::span::{FileId, Span};
use crate::suggest::did_you_mean;

const OBJECT_KEYS: &[&str] =
    &["shape", "size", "radius", "height", "at", "position", "rpy", "grasp", "movable", "holes"];
const HOLE_KEYS: &[&str] = &["at", "diameter", "depth"];
const CELL_KEYS: &[&str] = &["clearance_mm", "grasp_mm", "grasp_deg", "grasp_contact_mm"];
const SHAPES: &[&str] = &["box", "cylinder", "sphere"];

/// How far two objects may overlap where the world file puts them: what a
/// hand-typed position rounds to.
pub const OVERLAP_MM: f64 = 0.1;

/// The shape as the world file gives it, mm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ObjectShape {
    Box { size: [f64; 3] },
    Cylinder { radius: f64, height: f64 },
    Sphere { radius: f64 },
}

impl ObjectShape {
    pub fn name(&self) -> &'static str {
        match self {
            ObjectShape::Box { .. } => "box",
            ObjectShape::Cylinder { .. } => "cylinder",
            ObjectShape::Sphere { .. } => "sphere",
        }
    }
}

#[derive(Clone, Debug)]
pub struct Object {
    pub name: String,
    /// The table header's name.
    pub span: Span,
    pub shape: ObjectShape,
    /// The object's frame at the start, in the base frame.
    pub pose: Isometry3<f64>,
    /// The solids it is made of, in its own frame (one, or the boxes
    /// around a box's holes).
    pub(crate) parts: Vec<Solid>,
    /// A box's holes as the openings cut from it, in its own frame (for
    /// drawing: the parts are what is checked).
    pub(crate) openings: Vec<Solid>,
    /// Where the gripper takes it, in the object's own frame.
    pub grasp: Option<Isometry3<f64>>,
    pub movable: bool,
}

impl Object {
    /// Its solids where the object is at `pose`.
    pub(crate) fn solids_at(&self, pose: &Pose) -> impl Iterator<Item = Solid> + '_ {
        let pose = *pose;
        self.parts.iter().map(move |s| Solid { shape: s.shape, pose: pose.then(&s.pose) })
    }

    /// The one solid that holds all its parts, where the object is at
    /// `pose`, for an object made of more than one: nothing nearer than it
    /// is nearer than any part.
    pub(crate) fn hull_at(&self, pose: &Pose) -> Option<Solid> {
        (self.parts.len() > 1).then(|| {
            let s = outline(self);
            Solid { shape: s.shape, pose: pose.then(&s.pose) }
        })
    }
}

/// The checks' settings (`[cell]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellSettings {
    /// A link passing nearer an object than this is warned about.
    pub clearance_mm: f64,
    /// How near a movable object's grasp frame must be to the tip, and
    /// how little turned, for a CLOSE to take it.
    pub grasp_mm: f64,
    pub grasp_deg: f64,
    /// How deep a finger may press into the part a CLOSE takes, in the
    /// motion just before it (the last approach).
    pub grasp_contact_mm: f64,
}

impl Default for CellSettings {
    fn default() -> Self {
        CellSettings { clearance_mm: 5.0, grasp_mm: 2.0, grasp_deg: 2.0, grasp_contact_mm: 1.0 }
    }
}

pub(super) fn settings(file: FileId, t: &DeTable<'_>, diags: &mut Diagnostics) -> CellSettings {
    let mut s = CellSettings::default();
    for (k, v) in t.iter() {
        let key = k.get_ref().as_ref();
        let slot = match key {
            "clearance_mm" => &mut s.clearance_mm,
            "grasp_mm" => &mut s.grasp_mm,
            "grasp_deg" => &mut s.grasp_deg,
            "grasp_contact_mm" => &mut s.grasp_contact_mm,
            other => {
                diags.push(super::unknown_key(file, k, other, CELL_KEYS, "in [cell]"));
                continue;
            }
        };
        match value::number(file, v, key) {
            Ok(n) if n.value.is_finite() && n.value >= 0.0 && n.value <= 1000.0 => *slot = n.value,
            Ok(n) => diags.push(
                Diagnostic::error(codes::OBJECT_SIZE, format!("`{key}` must be between 0 and 1000, not {}", n.text))
                    .with_label(n.span, "out of range"),
            ),
            Err(d) => diags.push(d),
        }
    }
    s
}

/// An object before its frames are resolved.
pub(super) struct PendingObject<'a> {
    name: String,
    span: Span,
    table: &'a DeTable<'a>,
}

pub(super) fn pending<'a>(file: FileId, t: &'a DeTable<'a>, diags: &mut Diagnostics) -> Vec<PendingObject<'a>> {
    let mut out = Vec::new();
    for (k, v) in t.iter() {
        let name = k.get_ref().to_string();
        match value::table(file, v, &format!("objects.{name}")) {
            Ok(table) => out.push(PendingObject { name, span: span(file, k.span()), table }),
            Err(d) => diags.push(d),
        }
    }
    out
}

/// Every object, checked against the frames; then that none overlaps
/// another, or the table, where it starts.
pub(super) fn resolve(
    file: FileId,
    pending: Vec<PendingObject<'_>>,
    frames: &[Frame],
    diags: &mut Diagnostics,
) -> Vec<Object> {
    let index: HashMap<String, &Frame> = frames.iter().map(|f| (f.key.clone(), f)).collect();
    let objects: Vec<Object> = pending.iter().filter_map(|p| object(file, p, &index, frames, diags)).collect();
    overlaps(&objects, diags);
    objects
}

fn get<'a>(t: &'a DeTable<'a>, key: &str) -> Option<&'a Spanned<DeValue<'a>>> {
    t.iter().find(|(k, _)| k.get_ref() == key).map(|(_, v)| v)
}

fn object(
    file: FileId,
    p: &PendingObject<'_>,
    index: &HashMap<String, &Frame>,
    frames: &[Frame],
    diags: &mut Diagnostics,
) -> Option<Object> {
    let (name, t) = (&p.name, p.table);
    let mut ok = true;
    for (k, _) in t.iter() {
        if !OBJECT_KEYS.contains(&k.get_ref().as_ref()) {
            diags.push(super::unknown_key(file, k, k.get_ref(), OBJECT_KEYS, &format!("in object `{name}`")));
            ok = false;
        }
    }
    let shape = shape(file, name, p.span, t, diags);
    let pose = placement(file, name, p.span, t, index, frames, diags);
    let grasp = get(t, "grasp").map(|v| frame_expr(file, v, "grasp", index, frames, diags));
    let movable = match get(t, "movable") {
        Some(v) => value::boolean(file, v, "movable").map_err(|d| diags.push(d)).ok(),
        None => Some(false),
    };
    let (shape, pose, movable) = (shape?, pose?, movable?);
    let grasp = match grasp {
        Some(g) => Some(pose.inverse() * g?),
        None => None,
    };
    if grasp.is_some() && !movable {
        diags.push(
            Diagnostic::error(codes::OBJECT_SHAPE, format!("object `{name}` has a grasp frame but is not movable"))
                .with_label(p.span, "a fixed object never moves, so nothing grasps it")
                .with_help("add `movable = true`, or remove `grasp`"),
        );
        ok = false;
    }
    let (parts, openings) = match (shape, get(t, "holes")) {
        (ObjectShape::Box { size }, Some(h)) => holes(file, name, size, &pose, h, index, frames, diags)?,
        (_, Some(h)) => {
            diags.push(
                Diagnostic::error(
                    codes::OBJECT_HOLE,
                    format!("object `{name}` is a {}: only a box has holes", shape.name()),
                )
                .with_label(span(file, h.span()), "holes here"),
            );
            return None;
        }
        (shape, None) => (vec![solid(shape)], Vec::new()),
    };
    ok.then(|| Object { name: name.clone(), span: p.span, shape, pose, parts, openings, grasp, movable })
}

/// The one solid of an object without holes, in its own frame.
fn solid(shape: ObjectShape) -> Solid {
    let lifted = |h: f64| Pose { t: [0.0, 0.0, h / 2.0], ..Pose::IDENTITY };
    match shape {
        ObjectShape::Box { size } => Solid { shape: Shape::Box { half: size.map(|x| x / 2.0) }, pose: lifted(size[2]) },
        ObjectShape::Cylinder { radius, height } => {
            Solid { shape: Shape::Cylinder { radius, half_height: height / 2.0 }, pose: lifted(height) }
        }
        ObjectShape::Sphere { radius } => Solid { shape: Shape::Sphere { radius }, pose: Pose::IDENTITY },
    }
}

/// A positive, finite length (at most the workspace bound).
fn length(file: FileId, object: &str, v: &Spanned<DeValue<'_>>, key: &str) -> Result<f64, Diagnostic> {
    let n = value::number(file, v, key)?;
    if n.value.is_finite() && n.value > 0.0 && n.value <= bound::WORKSPACE_MM {
        Ok(n.value)
    } else {
        Err(Diagnostic::error(
            codes::OBJECT_SIZE,
            format!("object `{object}`: `{key}` must be a positive length in mm, not {}", n.text),
        )
        .with_label(n.span, "not a positive length")
        .with_help("sizes are in mm, greater than 0"))
    }
}

fn shape(file: FileId, name: &str, at: Span, t: &DeTable<'_>, diags: &mut Diagnostics) -> Option<ObjectShape> {
    let Some(v) = get(t, "shape") else {
        diags.push(
            Diagnostic::error(codes::OBJECT_SHAPE, format!("object `{name}` has no shape"))
                .with_label(at, "no `shape` here")
                .with_help(
                    "add `shape = \"box\"` (with `size`), \"cylinder\" (`radius`, `height`) or \"sphere\" (`radius`)",
                ),
        );
        return None;
    };
    let kind = value::string(file, v, "shape").map_err(|d| diags.push(d)).ok()?;
    let needs: &[&str] = match kind {
        "box" => &["size"],
        "cylinder" => &["radius", "height"],
        "sphere" => &["radius"],
        other => {
            let help = did_you_mean(other, SHAPES.iter().copied())
                .unwrap_or_else(|| "the shapes are \"box\", \"cylinder\" and \"sphere\"".into());
            diags.push(
                Diagnostic::error(codes::OBJECT_SHAPE, format!("object `{name}`: unknown shape \"{other}\""))
                    .with_label(span(file, v.span()), "not a shape")
                    .with_help(help),
            );
            return None;
        }
    };
    let mut ok = true;
    for key in ["size", "radius", "height"] {
        match (get(t, key), needs.contains(&key)) {
            (None, true) => {
                diags.push(
                    Diagnostic::error(codes::OBJECT_SHAPE, format!("object `{name}`: a {kind} needs `{key}`"))
                        .with_label(at, format!("missing `{key}`"))
                        .with_help(format!(
                            "a {kind} takes {}",
                            needs.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(" and ")
                        )),
                );
                ok = false;
            }
            (Some(v), false) => {
                diags.push(
                    Diagnostic::error(codes::OBJECT_SHAPE, format!("object `{name}`: a {kind} has no `{key}`"))
                        .with_label(span(file, v.span()), format!("not a key of a {kind}"))
                        .with_help(format!(
                            "a {kind} takes {}",
                            needs.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(" and ")
                        )),
                );
                ok = false;
            }
            _ => {}
        }
    }
    if !ok {
        return None;
    }
    let mut len =
        |key: &str| length(file, name, get(t, key).expect("checked present"), key).map_err(|d| diags.push(d)).ok();
    match kind {
        "box" => {
            let v = get(t, "size").expect("checked present");
            let nums = value::vec3(file, v, "size", "[x, y, z] in mm").map_err(|d| diags.push(d)).ok()?;
            let mut size = [0.0; 3];
            let mut ok = true;
            for (slot, n) in size.iter_mut().zip(&nums) {
                if n.value.is_finite() && n.value > 0.0 && n.value <= bound::WORKSPACE_MM {
                    *slot = n.value;
                } else {
                    diags.push(
                        Diagnostic::error(
                            codes::OBJECT_SIZE,
                            format!(
                                "object `{name}`: every side of `size` must be a positive length in mm, not {}",
                                n.text
                            ),
                        )
                        .with_label(n.span, "not a positive length")
                        .with_help("sizes are in mm, greater than 0"),
                    );
                    ok = false;
                }
            }
            ok.then_some(ObjectShape::Box { size })
        }
        "cylinder" => {
            let (radius, height) = (len("radius"), len("height"));
            Some(ObjectShape::Cylinder { radius: radius?, height: height? })
        }
        _ => Some(ObjectShape::Sphere { radius: len("radius")? }),
    }
}

/// `at = "FRAME ..."` (frames composed, as a define) or `position` + `rpy`.
fn placement(
    file: FileId,
    name: &str,
    at_span: Span,
    t: &DeTable<'_>,
    index: &HashMap<String, &Frame>,
    frames: &[Frame],
    diags: &mut Diagnostics,
) -> Option<Isometry3<f64>> {
    match (get(t, "at"), get(t, "position"), get(t, "rpy")) {
        (Some(v), None, None) => frame_expr(file, v, "at", index, frames, diags),
        (None, Some(p), Some(r)) => {
            let p = value::vec3(file, p, "position", "[x, y, z] in mm")
                .map_err(|d| vec![d])
                .and_then(|n| bound::position(name, "position", &n));
            let r = value::vec3(file, r, "rpy", "[roll, pitch, yaw] in degrees")
                .map_err(|d| vec![d])
                .and_then(|n| bound::angles(name, &n));
            match (p, r) {
                (Ok(p), Ok(r)) => {
                    let rot = Rotation3::from_euler_angles(r[0].to_radians(), r[1].to_radians(), r[2].to_radians());
                    Some(Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), rot.into()))
                }
                (p, r) => {
                    diags.extend(p.err().into_iter().chain(r.err()).flatten());
                    None
                }
            }
        }
        (at, p, r) => {
            let d = if at.is_some() {
                Diagnostic::error(
                    codes::OBJECT_SHAPE,
                    format!("object `{name}` is placed twice: by `at` and by `position`/`rpy`"),
                )
                .with_label(at_span, "an object takes one placement")
                .with_help("keep `at`, or `position` and `rpy`")
            } else if p.is_some() || r.is_some() {
                let missing = if p.is_some() { "rpy" } else { "position" };
                Diagnostic::error(codes::OBJECT_SHAPE, format!("object `{name}` lacks `{missing}`"))
                    .with_label(at_span, format!("missing `{missing}`"))
                    .with_help("an inline placement takes both `position` and `rpy`")
            } else {
                Diagnostic::error(codes::OBJECT_SHAPE, format!("object `{name}` is not placed"))
                    .with_label(at_span, "no `at`, and no `position` and `rpy`")
                    .with_help("add `at = \"FRAME\"`, or `position = [x, y, z]` and `rpy = [roll, pitch, yaw]`")
            };
            diags.push(d);
            None
        }
    }
}

/// A string of frame names, composed left to right (`"pin1 grasp"`).
fn frame_expr(
    file: FileId,
    v: &Spanned<DeValue<'_>>,
    key: &str,
    index: &HashMap<String, &Frame>,
    frames: &[Frame],
    diags: &mut Diagnostics,
) -> Option<Isometry3<f64>> {
    let text = value::string(file, v, key).map_err(|d| diags.push(d)).ok()?;
    let whole = span(file, v.span());
    let words: Vec<&str> = text.split_whitespace().collect();
    if words.is_empty() {
        diags.push(
            Diagnostic::error(codes::OBJECT_FRAME, format!("`{key}` names no frame"))
                .with_label(whole, "empty")
                .with_help(format!("name a frame of the world file, or frames to compose: {key} = \"pin1 grasp\"")),
        );
        return None;
    }
    let mut t = Isometry3::identity();
    let mut ok = true;
    for w in words {
        match index.get(&crate::name::key(w)) {
            Some(f) => t *= f.transform,
            None => {
                let help = did_you_mean(w, frames.iter().map(|f| f.name.as_str()));
                diags.push(
                    Diagnostic::error(codes::OBJECT_FRAME, format!("`{key}` names `{w}`, which is not a frame"))
                        .with_label(whole, "no frame of this name")
                        .with_help_opt(help),
                );
                ok = false;
            }
        }
    }
    ok.then_some(t)
}

/// A box's parts around its holes: the box cut along x, y and z at every
/// opening's sides and bottom, the cells in no opening kept, and kept
/// cells above each other merged.
#[allow(clippy::too_many_arguments)]
fn holes(
    file: FileId,
    name: &str,
    size: [f64; 3],
    pose: &Isometry3<f64>,
    v: &Spanned<DeValue<'_>>,
    index: &HashMap<String, &Frame>,
    frames: &[Frame],
    diags: &mut Diagnostics,
) -> Option<(Vec<Solid>, Vec<Solid>)> {
    let DeValue::Array(items) = v.get_ref() else {
        diags.push(
            Diagnostic::error(codes::BAD_VALUE, "`holes` must be an array of tables")
                .with_label(span(file, v.span()), "expected [{ at = \"FRAME\", diameter = 18 }]"),
        );
        return None;
    };
    // Each opening: x and y ranges, z range, in the object's frame.
    let mut openings: Vec<([f64; 2], [f64; 2], [f64; 2])> = Vec::new();
    let mut ok = true;
    for item in items {
        let Ok(h) = value::table(file, item, "holes").map_err(|d| diags.push(d)) else {
            ok = false;
            continue;
        };
        let here = span(file, item.span());
        for (k, _) in h.iter() {
            if !HOLE_KEYS.contains(&k.get_ref().as_ref()) {
                diags.push(super::unknown_key(file, k, k.get_ref(), HOLE_KEYS, &format!("in a hole of `{name}`")));
                ok = false;
            }
        }
        let (Some(at), Some(dia)) = (get(h, "at"), get(h, "diameter")) else {
            diags.push(
                Diagnostic::error(codes::OBJECT_HOLE, format!("a hole of `{name}` needs `at` and `diameter`"))
                    .with_label(here, "in this hole")
                    .with_help("{ at = \"hole1\", diameter = 18, depth = 20 }"),
            );
            ok = false;
            continue;
        };
        let centre = frame_expr(file, at, "at", index, frames, diags);
        let d = length(file, name, dia, "diameter").map_err(|e| diags.push(e)).ok();
        let depth = match get(h, "depth") {
            Some(v) => length(file, name, v, "depth").map_err(|e| diags.push(e)).ok(),
            None => Some(size[2]),
        };
        let (Some(centre), Some(d), Some(depth)) = (centre, d, depth) else {
            ok = false;
            continue;
        };
        let c = (pose.inverse() * centre).translation.vector;
        let on_bottom = c.z.abs() <= OVERLAP_MM;
        let on_top = (c.z - size[2]).abs() <= OVERLAP_MM;
        let within = c.x.abs() + d / 2.0 <= size[0] / 2.0 && c.y.abs() + d / 2.0 <= size[1] / 2.0;
        if !(on_bottom || on_top) || !within || depth > size[2] + OVERLAP_MM {
            let why = if !(on_bottom || on_top) {
                format!("its frame is {:.1} mm from the box's bottom face along the box's z, not on a face", c.z)
            } else if !within {
                format!(
                    "a {d} mm opening at [{:.1}, {:.1}] leaves the box's {} × {} mm face",
                    c.x, c.y, size[0], size[1]
                )
            } else {
                format!("it is {depth} mm deep in a box {} mm high", size[2])
            };
            diags.push(
                Diagnostic::error(codes::OBJECT_HOLE, format!("a hole of `{name}` does not fit the box: {why}"))
                    .with_label(here, "this hole")
                    .with_help("a hole's frame lies on the box's top or bottom face, its opening within that face"),
            );
            ok = false;
            continue;
        }
        let z = if on_bottom { [0.0, depth.min(size[2])] } else { [size[2] - depth.min(size[2]), size[2]] };
        openings.push(([c.x - d / 2.0, c.x + d / 2.0], [c.y - d / 2.0, c.y + d / 2.0], z));
    }
    if !ok {
        return None;
    }
    let cuts = |lo: f64, hi: f64, extra: &mut dyn Iterator<Item = f64>| {
        let mut v: Vec<f64> = [lo, hi].into_iter().chain(extra.filter(|x| *x > lo && *x < hi)).collect();
        v.sort_by(f64::total_cmp);
        v.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        v
    };
    let xs = cuts(-size[0] / 2.0, size[0] / 2.0, &mut openings.iter().flat_map(|o| o.0));
    let ys = cuts(-size[1] / 2.0, size[1] / 2.0, &mut openings.iter().flat_map(|o| o.1));
    let zs = cuts(0.0, size[2], &mut openings.iter().flat_map(|o| o.2));
    let inside = |x: f64, y: f64, z: f64| {
        openings.iter().any(|(ox, oy, oz)| ox[0] < x && x < ox[1] && oy[0] < y && y < oy[1] && oz[0] < z && z < oz[1])
    };
    let mut parts = Vec::new();
    for xw in xs.windows(2) {
        for yw in ys.windows(2) {
            let (cx, cy) = ((xw[0] + xw[1]) / 2.0, (yw[0] + yw[1]) / 2.0);
            let mut run: Option<f64> = None;
            for (k, zw) in zs.windows(2).enumerate() {
                let solid = !inside(cx, cy, (zw[0] + zw[1]) / 2.0);
                if solid && run.is_none() {
                    run = Some(zw[0]);
                }
                let last = k + 2 == zs.len();
                if let Some(z0) = run.filter(|_| !solid || last) {
                    let z1 = if solid { zw[1] } else { zw[0] };
                    let half = [(xw[1] - xw[0]) / 2.0, (yw[1] - yw[0]) / 2.0, (z1 - z0) / 2.0];
                    parts.push(Solid {
                        shape: Shape::Box { half },
                        pose: Pose { t: [cx, cy, (z0 + z1) / 2.0], ..Pose::IDENTITY },
                    });
                    run = None;
                }
            }
        }
    }
    let cut = openings
        .iter()
        .map(|(x, y, z)| {
            let half = [(x[1] - x[0]) / 2.0, (y[1] - y[0]) / 2.0, (z[1] - z[0]) / 2.0];
            let t = [(x[0] + x[1]) / 2.0, (y[0] + y[1]) / 2.0, (z[0] + z[1]) / 2.0];
            Solid { shape: Shape::Box { half }, pose: Pose { t, ..Pose::IDENTITY } }
        })
        .collect();
    Some((parts, cut))
}

/// The object as the world file gives it, in its own frame: what is drawn.
pub(crate) fn outline(o: &Object) -> Solid {
    solid(o.shape)
}

/// Two objects overlapping, or one sunk in the table, where they start.
fn overlaps(objects: &[Object], diags: &mut Diagnostics) {
    let placed: Vec<Vec<Solid>> =
        objects.iter().map(|o| o.solids_at(&Pose::from_isometry(&o.pose)).collect()).collect();
    for (i, a) in objects.iter().enumerate() {
        let low = placed[i].iter().map(Solid::height).fold(f64::INFINITY, f64::min);
        if low < -OVERLAP_MM {
            diags.push(
                Diagnostic::error(
                    codes::OBJECT_OVERLAP,
                    format!("object `{}` is {:.1} mm into the table", a.name, -low),
                )
                .with_label(a.span, "placed here")
                .with_note("the table is the plane z = 0 of the base frame")
                .with_help(format!("raise it by {:.1} mm", -low)),
            );
        }
        for (j, b) in objects.iter().enumerate().skip(i + 1) {
            let depth = placed[i]
                .iter()
                .flat_map(|s| placed[j].iter().map(move |t| (s, t)))
                .map(|(s, t)| overlap(s, t))
                .fold(f64::INFINITY, f64::min);
            if depth < -OVERLAP_MM {
                diags.push(
                    Diagnostic::error(
                        codes::OBJECT_OVERLAP,
                        format!("objects `{}` and `{}` overlap by {:.1} mm where they start", a.name, b.name, -depth),
                    )
                    .with_label(a.span, "this object")
                    .with_label(b.span, "overlaps this one")
                    .with_note(format!("objects may touch, or overlap by up to {OVERLAP_MM} mm"))
                    .with_help("move one of them, or make it smaller"),
                );
            }
        }
    }
}

/// The signed distance of two solids where they start (a lower bound of
/// it for solids apart): the exact depth of an overlap, for the message.
fn overlap(a: &Solid, b: &Solid) -> f64 {
    let reach = geom::norm(geom::sub(a.centre(), b.centre())) - a.shape.bounding_radius() - b.shape.bounding_radius();
    if reach > 0.0 {
        return reach;
    }
    let d = geom::distance_under(a, b, 0.0);
    if d < 0.0 { geom::deepest(a, b).min(0.0) } else { d }
}
