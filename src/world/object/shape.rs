//! An object's shape: its kind and its sizes, each checked.

use toml::de::DeTable;

use super::{ObjectShape, SHAPES, diagnostics, get, length};
use crate::diag::Diagnostics;
use crate::span::{FileId, Span};
use crate::suggest::did_you_mean;
use crate::world::bound;
use crate::world::value::{self, span};

pub(super) fn shape(
    file: FileId,
    name: &str,
    at: Span,
    t: &DeTable<'_>,
    diags: &mut Diagnostics,
) -> Option<ObjectShape> {
    let Some(v) = get(t, "shape") else {
        diags.push(diagnostics::no_shape(name, at));
        return None;
    };
    let kind = value::string(file, v, "shape").map_err(|d| diags.push(d)).ok()?;
    let needs: &[&str] = match kind {
        "box" => &["size"],
        "cylinder" => &["radius", "height"],
        "sphere" => &["radius"],
        other => {
            let nearest = did_you_mean(other, SHAPES.iter().copied());
            diags.push(diagnostics::unknown_shape(name, other, span(file, v.span()), nearest));
            return None;
        }
    };
    let mut ok = true;
    for key in ["size", "radius", "height"] {
        match (get(t, key), needs.contains(&key)) {
            (None, true) => {
                diags.push(diagnostics::shape_lacks(name, kind, key, needs, at));
                ok = false;
            }
            (Some(v), false) => {
                diags.push(diagnostics::shape_extra(name, kind, key, needs, span(file, v.span())));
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
                    diags.push(diagnostics::not_a_length(name, "size", true, &n.text, n.span));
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
