//! Analyses built on runs and batches, each a library call from a checked configuration
//! (or a batch's results) to a typed, serialisable result: the critical speeds of a speed
//! sweep ([`critical`]) and of a map over radii ([`map`]), the threshold y0 between decay and
//! hunting ([`threshold`]), the descending-speed methods ([`descent`]: ramp and
//! continuation), linear stability about the stationary solution ([`linear`]) and periodic
//! orbits computed directly, with their continuation in speed ([`orbits`]).

pub mod critical;
pub mod descent;
pub mod linear;
pub mod map;
pub mod orbits;
pub mod threshold;
