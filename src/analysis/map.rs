//! The stability map's evaluation: a batch of speed sweeps over radii (straight track
//! included) read back per radius, with the critical speeds of each ([`critical_speeds`]);
//! curves are flagged against the straight track's v_n when the map has one. [`run_map`]
//! runs a grid in memory and evaluates it in one call.

use super::critical::{critical_speeds, CriticalSpeeds, SweepPoint};
use crate::classify::RunClass;
use crate::ensemble::{run_in_memory, Backend, BatchResults, Case, CaseGrid};
use serde::Serialize;

/// One run of a radius's sweep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SweepRun {
    pub v_mps: f64,
    pub y0_m: f64,
    /// `None` for a failed case.
    pub class: Option<RunClass>,
    pub y_max_m: Option<f64>,
    pub ptp_m: Option<f64>,
}

impl SweepRun {
    /// True when the run left the tables or the motion grew without bound.
    pub fn unbounded(&self) -> bool {
        self.class == Some(RunClass::Unbounded)
    }
}

/// The runs of one radius (`inf`: straight track), in grid order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RadiusSweep {
    pub radius_m: f64,
    pub runs: Vec<SweepRun>,
}

/// The critical speeds of one radius.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriticalRow {
    pub radius_m: f64,
    #[serde(flatten)]
    pub speeds: CriticalSpeeds,
}

/// The evaluated map: every radius's runs and critical speeds, in the order of the radii.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapResult {
    pub sweeps: Vec<RadiusSweep>,
    pub critical: Vec<CriticalRow>,
}

/// Evaluates the batch `results` of the grid `cases` per radius of `radii` (cases without a
/// summary, e.g. of another shard, are left out).
pub fn evaluate_map(radii: &[f64], cases: &[Case], results: &BatchResults) -> MapResult {
    let sweeps: Vec<RadiusSweep> = radii
        .iter()
        .map(|&radius_m| RadiusSweep {
            radius_m,
            // `inf == inf`, so straight track needs no special case.
            runs: cases
                .iter()
                .enumerate()
                .filter(|(_, c)| c.radius_m == radius_m)
                .filter_map(|(i, c)| {
                    let s = results.get(i)?;
                    Some(SweepRun {
                        v_mps: c.v_mps,
                        y0_m: c.y0_m,
                        class: s.class(),
                        y_max_m: s.y_max_m,
                        ptp_m: s.ptp_m,
                    })
                })
                .collect(),
        })
        .collect();
    MapResult {
        critical: critical_rows(&sweeps),
        sweeps,
    }
}

/// Runs the map `grid` on `backend` in memory (no results file, no progress bar) and
/// evaluates it: the library form of `railstab map`.
pub fn run_map(backend: &dyn Backend, grid: &CaseGrid) -> anyhow::Result<MapResult> {
    let cases = grid.cases()?;
    let results = in_memory(backend, &cases)?;
    Ok(evaluate_map(&grid.radii, &cases, &results))
}

/// The summaries of `cases` on `backend` as the results of a whole (unsharded) batch.
pub(crate) fn in_memory(backend: &dyn Backend, cases: &[Case]) -> anyhow::Result<BatchResults> {
    let summaries = run_in_memory(backend, cases, None)?;
    Ok(BatchResults {
        ran: summaries.len(),
        resumed: 0,
        results: summaries.into_iter().enumerate().collect(),
    })
}

/// Critical speeds per radius (straight track first, so curves can be flagged against it).
pub fn critical_rows(sweeps: &[RadiusSweep]) -> Vec<CriticalRow> {
    let points = |sweep: &RadiusSweep| -> Vec<SweepPoint> {
        sweep
            .runs
            .iter()
            .map(|r| SweepPoint {
                v_mps: r.v_mps,
                class: r.class,
                ptp_m: r.ptp_m,
            })
            .collect()
    };
    let straight = sweeps
        .iter()
        .find(|s| s.radius_m.is_infinite())
        .and_then(|s| critical_speeds(&points(s), None).v_n_mps);
    sweeps
        .iter()
        .map(|s| CriticalRow {
            radius_m: s.radius_m,
            speeds: critical_speeds(
                &points(s),
                if s.radius_m.is_infinite() {
                    None
                } else {
                    straight
                },
            ),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::{Status, Summary};
    use crate::track::{CantRule, Turn};

    fn case(radius_m: f64, v_mps: f64) -> Case {
        Case {
            v_mps,
            radius_m,
            turn: Turn::Right,
            cant: CantRule::default(),
            y0_m: 0.0045,
            yaw0_rad: 0.0,
            distance_m: 100.0,
            dt_s: 5e-4,
            initial_state: None,
        }
    }

    fn summary(class: RunClass, ptp_m: f64) -> Summary {
        let mut s = Summary::failed("x");
        s.status = Status::Run(class);
        s.failure = None;
        s.ptp_m = Some(ptp_m);
        s.y_max_m = Some(ptp_m / 2.0);
        s
    }

    #[test]
    fn map_reads_each_radius_and_flags_curves_against_the_straight_track() {
        let cases = vec![
            case(600.0, 40.0),
            case(600.0, 50.0),
            case(f64::INFINITY, 40.0),
            case(f64::INFINITY, 50.0),
        ];
        let results = BatchResults {
            results: vec![
                (0, summary(RunClass::Periodic, 5e-3)),
                (1, summary(RunClass::Periodic, 6e-3)),
                (2, summary(RunClass::Stationary, 0.0)),
                // Case 3 in another shard: left out.
            ],
            resumed: 0,
            ran: 3,
        };
        let map = evaluate_map(&[600.0, f64::INFINITY], &cases, &results);
        assert_eq!(map.sweeps[0].runs.len(), 2);
        assert_eq!(map.sweeps[1].runs.len(), 1);
        assert_eq!(map.critical[0].radius_m, 600.0);
        assert_eq!(map.critical[0].speeds.v_n_mps, Some(40.0));
        assert_eq!(map.critical[1].speeds.v_n_mps, None);
        assert!(map.sweeps[0].runs.iter().all(|r| !r.unbounded()));
    }
}
