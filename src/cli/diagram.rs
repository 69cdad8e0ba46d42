//! `railstab diagram`: the complete bifurcation diagram of one radius in one SVG, assembled
//! from the outputs of `bifurcation`, `threshold`, `linear` and `orbits` in one folder:
//! stationary branch, stable periodic branch (solid), unstable periodic branch (dashed), the
//! computed orbits (stable solid, unstable dashed, folds and Hopf end), v_n, v_c and v_s marked.

use crate::analysis::critical::is_hunting;
use crate::classify::RunClass;
use crate::error::InputError;
use crate::report::orbits::{branch_series, DrawnOrbit};
use crate::report::{svg, Panel, Series, Style};
use clap::Args;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Draw the complete bifurcation diagram from `bifurcation.csv`, `threshold.csv`,
/// `linear.csv` and `orbits.csv` (each optional except the first) in `--dir`.
#[derive(Debug, Args)]
pub struct DiagramArgs {
    /// Folder with the CSV outputs of `bifurcation`, `threshold`, `linear`, `orbits`.
    #[arg(long, default_value = ".")]
    pub dir: PathBuf,
    /// Output SVG (default DIR/diagram.svg).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Rows of a CSV file as column-name → text maps; `None` when the file does not exist.
fn read_rows(path: &Path) -> Result<Option<Vec<HashMap<String, String>>>, InputError> {
    if !path.exists() {
        return Ok(None);
    }
    let name = path.display().to_string();
    let mut reader =
        csv::Reader::from_path(path).map_err(|e| InputError::file(&name, e.to_string()))?;
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| InputError::file(&name, e.to_string()))?
        .iter()
        .map(String::from)
        .collect();
    let mut rows = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let record =
            record.map_err(|e| InputError::field(&name, k + 2, "row", "", e.to_string()))?;
        rows.push(
            header
                .iter()
                .cloned()
                .zip(record.iter().map(String::from))
                .collect(),
        );
    }
    Ok(Some(rows))
}

fn number(row: &HashMap<String, String>, column: &str) -> Option<f64> {
    row.get(column).and_then(|v| v.parse().ok())
}

/// The speed where the growth rate first turns positive (linear interpolation).
fn linear_critical_speed(rows: &[HashMap<String, String>]) -> Option<f64> {
    let points: Vec<(f64, f64)> = rows
        .iter()
        .filter_map(|r| Some((number(r, "v_mps")?, number(r, "growth_rate_1ps")?)))
        .collect();
    points
        .windows(2)
        .find(|w| w[0].1 < 0.0 && w[1].1 >= 0.0)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * (-w[0].1) / (w[1].1 - w[0].1))
}

/// The folds and the Hopf end of `railstab orbits`' summary, when it is there.
fn orbit_markers(path: &Path) -> Result<Vec<(f64, String)>, InputError> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| InputError::io(path, e))?;
    let summary: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| InputError::file(&name, e.to_string()))?;
    let mut markers: Vec<(f64, String)> = summary["folds_v_mps"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|v| Some((v.as_f64()?, "fold".to_string())))
        .collect();
    if let Some(v) = summary["hopf_v_mps"].as_f64() {
        markers.push((v, "Hopf".to_string()));
    }
    Ok(markers)
}

pub fn run(args: &DiagramArgs) -> anyhow::Result<()> {
    let runs_path = args.dir.join("bifurcation.csv");
    let runs = read_rows(&runs_path)?.ok_or_else(|| {
        InputError::file(
            runs_path.display().to_string(),
            "not found: run `railstab bifurcation -o DIR` first",
        )
    })?;
    let (mut stationary, mut periodic, mut stationary_at) =
        (Vec::new(), Vec::new(), HashMap::new());
    for row in &runs {
        let (Some(v), Some(y_max)) = (number(row, "v_mps"), number(row, "y_max_m")) else {
            continue;
        };
        let class = row.get("status").and_then(|s| s.parse::<RunClass>().ok());
        let hunting = is_hunting(class, number(row, "ptp_m"));
        if hunting {
            periodic.push((v, y_max * 1e3));
        } else if row.get("status").map(String::as_str) == Some("stationary") {
            stationary.push((v, y_max * 1e3));
            stationary_at.insert(v.to_bits(), y_max);
        }
    }
    let mut panel = Panel::new("Bifurcation diagram", "v [m/s]", "max y_lw [mm]")
        .with(Series::new("stationary", stationary, Style::Markers))
        .with(Series::new("stable periodic", periodic, Style::Line));
    if let Some(rows) = read_rows(&args.dir.join("threshold.csv"))? {
        let unstable = rows
            .iter()
            .filter_map(|r| {
                let v = number(r, "v_mps")?;
                let base = stationary_at.get(&v.to_bits()).copied().unwrap_or(0.0);
                Some((v, (base + number(r, "threshold_y0_m")?) * 1e3))
            })
            .collect();
        panel.series.push(Series::new(
            "unstable periodic (threshold y0)",
            unstable,
            Style::Dashed,
        ));
    }
    if let Some(rows) = read_rows(&args.dir.join("orbits.csv"))? {
        let drawn: Vec<DrawnOrbit> = rows
            .iter()
            .filter_map(|r| {
                Some(DrawnOrbit {
                    v_mps: number(r, "v_mps")?,
                    value: number(r, "y_max_m")? * 1e3,
                    stable: r.get("stable")?.parse().ok()?,
                })
            })
            .collect();
        panel
            .series
            .extend(branch_series("computed orbits", &drawn));
        panel
            .markers
            .extend(orbit_markers(&args.dir.join("orbits_summary.json"))?);
    }
    if let Some(rows) = read_rows(&args.dir.join("bifurcation_critical.csv"))? {
        if let Some(row) = rows.first() {
            for (column, label) in [("v_n_mps", "v_n"), ("v_s_mps", "v_s")] {
                if let Some(v) = number(row, column) {
                    panel.markers.push((v, label.to_string()));
                }
            }
        }
    }
    if let Some(v_c) = read_rows(&args.dir.join("linear.csv"))?
        .as_deref()
        .and_then(linear_critical_speed)
    {
        panel.markers.push((v_c, "v_c".to_string()));
    }
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| args.dir.join("diagram.svg"));
    svg::write(&output, &[panel], 1).map_err(|e| InputError::io(&output, e))?;
    eprintln!("wrote {}", output.display());
    Ok(())
}
