//! Test fixtures shared by the unit tests of every layer above the run: HSFV1 on S1002/UIC60,
//! built once per test binary.

use super::Simulation;
use crate::vehicle::Vehicle;
use std::sync::OnceLock;

/// HSFV1 on S1002/UIC60 with the default (elastic) tables.
pub(crate) fn hsfv1() -> &'static Simulation {
    static SIM: OnceLock<Simulation> = OnceLock::new();
    SIM.get_or_init(|| Simulation::from_profiles(Vehicle::hsfv1(), "s1002", "uic60").unwrap())
}
