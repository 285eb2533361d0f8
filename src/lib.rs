//! `rhino`: an off-line programming toolchain for the RHINO XR-2 arm.
//! The pipeline, stage by stage, is in ARCHITECTURE.md.
//!
//! The public API is what the `rhino` command, the tests, the benches, the
//! monitor and the simulator use:
//!
//! - [`pipeline`]: the entry, [`pipeline::run`], on a program held in
//!   memory and a [`pipeline::Files`] reader; its [`pipeline::Options`],
//!   [`pipeline::Outcome`], [`pipeline::Status`], [`pipeline::Summary`].
//! - [`source`], [`span`], [`diag`], [`render`]: the files of a run, spans
//!   into them, diagnostics and their rendering (text or JSON lines).
//! - The stages, each with its entry and its representation:
//!   [`syntax`] (`token::lex`, `parse::parse`, the AST), [`lower`]
//!   (`lower`, the IR in `lower::ir`), [`world`] (`load`, `World`),
//!   [`resolve`] (`resolve`, `Target`), [`robot`] (`load`, `Profile`),
//!   [`kin`] (`Arm`: `fk`, `ik`, `nearest`, `violation`), [`motion`]
//!   (`plan`, `Motion`, the interpolation in `motion::interp`); and
//!   [`name`], the names they share.
//! - [`emit`]: the drive file as `rhino compile` writes it,
//!   [`emit::Encoded`] (from the pipeline with [`pipeline::Options::encode`]).
//! - [`trace`]: every sample of a motion (from a program, through the
//!   pipeline with [`pipeline::Options::trace`], or from a drive file),
//!   what the simulator's views draw; [`viewer`], the page that shows it;
//!   [`plot`], static pictures of it (SVG, PNG) for a report;
//!   [`tui`], the terminal's screen of it ([`tui::render`] into any
//!   ratatui backend, [`tui::State`] and its keys).
//! - [`urdf`]: the profile as a URDF for ROS, and the joint names and
//!   finger positions a trace's `JointTrajectory` gives.
//! - [`lsp`]: the language server ([`lsp::serve`] on any connection).
//! - [`monitor`]: the interactive system's state machine
//!   ([`monitor::Monitor::execute`]), which reads no terminal.
//!
//! Everything else is `pub(crate)`: the drive-file builders (in `emit`), the
//! suggestions, number formatting, and each stage's helpers.

#![forbid(unsafe_code)]
#![warn(unreachable_pub)]

pub mod cell;
pub mod diag;
pub mod emit;
pub mod geom;
pub(crate) mod hash;
pub mod kin;
pub mod lower;
pub mod lsp;
pub mod monitor;
pub mod motion;
pub mod name;
pub mod pipeline;
pub mod plot;
pub mod render;
pub(crate) mod repeats;
pub mod resolve;
pub mod robot;
pub mod source;
pub mod span;
pub(crate) mod suggest;
pub mod syntax;
pub(crate) mod text;
pub(crate) mod toml_syntax;
pub mod trace;
pub mod tui;
pub mod urdf;
pub mod viewer;
pub mod world;
