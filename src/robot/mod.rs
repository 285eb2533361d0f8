//! Robot profiles: the arm's geometry, limits, motors and controller, from
//! TOML. The XR-2's (Mark III) and the XR-4's (Mark IV) are built in. Entry: [`load`]; [`builtin`] names the
//! built-in ones. A checked profile is the form a drive file carries
//! ([`rhino_drive::Profile`]) and what the compiler derives from it.

pub mod body;
mod canonical;
mod check;
pub(crate) mod diagnostics;
mod schema;

use nalgebra::Isometry3;

use crate::diag::{Diagnostics, codes};
use crate::source::SourceMap;
use crate::span::FileId;
use rhino_drive as drive;
use schema::ProfileFile;

pub use rhino_drive::JOINTS;

/// The built-in profiles, by name.
const BUILTIN: &[(&str, &str)] = &[("xr2", include_str!("xr2.toml")), ("xr4", include_str!("xr4.toml"))];

pub fn builtin(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| n.eq_ignore_ascii_case(name)).map(|(_, t)| *t)
}

/// A built-in profile, loaded and checked (they are tested to be valid).
pub fn load_builtin(name: &str) -> Option<Profile> {
    let mut map = SourceMap::new();
    let (file, _) = map.add(format!("<built-in {name}>"), builtin(name)?.as_bytes().to_vec());
    load(&map, file).0
}

pub fn builtin_names() -> impl Iterator<Item = &'static str> {
    BUILTIN.iter().map(|(n, _)| *n)
}

/// A checked profile.
#[derive(Clone, Debug)]
pub struct Profile {
    /// Every number, checked, as a drive file carries them: what the
    /// stages read, so that a file's profile is the compiler's.
    pub drive: drive::Profile,
    /// The tool's transform, made from `drive.tool`.
    pub tool: Isometry3<f64>,
    /// The profile re-serialized: the same for files that differ only in
    /// comments, layout or key order. What `rhino robot show` prints.
    pub canonical: String,
    /// How far (mm) the tip of a MOVES may stray from its line between
    /// samples (`[motion] line_tolerance_mm`; compiler-side only).
    pub line_tolerance_mm: f64,
    /// The arm's shape for the work cell's checks (compiler-side only).
    pub body: body::Body,
}

/// The default `[motion] line_tolerance_mm`.
pub const LINE_TOLERANCE_MM: f64 = 1.0;

/// The range `line_tolerance_mm` must be within: finer than 0.01 mm is
/// below what a motor count resolves many times over; coarser than 10 mm
/// is no longer a straight line.
pub const LINE_TOLERANCE_RANGE: std::ops::RangeInclusive<f64> = 0.01..=10.0;

impl Profile {
    /// The profile of checked numbers: one a drive file carries (its
    /// reader has checked it), or one [`load`] has checked.
    /// A drive file's profile has the default motion settings.
    /// A drive file's profile has the default motion settings and the
    /// XR-2's shape.
    pub fn from_drive(drive: drive::Profile) -> Profile {
        Profile::with_motion(drive, LINE_TOLERANCE_MM, body::Body::xr2().clone())
    }

    fn with_motion(drive: drive::Profile, line_tolerance_mm: f64, body: body::Body) -> Profile {
        Profile {
            tool: canonical::tool(&drive.tool),
            canonical: canonical::canonical(&drive, line_tolerance_mm, &body),
            drive,
            line_tolerance_mm,
            body,
        }
    }

    pub fn name(&self) -> &str {
        &self.drive.name
    }
}

pub fn load(map: &SourceMap, file: FileId) -> (Option<Profile>, Diagnostics) {
    let mut diags = Diagnostics::default();
    let text = &map.get(file).text;
    let spec: ProfileFile = match toml::from_str(text) {
        Ok(spec) => spec,
        Err(e) => {
            let message = format!("the robot profile is not valid: {}", e.message().trim());
            diags.push(crate::toml_syntax::diagnostic(file, text, e.span(), codes::PROFILE_SCHEMA, message));
            return (None, diags);
        }
    };
    let profile = check::check(file, &spec, &mut diags);
    let body = body::check(file, &spec, &mut diags);
    if diags.has_errors() {
        return (None, diags);
    }
    let tolerance = *spec.motion.line_tolerance_mm.get_ref();
    (profile.zip(body).map(|(p, b)| Profile::with_motion(p, tolerance, b)), diags)
}
