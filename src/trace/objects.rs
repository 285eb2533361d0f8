//! The work cell's objects in a trace: each one's solids, and where it is
//! over the motion as a list of placements, each from a sample on: resting
//! (a pose in the base frame) or carried (a pose in the tip's frame). So an
//! object's pose at any sample is its last placement's, times the tip's
//! pose at that sample when it is carried ([`Trace::object_pose`]); the
//! page does the same with its own forward kinematics.

use nalgebra::Isometry3;
use serde::Serialize;

use super::{Pose, Trace, pose};
use crate::cell::{CellRun, Placement as CellPlacement};
use crate::geom::{Shape, Solid};
use crate::world::World;

#[derive(Clone, Debug, Serialize)]
pub struct Object {
    pub name: String,
    pub movable: bool,
    /// The solid the world file gives, as drawn.
    pub outline: Part,
    /// A box's holes, as the openings cut from it.
    pub openings: Vec<Part>,
    /// The solids checked: the outline, or the boxes around the openings.
    pub parts: Vec<Part>,
    pub path: Vec<Placement>,
}

/// What a part is drawn as (written `box`, `cylinder`, `sphere`): each
/// view matches on it, so a shape added here is one each must draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PartShape {
    Box,
    /// Along its z.
    Cylinder,
    Sphere,
}

/// One solid of an object, in the object's frame, centred at `pose`.
#[derive(Clone, Debug, Serialize)]
pub struct Part {
    pub shape: PartShape,
    /// A box's sides; a cylinder's diameter, diameter and height; a
    /// sphere's diameter three times. mm.
    pub size: [f64; 3],
    pub pose: Pose,
}

#[derive(Clone, Debug, Serialize)]
pub struct Placement {
    pub from_sample: usize,
    pub pose: Pose,
    pub carried: bool,
}

/// The objects of `world`, placed as the cell check found them (or where
/// they start, when it did not run).
pub(crate) fn objects(world: &World, run: Option<&CellRun>) -> Vec<Object> {
    world
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let parts = o.parts.iter().map(part).collect();
            let openings = o.openings.iter().map(part).collect();
            let outline = part(&crate::world::object::outline(o));
            let start = [CellPlacement { from_sample: 0, pose: o.pose, carried: false }];
            let path = run.and_then(|r| r.paths.get(i)).map_or(&start[..], |p| &p[..]);
            let path = path
                .iter()
                .map(|p| Placement { from_sample: p.from_sample, pose: pose(&p.pose), carried: p.carried })
                .collect();
            Object { name: o.name.clone(), movable: o.movable, outline, openings, parts, path }
        })
        .collect()
}

fn part(s: &Solid) -> Part {
    let (shape, size) = match s.shape {
        Shape::Box { half } => (PartShape::Box, half.map(|h| 2.0 * h)),
        Shape::Cylinder { radius, half_height } => {
            (PartShape::Cylinder, [2.0 * radius, 2.0 * radius, 2.0 * half_height])
        }
        // A capsule is only the arm's, never an object's: drawn as its sphere.
        Shape::Sphere { radius } | Shape::Capsule { radius, .. } => (PartShape::Sphere, [2.0 * radius; 3]),
    };
    Part { shape, size, pose: pose(&s.pose.to_isometry()) }
}

fn iso(p: &Pose) -> Isometry3<f64> {
    let m = nalgebra::Matrix4::from_fn(|r, c| p[r][c]);
    let rot = nalgebra::Rotation3::from_matrix_unchecked(m.fixed_view::<3, 3>(0, 0).into_owned());
    Isometry3::from_parts(nalgebra::Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]), rot.into())
}

impl Trace {
    /// Where object `object` is at sample `sample`, base frame.
    pub fn object_pose(&self, object: usize, sample: usize) -> Option<Pose> {
        let o = self.objects.get(object)?;
        let at = o.path.iter().rev().find(|p| p.from_sample <= sample).or(o.path.first())?;
        if !at.carried {
            return Some(at.pose);
        }
        let tip = iso(&self.samples.get(sample)?.tip);
        Some(pose(&(tip * iso(&at.pose))))
    }
}
