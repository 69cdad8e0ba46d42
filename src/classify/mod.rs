//! The **classification and metrics** of one run, computed
//! from a compact record that is built online, sample by sample ([`PeakTracker`]), so that the
//! GPU kernel can build the same record and the CPU classifies it ([`classify`]).
//!
//! # Definitions (docs/model.md, "Classification and metrics")
//! The signal is the leading wheelset's lateral displacement y_lw against distance s. Only its
//! **settled tail** counts: samples at s >= `tail_start_m` (chosen by the caller, e.g. the last
//! half of the run).
//!
//! * **Peak**: a local maximum or minimum of y, confirmed once y has swung back from it by
//!   more than 1e-6 m (so round-off chatter makes no peaks); its position and value are the
//!   vertex of the parabola through the three samples around it. The last 16 maxima and 16
//!   minima of the tail are kept.
//! * **p-t-p** (peak-to-peak): the difference between a maximum and the **following**
//!   minimum; reported `ptp_m` is the largest such difference among the kept peaks, so an
//!   offset (asymmetric) cycle in a curve gets its true p-t-p, and max y != -min y.
//! * **max y_lw, min y_lw**: the largest / smallest y over the tail (samples and interpolated
//!   peaks); **max |y_lw|** = max(|max|, |min|). For a stationary run all three are the final
//!   value (the stationary solution) and p-t-p is 0.
//! * **wavelength**: the mean distance between successive kept maxima and minima;
//!   **frequency** = v / wavelength.
//!
//! # Classes
//! * **stationary**: the range of the kept peaks (highest kept maximum minus lowest kept
//!   minimum; without oscillation, the range of y over the tail) is below `stationary_ptp_m`
//!   (default 1e-5 m), i.e. the last 16 cycles all stayed within it;
//! * **periodic** (limit cycle): the kept maxima, and the kept minima, each lie within
//!   max(`periodic_spread_abs_m` = 0.02 mm, `periodic_spread_rel` = 1 % of p-t-p); cycles of
//!   2..4 maxima per period (period doubling) are recognised by comparing peaks of equal
//!   phase, and reported in `period_peaks`;
//! * **growing / decaying**: still transient at the end of the run: the successive p-t-p
//!   values trend monotonically (|Kendall tau| >= 0.8); a tail without oscillation that
//!   drifts is decaying when its slope falls, growing otherwise;
//! * **irregular** (quasi-periodic or chaotic): peaks scatter without such a trend;
//! * **unbounded**: the integrator stopped the run (contact-table range exceeded, flange
//!   climb, yaw limit, or a non-finite value), with the reason and distance;
//! * **undetermined**: too few samples or peaks in the tail to decide (a tail shorter than
//!   four cycles): lengthen the run.
//!
//! # Early stop
//! A run that has come to rest ([`SettleDetector`]: a 100 m window that moved less than
//! 1 µm after one that moved more) is stopped there and reported **stationary**
//! ([`classify_run`]) with the distance it ran (`settled_m`); y_max / y_min are then the
//! extremes of that last window. Growing runs and drifts never settle. A run whose envelope
//! has not moved for 500 m (a steady cycle) is stopped once its tail (started where the
//! envelope became steady, if that is before the planned tail) holds 16 maxima and minima,
//! and classified as every run (see [`settle`](self::settle)).

pub mod class;
pub mod kinds;
pub mod peaks;
pub mod settle;
pub mod tolerances;

pub use class::{classify, classify_run, Classification};
pub use kinds::{RunClass, Unbounded, UnboundedReason};
pub use peaks::{parabola_vertex, Peak, PeakRing, PeakTracker, DEFAULT_MIN_SWING_M, PEAK_CAPACITY};
pub use settle::{
    drop_early_tail, SettleCriterion, SettleDetector, SettleStep, CYCLE_RESTART_WINDOWS,
    CYCLE_STEADY_ABS_M, CYCLE_STEADY_REL, CYCLE_STOP_WINDOWS, SETTLE_FLOOR_M, SETTLE_MAX_RATIO,
    SETTLE_TOLERANCE_M, SETTLE_WINDOW_M,
};
pub use tolerances::Tolerances;

#[cfg(test)]
mod tests;
