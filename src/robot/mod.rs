//! Robot profiles: the arm's geometry, limits, motors and controller, from
//! TOML. The XR-2's is built in. Entry: [`load`]; [`builtin`] names the
//! built-in ones. A checked profile is the form a drive file carries
//! ([`rhino_drive::Profile`]) and what the compiler derives from it.

mod canonical;
mod check;
mod schema;

use nalgebra::Isometry3;

use crate::diag::{Diagnostics, codes};
use crate::source::SourceMap;
use crate::span::FileId;
use rhino_drive as drive;
use schema::ProfileFile;

pub use rhino_drive::JOINTS;

/// The built-in profiles, by name.
const BUILTIN: &[(&str, &str)] = &[("xr2", include_str!("xr2.toml"))];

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
}

impl Profile {
    /// The profile of checked numbers: one a drive file carries (its
    /// reader has checked it), or one [`load`] has checked.
    pub fn from_drive(drive: drive::Profile) -> Profile {
        Profile { tool: canonical::tool(&drive.tool), canonical: canonical::canonical(&drive), drive }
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
    if diags.has_errors() {
        return (None, diags);
    }
    (profile.map(Profile::from_drive), diags)
}
