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
