//! Poses to transforms: each MOVE's frame names looked up in the world and
//! composed (Paul's transform equations, left to right), or interpolated
//! halfway for MID. Entry: [`resolve`]. Done once per MOVE statement, not
//! per executed op: every iteration of a loop moves to the same pose. A
//! pose whose position lies beyond the world's workspace bound (each frame
//! is within it; their composition need not be) is refused here, so the
//! kinematics only ever see positions within it. Each target keeps the
//! frames it came from, so the stages after this one need no world.

pub(crate) mod diagnostics;

use nalgebra::Isometry3;

use crate::diag::{Diagnostic, Diagnostics};
use crate::geom;
use crate::lower::ir::{Ir, Pose};
use crate::name::Name;
use crate::span::Span;
use crate::suggest::closest;
use crate::world::{Frame, World, bound};

/// Where a MOVE goes.
#[derive(Clone, Debug)]
pub struct Target {
    pub transform: Isometry3<f64>,
    /// The world frames it names, in order, as many times as named: where
    /// a diagnostic about the move points.
    pub frames: Vec<FrameRef>,
}

/// A world frame as diagnostics name it: as the world file writes its
/// name, and where it is defined.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FrameRef {
    pub name: String,
    pub span: Span,
}

impl From<&Frame> for FrameRef {
    fn from(f: &Frame) -> Self {
        FrameRef { name: f.name.clone(), span: f.span }
    }
}

/// One target per [`crate::lower::ir::PoseId`], in order.
pub fn resolve(ir: &Ir, world: &World) -> (Option<Vec<Target>>, Diagnostics) {
    let (each, diags) = resolve_each(ir, world);
    (each.into_iter().collect(), diags)
}

/// [`resolve`], pose by pose: `None` for each pose that did not resolve
/// (its errors in the diagnostics), so that what does not depend on it can
/// still be checked.
pub fn resolve_each(ir: &Ir, world: &World) -> (Vec<Option<Target>>, Diagnostics) {
    let mut diags = Diagnostics::default();
    let mut out = Vec::with_capacity(ir.poses.len());
    for pose in &ir.poses {
        out.push(resolve_one(pose, world, &mut diags));
    }
    (out, diags)
}

fn resolve_one(pose: &Pose, world: &World, diags: &mut Diagnostics) -> Option<Target> {
    // Every name is looked up, so that every unknown one is reported.
    let found: Vec<Option<&Frame>> = pose
        .frames()
        .iter()
        .map(|n| {
            let f = world.get(&n.key);
            if f.is_none() {
                diags.push(unknown(n, world));
            }
            f
        })
        .collect();
    let frames = found.into_iter().collect::<Option<Vec<&Frame>>>()?;
    let transform = match (pose, &frames[..]) {
        (Pose::Mid(_), [a, b]) => match geom::midpoint(&a.transform, &b.transform) {
            Some(mid) => mid,
            None => {
                diags.push(ambiguous(pose));
                return None;
            }
        },
        _ => frames.iter().fold(Isometry3::identity(), |acc, f| acc * f.transform),
    };
    if !bound::within(&transform) {
        diags.push(beyond(pose, &transform, &frames));
        return None;
    }
    Some(Target { transform, frames: frames.into_iter().map(FrameRef::from).collect() })
}

/// The span of a pose as written, from its first frame name to its last.
fn whole(pose: &Pose) -> Span {
    let names = pose.frames();
    names.iter().skip(1).fold(names[0].span, |acc, n| acc.to(n.span))
}

fn ambiguous(pose: &Pose) -> Diagnostic {
    diagnostics::mid_ambiguous(&pose.text(), whole(pose))
}

/// A MOVE whose frames, each within the workspace bound, compose to a
/// pose beyond it.
fn beyond(pose: &Pose, t: &Isometry3<f64>, frames: &[&Frame]) -> Diagnostic {
    let mut seen: Vec<&str> = Vec::new();
    let mut named: Vec<(&str, Span)> = Vec::new();
    for f in frames {
        if !seen.contains(&f.key.as_str()) {
            seen.push(&f.key);
            named.push((&f.name, f.span));
        }
    }
    diagnostics::pose_beyond(&pose.text(), whole(pose), t, &named)
}

fn unknown(n: &Name, world: &World) -> Diagnostic {
    let nearest = closest(&n.text, world.names()).map(|c| world.get(c).expect("a world name"));
    diagnostics::unknown_frame(&n.text, &n.key, n.span, nearest.map(|f| (f.name.as_str(), f.span)))
}
