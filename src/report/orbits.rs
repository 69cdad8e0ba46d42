//! A computed branch of periodic orbits as files: `orbits.csv` (one row per orbit) and
//! `multipliers.csv` (every Floquet multiplier), written row by row as the orbits are found
//! ([`OrbitTables`]), and drawn: the stable stretches solid, the unstable ones dashed (shared
//! by `railstab orbits` and `railstab diagram`).

use super::writer::{display, CsvFile};
use super::{Series, Style};
use crate::analysis::orbits::BranchPoint;
use crate::error::InputError;
use serde::Serialize;
use std::path::Path;

/// A row of `orbits.csv`.
#[derive(Debug, Default, Serialize)]
pub struct OrbitCsvRow {
    orbit: usize,
    #[serde(serialize_with = "display::num")]
    v_mps: f64,
    #[serde(serialize_with = "display::num")]
    period_s: f64,
    #[serde(serialize_with = "display::num")]
    frequency_hz: f64,
    #[serde(serialize_with = "display::num")]
    ptp_m: f64,
    #[serde(serialize_with = "display::num")]
    y_max_m: f64,
    #[serde(serialize_with = "display::num")]
    y_min_m: f64,
    stable: bool,
    #[serde(serialize_with = "display::num")]
    max_abs_multiplier: f64,
    #[serde(serialize_with = "display::num")]
    trivial_multiplier_error: f64,
    newton_iterations: usize,
    #[serde(serialize_with = "display::num")]
    residual: f64,
    #[serde(serialize_with = "display::num")]
    arclength: f64,
    #[serde(serialize_with = "display::num")]
    dv_ds: f64,
}

impl OrbitCsvRow {
    /// The row of orbit number `k` of a branch.
    pub fn of(k: usize, p: &BranchPoint) -> OrbitCsvRow {
        let o = &p.orbit;
        OrbitCsvRow {
            orbit: k,
            v_mps: o.param,
            period_s: o.period,
            frequency_hz: 1.0 / o.period,
            ptp_m: o.ptp(),
            y_max_m: o.observed_max,
            y_min_m: o.observed_min,
            stable: o.floquet.stable,
            max_abs_multiplier: o.floquet.max_abs,
            trivial_multiplier_error: o.floquet.trivial_error(),
            newton_iterations: o.newton_iterations,
            residual: o.residual,
            arclength: p.arclength,
            dv_ds: p.dparam_ds,
        }
    }
}

/// A row of `multipliers.csv`.
#[derive(Debug, Default, Serialize)]
pub struct MultiplierCsvRow {
    orbit: usize,
    #[serde(serialize_with = "display::num")]
    v_mps: f64,
    #[serde(serialize_with = "display::num")]
    re: f64,
    #[serde(serialize_with = "display::num")]
    im: f64,
    #[serde(serialize_with = "display::num")]
    abs: f64,
}

/// The rows of orbit number `k`'s multipliers.
pub fn multiplier_rows(k: usize, p: &BranchPoint) -> Vec<MultiplierCsvRow> {
    let o = &p.orbit;
    o.floquet
        .multipliers
        .iter()
        .map(|m| MultiplierCsvRow {
            orbit: k,
            v_mps: o.param,
            re: m.re,
            im: m.im,
            abs: m.norm(),
        })
        .collect()
}

/// `orbits.csv` and `multipliers.csv` in a folder, a row (or rows) per orbit as it is found.
pub struct OrbitTables {
    orbits: CsvFile<OrbitCsvRow>,
    multipliers: CsvFile<MultiplierCsvRow>,
    count: usize,
}

impl OrbitTables {
    /// Creates both files in `dir`, with their headers.
    pub fn create(dir: &Path) -> Result<OrbitTables, InputError> {
        Ok(OrbitTables {
            orbits: CsvFile::create(&dir.join("orbits.csv"))?,
            multipliers: CsvFile::create(&dir.join("multipliers.csv"))?,
            count: 0,
        })
    }

    /// Appends the next orbit of the branch.
    pub fn push(&mut self, p: &BranchPoint) -> Result<(), InputError> {
        let k = self.count;
        self.orbits.push(&[OrbitCsvRow::of(k, p)])?;
        self.multipliers.push(&multiplier_rows(k, p))?;
        self.count += 1;
        Ok(())
    }
}

/// One orbit of a branch as drawn: speed, the plotted amplitude, stability.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrawnOrbit {
    pub v_mps: f64,
    pub value: f64,
    pub stable: bool,
}

/// The branch as two series, `"{label} stable"` (solid) and `"{label} unstable"` (dashed),
/// in branch order; each stretch also takes the next orbit, so the two join where the
/// stability changes.
pub fn branch_series(label: &str, orbits: &[DrawnOrbit]) -> [Series; 2] {
    let stretch = |stable: bool| -> Vec<(f64, f64)> {
        orbits
            .iter()
            .enumerate()
            .map(|(i, o)| {
                let keep = o.stable == stable || (i > 0 && orbits[i - 1].stable == stable);
                match keep {
                    true => (o.v_mps, o.value),
                    false => (f64::NAN, f64::NAN),
                }
            })
            .collect()
    };
    [
        Series::new(format!("{label} stable"), stretch(true), Style::Line),
        Series::new(format!("{label} unstable"), stretch(false), Style::Dashed),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stretches_join_where_stability_changes() {
        let o = |v: f64, stable| DrawnOrbit {
            v_mps: v,
            value: v,
            stable,
        };
        let [stable, unstable] = branch_series("x", &[o(1.0, true), o(2.0, true), o(3.0, false)]);
        assert_eq!(stable.points[2], (3.0, 3.0));
        assert!(unstable.points[1].0.is_nan() && unstable.points[2] == (3.0, 3.0));
        assert_eq!(stable.style, Style::Line);
        assert_eq!(unstable.style, Style::Dashed);
    }
}
