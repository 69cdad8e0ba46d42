//! The grid the contact tables are built on ([`TableGrid`]: lateral shifts and yaw angles)
//! and what one grid point holds ([`TableEntry`]).

use super::elastic::ElasticWheel;
use super::search::ContactSolution;
use crate::error::InputError;

/// The table grid: uniform in `y_rel`, any increasing set of yaw angles.
#[derive(Debug, Clone, PartialEq)]
pub struct TableGrid {
    /// Lowest lateral shift [m].
    pub y_min: f64,
    /// Lateral step [m].
    pub y_step: f64,
    /// Number of lateral points.
    pub y_count: usize,
    /// Yaw angles [rad], strictly increasing.
    pub yaws: Vec<f64>,
}

impl TableGrid {
    /// ±15 mm in 0.1 mm steps, yaw −20…+20 mrad in 9 values.
    pub fn standard() -> TableGrid {
        TableGrid::symmetric(0.015, 1e-4, 0.020, 9)
    }

    /// `y_rel` over ±`y_max` in steps `y_step`, `yaw_count` yaw angles over ±`yaw_max`.
    pub fn symmetric(y_max: f64, y_step: f64, yaw_max: f64, yaw_count: usize) -> TableGrid {
        let y_count = (2.0 * y_max / y_step).round() as usize + 1;
        let yaws = if yaw_count <= 1 {
            vec![0.0]
        } else {
            (0..yaw_count)
                .map(|k| -yaw_max + 2.0 * yaw_max * k as f64 / (yaw_count - 1) as f64)
                .collect()
        };
        TableGrid {
            y_min: -y_max,
            y_step,
            y_count,
            yaws,
        }
    }

    /// Checks the grid is usable.
    pub fn validate(&self) -> Result<(), InputError> {
        if !(self.y_step > 0.0 && self.y_step <= 1e-3) {
            return Err(InputError::parameter(
                "y step",
                self.y_step,
                "expected 0 < step <= 1 mm",
            ));
        }
        if self.y_count < 3 || !self.y_min.is_finite() || self.y_min >= 0.0 {
            return Err(InputError::parameter(
                "y range",
                self.y_min,
                "expected a range around zero with >= 3 points",
            ));
        }
        if self.yaws.is_empty() || self.yaws.iter().any(|v| !v.is_finite() || v.abs() > 0.1) {
            return Err(InputError::parameter(
                "yaw angles",
                format!("{:?}", self.yaws),
                "expected finite angles within ±0.1 rad",
            ));
        }
        if self.yaws.windows(2).any(|w| w[1] <= w[0]) {
            return Err(InputError::parameter(
                "yaw angles",
                format!("{:?}", self.yaws),
                "must be strictly increasing",
            ));
        }
        Ok(())
    }

    /// Lateral shift of point `i` [m].
    pub fn y(&self, i: usize) -> f64 {
        self.y_min + i as f64 * self.y_step
    }

    /// Highest lateral shift [m].
    pub fn y_max(&self) -> f64 {
        self.y(self.y_count - 1)
    }
}

/// One table entry: the contact solution plus the axle's vertical shift relative to the
/// centred pose.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TableEntry {
    pub contact: ContactSolution,
    /// Rise of the axle centre relative to the centred, unyawed wheelset [m].
    pub z_shift: f64,
    /// The elastic contact of both wheels `[left, right]` under the static wheel load, when
    /// the tables were built elastic ([`ContactTables::build_elastic`]).
    pub elastic: Option<[ElasticWheel; 2]>,
}

impl TableEntry {
    /// Elastic rolling-radius difference r_left − r_right [m] (load-weighted), when the
    /// entry carries the elastic contact.
    pub fn elastic_delta_r(&self) -> Option<f64> {
        self.elastic
            .map(|[l, r]| l.contact.rolling_radius - r.contact.rolling_radius)
    }
}
