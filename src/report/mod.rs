//! Output: SVG line plots (hand-written SVG, no font or system dependency), bifurcation
//! diagrams of speed sweeps, the critical-speed table, and the writer layer ([`writer`]):
//! every CSV through the `csv` crate from typed rows, JSON through serde_json.

pub mod analyses;
pub mod bifurcation;
pub mod critical;
pub mod orbits;
pub mod patch;
pub mod run;
pub mod svg;
pub mod tables;
pub mod writer;

pub use svg::{Panel, Series, Style, Symbol};
