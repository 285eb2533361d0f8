//! The arm's shape, for the work cell's collision checks: each link a
//! capsule in the frame it moves with, and the gripper's fingers as boxes
//! that open and close with the gripper's counts. The compiler's alone: a
//! drive file does not carry it. A profile without `[[links]]` or
//! `[fingers]` has the built-in XR-2's.

use std::sync::OnceLock;

use toml::Spanned;

use super::diagnostics;
use super::schema::{FingerSpec, LinkSpec, ProfileFile};
use crate::diag::Diagnostics;
use crate::span::{FileId, Span};
use rhino_drive::JOINTS;

/// The frame a link's capsule moves with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyFrame {
    /// The table's: the base does not move.
    Base,
    /// The frame after joint `i` (its DH frame `i + 1`).
    Joint(usize),
    /// The gripper tip's (the tool frame).
    Tool,
}

#[derive(Clone, Debug, PartialEq)]
pub struct LinkShape {
    pub name: String,
    pub frame: BodyFrame,
    pub from: [f64; 3],
    pub to: [f64; 3],
    pub radius_mm: f64,
}

impl LinkShape {
    /// Part of the gripper: it holds a carried part, so the two are not
    /// checked against each other.
    pub fn is_gripper(&self) -> bool {
        self.frame == BodyFrame::Tool
    }
}

#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Fingers {
    /// Width (x), thickness (y) and length back from the tip (z), mm.
    pub size_mm: [f64; 3],
    pub open_gap_mm: f64,
    pub mm_per_count: f64,
}

impl Fingers {
    /// Half the gap between the inner faces, `closed` counts closed from
    /// open: the fingers stop where they meet.
    pub fn half_gap(&self, closed: f64) -> f64 {
        (self.open_gap_mm / 2.0 - closed * self.mm_per_count).max(0.0)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    pub links: Vec<LinkShape>,
    pub fingers: Fingers,
}

impl Body {
    /// The built-in XR-2's shape.
    pub fn xr2() -> &'static Body {
        static XR2: OnceLock<Body> = OnceLock::new();
        XR2.get_or_init(|| super::load_builtin("xr2").expect("the built-in profile is valid").body)
    }
}

/// The frame names a link may move with, in the order of the chain.
fn frame_of(name: &str, joints: &[String]) -> Option<BodyFrame> {
    match name {
        "base" => Some(BodyFrame::Base),
        "tool" => Some(BodyFrame::Tool),
        _ => joints.iter().position(|j| j == name).map(BodyFrame::Joint),
    }
}

pub(super) fn frame_name(frame: BodyFrame, joints: &[String]) -> String {
    match frame {
        BodyFrame::Base => "base".into(),
        BodyFrame::Tool => "tool".into(),
        BodyFrame::Joint(i) => joints.get(i).cloned().unwrap_or_default(),
    }
}

fn span<T>(file: FileId, s: &Spanned<T>) -> Span {
    Span::new(file, s.span())
}

fn positive(file: FileId, what: &str, v: &Spanned<f64>, diags: &mut Diagnostics) -> bool {
    let x = *v.get_ref();
    let ok = x.is_finite() && x > 0.0;
    if !ok {
        diags.push(diagnostics::not_positive_mm(what, x, span(file, v)));
    }
    ok
}

/// The body the profile gives, checked; the XR-2's where it gives none.
pub(super) fn check(file: FileId, spec: &ProfileFile, diags: &mut Diagnostics) -> Option<Body> {
    let joints: Vec<String> = spec.joints.get_ref().iter().map(|j| j.get_ref().name.clone()).collect();
    let mut ok = true;
    let links = match &spec.links {
        None => Body::xr2().links.clone(),
        Some(links) => links.get_ref().iter().filter_map(|l| link(file, l, &joints, diags, &mut ok)).collect(),
    };
    let fingers = match &spec.fingers {
        None => Body::xr2().fingers,
        Some(f) => {
            let FingerSpec { size_mm, open_gap_mm, mm_per_count } = f.get_ref();
            let size = *size_mm.get_ref();
            for (x, axis) in size.iter().zip(["width", "thickness", "length"]) {
                let v = Spanned::new(size_mm.span(), *x);
                ok &= positive(file, &format!("the fingers' {axis}"), &v, diags);
            }
            ok &= positive(file, "open_gap_mm", open_gap_mm, diags);
            ok &= positive(file, "mm_per_count", mm_per_count, diags);
            Fingers { size_mm: size, open_gap_mm: *open_gap_mm.get_ref(), mm_per_count: *mm_per_count.get_ref() }
        }
    };
    ok.then_some(Body { links, fingers })
}

fn link(
    file: FileId,
    l: &Spanned<LinkSpec>,
    joints: &[String],
    diags: &mut Diagnostics,
    ok: &mut bool,
) -> Option<LinkShape> {
    let spec = l.get_ref();
    let frame = frame_of(spec.frame.get_ref(), joints);
    if frame.is_none() {
        let names: Vec<String> =
            ["base"].into_iter().map(String::from).chain(joints.iter().cloned()).chain(["tool".into()]).collect();
        diags.push(diagnostics::link_frame(&spec.name, spec.frame.get_ref(), &names, span(file, &spec.frame)));
        *ok = false;
    }
    let finite = spec.from.iter().chain(&spec.to).all(|x| x.is_finite());
    if !finite {
        diags.push(diagnostics::link_not_finite(&spec.name, span(file, l)));
        *ok = false;
    }
    *ok &= positive(file, &format!("link `{}`'s radius_mm", spec.name), &spec.radius_mm, diags);
    Some(LinkShape {
        name: spec.name.clone(),
        frame: frame?,
        from: spec.from,
        to: spec.to,
        radius_mm: *spec.radius_mm.get_ref(),
    })
}

/// The body as the canonical profile writes it.
pub(super) fn specs(body: &Body, joints: &[String]) -> (Vec<Spanned<LinkSpec>>, FingerSpec) {
    fn s<T>(v: T) -> Spanned<T> {
        Spanned::new(0..0, v)
    }
    let links = body
        .links
        .iter()
        .map(|l| {
            s(LinkSpec {
                name: l.name.clone(),
                frame: s(frame_name(l.frame, joints)),
                from: l.from,
                to: l.to,
                radius_mm: s(l.radius_mm),
            })
        })
        .collect();
    let f = &body.fingers;
    let fingers = FingerSpec { size_mm: s(f.size_mm), open_gap_mm: s(f.open_gap_mm), mm_per_count: s(f.mm_per_count) };
    (links, fingers)
}

/// How many joints a frame follows: the links whose motion moves it.
pub fn joints_moving(frame: BodyFrame) -> usize {
    match frame {
        BodyFrame::Base => 0,
        BodyFrame::Joint(i) => i + 1,
        BodyFrame::Tool => JOINTS,
    }
}
