//! Output: SVG line plots (hand-written SVG, no font or system dependency), bifurcation
//! diagrams of speed sweeps, CSV helpers and the critical-speed table.

pub mod bifurcation;
pub mod critical;
pub mod orbits;
pub mod svg;
pub mod tables;

pub use svg::{Panel, Series, Style, Symbol};
