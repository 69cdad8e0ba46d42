//! The critical speeds of a sweep per radius (v_n, v_s, flags) as `critical.csv` and as the
//! table `map` and `bifurcation` print at the end: the answer the user ran them for.

use super::writer::{csv_text, display};
use crate::analysis::map::CriticalRow;
use crate::ensemble::case::format_radius;
use serde::Serialize;

/// A row of `critical.csv`.
#[derive(Debug, Default, Serialize)]
struct CriticalCsvRow<'a> {
    #[serde(serialize_with = "radius")]
    radius_m: f64,
    #[serde(serialize_with = "display::opt")]
    v_n_mps: Option<f64>,
    #[serde(serialize_with = "display::opt")]
    v_s_mps: Option<f64>,
    #[serde(serialize_with = "display::semicolons")]
    flags: &'a [String],
}

/// The radius as in the batch CSV's key (`inf` = straight track).
fn radius<S: serde::Serializer>(r: &f64, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(&format_radius(*r))
}

/// `critical.csv`: `radius_m,v_n_mps,v_s_mps,flags` (`inf` = straight track, an empty cell
/// where there is no such speed, flags separated by `;`).
pub fn critical_csv(per_radius: &[CriticalRow]) -> String {
    let rows: Vec<CriticalCsvRow> = per_radius
        .iter()
        .map(|r| CriticalCsvRow {
            radius_m: r.radius_m,
            v_n_mps: r.speeds.v_n_mps,
            v_s_mps: r.speeds.v_s_mps,
            flags: &r.speeds.flags,
        })
        .collect();
    csv_text(&rows)
}

/// The same as an aligned text table, one line per radius (`straight` for R = inf, `—`
/// where there is no such speed, flags separated by `; `).
pub fn critical_table(per_radius: &[CriticalRow]) -> String {
    let opt = |v: Option<f64>| v.map_or("—".to_string(), |x| format!("{x}"));
    let rows: Vec<[String; 4]> = per_radius
        .iter()
        .map(|row| {
            let (r, c) = (row.radius_m, &row.speeds);
            let radius = if r.is_infinite() {
                "straight".to_string()
            } else {
                format!("{r} m")
            };
            [radius, opt(c.v_n_mps), opt(c.v_s_mps), c.flags.join("; ")]
        })
        .collect();
    let header = ["radius", "v_n [m/s]", "v_s [m/s]", "flags"].map(String::from);
    let width = |col: usize| {
        std::iter::once(&header)
            .chain(&rows)
            .map(|row| row[col].chars().count())
            .max()
            .unwrap_or(0)
    };
    let widths = [width(0), width(1), width(2)];
    let mut text = String::new();
    for row in std::iter::once(&header).chain(&rows) {
        let line = format!(
            "{:<w0$}  {:>w1$}  {:>w2$}  {}",
            row[0],
            row[1],
            row[2],
            row[3],
            w0 = widths[0],
            w1 = widths[1],
            w2 = widths[2]
        );
        text += line.trim_end();
        text.push('\n');
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::critical::CriticalSpeeds;

    fn example() -> Vec<CriticalRow> {
        vec![
            CriticalRow {
                radius_m: 600.0,
                speeds: CriticalSpeeds {
                    v_n_mps: Some(49.0),
                    v_s_mps: Some(59.0),
                    flags: vec!["micro_cycle@11-47".into(), "stationary_above_vn@52".into()],
                },
            },
            CriticalRow {
                radius_m: f64::INFINITY,
                speeds: CriticalSpeeds {
                    v_n_mps: Some(5.5),
                    ..CriticalSpeeds::default()
                },
            },
        ]
    }

    #[test]
    fn csv_and_table_say_the_same() {
        assert_eq!(
            critical_csv(&example()),
            "radius_m,v_n_mps,v_s_mps,flags\n\
             600,49,59,micro_cycle@11-47;stationary_above_vn@52\n\
             inf,5.5,,\n"
        );
        assert_eq!(
            critical_table(&example()),
            "radius    v_n [m/s]  v_s [m/s]  flags\n\
             600 m            49         59  micro_cycle@11-47; stationary_above_vn@52\n\
             straight        5.5          —\n"
        );
    }
}
