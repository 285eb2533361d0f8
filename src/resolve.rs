//! Poses to transforms: each MOVE's frame names looked up in the world and
//! composed (Paul's transform equations, left to right), or interpolated
//! halfway for MID. Entry: [`resolve`]. Done once per MOVE statement, not
//! per executed op: every iteration of a loop moves to the same pose. A
//! pose whose position lies beyond the world's workspace bound (each frame
//! is within it; their composition need not be) is refused here, so the
//! kinematics only ever see positions within it.

use nalgebra::Isometry3;

use crate::diag::{Diagnostic, Diagnostics, codes};
use crate::lower::ir::Ir;
use crate::suggest::closest;
use crate::syntax::ast::{Name, PoseExpr};
use crate::world::{World, bound};

/// One transform per [`crate::lower::ir::PoseId`], in order.
pub fn resolve(ir: &Ir, world: &World) -> (Option<Vec<Isometry3<f64>>>, Diagnostics) {
    let mut diags = Diagnostics::default();
    let mut out = Vec::with_capacity(ir.poses.len());
    for pose in &ir.poses {
        let mut lookup = |n: &Name| match world.get(&n.key) {
            Some(f) => Some(f.transform),
            None => {
                diags.push(unknown(n, world));
                None
            }
        };
        let t = match &pose.expr {
            PoseExpr::Compose(names) => {
                let parts: Vec<Option<Isometry3<f64>>> = names.iter().map(&mut lookup).collect();
                parts.into_iter().try_fold(Isometry3::identity(), |acc, p| p.map(|p| acc * p))
            }
            PoseExpr::Mid(a, b) => match (lookup(a), lookup(b)) {
                (Some(ta), Some(tb)) => {
                    let mid = midpoint(&ta, &tb);
                    if mid.is_none() {
                        diags.push(
                            Diagnostic::error(
                                codes::MID_AMBIGUOUS,
                                format!("`{} MID {}` has no single halfway orientation", a.text, b.text),
                            )
                            .with_label(a.span.to(b.span), "the two orientations are 180° apart")
                            .with_help("turn one of the frames slightly, or MOVE to an explicit frame in between"),
                        );
                    }
                    mid
                }
                _ => None,
            },
        };
        if let Some(t) = t.filter(|t| !bound::within(t)) {
            diags.push(beyond(&pose.expr, &t, world));
        }
        out.push(t.unwrap_or_else(Isometry3::identity));
    }
    if diags.has_errors() { (None, diags) } else { (Some(out), diags) }
}

/// Position midpoint, rotation slerp at one half; `None` when the rotations
/// are opposite and the halfway rotation is not unique.
pub fn midpoint(a: &Isometry3<f64>, b: &Isometry3<f64>) -> Option<Isometry3<f64>> {
    let p = a.translation.vector.lerp(&b.translation.vector, 0.5);
    // Opposite rotations (180° apart) have no unique halfway rotation.
    if a.rotation.angle_to(&b.rotation) > std::f64::consts::PI - 1e-6 {
        return None;
    }
    let r = a.rotation.try_slerp(&b.rotation, 0.5, 1e-9)?;
    Some(Isometry3::from_parts(p.into(), r))
}

/// A MOVE whose frames, each within the workspace bound, compose to a
/// pose beyond it.
fn beyond(expr: &PoseExpr, t: &Isometry3<f64>, world: &World) -> Diagnostic {
    let names: Vec<&Name> = match expr {
        PoseExpr::Compose(names) => names.iter().collect(),
        PoseExpr::Mid(a, b) => vec![a, b],
    };
    let text = match expr {
        PoseExpr::Compose(_) => names.iter().map(|n| n.text.as_str()).collect::<Vec<_>>().join(" "),
        PoseExpr::Mid(a, b) => format!("{} MID {}", a.text, b.text),
    };
    let whole = names[0].span.to(names[names.len() - 1].span);
    let mut d = Diagnostic::error(
        codes::POSE_BOUND,
        format!("the pose `{text}` lies beyond the workspace bound of {}", bound::bound_text()),
    )
    .with_label(whole, format!("composes to {}", bound::position_text(t)));
    let mut seen: Vec<&str> = Vec::new();
    for n in names {
        if seen.contains(&n.key.as_str()) {
            continue;
        }
        seen.push(&n.key);
        if let Some(f) = world.get(&n.key) {
            d = d.with_label(f.span, format!("`{}` is defined here", f.name));
        }
    }
    d.with_help("each frame is within the bound, but their composition is not: check their translations")
}

fn unknown(n: &Name, world: &World) -> Diagnostic {
    let mut d = Diagnostic::error(codes::UNKNOWN_FRAME, format!("the world file has no frame `{}`", n.text))
        .with_label(n.span, "no frame of this name");
    if let Some(c) = closest(&n.text, world.names()) {
        let f = world.get(c).expect("a world name");
        d = d
            .with_label(f.span, format!("`{}` is defined here", f.name))
            .with_help(format!("did you mean `{}`?", f.name));
    } else {
        d = d.with_help(format!("add `[frames.{}]` to the world file", n.key));
    }
    d
}
