//! The terminal view's colours, one for each thing drawn: the panel and
//! the views share them.

use ratatui::style::Color;

pub(super) const ARM: Color = Color::LightGreen;
pub(super) const NEAR: Color = Color::Yellow;
pub(super) const ERROR: Color = Color::Red;
pub(super) const TABLE: Color = Color::DarkGray;
pub(super) const PATH: Color = Color::Gray;
/// The straight line from sample to sample, under the executed path.
pub(super) const PLANNED: Color = Color::DarkGray;
pub(super) const FRAME: Color = Color::Yellow;
pub(super) const TARGET: Color = Color::Cyan;
pub(super) const OBJECT: Color = Color::Blue;
pub(super) const CARRIED: Color = Color::LightCyan;
