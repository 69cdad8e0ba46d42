//! The CSV tables of the analyses' results, one typed row per line: `threshold.csv`,
//! `ramp.csv`, `continuation.csv` and `linear.csv`. Numbers keep Rust's `Display` form, no
//! value is an empty field (see [`super::writer`]).

use super::writer::{csv_text, display};
use crate::analysis::descent::{ContinuationResult, RampResult};
use crate::analysis::linear::ScanPoint;
use crate::analysis::threshold::ThresholdResult;
use serde::Serialize;

#[derive(Debug, Default, Serialize)]
struct ThresholdCsvRow {
    #[serde(serialize_with = "display::num")]
    v_mps: f64,
    #[serde(serialize_with = "display::opt")]
    threshold_y0_m: Option<f64>,
    #[serde(serialize_with = "display::opt")]
    hunting_ptp_m: Option<f64>,
    /// Free text (`decay; hunting p-t-p 6.2 mm`): quoted where CSV needs it.
    attractors: String,
}

/// `threshold.csv`: `v_mps,threshold_y0_m,hunting_ptp_m,attractors` (attractors by label,
/// separated by `; `).
pub fn threshold_csv(result: &ThresholdResult) -> String {
    let rows: Vec<ThresholdCsvRow> = result
        .rows
        .iter()
        .map(|r| ThresholdCsvRow {
            v_mps: r.v_mps,
            threshold_y0_m: r.threshold_y0_m,
            hunting_ptp_m: r.hunting_ptp_m,
            attractors: attractor_labels(r),
        })
        .collect();
    csv_text(&rows)
}

/// The distinct attractors of a threshold row as one text, separated by `; `.
pub fn attractor_labels(row: &crate::analysis::threshold::ThresholdRow) -> String {
    row.attractors
        .iter()
        .map(|a| a.label())
        .collect::<Vec<_>>()
        .join("; ")
}

#[derive(Debug, Default, Serialize)]
struct RampCsvRow {
    #[serde(serialize_with = "display::num")]
    distance_m: f64,
    #[serde(serialize_with = "display::num")]
    v_mps: f64,
    #[serde(serialize_with = "display::num")]
    ptp_m: f64,
}

/// `ramp.csv`: one row per 20 m window.
pub fn ramp_csv(result: &RampResult) -> String {
    let rows: Vec<RampCsvRow> = result
        .windows
        .iter()
        .map(|w| RampCsvRow {
            distance_m: w.distance_m,
            v_mps: w.v_mps,
            ptp_m: w.ptp_m,
        })
        .collect();
    csv_text(&rows)
}

#[derive(Debug, Default, Serialize)]
struct ContinuationCsvRow {
    #[serde(serialize_with = "display::num")]
    v_mps: f64,
    status: &'static str,
    #[serde(serialize_with = "display::opt")]
    y_max_m: Option<f64>,
    #[serde(serialize_with = "display::opt")]
    y_min_m: Option<f64>,
    #[serde(serialize_with = "display::opt")]
    ptp_m: Option<f64>,
    #[serde(serialize_with = "display::opt")]
    frequency_hz: Option<f64>,
}

/// `continuation.csv`: one row per speed.
pub fn continuation_csv(result: &ContinuationResult) -> String {
    let rows: Vec<ContinuationCsvRow> = result
        .rows
        .iter()
        .map(|r| ContinuationCsvRow {
            v_mps: r.v_mps,
            status: r.status.as_str(),
            y_max_m: r.y_max_m,
            y_min_m: r.y_min_m,
            ptp_m: r.ptp_m,
            frequency_hz: r.frequency_hz,
        })
        .collect();
    csv_text(&rows)
}

#[derive(Debug, Default, Serialize)]
struct LinearCsvRow {
    #[serde(serialize_with = "display::num")]
    v_mps: f64,
    #[serde(serialize_with = "display::opt")]
    growth_rate_1ps: Option<f64>,
    #[serde(serialize_with = "display::opt")]
    frequency_hz: Option<f64>,
    #[serde(serialize_with = "display::opt")]
    damping_ratio: Option<f64>,
    /// Why the speed has no eigenvalues (empty otherwise).
    note: String,
}

/// `linear.csv`: growth rate, frequency and damping ratio of the least stable oscillatory
/// mode per speed, and why a speed has none (no stationary solution found).
pub fn linear_csv(scan: &[ScanPoint]) -> String {
    let rows: Vec<LinearCsvRow> = scan
        .iter()
        .map(|p| LinearCsvRow {
            v_mps: p.v_mps,
            growth_rate_1ps: p.growth_rate,
            frequency_hz: p.mode.map(|m| m.frequency_hz),
            damping_ratio: p.mode.map(|m| m.damping_ratio),
            note: p.failure.clone().unwrap_or_default(),
        })
        .collect();
    csv_text(&rows)
}
