//! The checks of a run that read the file and the controller's word, not
//! the journal or the arm's state: what `prepare` and `probe` refuse on.

use std::path::Path;

use super::Refused;
use crate::host::SPEED_MARGIN;
use crate::mark3::home;
use crate::mark3::verdict::{confirmable, lost_digit_max};
use crate::plan::Counts;
use rhino_drive::{self as drive, DriveFile, Motor};

/// Reads and verifies a drive file: a regular file, not absurdly large,
/// that passes every check of the reader.
pub fn read_file(path: &Path) -> Result<(DriveFile, Vec<u8>), Refused> {
    let bytes = drive::read_regular(path, drive::MAX_FILE_BYTES)
        .map_err(|e| Refused::Read { path: path.to_path_buf(), error: e.to_string() })?;
    let file = drive::read(&bytes).map_err(|error| Refused::File { path: path.to_path_buf(), error })?;
    Ok((file, bytes))
}

/// Every step size in the file must be confirmable by a reply even when
/// the motor runs at the fastest speed assumed.
pub(super) fn check_speed(path: &Path, file: &DriveFile, baud: u32) -> Result<(), Refused> {
    let c = &file.header.profile.controller;
    // The query's characters follow the step's last byte: the least time
    // a motor runs before its reply is made.
    let wire = c.kind.protocol().query_tail_chars() as f64 * c.char_seconds(baud);
    let mut present = [false; 96];
    for s in file.segments.iter().flat_map(|s| &s.steps).flatten() {
        present[usize::from(s.unsigned_abs())] = true;
    }
    let sizes: Vec<u8> = (1..=95u8).filter(|&n| present[usize::from(n)]).collect();
    let fastest = c.fastest() * SPEED_MARGIN;
    let Some(&step) = sizes.iter().find(|&&n| !confirmable(n, fastest, wire)) else { return Ok(()) };
    let covered =
        sizes.iter().map(|&n| f64::from(n - lost_digit_max(n)) / wire / SPEED_MARGIN).fold(f64::INFINITY, f64::min);
    Err(Refused::Speed {
        path: path.to_path_buf(),
        speed: c.fastest(),
        fastest,
        step,
        wire_ms: wire * 1e3,
        baud,
        covered: (covered - 1e-9).floor(),
    })
}

/// Refuses a start where a switch says the arm is elsewhere: each motor
/// with a switch (and not moving) must read closed exactly when its
/// counts are at or past the switch.
pub(super) fn check_switches(file: &DriveFile, counts: &Counts, bits: u8, moving: &[Motor]) -> Result<(), Refused> {
    home::switches_agree(&file.header.profile, counts, bits, moving)
        .map_err(|why| Refused::Position(format!("{why}. Home it with --home")))
}
