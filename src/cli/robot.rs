//! `rhino robot show` and `rhino robot urdf`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use rhino::render;
use rhino::robot::Profile;
use rhino::source::SourceMap;

/// The profile `--robot` names (a file, or a built-in's name), else the
/// built-in XR-2, checked; its diagnostics printed. With its name.
fn load(robot: Option<&Path>) -> Result<(String, Profile), ExitCode> {
    let (name, bytes) = match robot {
        Some(path) => match rhino::pipeline::builtin_named(path) {
            Some((name, text)) => (name, text.as_bytes().to_vec()),
            None => (path.display().to_string(), super::read(path, "robot profile")?),
        },
        None => ("<built-in xr2>".to_string(), rhino::robot::builtin("xr2").expect("built in").as_bytes().to_vec()),
    };
    let mut map = SourceMap::new();
    let (file, bad) = map.add(name.clone(), bytes);
    let (profile, diags) = match bad {
        Some(d) => (None, vec![d]),
        None => {
            let (p, d) = rhino::robot::load(&map, file);
            (p, d.0)
        }
    };
    let _ = render::render(&mut std::io::stderr().lock(), &map, &diags, super::format(super::MessageFormat::Human));
    profile.map(|p| (name, p)).ok_or(ExitCode::from(1))
}

pub fn show(robot: Option<PathBuf>) -> Result<ExitCode, ExitCode> {
    let (name, profile) = load(robot.as_deref())?;
    super::out(&format!("# the effective robot profile, from {name}\n{}", profile.canonical));
    Ok(ExitCode::SUCCESS)
}

pub fn urdf(robot: Option<PathBuf>, output: Option<PathBuf>) -> Result<ExitCode, ExitCode> {
    let (_, profile) = load(robot.as_deref())?;
    super::trace::write(output.as_deref(), &rhino::urdf::urdf(&profile))?;
    Ok(ExitCode::SUCCESS)
}
