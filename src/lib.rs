//! railstab: non-linear stability analysis of railway vehicles on straight and curved track.
//!
//! The one data path: profiles -> contact tables -> (vehicle, track, case grid) ->
//! backend batch run -> per-case summaries -> analyses -> CSV + SVG.

pub mod analysis;
pub mod classify;
pub mod cli;
pub mod contact;
pub mod digest;
pub mod ensemble;
pub mod error;
pub mod geometry;
pub mod gpu;
pub mod integrate;
pub mod model;
pub mod profile;
pub mod real;
pub mod report;
pub mod sensitivity;
pub mod simulate;
pub mod track;
pub mod vehicle;
pub mod wgsl;

pub use error::InputError;
pub use real::Real;
