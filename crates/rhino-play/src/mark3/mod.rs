//! The Mark III as the player drives it: relative steps, each sent with a
//! query of its motor, whose one-byte reply (the counts still to go) is
//! weighed against what a byte lost on the line could have left
//! ([`verdict`]); then the motors polled until each reports 0. Nothing is
//! read back but the counts to go, so a command whose reply does not
//! settle it is left to the operator.

pub(crate) mod home;
mod play;
pub(crate) mod verdict;

pub(crate) use play::play;
