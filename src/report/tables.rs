//! CSV form of the contact parameter tables: one row per (yaw, y_rel), SI units in the column
//! names.

use crate::geometry::{ContactTables, ElasticWheel};
use std::io::Write;

/// Column names of the rigid contact, in order.
pub const COLUMNS: [&str; 22] = [
    "yaw_rad",
    "y_rel_m",
    "r_left_m",
    "r_right_m",
    "delta_r_m",
    "contact_angle_left_rad",
    "contact_angle_right_rad",
    "roll_rad",
    "z_shift_m",
    "y_wheel_left_m",
    "y_wheel_right_m",
    "y_rail_left_m",
    "y_rail_right_m",
    "x_lead_left_m",
    "x_lead_right_m",
    "arm_left_m",
    "arm_right_m",
    "curv_x_left_1pm",
    "curv_y_left_1pm",
    "curv_x_right_1pm",
    "curv_y_right_1pm",
    "axle_height_m",
];

/// Per-wheel columns of the elastic contact (each written `_left` then `_right`), after
/// the elastic Δr: load-weighted geometry, patch count and up to three patches' load
/// shares (ordered along the wheel profile; 0 where absent), rigid approach carrying the
/// load, equivalent-ellipse semi-axes (load-share blend of the patches').
pub const ELASTIC_WHEEL_COLUMNS: [&str; 13] = [
    "elastic_r",
    "elastic_contact_angle",
    "elastic_y_wheel",
    "elastic_y_rail",
    "elastic_arm",
    "patches",
    "patch1_share",
    "patch2_share",
    "patch3_share",
    "normal_force",
    "approach",
    "semi_a",
    "semi_b",
];

/// Unit suffix of an elastic column.
fn unit(column: &str) -> &'static str {
    match column {
        "elastic_contact_angle" => "_rad",
        "patches" | "patch1_share" | "patch2_share" | "patch3_share" => "",
        "normal_force" => "_n",
        _ => "_m",
    }
}

/// The header: the rigid columns, then (elastic tables) `elastic_delta_r_m` and the
/// per-wheel elastic columns.
pub fn header(elastic: bool) -> Vec<String> {
    let mut h: Vec<String> = COLUMNS.iter().map(|c| c.to_string()).collect();
    if elastic {
        h.push("elastic_delta_r_m".into());
        for side in ["left", "right"] {
            for c in ELASTIC_WHEEL_COLUMNS {
                h.push(format!("{c}_{side}{}", unit(c)));
            }
        }
    }
    h
}

/// The per-wheel elastic values in [`ELASTIC_WHEEL_COLUMNS`] order.
fn elastic_values(w: &ElasticWheel) -> [f64; 13] {
    let shares = w.load_shares();
    let share = |k: usize| shares.get(k).copied().unwrap_or(0.0);
    let (a, b) = w.equivalent_ellipse();
    let c = &w.contact;
    [
        c.rolling_radius,
        c.contact_angle,
        c.y_wheel,
        c.y_rail,
        c.lateral_arm,
        w.patch_count as f64,
        share(0),
        share(1),
        share(2),
        w.normal_force,
        w.approach,
        a,
        b,
    ]
}

/// Writes all table rows as CSV.
pub fn write_csv(tables: &ContactTables, out: impl Write) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record(header(tables.is_elastic()))?;
    for (k, &yaw) in tables.grid.yaws.iter().enumerate() {
        for i in 0..tables.grid.y_count {
            let e = tables.at(k, i);
            let (c, l, r) = (&e.contact, &e.contact.left, &e.contact.right);
            let mut values = vec![
                yaw,
                tables.grid.y(i),
                l.rolling_radius,
                r.rolling_radius,
                c.delta_r(),
                l.contact_angle,
                r.contact_angle,
                c.roll,
                e.z_shift,
                l.y_wheel,
                r.y_wheel,
                l.y_rail,
                r.y_rail,
                l.x_lead,
                r.x_lead,
                l.lateral_arm,
                r.lateral_arm,
                l.curv_x,
                l.curv_y,
                r.curv_x,
                r.curv_y,
                c.axle_height,
            ];
            if let (Some([el, er]), Some(delta_r)) = (&e.elastic, e.elastic_delta_r()) {
                values.push(delta_r);
                values.extend(elastic_values(el));
                values.extend(elastic_values(er));
            }
            w.write_record(values.iter().map(|v| format!("{v:.9e}")))?;
        }
    }
    w.flush()
}
