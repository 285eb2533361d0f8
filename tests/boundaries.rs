//! The crate boundaries the architecture promises: the player and the
//! drive-file reader link no parser, no kinematics and no TOML. Checked on
//! the dependency graph itself, so that no import can slip past.

use std::process::Command;

fn normal_dependencies(package: &str) -> Vec<String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let o = Command::new(cargo)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["tree", "--offline", "--locked", "-p", package, "-e", "normal", "--prefix", "none"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap().lines().filter_map(|l| l.split(' ').next()).map(String::from).collect()
}

#[test]
fn the_player_and_the_reader_link_no_compiler() {
    for package in ["rhino-play", "rhino-drive"] {
        let deps = normal_dependencies(package);
        assert!(deps.iter().any(|d| d == package), "{package}: {deps:?}");
        for forbidden in ["rhino", "chumsky", "logos", "ariadne", "nalgebra", "toml", "serde_json"] {
            assert!(!deps.iter().any(|d| d == forbidden), "{package} depends on {forbidden}: {deps:?}");
        }
    }
    // The reader needs no serial line either.
    assert!(!normal_dependencies("rhino-drive").iter().any(|d| d == "serialport"));
}
