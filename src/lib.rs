//! `rhino`: an off-line programming toolchain for the RHINO XR-2 arm.
//! The pipeline, stage by stage, is in ARCHITECTURE.md.

pub mod diag;
pub mod emit;
pub mod kin;
pub mod lower;
pub mod motion;
pub mod name;
pub mod pipeline;
pub mod render;
pub mod resolve;
pub mod robot;
pub mod source;
pub mod span;
pub mod suggest;
pub mod syntax;
pub mod text;
pub mod world;
