//! Decimated series of chosen cases of a batch: the request ([`SeriesRequest`]: which cases,
//! how far apart the samples, how many at most per case), the decimation rule every backend
//! shares ([`SeriesPlan`]), and the series returned with a case's summary ([`CaseSeries`]:
//! the leading wheelset's y, dy/dt and yaw, the trailing wheelset's y and yaw and the track's
//! lateral displacements, against distance), with its CSV form.
//!
//! A sample is taken every `every` RK4 steps, at distance `step · dt · v` (the step count,
//! never an accumulated float), so the CPU and GPU paths sample the same points. A series
//! that would exceed its capacity is decimated more (a larger `every`), never cut off or
//! overflowed; [`CaseSeries::decimated`] says so.

use crate::error::InputError;
use std::io::Write;

/// Most samples per case unless the request says otherwise (4 km at 0.5 m).
pub const DEFAULT_MAX_SAMPLES: usize = 8192;

/// Which cases of a batch record a decimated series, and how.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesRequest {
    /// Indices into the batch (the slice given to the backend, or the grid of
    /// [`crate::ensemble::run_batch`]); unknown indices are ignored.
    pub cases: Vec<usize>,
    /// Distance between samples [m] (rounded to a whole number of steps, at least one).
    pub spacing_m: f64,
    /// Most samples one case may hold (at least 2).
    pub max_samples: usize,
}

/// The series one case is asked for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesSpec {
    pub spacing_m: f64,
    pub max_samples: usize,
}

impl Default for SeriesRequest {
    fn default() -> Self {
        SeriesRequest::none()
    }
}

impl SeriesRequest {
    /// No case records a series.
    pub fn none() -> SeriesRequest {
        SeriesRequest {
            cases: Vec::new(),
            spacing_m: 0.5,
            max_samples: DEFAULT_MAX_SAMPLES,
        }
    }

    /// `cases` every `spacing_m`, at most [`DEFAULT_MAX_SAMPLES`] samples each.
    pub fn new(cases: Vec<usize>, spacing_m: f64) -> SeriesRequest {
        SeriesRequest {
            cases,
            spacing_m,
            max_samples: DEFAULT_MAX_SAMPLES,
        }
    }

    /// Checks the spacing (finite, > 0) and the capacity (>= 2).
    pub fn validate(&self) -> Result<(), InputError> {
        if !(self.spacing_m.is_finite() && self.spacing_m > 0.0) {
            return Err(InputError::parameter(
                "series spacing",
                self.spacing_m,
                "must be finite and > 0 [m]",
            ));
        }
        if self.max_samples < 2 {
            return Err(InputError::parameter(
                "series capacity",
                self.max_samples,
                "must be at least 2 samples",
            ));
        }
        Ok(())
    }

    /// True when no case is chosen.
    pub fn is_empty(&self) -> bool {
        self.cases.is_empty()
    }

    /// What batch case `index` is asked for, if it is chosen.
    pub fn for_case(&self, index: usize) -> Option<SeriesSpec> {
        self.cases.contains(&index).then_some(SeriesSpec {
            spacing_m: self.spacing_m,
            max_samples: self.max_samples,
        })
    }

    /// The request for a sub-batch whose case `local` is case `indices[local]` of this batch.
    pub fn within(&self, indices: &[usize]) -> SeriesRequest {
        SeriesRequest {
            cases: (0..indices.len())
                .filter(|&local| self.cases.contains(&indices[local]))
                .collect(),
            ..self.clone()
        }
    }
}

/// When one run samples its series: every `every` steps of `step_m`, from step 0 to
/// `steps` inclusive, so at most `steps / every + 1` samples, never more than
/// `max_samples`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesPlan {
    pub every: u64,
    /// The step count the requested spacing rounds to.
    pub requested_every: u64,
    pub step_m: f64,
    pub requested_spacing_m: f64,
    pub max_samples: usize,
}

impl SeriesPlan {
    /// The plan of a run of `steps` steps of `step_m` metres (v dt) for `spec`: the
    /// requested spacing in whole steps, or, when that would give more than
    /// `spec.max_samples` samples, the smallest step count that does not.
    pub fn of(spec: &SeriesSpec, step_m: f64, steps: u64) -> SeriesPlan {
        let requested_every = crate::integrate::whole_steps(spec.spacing_m, step_m);
        let cap = spec.max_samples.max(2) as u64;
        let every = if steps / requested_every < cap {
            requested_every
        } else {
            (steps / cap + 1).max(requested_every)
        };
        SeriesPlan {
            every,
            requested_every,
            step_m,
            requested_spacing_m: spec.spacing_m,
            max_samples: spec.max_samples.max(2),
        }
    }

    /// Most samples the run can record (if it runs to its end).
    pub fn most_samples(&self, steps: u64) -> u64 {
        steps / self.every + 1
    }

    /// An empty series of this plan.
    pub fn series(&self) -> CaseSeries {
        CaseSeries {
            requested_spacing_m: self.requested_spacing_m,
            spacing_m: self.every as f64 * self.step_m,
            decimated: self.every > self.requested_every,
            max_samples: self.max_samples,
            samples: Vec::new(),
        }
    }
}

/// One sample of a series (SI units; `_tw` the trailing wheelset, `y_track` the lateral
/// track displacement under the leading/trailing wheelset).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesSample {
    pub distance_m: f64,
    pub y_lw_m: f64,
    pub vy_lw_mps: f64,
    pub yaw_lw_rad: f64,
    pub y_tw_m: f64,
    pub yaw_tw_rad: f64,
    pub y_track_lw_m: f64,
    pub y_track_tw_m: f64,
}

/// The CSV columns of a series, in [`SeriesSample::values`] order.
pub const SERIES_COLUMNS: [&str; 8] = [
    "distance_m",
    "y_lw_m",
    "vy_lw_mps",
    "yaw_lw_rad",
    "y_tw_m",
    "yaw_tw_rad",
    "y_track_lw_m",
    "y_track_tw_m",
];

impl SeriesSample {
    /// The sample from its recorded quantities in column order (after the distance).
    pub fn of_values(distance_m: f64, v: [f64; 7]) -> SeriesSample {
        SeriesSample {
            distance_m,
            y_lw_m: v[0],
            vy_lw_mps: v[1],
            yaw_lw_rad: v[2],
            y_tw_m: v[3],
            yaw_tw_rad: v[4],
            y_track_lw_m: v[5],
            y_track_tw_m: v[6],
        }
    }

    /// The values in [`SERIES_COLUMNS`] order.
    pub fn values(&self) -> [f64; 8] {
        [
            self.distance_m,
            self.y_lw_m,
            self.vy_lw_mps,
            self.yaw_lw_rad,
            self.y_tw_m,
            self.yaw_tw_rad,
            self.y_track_lw_m,
            self.y_track_tw_m,
        ]
    }
}

/// The decimated series of one case.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseSeries {
    pub requested_spacing_m: f64,
    /// The spacing used [m]: the requested one in whole steps, larger when `decimated`.
    pub spacing_m: f64,
    /// True when the requested spacing would have exceeded `max_samples` samples.
    pub decimated: bool,
    pub max_samples: usize,
    pub samples: Vec<SeriesSample>,
}

impl CaseSeries {
    /// Writes the series as CSV (header [`SERIES_COLUMNS`], one row per sample).
    pub fn write_csv(&self, mut out: impl Write) -> std::io::Result<()> {
        let mut w = csv::WriterBuilder::new()
            .terminator(csv::Terminator::Any(b'\n'))
            .from_writer(&mut out);
        w.write_record(SERIES_COLUMNS)?;
        for s in &self.samples {
            w.write_record(s.values().iter().map(|v| format!("{v:.9e}")))?;
        }
        w.flush()?;
        drop(w);
        out.flush()
    }

    /// One line on how the series was decimated when it had to be (`None` otherwise).
    pub fn decimation_note(&self) -> Option<String> {
        self.decimated.then(|| {
            format!(
                "a series every {} m would exceed {} samples: decimated to every {:.4} m",
                self.requested_spacing_m, self.max_samples, self.spacing_m
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(spacing_m: f64, max_samples: usize) -> SeriesSpec {
        SeriesSpec {
            spacing_m,
            max_samples,
        }
    }

    #[test]
    fn plan_keeps_the_requested_spacing_within_capacity() {
        // 100 m in steps of 5 mm: 20 000 steps, 0.5 m = 100 steps, 201 samples.
        let plan = SeriesPlan::of(&spec(0.5, 201), 0.005, 20_000);
        assert_eq!(plan.every, 100);
        assert_eq!(plan.most_samples(20_000), 201);
        assert!(!plan.series().decimated);
    }

    #[test]
    fn plan_decimates_more_when_the_series_would_exceed_capacity() {
        for (cap, steps) in [(200usize, 20_000u64), (2, 7), (3, 20_001), (1000, 999_999)] {
            let plan = SeriesPlan::of(&spec(0.5, cap), 0.005, steps);
            assert!(plan.most_samples(steps) <= cap as u64, "{cap} {steps}");
            assert!(plan.every > plan.requested_every || steps / plan.every < cap as u64);
            // The smallest step count that fits: one step fewer would not.
            if plan.every > plan.requested_every {
                assert!(steps / (plan.every - 1) + 1 > cap as u64, "{cap} {steps}");
                assert!(plan.series().decimated);
            }
        }
    }

    #[test]
    fn request_within_a_sub_batch_reindexes_the_chosen_cases() {
        let request = SeriesRequest::new(vec![3, 7, 9], 0.5);
        let sub = request.within(&[1, 3, 5, 9]);
        assert_eq!(sub.cases, vec![1, 3]);
        assert_eq!(sub.for_case(1).map(|s| s.spacing_m), Some(0.5));
        assert_eq!(sub.for_case(0), None);
        assert!(SeriesRequest::new(vec![], 0.0).validate().is_err());
    }
}
