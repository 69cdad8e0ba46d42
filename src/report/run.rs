//! The outputs of one run (`railstab simulate`): its summary as one JSON object and its
//! decimated series as CSV (distance, time, both wheelsets' y, ẏ and ψ, track
//! displacements, normal and lateral contact forces; numbers to ten significant digits).

use crate::classify::Classification;
use crate::model::{rail_vertical, track_lateral, wheelset, N_DOF, WS_Y, WS_YAW};
use crate::simulate::Series;
use std::io::Write;

/// The summary as one JSON object.
pub fn summary_json(c: &Classification, stationary_y: f64) -> String {
    serde_json::json!({
        "status": c.class.as_str(),
        "y_max_m": c.y_max_m,
        "y_min_m": c.y_min_m,
        "y_absmax_m": c.y_absmax_m,
        "ptp_m": c.ptp_m,
        "frequency_hz": c.frequency_hz,
        "wavelength_m": c.wavelength_m,
        "unbounded_reason": c.unbounded.map(|u| u.reason.as_str()),
        "unbounded_at_m": c.unbounded.map(|u| u.distance_m),
        "settled_m": c.settled_m,
        "stationary_y_m": stationary_y,
    })
    .to_string()
}

/// The series as CSV: distance, time, both wheelsets' y, ẏ and ψ, track displacements,
/// normal and lateral contact forces.
pub fn write_series(series: &Series, v: f64, out: impl Write) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    let mut header = vec!["distance_m".to_string(), "time_s".to_string()];
    for name in ["lead", "trail"] {
        header.extend([
            format!("{name}_y_m"),
            format!("{name}_vy_mps"),
            format!("{name}_yaw_rad"),
        ]);
    }
    header.extend(["track_y_lead_m", "track_y_trail_m"].map(String::from));
    for wheel in ["lead_left", "lead_right", "trail_left", "trail_right"] {
        header.push(format!("rail_z_{wheel}_m"));
    }
    for quantity in ["normal", "lateral"] {
        for wheel in ["lead_left", "lead_right", "trail_left", "trail_right"] {
            header.push(format!("{quantity}_{wheel}_n"));
        }
    }
    w.write_record(&header)?;
    for (k, x) in series.states.iter().enumerate() {
        let s = series.distance_m[k];
        let mut row = vec![s, s / v];
        for i in 0..2 {
            let ws = wheelset(i);
            row.extend([x[ws + WS_Y], x[N_DOF + ws + WS_Y], x[ws + WS_YAW]]);
        }
        row.extend([x[track_lateral(0)], x[track_lateral(1)]]);
        row.extend(
            [
                rail_vertical(0, 0),
                rail_vertical(0, 1),
                rail_vertical(1, 0),
                rail_vertical(1, 1),
            ]
            .map(|i| x[i]),
        );
        row.extend(series.normal_n[k]);
        row.extend(series.lateral_n[k]);
        w.write_record(row.iter().map(|v| format!("{v:.9e}")))?;
    }
    w.flush()
}
