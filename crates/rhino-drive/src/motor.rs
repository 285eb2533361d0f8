//! A Mark III motor port, A to H. The drive file's per-motor arrays hold
//! motors A..F (the arm and its gripper), in letter order.

use serde::{Deserialize, Serialize};

/// One of the controller's motor ports: A = 0 … H = 7.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(try_from = "u8", into = "u8")]
pub struct Motor(u8);

/// Motors A..F: the ones a drive file commands.
pub const MOTORS: usize = 6;
/// The controller's motor ports, A..H.
pub const PORTS: usize = 8;

impl Motor {
    /// Every port of the controller, A to H.
    pub const ALL: [Motor; PORTS] = [Motor(0), Motor(1), Motor(2), Motor(3), Motor(4), Motor(5), Motor(6), Motor(7)];

    pub fn from_letter(c: char) -> Option<Motor> {
        let c = c.to_ascii_uppercase();
        ('A'..='H').contains(&c).then(|| Motor(c as u8 - b'A'))
    }

    pub fn from_index(i: usize) -> Option<Motor> {
        (i < PORTS).then_some(Motor(i as u8))
    }

    pub fn letter(self) -> char {
        (b'A' + self.0) as char
    }

    pub fn index(self) -> usize {
        usize::from(self.0)
    }

    /// The motors a drive file commands, A..F, in index order.
    pub fn driven() -> impl Iterator<Item = Motor> {
        Motor::ALL.into_iter().take(MOTORS)
    }
}

impl std::fmt::Display for Motor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.letter())
    }
}

impl TryFrom<u8> for Motor {
    type Error = String;

    fn try_from(i: u8) -> Result<Motor, String> {
        Motor::from_index(usize::from(i))
            .ok_or_else(|| format!("motor index {i} is not a Mark III motor (0..=7, A..H)"))
    }
}

impl From<Motor> for u8 {
    fn from(m: Motor) -> u8 {
        m.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn letters_and_indices_agree() {
        for (i, m) in Motor::ALL.iter().enumerate() {
            assert_eq!(m.index(), i);
            assert_eq!(Motor::from_letter(m.letter()), Some(*m));
            assert_eq!(Motor::from_letter(m.letter().to_ascii_lowercase()), Some(*m));
        }
        assert_eq!(Motor::from_letter('I'), None);
        assert_eq!(Motor::from_index(8), None);
    }
}
