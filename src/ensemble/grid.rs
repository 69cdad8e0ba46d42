//! Case grids: the cartesian product of radii, speeds and initial disturbances in a fixed,
//! documented order, and [`Shard`]s of it (every N-th case) for job arrays.

use super::case::Case;
use crate::error::InputError;
use crate::integrate::StepRule;
use crate::track::{CantRule, Turn};
use std::fmt;
use std::str::FromStr;

/// A grid of cases. [`CaseGrid::cases`] orders them radius-major: for each radius (in the
/// order given), each speed, each y0, each yaw0 (innermost).
#[derive(Debug, Clone, PartialEq)]
pub struct CaseGrid {
    /// Radii [m] (`f64::INFINITY` for straight track).
    pub radii: Vec<f64>,
    /// Speeds [m/s].
    pub speeds: Vec<f64>,
    /// Initial lateral displacements [m].
    pub y0s: Vec<f64>,
    /// Initial yaw angles [rad] (`vec![0.0]` for none).
    pub yaw0s: Vec<f64>,
    pub turn: Turn,
    pub cant: CantRule,
    /// Distance of every run [m].
    pub distance_m: f64,
    /// Time step of each run, by speed.
    pub dt: StepRule,
}

impl CaseGrid {
    /// Every case of the grid in grid order; rejects an empty axis or an invalid case.
    pub fn cases(&self) -> Result<Vec<Case>, InputError> {
        let axes = [
            ("radii", self.radii.len()),
            ("speeds", self.speeds.len()),
            ("y0s", self.y0s.len()),
            ("yaw0s", self.yaw0s.len()),
        ];
        if let Some((name, _)) = axes.iter().find(|(_, n)| *n == 0) {
            return Err(InputError::parameter(
                *name,
                "[]",
                "needs at least one value",
            ));
        }
        let mut cases = Vec::with_capacity(axes.iter().map(|(_, n)| n).product());
        for &radius_m in &self.radii {
            for &v_mps in &self.speeds {
                for &y0_m in &self.y0s {
                    for &yaw0_rad in &self.yaw0s {
                        let case = self.case(radius_m, v_mps, y0_m, yaw0_rad);
                        case.validate()?;
                        cases.push(case);
                    }
                }
            }
        }
        Ok(cases)
    }

    fn case(&self, radius_m: f64, v_mps: f64, y0_m: f64, yaw0_rad: f64) -> Case {
        Case {
            v_mps,
            radius_m,
            turn: self.turn,
            cant: self.cant,
            y0_m,
            yaw0_rad,
            distance_m: self.distance_m,
            dt_s: self.dt.dt_at(v_mps),
            initial_state: None,
        }
    }
}

/// Shard K of N: the cases whose 0-based grid index i has `i % N == K - 1` (K in 1..=N), so
/// every shard gets a similar mix of radii and speeds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Shard {
    k: usize,
    n: usize,
}

impl Shard {
    /// Shard `k` of `n`; needs 1 <= k <= n.
    pub fn new(k: usize, n: usize) -> Result<Shard, InputError> {
        if n == 0 || k == 0 || k > n {
            return Err(InputError::parameter(
                "shard",
                format!("{k}/{n}"),
                "needs K/N with 1 <= K <= N",
            ));
        }
        Ok(Shard { k, n })
    }

    /// The whole grid (1/1).
    pub fn all() -> Shard {
        Shard { k: 1, n: 1 }
    }

    /// K (1-based).
    pub fn k(&self) -> usize {
        self.k
    }

    /// N.
    pub fn n(&self) -> usize {
        self.n
    }

    /// True when grid index `index` belongs to this shard.
    pub fn contains(&self, index: usize) -> bool {
        index % self.n == self.k - 1
    }

    /// The grid indices of this shard among `count` cases, ascending.
    pub fn indices(&self, count: usize) -> Vec<usize> {
        (self.k - 1..count).step_by(self.n).collect()
    }

    /// `map.csv` -> `map.shard-3-of-8.csv` (unchanged for 1/1), so shards of one job array
    /// can share an output folder.
    pub fn file_name(&self, base: &str) -> String {
        if self.n == 1 {
            return base.to_string();
        }
        let (stem, ext) = match base.rsplit_once('.') {
            Some((stem, ext)) if !stem.is_empty() => (stem, format!(".{ext}")),
            _ => (base, String::new()),
        };
        format!("{stem}.shard-{}-of-{}{ext}", self.k, self.n)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

impl FromStr for Shard {
    type Err = InputError;
    /// Parses `K/N`, e.g. `3/8`.
    fn from_str(text: &str) -> Result<Shard, InputError> {
        let bad = || InputError::parameter("shard", text, "expected K/N with 1 <= K <= N");
        let (k, n) = text.trim().split_once('/').ok_or_else(bad)?;
        let k = k.trim().parse::<usize>().map_err(|_| bad())?;
        let n = n.trim().parse::<usize>().map_err(|_| bad())?;
        Shard::new(k, n).map_err(|_| bad())
    }
}

/// The cases of `grid` in shard `shard`, with their grid indices.
pub fn shard(grid: &[Case], shard: Shard) -> Vec<(usize, &Case)> {
    shard
        .indices(grid.len())
        .into_iter()
        .map(|i| (i, &grid[i]))
        .collect()
}
