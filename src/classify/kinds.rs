//! What kind of motion a run shows ([`RunClass`]) and why a run was stopped early
//! ([`Unbounded`], [`UnboundedReason`]), with their text forms (the results CSV's `status`
//! and `unbounded_reason` columns).

use crate::error::InputError;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Why the integrator stopped a run early.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UnboundedReason {
    /// y_rel (or yaw) left the range of the contact tables.
    TableRangeExceeded,
    /// The flange-climb indicator exceeded its limit.
    FlangeClimb,
    /// A wheelset yaw angle exceeded its limit.
    YawLimit,
    /// A state value became NaN or infinite.
    NonFinite,
}

impl UnboundedReason {
    /// Name in CSV output: `table_range`, `flange_climb`, `yaw_limit`, `non_finite`.
    pub fn as_str(self) -> &'static str {
        match self {
            UnboundedReason::TableRangeExceeded => "table_range",
            UnboundedReason::FlangeClimb => "flange_climb",
            UnboundedReason::YawLimit => "yaw_limit",
            UnboundedReason::NonFinite => "non_finite",
        }
    }

    const ALL: [UnboundedReason; 4] = [
        UnboundedReason::TableRangeExceeded,
        UnboundedReason::FlangeClimb,
        UnboundedReason::YawLimit,
        UnboundedReason::NonFinite,
    ];
}

/// The reason a run stopped and where.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Unbounded {
    pub reason: UnboundedReason,
    /// Distance travelled when the run stopped [m].
    pub distance_m: f64,
}

/// What kind of motion the settled tail of a run shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunClass {
    /// At rest (p-t-p below tolerance): the stationary solution.
    Stationary,
    /// A limit cycle: successive maxima and minima repeat within tolerance.
    Periodic,
    /// Quasi-periodic or chaotic: peaks scatter without a trend.
    Irregular,
    /// Still transient, amplitude growing.
    Growing,
    /// Still transient, amplitude decaying.
    Decaying,
    /// Too few samples or peaks in the tail to tell.
    Undetermined,
    /// The run was stopped (see [`Classification::unbounded`]).
    Unbounded,
}

impl RunClass {
    /// Name in CSV output (`status` column).
    pub fn as_str(self) -> &'static str {
        match self {
            RunClass::Stationary => "stationary",
            RunClass::Periodic => "periodic",
            RunClass::Irregular => "irregular",
            RunClass::Growing => "growing",
            RunClass::Decaying => "decaying",
            RunClass::Undetermined => "undetermined",
            RunClass::Unbounded => "unbounded",
        }
    }

    const ALL: [RunClass; 7] = [
        RunClass::Stationary,
        RunClass::Periodic,
        RunClass::Irregular,
        RunClass::Growing,
        RunClass::Decaying,
        RunClass::Undetermined,
        RunClass::Unbounded,
    ];
}

macro_rules! text_enum {
    ($t:ty, $what:literal) => {
        impl fmt::Display for $t {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.as_str())
            }
        }
        impl FromStr for $t {
            type Err = InputError;
            fn from_str(text: &str) -> Result<Self, InputError> {
                <$t>::ALL
                    .into_iter()
                    .find(|x| x.as_str() == text.trim())
                    .ok_or_else(|| InputError::parameter($what, text, "unknown name"))
            }
        }
    };
}
text_enum!(RunClass, "status");
text_enum!(UnboundedReason, "unbounded_reason");
