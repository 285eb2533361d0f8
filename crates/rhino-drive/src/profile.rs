//! The robot profile as a drive file carries it: plain numbers, no TOML,
//! so that the player (and any other reader) derives the limits it
//! enforces from the profile itself rather than trusting a second copy.

use serde::{Deserialize, Serialize};

use super::motor::{MOTORS, Motor};

/// Joints of the XR-2's shape: waist, shoulder, elbow, wrist pitch, roll.
pub const JOINTS: usize = 5;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ControllerKind {
    Mark3,
    /// A new variant index: readers that know only the Mark III refuse its
    /// files (the file does not decode); Mark III files are unchanged.
    Mark4,
}

impl ControllerKind {
    /// The name a robot profile gives it.
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Mark3 => "mark3",
            ControllerKind::Mark4 => "mark4",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Parity {
    None,
    Even,
    Odd,
}

impl Parity {
    /// The letter of `9600 7E2`.
    pub fn letter(self) -> char {
        match self {
            Parity::None => 'N',
            Parity::Even => 'E',
            Parity::Odd => 'O',
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    pub kind: ControllerKind,
    pub baud: u32,
    pub data_bits: u8,
    pub parity: Parity,
    pub stop_bits: u8,
    /// The largest step of one motor in one sample.
    pub max_counts_per_command: u8,
    /// The motors' speed, where a motor has none of its own.
    pub counts_per_second: f64,
    /// Each motor's speed (A..F), counts a second: for the model of the
    /// controller's execution, time estimates and the player's checks.
    pub motor_counts_per_second: [f64; MOTORS],
}

impl Controller {
    /// Bits one character takes on the line: start, data, parity, stop.
    pub fn bits_per_char(&self) -> u32 {
        1 + u32::from(self.data_bits) + u32::from(self.parity != Parity::None) + u32::from(self.stop_bits)
    }

    /// Each motor's speed (A..F), counts a second.
    pub fn speeds(&self) -> [f64; MOTORS] {
        self.motor_counts_per_second
    }

    /// The fastest motor's speed, counts a second.
    pub fn fastest(&self) -> f64 {
        self.motor_counts_per_second.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }

    /// The slowest motor's speed, counts a second.
    pub fn slowest(&self) -> f64 {
        self.motor_counts_per_second.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// Seconds one character takes at `baud`.
    pub fn char_seconds(&self, baud: u32) -> f64 {
        f64::from(self.bits_per_char()) / f64::from(baud.max(1))
    }
}

/// One joint's Denavit-Hartenberg numbers and link range.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    pub name: String,
    pub d_mm: f64,
    pub a_mm: f64,
    pub alpha_deg: f64,
    pub offset_deg: f64,
    pub min_deg: f64,
    pub max_deg: f64,
}

/// The motor that drives a joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointMotor {
    pub motor: Motor,
    pub counts_per_deg: f64,
    pub min_counts: Option<i32>,
    pub max_counts: Option<i32>,
    /// Motor angle = coupling · link angles (degrees).
    pub coupling: [f64; JOINTS],
    /// Where its limit switch closes, in counts from the reference
    /// position: closed from there on, away from the reference.
    pub switch_counts: Option<i32>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tool {
    pub translate_mm: [f64; 3],
    pub rpy_deg: [f64; 3],
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gripper {
    pub motor: Motor,
    pub open_counts: i32,
    pub max_close_counts: i32,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Profile {
    pub name: String,
    pub joints: [Joint; JOINTS],
    /// `motors[i]` drives `joints[i]`.
    pub motors: [JointMotor; JOINTS],
    pub tool: Tool,
    pub gripper: Gripper,
    pub controller: Controller,
}

/// A motor's allowed absolute counts, inclusive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Limit {
    pub min: i32,
    pub max: i32,
}

impl Limit {
    pub fn contains(&self, counts: i64) -> bool {
        i64::from(self.min) <= counts && counts <= i64::from(self.max)
    }
}

/// The ranges within which a reader accepts a profile's numbers: beyond
/// them a time or a count computed from them would not be meaningful.
pub const BAUD: std::ops::RangeInclusive<u32> = 50..=4_000_000;
pub const COUNTS_PER_SECOND: std::ops::RangeInclusive<f64> = 1.0..=100_000.0;
const COUNTS_PER_DEG: std::ops::RangeInclusive<f64> = 1e-3..=1e4;
const DEGREES: std::ops::RangeInclusive<f64> = -720.0..=720.0;
const MM: std::ops::RangeInclusive<f64> = -1e5..=1e5;

impl Profile {
    /// The counts each motor A..F may reach: a joint motor's count limits,
    /// and within them what the link ranges allow (the coupling is linear,
    /// so its extremes over the box of link ranges are at the corners);
    /// the gripper from open to fully closed.
    pub fn limits(&self) -> [Limit; MOTORS] {
        let mut out = [Limit { min: 0, max: 0 }; MOTORS];
        for (i, m) in self.motors.iter().enumerate() {
            let (lo, hi) = self.count_box(i);
            // Within ±i32 by the ranges `check` enforces.
            let (lo, hi) = (lo.floor() as i32, hi.ceil() as i32);
            out[m.motor.index()] =
                Limit { min: m.min_counts.map_or(lo, |c| c.max(lo)), max: m.max_counts.map_or(hi, |c| c.min(hi)) };
        }
        let g = &self.gripper;
        let closed = g.open_counts.saturating_add(g.max_close_counts);
        out[g.motor.index()] = Limit { min: g.open_counts.min(closed), max: g.open_counts.max(closed) };
        out
    }

    /// The least and most counts joint `i`'s motor reaches over the box of
    /// link ranges, unrounded: its counts are linear in the links, so the
    /// extremes are at the box's corners.
    pub fn count_box(&self, i: usize) -> (f64, f64) {
        let m = &self.motors[i];
        let k = |j: usize| m.coupling[j] * m.counts_per_deg;
        let (mut lo, mut hi) = (0.0, 0.0);
        for (j, joint) in self.joints.iter().enumerate() {
            let (a, b) = (k(j) * joint.min_deg, k(j) * joint.max_deg);
            lo += a.min(b);
            hi += a.max(b);
        }
        (lo, hi)
    }

    /// Every number within the ranges a reader accepts, and the motors a
    /// permutation of A..F. The message names the first field that is not.
    pub fn check(&self) -> Result<(), String> {
        let c = &self.controller;
        if !BAUD.contains(&c.baud) {
            return Err(format!("the baud rate {} is outside {}..={}", c.baud, BAUD.start(), BAUD.end()));
        }
        if !matches!(c.data_bits, 7 | 8) || !matches!(c.stop_bits, 1 | 2) {
            return Err(format!(
                "{} data bits and {} stop bits: expected 7 or 8, and 1 or 2",
                c.data_bits, c.stop_bits
            ));
        }
        let protocol = c.kind.protocol();
        let largest = protocol.largest_step();
        if !(1..=largest).contains(&c.max_counts_per_command) {
            return Err(format!(
                "max_counts_per_command is {}; the {} takes 1..={largest}",
                c.max_counts_per_command,
                protocol.name()
            ));
        }
        let speeds = std::iter::once(('*', c.counts_per_second))
            .chain(Motor::driven().map(|m| (m.letter(), c.motor_counts_per_second[m.index()])));
        for (m, speed) in speeds {
            if !COUNTS_PER_SECOND.contains(&speed) {
                let who = if m == '*' { "the motors'".to_string() } else { format!("motor {m}'s") };
                return Err(format!(
                    "{who} speed {speed} counts/s is outside {}..={}",
                    COUNTS_PER_SECOND.start(),
                    COUNTS_PER_SECOND.end()
                ));
            }
        }
        for j in &self.joints {
            let lengths = [j.d_mm, j.a_mm];
            let angles = [j.alpha_deg, j.offset_deg, j.min_deg, j.max_deg];
            if !lengths.iter().all(|x| MM.contains(x)) || !angles.iter().all(|x| DEGREES.contains(x)) {
                return Err(format!("joint `{}` has a length or angle that is not a sane finite number", j.name));
            }
            if !(j.min_deg <= 0.0 && 0.0 <= j.max_deg) {
                return Err(format!("joint `{}`'s range {} to {} excludes 0", j.name, j.min_deg, j.max_deg));
            }
        }
        let mut seen = [false; 8];
        let letters = self.motors.iter().map(|m| m.motor).chain([self.gripper.motor]);
        for m in letters {
            if m.index() >= MOTORS || std::mem::replace(&mut seen[m.index()], true) {
                return Err(format!("motor {m} is used twice or is not one of A..F"));
            }
        }
        for m in &self.motors {
            if !COUNTS_PER_DEG.contains(&m.counts_per_deg) || !m.coupling.iter().all(|k| (-10.0..=10.0).contains(k)) {
                return Err(format!("motor {}'s counts_per_deg or coupling is not a sane finite number", m.motor));
            }
            if m.min_counts.is_some_and(|c| c > 0) || m.max_counts.is_some_and(|c| c < 0) {
                return Err(format!("motor {}'s count limits exclude 0, the reference position", m.motor));
            }
            if let Some(s) = m.switch_counts
                && (s == 0 || protocol.switch_bit(m.motor).is_none())
            {
                return Err(format!(
                    "motor {} has a switch at {s} counts: there is none the controller reports",
                    m.motor
                ));
            }
        }
        let g = &self.gripper;
        if let Some(port) = protocol.gripper().filter(|&port| port != g.motor) {
            return Err(format!(
                "the gripper is motor {}: the {} drives motor {port} as its gripper",
                g.motor,
                protocol.name()
            ));
        }
        if g.max_close_counts <= 0 || g.open_counts.checked_add(g.max_close_counts).is_none() {
            return Err(format!("the gripper's max_close_counts {} is not positive", g.max_close_counts));
        }
        if !self.tool.translate_mm.iter().all(|x| MM.contains(x))
            || !self.tool.rpy_deg.iter().all(|x| DEGREES.contains(x))
        {
            return Err("the tool's translate or rpy is not a sane finite number".into());
        }
        for (m, l) in Motor::driven().zip(self.limits()) {
            if l.min > l.max || !l.contains(0) {
                return Err(format!("motor {m}'s limits {} to {} exclude the reference position", l.min, l.max));
            }
            if let Some(most) = protocol.position_limit().filter(|&most| l.min < -most || l.max > most) {
                return Err(format!(
                    "motor {m}'s limits {} to {} reach past the {}'s positions, -{most}..{most}",
                    l.min,
                    l.max,
                    protocol.name()
                ));
            }
            let switch = self.motors.iter().find(|j| j.motor == m).and_then(|j| j.switch_counts);
            if let Some(s) = switch.filter(|s| !l.contains(i64::from(*s))) {
                return Err(format!("motor {m}'s switch at {s} counts is outside its limits {} to {}", l.min, l.max));
            }
        }
        Ok(())
    }

    /// The switch position of motor `m`, if the profile gives one.
    pub fn switch(&self, m: Motor) -> Option<i32> {
        self.motors.iter().find(|j| j.motor == m).and_then(|j| j.switch_counts)
    }
}
