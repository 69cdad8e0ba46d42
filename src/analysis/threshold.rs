//! The threshold analysis: for each speed a dense sweep of the initial displacement y0; the
//! threshold between decay and hunting traces the unstable periodic branch, and speeds where
//! different y0 end on different attractors are told apart. Decided on the typed outcome of
//! every run ([`Attractor`], from its [`RunClass`]), never on text.

use super::critical::is_hunting;
use crate::classify::RunClass;
use crate::ensemble::{Backend, BatchResults, CaseGrid, Summary};
use crate::error::InputError;
use serde::Serialize;

/// The checked grid of a threshold sweep: speeds, and initial displacements in ascending
/// order. The batch's cases are speed-major, y0 inner, in this order.
#[derive(Debug, Clone, PartialEq)]
pub struct ThresholdGrid {
    pub speeds: Vec<f64>,
    pub y0s: Vec<f64>,
}

impl ThresholdGrid {
    /// The grid of `speeds` and `y0s` (sorted here); both must be non-empty.
    pub fn new(speeds: Vec<f64>, mut y0s: Vec<f64>) -> Result<ThresholdGrid, InputError> {
        if speeds.is_empty() {
            return Err(InputError::parameter("--v", "", "need at least one speed"));
        }
        if y0s.is_empty() {
            return Err(InputError::parameter("--y0", "", "need at least one y0"));
        }
        y0s.sort_by(f64::total_cmp);
        Ok(ThresholdGrid { speeds, y0s })
    }

    /// The threshold grid of a batch grid of one radius and one yaw; its y0 must ascend (the
    /// batch's order is the analysis's).
    pub fn of_cases(grid: &CaseGrid) -> Result<ThresholdGrid, InputError> {
        if grid.radii.len() != 1 || grid.yaw0s.len() != 1 {
            return Err(InputError::parameter(
                "grid",
                format!("{} radii, {} yaws", grid.radii.len(), grid.yaw0s.len()),
                "a threshold sweep has one radius and one yaw",
            ));
        }
        let checked = ThresholdGrid::new(grid.speeds.clone(), grid.y0s.clone())?;
        if checked.y0s != grid.y0s {
            return Err(InputError::parameter(
                "--y0",
                format!("{:?}", grid.y0s),
                "must ascend",
            ));
        }
        Ok(checked)
    }

    /// The grid index of speed `k`, displacement `j`.
    pub fn index(&self, k: usize, j: usize) -> usize {
        k * self.y0s.len() + j
    }
}

/// The outcome of one run, coarse enough to compare attractors.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Attractor {
    /// Back to rest: stationary, or a cycle too small to count as hunting.
    Decay,
    /// A limit cycle that counts as hunting, with its p-t-p of y_lw [m].
    Hunting { ptp_m: f64 },
    /// Any other class (unbounded, irregular, ...).
    Other { class: RunClass },
    /// The simulator failed.
    Failed,
}

impl Attractor {
    /// The attractor a run ended on.
    pub fn of(s: &Summary) -> Attractor {
        if is_hunting(s.class(), s.ptp_m) {
            return Attractor::Hunting {
                ptp_m: s.ptp_m.unwrap_or(0.0),
            };
        }
        match s.class() {
            Some(RunClass::Periodic) | Some(RunClass::Stationary) => Attractor::Decay,
            Some(class) => Attractor::Other { class },
            None => Attractor::Failed,
        }
    }

    /// Its name: `decay`, `hunting p-t-p 6.2 mm` (to 0.1 mm, the resolution at which two
    /// cycles count as the same attractor), the class name, or `failed`.
    pub fn label(&self) -> String {
        match self {
            Attractor::Decay => "decay".to_string(),
            Attractor::Hunting { ptp_m } => format!("hunting p-t-p {:.1} mm", ptp_m * 1e3),
            Attractor::Other { class } => class.as_str().to_string(),
            Attractor::Failed => "failed".to_string(),
        }
    }
}

/// The threshold at one speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThresholdRow {
    pub v_mps: f64,
    /// Midway between the largest y0 that decays and the smallest that hunts, when every
    /// smaller y0 decays [m].
    pub threshold_y0_m: Option<f64>,
    /// The p-t-p of the first hunting run [m].
    pub hunting_ptp_m: Option<f64>,
    /// The distinct attractors of the speed, ordered by [`Attractor::label`].
    pub attractors: Vec<Attractor>,
}

impl ThresholdRow {
    /// True when different y0 end on different attractors.
    pub fn mixed(&self) -> bool {
        self.attractors.len() > 1
    }
}

/// The thresholds of a sweep, one row per speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThresholdResult {
    pub rows: Vec<ThresholdRow>,
}

impl ThresholdResult {
    /// The unstable branch: (speed [m/s], threshold y0 [m]) where there is a threshold.
    pub fn branch(&self) -> Vec<(f64, f64)> {
        self.rows
            .iter()
            .filter_map(|r| Some((r.v_mps, r.threshold_y0_m?)))
            .collect()
    }
}

/// Evaluates the batch `results` of `grid`.
pub fn threshold(grid: &ThresholdGrid, results: &BatchResults) -> ThresholdResult {
    let rows = grid
        .speeds
        .iter()
        .enumerate()
        .map(|(k, &v)| {
            let runs: Vec<(f64, &Summary)> = (0..grid.y0s.len())
                .filter_map(|j| Some((grid.y0s[j], results.get(grid.index(k, j))?)))
                .collect();
            threshold_row(v, &runs)
        })
        .collect();
    ThresholdResult { rows }
}

/// Runs the threshold sweep `grid` (see [`ThresholdGrid::of_cases`]) on `backend` in
/// memory and evaluates it: the library form of `railstab threshold`.
pub fn run_threshold(backend: &dyn Backend, grid: &CaseGrid) -> anyhow::Result<ThresholdResult> {
    let checked = ThresholdGrid::of_cases(grid)?;
    let results = super::map::in_memory(backend, &grid.cases()?)?;
    Ok(threshold(&checked, &results))
}

/// The row of one speed from its runs in ascending y0.
fn threshold_row(v_mps: f64, runs: &[(f64, &Summary)]) -> ThresholdRow {
    let kinds: Vec<Attractor> = runs.iter().map(|(_, s)| Attractor::of(s)).collect();
    let first_hunting = kinds
        .iter()
        .position(|a| matches!(a, Attractor::Hunting { .. }));
    let threshold_y0_m = first_hunting
        .filter(|&j| j > 0 && kinds[..j].iter().all(|a| *a == Attractor::Decay))
        .map(|j| 0.5 * (runs[j - 1].0 + runs[j].0));
    let hunting_ptp_m = first_hunting.and_then(|j| runs[j].1.ptp_m);
    let mut labelled: Vec<(String, Attractor)> = kinds.iter().map(|a| (a.label(), *a)).collect();
    labelled.sort_by(|a, b| a.0.cmp(&b.0));
    labelled.dedup_by(|a, b| a.0 == b.0);
    ThresholdRow {
        v_mps,
        threshold_y0_m,
        hunting_ptp_m,
        attractors: labelled.into_iter().map(|(_, a)| a).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::Status;

    fn run(class: RunClass, ptp_m: f64) -> Summary {
        let mut s = Summary::failed("x");
        s.status = Status::Run(class);
        s.failure = None;
        s.ptp_m = Some(ptp_m);
        s
    }

    #[test]
    fn threshold_lies_between_the_last_decay_and_the_first_hunting_run() {
        let (a, b, c) = (
            run(RunClass::Stationary, 0.0),
            run(RunClass::Periodic, 5e-5),
            run(RunClass::Periodic, 6.24e-3),
        );
        let row = threshold_row(50.0, &[(0.001, &a), (0.002, &b), (0.003, &c)]);
        assert_eq!(row.threshold_y0_m, Some(0.0025));
        assert_eq!(row.hunting_ptp_m, Some(6.24e-3));
        assert_eq!(
            row.attractors,
            vec![Attractor::Decay, Attractor::Hunting { ptp_m: 6.24e-3 }]
        );
        assert_eq!(row.attractors[1].label(), "hunting p-t-p 6.2 mm");
        let unbounded = run(RunClass::Unbounded, 0.0);
        let row = threshold_row(50.0, &[(0.001, &unbounded), (0.002, &c)]);
        assert_eq!(row.threshold_y0_m, None);
        assert!(row.mixed());
    }

    #[test]
    fn threshold_reads_the_grid_speed_major() {
        let grid = ThresholdGrid::new(vec![40.0, 60.0], vec![0.003, 0.001]).unwrap();
        assert_eq!(grid.y0s, vec![0.001, 0.003]);
        let results = BatchResults {
            results: vec![
                (0, run(RunClass::Stationary, 0.0)),
                (1, run(RunClass::Stationary, 0.0)),
                (2, run(RunClass::Stationary, 0.0)),
                (3, run(RunClass::Periodic, 4e-3)),
            ],
            resumed: 0,
            ran: 4,
        };
        let result = threshold(&grid, &results);
        assert_eq!(result.rows[0].threshold_y0_m, None);
        assert_eq!(result.rows[1].threshold_y0_m, Some(0.002));
        assert_eq!(result.branch(), vec![(60.0, 0.002)]);
        assert!(ThresholdGrid::new(vec![], vec![0.001]).is_err());
    }
}
