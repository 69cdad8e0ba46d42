//! [`SettleDetector`]: decides online, from the samples the [`PeakTracker`](super::PeakTracker) gets (the
//! leading wheelset's lateral displacement every 0.05 m), that a run has come to rest on its
//! stationary solution or settled on a steady cycle (see *Steady cycles* below), so that the
//! integrator may stop it early. Fixed-size and
//! allocation-free like the peak record: the GPU kernel (`shaders/peaks.wgsl`) runs the same
//! arithmetic on the same samples.
//!
//! # The criterion
//! The samples are cut into consecutive windows of [`SETTLE_WINDOW_M`] = 100 m (a fixed
//! number of samples, several hunting wavelengths of 5-20 m), and each complete window's
//! range r = max y - min y is kept. After at least two complete windows, the run is
//! **settled** at the end of window k when
//!
//! 1. r_k < `tolerance_m` (default [`SETTLE_TOLERANCE_M`] = 1 µm, a tenth of the
//!    classifier's stationary tolerance `Tolerances::default().stationary_ptp_m`), and
//! 2. r_k <= `max_ratio` · r_(k-1) (default [`SETTLE_MAX_RATIO`] = 0.9: the motion is still
//!    dying away, not merely small), or r_k <= `floor_m` (default [`SETTLE_FLOOR_M`] = 10 nm:
//!    at rest to within the f32 round-off of a state of a few mm, where the ratio of two
//!    ranges of rounding noise means nothing).
//!
//! With the ranges shrinking by at least `max_ratio` per window, what motion is left after
//! window k is bounded by r_k · q / (1 - q) <= 9 µm for q = 0.9, below the stationary
//! tolerance (10 µm): a run stopped here would have been classified stationary had it run on.
//!
//! # What it cannot stop at rest
//! * a **constant-amplitude cycle** (any limit cycle, the 0.03 mm micro cycles included):
//!   its window ranges are its p-t-p (>= 1 µm fails 1.), and a smaller one has equal ranges
//!   in every window (fails 2. unless it is below 10 nm);
//! * a **growing** run: its ranges grow, so r_k > r_(k-1) fails 2.;
//! * a **slow drift** still moving, y = a + b s: every window has the same range |b| · 100 m,
//!   so it fails 2. unless |b| < 1e-10 (1 µm per 10 km);
//! * an **irregular** run: it moves by more than 1 µm.
//!
//! It can only stop a run whose last window moved less than 1 µm after a window that moved
//! more: a run at rest, to within less than a tenth of what the classifier calls stationary.
//!
//! # Steady cycles
//! The same windows also stop a run that has settled on a **steady cycle** (any attractor
//! whose envelope no longer moves: a limit cycle, a period-doubled cycle). A complete window
//! is *steady* when its max and its min each equal those of the window before to within
//! [`CYCLE_STEADY_REL`] (0.1 %) of its range plus [`CYCLE_STEADY_ABS_M`] (10 nm, f32
//! round-off): well inside the classifier's periodic spread (1 % of p-t-p over the last 16
//! cycles) and above the sampling error of a window's extreme (y sampled every 0.05 m misses
//! the crest of a 5 m wave by at most 0.05 % of its amplitude, 0.025 % of the range).
//! [`SettleDetector::follow_cycle`] then
//!
//! 1. after [`CYCLE_RESTART_WINDOWS`] steady windows in a row (300 m of an unchanged
//!    envelope), moves the start of the classified tail back to now, if it lies later
//!    (the classifier then sees only the steady part, as it would have seen the end of the
//!    full run);
//! 2. undoes that restart ([`drop_early_tail`]) if a later window is not steady while the
//!    planned tail start is still ahead (past it, the earlier tail is kept: it holds the
//!    whole planned tail); the integrator does the same when the run stops unbounded, so such
//!    runs report what the full run would;
//! 3. stops the run after [`CYCLE_STOP_WINDOWS`] steady windows in a row (500 m unchanged)
//!    once the tail holds a full ring of peaks (16 maxima and minima) that repeat as the
//!    classifier's periodic class demands (`peaks_repeat`: a steady envelope over scattered,
//!    quasi-periodic peaks goes on), leaving the class and metrics to the classifier as for
//!    any run (`settled_m` records where it stopped).
//!
//! A slow transient passes for steady only if its envelope moves less than 0.1 % of the
//! range per 100 m for 500 m. The check: the default map with and without this stop gives
//! 792 of 792 statuses equal and every metric within 1 % or 0.05 mm (docs/validation.md).

use super::peaks::{PeakRing, PeakTracker, PEAK_CAPACITY};
use super::tolerances::Tolerances;
use crate::real::Real;

/// Window length [m]: several hunting wavelengths (5-20 m).
pub const SETTLE_WINDOW_M: f64 = 100.0;

/// Largest range of y in the last window of a settled run [m]: a tenth of the classifier's
/// stationary tolerance (`Tolerances::default().stationary_ptp_m` = 1e-5 m).
pub const SETTLE_TOLERANCE_M: f64 = 1e-6;

/// Largest ratio of the last window's range to the previous window's.
pub const SETTLE_MAX_RATIO: f64 = 0.9;

/// A last-window range at or below this needs no shrinking [m] (f32 round-off scale).
pub const SETTLE_FLOOR_M: f64 = 1e-8;

/// Envelope change allowed between two steady windows, relative to the window's range.
pub const CYCLE_STEADY_REL: f64 = 1e-3;

/// Envelope change always allowed between two steady windows [m] (f32 round-off of y).
pub const CYCLE_STEADY_ABS_M: f64 = 1e-8;

/// Steady windows in a row (3 windows, 300 m, of one envelope) after which the classified
/// tail may start.
pub const CYCLE_RESTART_WINDOWS: u32 = 2;

/// Steady windows in a row (5 windows, 500 m, of one envelope) after which a run whose full
/// ring of peaks repeats stops.
pub const CYCLE_STOP_WINDOWS: u32 = 4;

/// What one sample did to the settle test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SettleStep {
    /// Added to the current window.
    Sampled,
    /// Completed a window (not settled): time for [`SettleDetector::follow_cycle`].
    WindowEnded,
    /// Completed a window and settled the run at rest.
    Settled,
}

/// The thresholds of the settle criterion (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SettleCriterion {
    /// Samples per window; 0 never settles (early stop off).
    pub window_samples: u32,
    pub tolerance_m: f64,
    pub max_ratio: f64,
    pub floor_m: f64,
}

impl SettleCriterion {
    /// The default thresholds for samples `spacing_m` apart (windows of
    /// [`SETTLE_WINDOW_M`]).
    pub fn for_spacing(spacing_m: f64) -> SettleCriterion {
        let samples = (SETTLE_WINDOW_M / spacing_m).round();
        SettleCriterion {
            window_samples: samples.clamp(1.0, u32::MAX as f64) as u32,
            tolerance_m: SETTLE_TOLERANCE_M,
            max_ratio: SETTLE_MAX_RATIO,
            floor_m: SETTLE_FLOOR_M,
        }
    }

    /// A criterion that never settles (runs go their full distance).
    pub fn never() -> SettleCriterion {
        SettleCriterion {
            window_samples: 0,
            ..SettleCriterion::for_spacing(1.0)
        }
    }
}

/// The online settle test of one run (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SettleDetector<R: Real = f64> {
    /// Samples per window; 0 never settles.
    pub window_samples: u32,
    pub tolerance_m: R,
    pub max_ratio: R,
    pub floor_m: R,
    /// Samples in the current window so far.
    pub in_window: u32,
    /// Range of the current window so far.
    pub window_min_m: R,
    pub window_max_m: R,
    /// Complete windows.
    pub windows: u32,
    /// Range of the last complete window but one.
    pub previous_range_m: R,
    /// Smallest and largest y of the last complete window.
    pub last_min_m: R,
    pub last_max_m: R,
    /// Complete windows in a row whose envelope equals the one before (see the module doc).
    pub steady_windows: u32,
    /// Distance of the sample that completed the settled window.
    pub settled_at_m: Option<R>,
    /// True when the run stopped on a steady cycle rather than at rest.
    pub on_cycle: bool,
}

impl<R: Real> SettleDetector<R> {
    pub fn new(criterion: &SettleCriterion) -> Self {
        SettleDetector {
            window_samples: criterion.window_samples,
            tolerance_m: R::of(criterion.tolerance_m),
            max_ratio: R::of(criterion.max_ratio),
            floor_m: R::of(criterion.floor_m),
            in_window: 0,
            window_min_m: R::infinity(),
            window_max_m: R::neg_infinity(),
            windows: 0,
            previous_range_m: R::zero(),
            last_min_m: R::zero(),
            last_max_m: R::zero(),
            steady_windows: 0,
            settled_at_m: None,
            on_cycle: false,
        }
    }

    /// True once the run has settled.
    pub fn is_settled(&self) -> bool {
        self.settled_at_m.is_some()
    }

    /// Adds one sample (distances increasing). Non-finite samples and samples after settling
    /// are ignored.
    pub fn push(&mut self, distance_m: R, y_m: R) -> SettleStep {
        if self.window_samples == 0 || self.is_settled() || !y_m.is_finite() {
            return SettleStep::Sampled;
        }
        self.window_min_m = self.window_min_m.min(y_m);
        self.window_max_m = self.window_max_m.max(y_m);
        self.in_window += 1;
        if self.in_window < self.window_samples {
            return SettleStep::Sampled;
        }
        let range = self.window_max_m - self.window_min_m;
        let shrinking = range <= self.max_ratio * self.previous_range_m || range <= self.floor_m;
        let settled = self.windows >= 1 && range < self.tolerance_m && shrinking;
        let allowed = R::of(CYCLE_STEADY_REL) * range + R::of(CYCLE_STEADY_ABS_M);
        let steady = self.windows >= 1
            && (self.window_max_m - self.last_max_m).abs() <= allowed
            && (self.window_min_m - self.last_min_m).abs() <= allowed;
        self.steady_windows = if steady { self.steady_windows + 1 } else { 0 };
        self.previous_range_m = range;
        self.last_min_m = self.window_min_m;
        self.last_max_m = self.window_max_m;
        self.windows += 1;
        self.in_window = 0;
        self.window_min_m = R::infinity();
        self.window_max_m = R::neg_infinity();
        if settled {
            self.settled_at_m = Some(distance_m);
            return SettleStep::Settled;
        }
        SettleStep::WindowEnded
    }

    /// One sample into the settle test and, when it ends a window, the steady-cycle test
    /// ([`Self::follow_cycle`]); true when the run is to stop as settled (at rest or on its
    /// cycle).
    pub fn sample(
        &mut self,
        tracker: &mut PeakTracker<R>,
        planned_tail_m: R,
        distance_m: R,
        y_m: R,
    ) -> bool {
        match self.push(distance_m, y_m) {
            SettleStep::Settled => true,
            SettleStep::WindowEnded => self.follow_cycle(tracker, planned_tail_m, distance_m),
            SettleStep::Sampled => false,
        }
    }

    /// The steady-cycle part of early stop (module doc), after a window ended at
    /// `distance_m`: moves the tail start of `tracker` (planned at `planned_tail_m`) and
    /// returns true when the run is to stop on its steady cycle.
    pub fn follow_cycle(
        &mut self,
        tracker: &mut PeakTracker<R>,
        planned_tail_m: R,
        distance_m: R,
    ) -> bool {
        let steady = self.steady_windows;
        if steady == CYCLE_RESTART_WINDOWS && distance_m < tracker.tail_start_m {
            tracker.restart_tail(distance_m);
        } else if steady == 0 {
            drop_early_tail(tracker, planned_tail_m, distance_m);
        }
        let full = PEAK_CAPACITY as u32;
        let stop = steady >= CYCLE_STOP_WINDOWS
            && tracker.maxima.count >= full
            && tracker.minima.count >= full
            && peaks_repeat(tracker, self.last_max_m - self.last_min_m);
        if stop {
            self.settled_at_m = Some(distance_m);
            self.on_cycle = true;
        }
        stop
    }
}

/// Undoes a tail restart before the planned tail start `planned_tail_m` while that start is
/// still ahead (at `distance_m`): the record is then the full run's again. Called when the
/// envelope moves and when the run stops unbounded. Past the planned start the earlier tail
/// is kept (it holds the whole planned tail and a steady stretch before it).
pub fn drop_early_tail<R: Real>(tracker: &mut PeakTracker<R>, planned_tail_m: R, distance_m: R) {
    if distance_m < planned_tail_m && tracker.tail_start_m < planned_tail_m {
        tracker.restart_tail(planned_tail_m);
    }
}

/// The classifier's periodic test on a full ring of peaks ([`Tolerances::default`]), with
/// the last window's range `range_m` for the p-t-p: the held maxima, and the held minima,
/// repeat with a period of 1 to `max_period_peaks` maxima to within
/// max(`periodic_spread_abs_m`, `periodic_spread_rel` · range). A steady envelope over
/// scattered peaks (quasi-periodic motion) does not stop the run.
fn peaks_repeat<R: Real>(tracker: &PeakTracker<R>, range_m: R) -> bool {
    let tol = Tolerances::default();
    let allowed = R::of(tol.periodic_spread_abs_m).max(R::of(tol.periodic_spread_rel) * range_m);
    (1..=tol.max_period_peaks as usize).any(|period| {
        phase_spread(&tracker.maxima, period) <= allowed
            && phase_spread(&tracker.minima, period) <= allowed
    })
}

/// Largest range of y among the held peaks of `ring` of equal phase (index from the oldest
/// held, modulo `period`).
pub fn phase_spread<R: Real>(ring: &PeakRing<R>, period: usize) -> R {
    let first = ring.first_held();
    let held = (ring.count - first) as usize;
    let mut worst = R::zero();
    for phase in 0..period {
        let (mut lo, mut hi) = (R::infinity(), R::neg_infinity());
        for k in (phase..held).step_by(period) {
            let y = ring.y_m[(first as usize + k) % PEAK_CAPACITY];
            lo = lo.min(y);
            hi = hi.max(y);
        }
        worst = worst.max(hi - lo);
    }
    worst
}

#[cfg(test)]
#[path = "settle_tests.rs"]
mod tests;
