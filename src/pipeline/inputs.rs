//! The files a run reads besides the program: the world file (named, or
//! found beside the program) and the robot profile (named, or named by the
//! world file, or built in). Read through [`Files`], never directly.

use std::io;
use std::path::{Path, PathBuf};

use super::{Files, Options, ReadError, Run, beside};
use crate::robot::{self, Profile};

pub(super) enum World {
    File {
        path: PathBuf,
        bytes: Vec<u8>,
    },
    /// No world file was named, and none was beside the program (`None`:
    /// the program is not a file, as `<stdin>`, so nothing is beside it).
    Missing {
        looked: Option<PathBuf>,
    },
}

pub(super) struct Inputs {
    pub world: World,
    /// The profile named in the options: its name in diagnostics and its
    /// bytes.
    pub robot: Option<(String, Vec<u8>)>,
}

/// Reads the files the options name, and looks for the world file beside
/// the program when they name none. A named file that cannot be read, or
/// a world file found but unreadable, ends the run before it starts.
pub(super) fn read(program: &Path, files: &mut dyn Files, opts: &Options) -> Result<Inputs, ReadError> {
    let mut read = |what: &'static str, path: &Path| {
        files.read(path).map_err(|error| ReadError { what, path: path.to_path_buf(), error })
    };
    let robot = match &opts.robot {
        Some(path) => Some(match builtin_named(path) {
            Some((name, text)) => (name, text.as_bytes().to_vec()),
            None => (path.display().to_string(), read("robot profile", path)?),
        }),
        None => None,
    };
    let world = match &opts.world {
        Some(path) => World::File { path: path.clone(), bytes: read("world file", path)? },
        None if is_not_a_file(program) => World::Missing { looked: None },
        None => {
            let path = beside(program, "world.toml");
            match read("world file", &path) {
                Ok(bytes) => World::File { path, bytes },
                Err(e) if e.error.kind() == io::ErrorKind::NotFound => World::Missing { looked: Some(path) },
                Err(e) => return Err(e),
            }
        }
    };
    Ok(Inputs { world, robot })
}

/// A program named as `<stdin>` or `<monitor>` is: text with no folder,
/// so with no world file beside it (whatever the current folder holds).
fn is_not_a_file(program: &Path) -> bool {
    program.to_str().is_some_and(|p| p.starts_with('<') && p.ends_with('>'))
}

/// `--robot xr2`: a built-in profile named as the world file's `robot`
/// names one, with its name in diagnostics. Only a bare name is one (no
/// folder, no extension): `./xr2` is the file `xr2`.
pub fn builtin_named(path: &Path) -> Option<(String, &'static str)> {
    let name = path.to_str().filter(|n| !n.contains(['/', '.']))?;
    robot::builtin(name).map(|text| (format!("<built-in {}>", name.to_ascii_lowercase()), text))
}

impl Run {
    /// The profile in force: the one named in the options, else the
    /// world's `robot`, else the built-in XR-2. `None` (with diagnostics)
    /// when it is not valid. A profile file the world names is relative
    /// to the world file.
    pub(super) fn profile(
        &mut self,
        named: Option<(String, Vec<u8>)>,
        world: Option<(&crate::world::World, &Path)>,
        files: &mut dyn Files,
        allow_path: bool,
    ) -> Option<Profile> {
        let wanted = world.and_then(|(w, _)| w.robot.clone());
        let overridden = named.is_some();
        let (name, bytes) = match (named, &wanted) {
            (Some((name, bytes)), _) => (name, bytes),
            (None, Some((key, span))) => match robot::builtin(key) {
                Some(text) => (format!("<built-in {key}>"), text.as_bytes().to_vec()),
                None if key.ends_with(".toml") => {
                    // A world file from elsewhere must not make the run read
                    // any file of the machine (and show its first line).
                    let outside = Path::new(key).is_absolute()
                        || Path::new(key).components().any(|c| c == std::path::Component::ParentDir);
                    if outside && !allow_path {
                        self.out.diags.push(robot::diagnostics::robot_outside(key, *span));
                        return None;
                    }
                    let dir = world.and_then(|(_, p)| p.parent()).unwrap_or(Path::new(""));
                    let path = dir.join(key);
                    match files.read(&path) {
                        Ok(bytes) => (path.display().to_string(), bytes),
                        Err(e) => {
                            self.out.diags.push(robot::diagnostics::robot_unreadable(key, e, &path, *span));
                            return None;
                        }
                    }
                }
                None => {
                    let names: Vec<&str> = robot::builtin_names().collect();
                    self.out.diags.push(robot::diagnostics::robot_unknown(key, &names, *span));
                    return None;
                }
            },
            (None, None) => {
                ("<built-in xr2>".to_string(), robot::builtin("xr2").expect("built in").as_bytes().to_vec())
            }
        };
        let file = self.add_source(name, bytes)?;
        let (profile, diags) = robot::load(&self.out.map, file);
        self.out.diags.extend(diags.0);
        let profile = profile?;
        if let Some((key, span)) = wanted.filter(|(key, _)| overridden && !key.eq_ignore_ascii_case(profile.name())) {
            self.out.diags.push(robot::diagnostics::robot_mismatch(&key, profile.name(), span));
        }
        Some(profile)
    }
}
