//! A box's holes: each a square opening along the box's z, the box
//! stored as the boxes around its openings.

use std::collections::HashMap;

use nalgebra::Isometry3;
use toml::Spanned;
use toml::de::DeValue;

use super::diagnostics::{self, Misfit};
use super::{HOLE_KEYS, OVERLAP_MM, frame_expr, get, length};
use crate::diag::Diagnostics;
use crate::geom::{Pose, Shape, Solid};
use crate::span::FileId;
use crate::world::Frame;
use crate::world::value::{self, span};

/// A box's parts around its holes: the box cut along x, y and z at every
/// opening's sides and bottom, the cells in no opening kept, and kept
/// cells above each other merged.
#[allow(clippy::too_many_arguments)]
pub(super) fn holes(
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
        diags.push(diagnostics::holes_not_tables(span(file, v.span())));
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
                diags.push(crate::world::unknown_key(
                    file,
                    k,
                    k.get_ref(),
                    HOLE_KEYS,
                    &format!("in a hole of `{name}`"),
                ));
                ok = false;
            }
        }
        let (Some(at), Some(dia)) = (get(h, "at"), get(h, "diameter")) else {
            diags.push(diagnostics::hole_lacks(name, here));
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
            let misfit = if !(on_bottom || on_top) {
                Misfit::OffFace { z: c.z }
            } else if !within {
                Misfit::Outside { diameter: d, at: [c.x, c.y], face: [size[0], size[1]] }
            } else {
                Misfit::TooDeep { depth, height: size[2] }
            };
            diags.push(diagnostics::hole_misfit(name, misfit, here));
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
