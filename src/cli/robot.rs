//! `rhino robot show`.

use std::path::PathBuf;
use std::process::ExitCode;

use rhino::render;
use rhino::source::SourceMap;

pub fn show(robot: Option<PathBuf>) -> Result<ExitCode, ExitCode> {
    let (name, bytes) = match robot {
        Some(path) => (path.display().to_string(), super::read(&path, "robot profile")?),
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
    match profile {
        Some(p) => {
            super::out(&format!("# the effective robot profile, from {name}\n{}", p.canonical));
            Ok(ExitCode::SUCCESS)
        }
        None => Ok(ExitCode::from(1)),
    }
}
