//! The per-case result of a batch: the classification and metrics of the run, the resolved
//! cant, and optionally the final state (for continuation). Deterministic: no wall time.

use super::series::CaseSeries;
use crate::classify::{Classification, RunClass, Unbounded};
use serde::{Deserialize, Serialize};
use std::fmt;

/// What became of a case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// The run finished and was classified (`unbounded` included).
    Run(RunClass),
    /// The simulator failed (it panicked or could not set the case up): see `failure`.
    Failed,
}

impl Status {
    /// Name in the `status` column: the class name, or `failed`.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Run(class) => class.as_str(),
            Status::Failed => "failed",
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The result of one case. Metrics are `None` where they do not exist (frequency of a
/// stationary run, everything of a failed case) and never NaN.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub status: Status,
    /// Reason and distance when the run was stopped (status `unbounded`).
    pub unbounded: Option<Unbounded>,
    /// Distance run when the run was stopped early because it had settled, at rest (status
    /// `stationary`) or on a steady cycle (any other status) [m]; `None` for a run of the
    /// full distance.
    #[serde(default)]
    pub settled_m: Option<f64>,
    /// Why the case failed (status `failed`), one line.
    pub failure: Option<String>,
    /// What a user should know about a run that did not fail (e.g. it started from the
    /// centred position because no stationary solution was found), one line.
    #[serde(default)]
    pub note: Option<String>,
    /// The cant H the simulator resolved from the case's rule [m].
    pub cant_m: Option<f64>,
    pub y_max_m: Option<f64>,
    pub y_min_m: Option<f64>,
    pub y_absmax_m: Option<f64>,
    pub ptp_m: Option<f64>,
    pub frequency_hz: Option<f64>,
    pub wavelength_m: Option<f64>,
    /// Maxima per period of a periodic run (1 = simple limit cycle).
    pub period_peaks: Option<u32>,
    /// The state at the end of the run, in the simulator's layout (for continuation). Not
    /// written to CSV.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub final_state: Option<Vec<f64>>,
    /// The decimated series, for the cases a [`crate::ensemble::SeriesRequest`] chose. Not
    /// written to CSV.
    #[serde(skip)]
    pub series: Option<CaseSeries>,
}

impl Summary {
    /// The summary of a classified run.
    pub fn classified(
        classification: &Classification,
        cant_m: Option<f64>,
        final_state: Option<Vec<f64>>,
    ) -> Summary {
        let c = classification;
        Summary {
            status: Status::Run(c.class),
            unbounded: c.unbounded,
            settled_m: c.settled_m.and_then(finite),
            failure: None,
            note: None,
            cant_m: cant_m.filter(|x| x.is_finite()),
            y_max_m: finite(c.y_max_m),
            y_min_m: finite(c.y_min_m),
            y_absmax_m: finite(c.y_absmax_m),
            ptp_m: finite(c.ptp_m),
            frequency_hz: c.frequency_hz.and_then(finite),
            wavelength_m: c.wavelength_m.and_then(finite),
            period_peaks: c.period_peaks,
            final_state,
            series: None,
        }
    }

    /// A failed case: `reason` is kept to one line (control characters become spaces).
    pub fn failed(reason: impl AsRef<str>) -> Summary {
        let line: String = reason
            .as_ref()
            .chars()
            .map(|ch| if ch.is_control() { ' ' } else { ch })
            .collect();
        Summary {
            status: Status::Failed,
            unbounded: None,
            settled_m: None,
            failure: Some(line.trim().to_string()),
            note: None,
            cant_m: None,
            y_max_m: None,
            y_min_m: None,
            y_absmax_m: None,
            ptp_m: None,
            frequency_hz: None,
            wavelength_m: None,
            period_peaks: None,
            final_state: None,
            series: None,
        }
    }

    /// The class of a run that did not fail.
    pub fn class(&self) -> Option<RunClass> {
        match self.status {
            Status::Run(class) => Some(class),
            Status::Failed => None,
        }
    }
}

/// `Some(x)` for finite x.
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}
