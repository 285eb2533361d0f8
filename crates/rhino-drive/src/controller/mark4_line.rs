//! What the Mark IV's protocol (`mark4`) and its model of execution
//! (`mark4_execution`) both know of its line: the gripper's port and how
//! many characters each command and its reply take.

use crate::Motor;

/// The gripper's port: in XR-3 mode the controller drives motor A as the
/// gripper, by `GO` and `GC` alone.
pub const GRIPPER: Motor = Motor::ALL[0];

/// The farthest a position may be from 0, counts (`PD`'s range).
pub const POSITION_LIMIT: i32 = 32767;

/// `PD,F,-32767` CR: the longest destination command, characters.
pub const PD_CHARS: usize = 12;
/// `PW,F` CR, then its reply of at most `-32767` CR.
pub const READBACK_CHARS: usize = 5 + 7;
/// `MC` CR, `GC` CR, `GO` CR.
pub const START_CHARS: usize = 3;
/// `SA` CR, then its reply of at most `63` CR.
pub const STATUS_CHARS: usize = 3 + 3;
/// `SA` CR, then `0` CR: the reply that says no motor moves.
pub const STILL_CHARS: usize = 3 + 2;
/// `GS` CR, then its reply `0` or `1` CR: the gripper read back.
pub const GRIPPER_READBACK_CHARS: usize = 3 + 2;

/// Characters of `n` in decimal, its sign with it.
pub fn digits(n: i32) -> usize {
    let mut m = n.unsigned_abs();
    let mut d = usize::from(n < 0) + 1;
    while m >= 10 {
        m /= 10;
        d += 1;
    }
    d
}

/// `PD,m,n` CR: a destination, characters.
pub fn destination_chars(n: i32) -> usize {
    5 + digits(n) + 1
}

/// `PW,m` CR or `PA,m` CR, then its reply `n` CR: a position read back.
pub fn readback_chars(n: i32) -> usize {
    5 + digits(n) + 1
}
