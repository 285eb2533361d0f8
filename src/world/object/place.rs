//! Where an object is: its `at` frame, or a frame expression of the
//! world's frames.

use std::collections::HashMap;

use nalgebra::{Isometry3, Rotation3, Translation3};
use toml::Spanned;
use toml::de::{DeTable, DeValue};

use super::{diagnostics, get};
use crate::diag::Diagnostics;
use crate::span::{FileId, Span};
use crate::suggest::did_you_mean;
use crate::world::value::{self, span};
use crate::world::{Frame, bound};

/// `at = "FRAME ..."` (frames composed, as a define) or `position` + `rpy`.
pub(super) fn placement(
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
                diagnostics::placed_twice(name, at_span)
            } else if p.is_some() || r.is_some() {
                let missing = if p.is_some() { "rpy" } else { "position" };
                diagnostics::placement_lacks(name, missing, at_span)
            } else {
                diagnostics::not_placed(name, at_span)
            };
            diags.push(d);
            None
        }
    }
}

/// A string of frame names, composed left to right (`"pin1 grasp"`).
pub(super) fn frame_expr(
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
        diags.push(diagnostics::names_no_frame(key, whole));
        return None;
    }
    let mut t = Isometry3::identity();
    let mut ok = true;
    for w in words {
        match index.get(&crate::name::key(w)) {
            Some(f) => t *= f.transform,
            None => {
                let help = did_you_mean(w, frames.iter().map(|f| f.name.as_str()));
                diags.push(diagnostics::unknown_frame(key, w, whole, help));
                ok = false;
            }
        }
    }
    ok.then_some(t)
}
