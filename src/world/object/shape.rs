//! An object's shape: its kind and its sizes, each checked.

use toml::de::DeTable;

use super::{ObjectShape, SHAPES, get, length};
use crate::diag::{Diagnostic, Diagnostics, codes};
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
