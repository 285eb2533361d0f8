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

use nalgebra::Isometry3;
use toml::Spanned;
use toml::de::{DeTable, DeValue};

use super::value::{self, span};
use super::{Frame, bound};
use crate::diag::{Diagnostic, Diagnostics};
use crate::geom::{Pose, Shape, Solid};
use crate::span::{FileId, Span};

mod diagnostics;
mod holes;
mod overlap;
mod place;
mod shape;

use holes::holes;
pub(crate) use overlap::outline;
use overlap::overlaps;
use place::{frame_expr, placement};
use shape::shape;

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
            Ok(n) => diags.push(diagnostics::setting_range(key, &n.text, n.span)),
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
        diags.push(diagnostics::grasp_fixed(name, p.span));
        ok = false;
    }
    let (parts, openings) = match (shape, get(t, "holes")) {
        (ObjectShape::Box { size }, Some(h)) => holes(file, name, size, &pose, h, index, frames, diags)?,
        (_, Some(h)) => {
            diags.push(diagnostics::holes_not_box(name, shape.name(), span(file, h.span())));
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
        Err(diagnostics::not_a_length(object, key, false, &n.text, n.span))
    }
}
