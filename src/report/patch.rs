//! The CSV of `railstab patch`: the strips of one contact patch (one row per strip, the
//! columns of every method side by side) or, for a sweep of shifts, one row per shift and
//! method with the patch's measures.

use super::writer::{csv_text, display, records_text};
use crate::geometry::patch::PatchReport;

/// The CSV: one row per strip (columns per method, so text records).
pub fn csv(report: &PatchReport) -> String {
    let mut header: Vec<String> = ["s_m", "width_m", "gap_m", "cos_angle"]
        .map(String::from)
        .into();
    for (label, _) in report.views() {
        let name = label.replace([' ', '-'], "_");
        header.push(format!("half_length_{name}_m"));
        header.push(format!("load_{name}_n"));
    }
    let rows = report.strips.iter().enumerate().map(|(k, strip)| {
        let gap = if strip.gap.is_finite() {
            format!("{}", strip.gap)
        } else {
            String::new()
        };
        let mut row = vec![
            strip.s.to_string(),
            strip.width.to_string(),
            gap,
            strip.cos_angle.to_string(),
        ];
        for (_, view) in report.views() {
            row.push(view.half_length[k].to_string());
            row.push(view.load[k].to_string());
        }
        row
    });
    records_text(std::iter::once(header).chain(rows))
}

/// A row of a sweep's CSV.
#[derive(Debug, Default, serde::Serialize)]
struct SweepRow {
    #[serde(serialize_with = "display::num")]
    y_rel_m: f64,
    method: &'static str,
    #[serde(serialize_with = "display::num")]
    approach_m: f64,
    patches: usize,
    #[serde(serialize_with = "display::num")]
    area_m2: f64,
    #[serde(serialize_with = "display::num")]
    semi_a_m: f64,
    #[serde(serialize_with = "display::num")]
    semi_b_m: f64,
    #[serde(serialize_with = "display::num")]
    load_centre_m: f64,
    #[serde(serialize_with = "display::num")]
    normal_force_n: f64,
    #[serde(serialize_with = "display::opt")]
    load_difference_to_exact: Option<f64>,
}

/// A sweep's CSV: one row per shift and method; the exact solution's columns empty where
/// there is none.
pub fn sweep_csv(reports: &[(f64, PatchReport)]) -> String {
    let mut rows = Vec::new();
    for (y, report) in reports {
        for (label, view) in report.views() {
            let m = view.measures(&report.strips);
            rows.push(SweepRow {
                y_rel_m: *y,
                method: label,
                approach_m: m.approach,
                patches: view.patches,
                area_m2: m.area,
                semi_a_m: m.semi_a,
                semi_b_m: m.semi_b,
                load_centre_m: m.centre,
                normal_force_n: m.normal_force,
                load_difference_to_exact: report.load_difference_to_exact(view),
            });
        }
    }
    csv_text(&rows)
}
