//! The header of a version 2 or 3 file, whose controller gives all motors
//! one speed: read, then taken as a version 4 header with that speed for
//! every motor.

use serde::Deserialize;

use super::format::{
    Controller, ControllerKind, Gripper, Header, JOINTS, Joint, JointMotor, MOTORS, Parity, Profile, Tool,
};

#[derive(Deserialize)]
pub(crate) struct HeaderV3 {
    profile: ProfileV3,
    program_name: String,
    program_sha256: [u8; 32],
    world_sha256: Option<[u8; 32]>,
    compiler_version: String,
    start_counts: [i32; MOTORS],
    segment_count: u32,
    sample_count: u64,
    cycle_start: Option<u32>,
}

#[derive(Deserialize)]
struct ProfileV3 {
    name: String,
    joints: [Joint; JOINTS],
    motors: [JointMotor; JOINTS],
    tool: Tool,
    gripper: Gripper,
    controller: ControllerV3,
}

#[derive(Deserialize)]
struct ControllerV3 {
    kind: ControllerKind,
    baud: u32,
    data_bits: u8,
    parity: Parity,
    stop_bits: u8,
    max_counts_per_command: u8,
    counts_per_second: f64,
}

impl From<HeaderV3> for Header {
    fn from(h: HeaderV3) -> Header {
        let p = h.profile;
        let c = p.controller;
        let controller = Controller {
            kind: c.kind,
            baud: c.baud,
            data_bits: c.data_bits,
            parity: c.parity,
            stop_bits: c.stop_bits,
            max_counts_per_command: c.max_counts_per_command,
            counts_per_second: c.counts_per_second,
            motor_counts_per_second: [c.counts_per_second; MOTORS],
        };
        Header {
            profile: Profile {
                name: p.name,
                joints: p.joints,
                motors: p.motors,
                tool: p.tool,
                gripper: p.gripper,
                controller,
            },
            program_name: h.program_name,
            program_sha256: h.program_sha256,
            world_sha256: h.world_sha256,
            compiler_version: h.compiler_version,
            start_counts: h.start_counts,
            segment_count: h.segment_count,
            sample_count: h.sample_count,
            cycle_start: h.cycle_start,
        }
    }
}
