//! A fake simulator for engine tests: a deterministic, sleep-free formula of the case that
//! gives stationary, periodic and unbounded runs, and panics for one chosen case.

use railstab::classify::{Classification, RunClass, Unbounded, UnboundedReason};
use railstab::ensemble::{Case, CaseGrid, Summary};
use railstab::track::{CantRule, Turn};

/// Above this speed a run is unbounded (flange climb).
pub const UNBOUNDED_ABOVE_MPS: f64 = 60.0;
/// At this speed (on straight track, y0 = 1 mm) the simulator panics.
pub const PANIC_SPEED_MPS: f64 = 25.0;

pub struct FakeSimulator;

impl railstab::ensemble::Simulator for FakeSimulator {
    fn simulate(&self, case: &Case) -> Summary {
        if case.is_straight() && case.v_mps == PANIC_SPEED_MPS && case.y0_m == 0.001 {
            panic!("fake model blew up at v = {}", case.v_mps);
        }
        let cant_m = (!case.is_straight()).then(|| 0.16f64.min(300.0 * 0.1 / case.radius_m));
        Summary::classified(
            &classification(case),
            cant_m,
            Some(vec![case.y0_m, case.v_mps]),
        )
    }
}

/// Stationary below 40 m/s (offset in curves, settled after 200 m + 10 s per m/s), a limit
/// cycle above, unbounded above 60 m/s.
fn classification(case: &Case) -> Classification {
    let offset = if case.is_straight() {
        0.0
    } else {
        0.3 / case.radius_m
    };
    let amplitude = if case.v_mps > 40.0 {
        1e-4 * (case.v_mps - 40.0).sqrt() + 1e-3 * case.y0_m
    } else {
        0.0
    };
    let wavelength = 15.0 + case.v_mps / 7.0;
    let unbounded = (case.v_mps > UNBOUNDED_ABOVE_MPS).then(|| Unbounded {
        reason: UnboundedReason::FlangeClimb,
        distance_m: case.distance_m * UNBOUNDED_ABOVE_MPS / case.v_mps / 3.0,
    });
    let class = match (unbounded, amplitude > 0.0) {
        (Some(_), _) => RunClass::Unbounded,
        (None, true) => RunClass::Periodic,
        (None, false) => RunClass::Stationary,
    };
    let oscillates = class == RunClass::Periodic;
    Classification {
        class,
        unbounded,
        y_max_m: offset + amplitude,
        y_min_m: offset - amplitude,
        y_absmax_m: offset + amplitude,
        ptp_m: 2.0 * amplitude,
        y_last_m: offset,
        frequency_hz: oscillates.then(|| case.v_mps / wavelength),
        wavelength_m: oscillates.then_some(wavelength),
        period_peaks: oscillates.then_some(1),
        tail_maxima: if oscillates { 20 } else { 0 },
        // Stationary runs stop early, as the model's do once settled.
        settled_m: (class == RunClass::Stationary).then_some(200.0 + 10.0 * case.v_mps),
    }
}

/// A small map: 3 radii x 12 speeds x 2 initial displacements = 72 cases.
pub fn small_grid() -> CaseGrid {
    CaseGrid {
        radii: vec![300.0, 1200.0, f64::INFINITY],
        speeds: railstab::ensemble::parse_range("10:65:5").unwrap(),
        y0s: vec![0.001, 0.0045],
        yaw0s: vec![0.0],
        turn: Turn::Left,
        cant: CantRule::default(),
        distance_m: 1000.0,
        dt: railstab::simulate::StepRule::Fixed(1e-4),
    }
}
