//! The classifier's thresholds ([`Tolerances`]), with their documented defaults and checks.

use crate::error::InputError;
use serde::{Deserialize, Serialize};

/// Thresholds of the classifier (documented defaults in [`Tolerances::default`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Tolerances {
    /// Stationary when the range of the held peaks (or of y over the tail, without peaks) is
    /// below this [m].
    pub stationary_ptp_m: f64,
    /// Periodic when the spread of the held maxima and of the held minima is at most
    /// `max(periodic_spread_abs_m, periodic_spread_rel * ptp)`.
    pub periodic_spread_rel: f64,
    /// See `periodic_spread_rel` [m].
    pub periodic_spread_abs_m: f64,
    /// Growing / Decaying when Kendall's tau of the successive p-t-p values is at least this
    /// in magnitude (1 = strictly monotone).
    pub trend_tau: f64,
    /// Fewest maxima and minima in the tail for periodic or irregular.
    pub min_peaks: u32,
    /// Longest cycle tried, in maxima per period (1 = simple cycle, 2 = period-doubled, ...).
    pub max_period_peaks: u32,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            stationary_ptp_m: 1e-5,
            periodic_spread_rel: 0.01,
            periodic_spread_abs_m: 2e-5,
            trend_tau: 0.8,
            min_peaks: 4,
            max_period_peaks: 4,
        }
    }
}

impl Tolerances {
    /// Checks that every threshold is usable (finite, non-negative, tau in (0, 1]).
    pub fn validate(&self) -> Result<(), InputError> {
        let lengths = [
            ("stationary_ptp_m", self.stationary_ptp_m),
            ("periodic_spread_rel", self.periodic_spread_rel),
            ("periodic_spread_abs_m", self.periodic_spread_abs_m),
        ];
        for (field, value) in lengths {
            if !(value.is_finite() && value >= 0.0) {
                return Err(InputError::parameter(
                    field,
                    value,
                    "must be finite and >= 0",
                ));
            }
        }
        if !(self.trend_tau > 0.0 && self.trend_tau <= 1.0) {
            return Err(InputError::parameter(
                "trend_tau",
                self.trend_tau,
                "must lie in (0, 1]",
            ));
        }
        if self.min_peaks < 2 {
            return Err(InputError::parameter(
                "min_peaks",
                self.min_peaks,
                "must be >= 2",
            ));
        }
        if self.max_period_peaks < 1 {
            return Err(InputError::parameter(
                "max_period_peaks",
                self.max_period_peaks,
                "must be >= 1",
            ));
        }
        Ok(())
    }
}
