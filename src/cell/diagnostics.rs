//! What the cell check reports, E0613, E0616, E0617 and W0604 to W0607:
//! one constructor per problem, its wording and help here and nowhere
//! else; the check passes the contacts, parts and places it found.

use super::{CONTACT_MM, Hit, REST_MM};
use crate::diag::{Diagnostic, codes};
use crate::span::Span;
use crate::world::object::{CellSettings, Object};

/// An object, or the table (`None`), as messages name it.
fn name(objects: &[Object], object: Option<usize>) -> String {
    match object {
        Some(i) => format!("`{}`", objects[i].name),
        None => "the table".to_string(),
    }
}

/// Where in its move a contact is, and when.
fn place(h: &Hit) -> String {
    let place = if h.fraction >= 1.0 {
        format!("at sample {} of {}", h.sample + 1, h.samples)
    } else if h.sample == 0 {
        format!("before sample 1 of {}", h.samples)
    } else {
        format!("between samples {} and {} of {}", h.sample, h.sample + 1, h.samples)
    };
    format!("{place} (t = {:.2} s)", h.t)
}

/// E0613: the first contact `first` of a motion, `depth` mm deep at its
/// deepest, with the others of the motion, `contacts`; `op` is the
/// statement, for a program that moves.
pub(super) fn collision(
    objects: &[Object],
    first: &Hit,
    depth: f64,
    contacts: &[&Hit],
    op: Option<Span>,
) -> Diagnostic {
    let (what, into) = (first.body.as_str(), name(objects, first.object));
    let at_start = first.sample == 0 && first.fraction == 0.0 && first.t == 0.0;
    let message = if at_start {
        format!("the {what} is in {into} where the arm starts, {depth:.1} mm deep")
    } else {
        format!("the {what} runs into {into} during this motion, {depth:.1} mm deep")
    };
    let mut d = Diagnostic::error(codes::COLLISION, message);
    if let Some(op) = op {
        d = d.with_label(op, format!("first touches {}", place(first)));
    }
    d = match first.object {
        Some(i) => d.with_label(objects[i].span, format!("`{}` is here in the world file", objects[i].name)),
        None => d.with_note("the table is the plane z = 0 of the base frame"),
    };
    let mut others: Vec<String> = Vec::new();
    for h in contacts {
        let pair = format!("the {} and {}", h.body, name(objects, h.object));
        let is_first = h.body == first.body && h.object == first.object;
        if !is_first && !others.contains(&pair) {
            others.push(pair);
        }
    }
    if !others.is_empty() {
        d = d.with_note(format!("in the same motion also: {}", others.join("; ")));
    }
    let help = match first.object {
        Some(i) if at_start => {
            format!("move `{}` in the world file: the arm starts at its reference position", objects[i].name)
        }
        Some(i) => format!(
            "add a MOVE that takes the arm around or above `{}` first, or move it in the world file",
            objects[i].name
        ),
        None => "add a MOVE before this one to a pose higher above the table".to_string(),
    };
    d.with_help(help).with_note(format!("solids may touch, or overlap by up to {CONTACT_MM} mm"))
}

/// W0604: the nearest pass `near` of a motion, within the `clearance_mm`;
/// `op` is the statement, for a program that moves.
pub(super) fn clearance(objects: &[Object], near: &Hit, clearance_mm: f64, op: Option<Span>) -> Diagnostic {
    let mut d = Diagnostic::warning(
        codes::CLEARANCE,
        format!(
            "the {} passes {:.1} mm from {}, within the cell's clearance of {clearance_mm} mm",
            near.body,
            near.distance,
            name(objects, near.object)
        ),
    );
    if let Some(op) = op {
        d = d.with_label(op, format!("nearest {}", place(near)));
    }
    if let Some(i) = near.object {
        d = d.with_label(objects[i].span, format!("`{}` is here", objects[i].name));
    }
    d.with_note("`[cell] clearance_mm` in the world file sets the clearance")
}

/// E0617: a finger pressing `depth` mm into part `o`, where it presses
/// deepest (`h`), before the CLOSE takes it, deeper than `allow`; `op` is
/// the statement, for a program that moves.
pub(super) fn grasp_push(o: &Object, h: &Hit, depth: f64, allow: f64, op: Option<Span>) -> Diagnostic {
    let mut d = Diagnostic::error(
        codes::GRASP_PUSH,
        format!(
            "the {} presses {depth:.1} mm into `{}` before the CLOSE takes it, where the cell allows {allow} mm",
            h.body, o.name
        ),
    );
    if let Some(at) = op {
        d = d.with_label(at, format!("presses deepest {}", place(h)));
    }
    d.with_label(o.span, "this part")
        .with_note("a finger that presses into a part before it closes pushes the part off its place")
        .with_note(format!("`[cell] grasp_contact_mm` in the world file sets how deep it may press ({allow} mm)"))
        .with_help(format!(
            "approach `{}` with the fingers open around it, or raise `[cell] grasp_contact_mm` in the world file",
            o.name
        ))
}

/// W0605: a CLOSE at `at` that took nothing; `nearest` is the movable
/// part with a grasp frame nearest the tip, how far and how turned.
pub(super) fn grips_nothing(at: Span, nearest: Option<(&Object, f64, f64)>, s: &CellSettings) -> Diagnostic {
    let d =
        Diagnostic::warning(codes::GRIPS_NOTHING, "this CLOSE grips nothing: no part's grasp frame is at the gripper");
    let d = match nearest {
        Some((o, mm, deg)) => {
            d.with_label(
                at,
                format!(
                    "the nearest, `{}`'s grasp frame, is {mm:.1} mm from the tip and turned {deg:.1}° from it",
                    o.name
                ),
            )
            .with_label(o.span, "this part")
            .with_note(format!("a CLOSE takes a part within {} mm and {}° of its grasp frame", s.grasp_mm, s.grasp_deg))
        }
        None => d.with_label(at, "the world file has no movable object with a grasp frame"),
    };
    d.with_help("MOVE to the part's grasp frame before CLOSE, or give the part `grasp` and `movable = true`")
}

/// W0606: part `o` released at `at`, its lowest point `low` mm above the
/// table with nothing under it.
pub(super) fn floating(o: &Object, low: f64, at: Span) -> Diagnostic {
    Diagnostic::warning(
        codes::FLOATING,
        format!("`{}` is released with nothing under it: it is left where it is, {low:.1} mm above the table", o.name),
    )
    .with_label(at, "released here")
    .with_label(o.span, "this part")
    .with_note(format!("a part rests on the table or an object within {REST_MM} mm below it; there is no physics"))
    .with_help("lower the part onto what should hold it before OPEN")
}

/// E0616: a CLOSE at `at` whose fingers, `closed` counts from open, close
/// `past` mm a side narrower than part `o`; they meet it at `meet` counts.
pub(super) fn squeeze(o: &Object, past: f64, closed: f64, meet: f64, at: Span) -> Diagnostic {
    Diagnostic::error(
        codes::SQUEEZE,
        format!(
            "this CLOSE closes the fingers {past:.1} mm into `{}` on each side: they meet it at {meet:.0} counts closed, and it closes {closed:.0}",
            o.name
        ),
    )
    .with_label(at, format!("the fingers meet `{}` at {meet:.0} counts", o.name))
    .with_label(o.span, "this part")
    .with_note("the Mark III closes the gripper by count, not by force: past the part its motor stalls or crushes it")
    .with_help(format!("close to where the fingers meet the part: CLOSE {meet:.0}"))
}

/// W0607: a cycle from `at` whose `passes` each leave the parts otherwise
/// than they found them.
pub(super) fn cell_unsettled(passes: usize, at: Span) -> Diagnostic {
    Diagnostic::warning(
        codes::CELL_UNSETTLED,
        format!("after {passes} passes this cycle still leaves the parts otherwise than it found them"),
    )
    .with_label(at, "each pass from here moves a part the next finds elsewhere")
    .with_note(format!("the work cell is checked over {passes} passes; the passes after them are not"))
    .with_help("bring every part the cycle moves back to where the cycle takes it, or end the program")
}

/// The note on what a cycle's pass `pass` (past the first) finds: in the
/// cell the pass before left.
pub(super) fn in_pass(d: Diagnostic, pass: usize) -> Diagnostic {
    d.with_note(format!("in the cycle's pass {pass}, in the cell pass {} left", pass - 1))
}
