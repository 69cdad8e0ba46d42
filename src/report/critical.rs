//! The critical speeds of a sweep per radius (v_n, v_s, flags) as `critical.csv` and as the
//! table `map` and `bifurcation` print at the end: the answer the user ran them for.

use crate::analysis::critical::CriticalSpeeds;
use crate::ensemble::case::format_radius;

/// `critical.csv`: `radius_m,v_n_mps,v_s_mps,flags` (`inf` = straight track, an empty cell
/// where there is no such speed, flags separated by `;`).
pub fn critical_csv(per_radius: &[(f64, CriticalSpeeds)]) -> String {
    let mut text = String::from("radius_m,v_n_mps,v_s_mps,flags\n");
    let opt = |v: Option<f64>| v.map(|x| format!("{x}")).unwrap_or_default();
    for (r, c) in per_radius {
        text += &format!(
            "{},{},{},{}\n",
            format_radius(*r),
            opt(c.v_n_mps),
            opt(c.v_s_mps),
            c.flags.join(";")
        );
    }
    text
}

/// The same as an aligned text table, one line per radius (`straight` for R = inf, `—`
/// where there is no such speed, flags separated by `; `).
pub fn critical_table(per_radius: &[(f64, CriticalSpeeds)]) -> String {
    let opt = |v: Option<f64>| v.map_or("—".to_string(), |x| format!("{x}"));
    let rows: Vec<[String; 4]> = per_radius
        .iter()
        .map(|(r, c)| {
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

    fn example() -> Vec<(f64, CriticalSpeeds)> {
        vec![
            (
                600.0,
                CriticalSpeeds {
                    v_n_mps: Some(49.0),
                    v_s_mps: Some(59.0),
                    flags: vec!["micro_cycle@11-47".into(), "stationary_above_vn@52".into()],
                },
            ),
            (
                f64::INFINITY,
                CriticalSpeeds {
                    v_n_mps: Some(5.5),
                    ..CriticalSpeeds::default()
                },
            ),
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
