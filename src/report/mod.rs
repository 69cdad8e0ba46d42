//! Output: SVG line plots (hand-written SVG, no font or system dependency), CSV helpers and
//! the critical-speed table.

pub mod critical;
pub mod svg;
pub mod tables;

pub use svg::{Panel, Series, Style};
