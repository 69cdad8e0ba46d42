//! `--series-case`: the decimated series of chosen grid cases of a batch command (`map`,
//! `bifurcation`, `threshold`) written as `series/case-N.csv` (SI units) and
//! `series/case-N.svg` (y_lw against distance).

use crate::ensemble::case::format_radius;
use crate::ensemble::{BatchResults, Case, CaseSeries, SeriesRequest, Shard};
use crate::error::InputError;
use crate::report::{svg, Panel, Series as PlotSeries, Style};
use std::path::{Path, PathBuf};

/// Checks the chosen cases against the grid (an index beyond it is an error) and the
/// spacing, before anything runs.
pub fn check(request: &SeriesRequest, cases: &[Case]) -> Result<(), InputError> {
    request.validate()?;
    match request.cases.iter().find(|&&i| i >= cases.len()) {
        Some(&bad) => Err(InputError::parameter(
            "--series-case",
            bad,
            format!("the grid has cases 0..{}", cases.len()),
        )),
        None => Ok(()),
    }
}

/// Writes the series of every case `request` chose that this run (shard `shard`) produced
/// into `output/series/`; says on stderr which chosen cases have none (resumed from the
/// file, or in another shard) and which were decimated more than asked.
pub fn write(
    request: &SeriesRequest,
    shard: Shard,
    output: &Path,
    cases: &[Case],
    results: &BatchResults,
) -> anyhow::Result<()> {
    if request.is_empty() {
        return Ok(());
    }
    let dir = output.join("series");
    std::fs::create_dir_all(&dir).map_err(|e| InputError::io(&dir, e))?;
    for &index in &request.cases {
        let Some(series) = results.get(index).and_then(|s| s.series.as_ref()) else {
            let why = if shard.contains(index) {
                "kept from the earlier run (--resume) or failed"
            } else {
                "not in this shard"
            };
            eprintln!("warning: case {index} has no series: {why}");
            continue;
        };
        if let Some(note) = series.decimation_note() {
            eprintln!("warning: case {index}: {note}");
        }
        for path in write_case(&dir, index, &cases[index], series)? {
            eprintln!("wrote {}", path.display());
        }
    }
    Ok(())
}

/// Writes `case-N.csv` and `case-N.svg` into `dir`, returning their paths.
fn write_case(
    dir: &Path,
    index: usize,
    case: &Case,
    series: &CaseSeries,
) -> anyhow::Result<[PathBuf; 2]> {
    let csv = dir.join(format!("case-{index}.csv"));
    let file = std::fs::File::create(&csv).map_err(|e| InputError::io(&csv, e))?;
    series
        .write_csv(std::io::BufWriter::new(file))
        .map_err(|e| InputError::io(&csv, e))?;
    let plot = dir.join(format!("case-{index}.svg"));
    let title = format!(
        "case {index}: v {} m/s, R {} m, y0 {} mm (every {:.3} m)",
        case.v_mps,
        format_radius(case.radius_m),
        case.y0_m * 1e3,
        series.spacing_m
    );
    let points = series
        .samples
        .iter()
        .map(|s| (s.distance_m, s.y_lw_m * 1e3))
        .collect();
    let panel = Panel::new(title, "distance [m]", "y_lw [mm]").with(PlotSeries::new(
        "leading wheelset",
        points,
        Style::Line,
    ));
    svg::write(&plot, &[panel], 1).map_err(|e| InputError::io(&plot, e))?;
    Ok([csv, plot])
}
