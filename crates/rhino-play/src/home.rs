//! What homing can fail with, on any controller: each homes its own way
//! (the Mark III by stepping to its switches, `mark3::home`; the Mark IV
//! by `HH`, `mark4::home`).

use rhino_drive::Motor;

#[derive(Debug, thiserror::Error)]
pub enum HomeError {
    #[error("the robot profile gives no switch position (`switch_counts`) for motor {}: --home cannot find {}",
        .0.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(", "), if .0.len() == 1 { "it" } else { "them" })]
    NoSwitch(Vec<Motor>),
    #[error(
        "motor {motor}'s switch did not {what} within {travelled} counts of travel: check the switch and its position in the profile"
    )]
    Switch { motor: Motor, what: &'static str, travelled: u32 },
    #[error("motor {motor} did not finish a homing step in time: it is stalled or blocked")]
    Stall { motor: Motor },
    #[error("the line to the controller failed while homing motor {motor}: {error}")]
    Line { motor: Motor, error: String },
}
