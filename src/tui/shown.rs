//! The pose the screen shows at the playback clock: a sample's own, as the
//! trace gives it, when the clock is at the sample's time; between two
//! samples, the executed one (each motor's counts as its runs have moved
//! them, [`Trace::counts_at`], turned into link angles and the tip).

use std::collections::BTreeMap;

use crate::kin::{Arm, CountsToLinks};
use crate::robot::Profile;
use crate::trace::{Pose, Sample, Trace, pose};
use rhino_drive::{JOINTS, Motor};

/// What the views and the panel draw of the arm.
#[derive(Clone, Debug)]
pub(super) struct Shown {
    pub(super) links_deg: [f64; JOINTS],
    /// Motors by letter, to the nearest count (a motor counts whole steps).
    pub(super) counts: BTreeMap<String, i64>,
    /// The gripper's counts, fractional between samples.
    pub(super) gripper: f64,
    pub(super) tip: Pose,
}

impl Shown {
    pub(super) fn of_sample(s: &Sample) -> Shown {
        Shown { links_deg: s.links_deg, counts: s.counts.clone(), gripper: s.gripper as f64, tip: s.tip }
    }
}

/// Counts into link angles and the tip, by the trace's profile.
#[derive(Debug)]
pub(crate) struct Executed {
    arm: Arm,
    /// `None` when the profile's coupling cannot be inverted: then the
    /// screen shows samples only.
    to_links: Option<CountsToLinks>,
    gripper: usize,
}

impl Executed {
    pub(super) fn new(trace: &Trace) -> Executed {
        let profile = Profile::from_drive(trace.robot.clone());
        Executed {
            arm: Arm::new(&profile),
            to_links: CountsToLinks::new(&profile),
            gripper: profile.drive.gripper.motor.index(),
        }
    }

    /// The pose at time `t` of the executed path.
    pub(super) fn at(&self, trace: &Trace, t: f64) -> Option<Shown> {
        let to_links = self.to_links.as_ref()?;
        let counts = trace.counts_at(t);
        let q = to_links.links_f(&counts);
        Some(Shown {
            links_deg: q.map(f64::to_degrees),
            counts: Motor::driven().map(|m| (m.to_string(), counts[m.index()].round() as i64)).collect(),
            gripper: counts[self.gripper],
            tip: pose(&self.arm.fk(&q)),
        })
    }
}
