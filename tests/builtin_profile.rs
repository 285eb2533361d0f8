//! The player knows the built-in XR-2 as a value (`rhino_drive::xr2`),
//! since it parses no TOML; the compiler knows it from
//! `src/robot/xr2.toml`. They are one profile: a drive file compiled for
//! the built-in is the player's built-in to the last bit.

#[test]
fn the_compilers_built_in_xr2_is_the_players() {
    let compiled = rhino::robot::load_builtin("xr2").expect("the built-in XR-2 loads");
    assert_eq!(compiled.drive, rhino_drive::xr2());
    assert_eq!(rhino_drive::profile_sha256(&compiled.drive), rhino_drive::profile_sha256(&rhino_drive::xr2()));
    // Every built-in name the compiler knows, the player knows, and no other.
    let names: Vec<&str> = rhino::robot::builtin_names().collect();
    assert_eq!(names, rhino_drive::BUILTIN_NAMES);
    for name in names {
        let compiled = rhino::robot::load_builtin(name).unwrap();
        assert_eq!(Some(compiled.drive), rhino_drive::builtin_profile(name), "{name}");
    }
}
