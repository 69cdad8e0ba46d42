//! Analyses built on runs and batches: the critical speeds of a speed sweep ([`critical`]),
//! linear stability about the stationary solution ([`linear`]) and periodic orbits computed
//! directly, with their continuation in speed ([`orbits`]).

pub mod critical;
pub mod linear;
pub mod orbits;
