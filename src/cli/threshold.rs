//! `railstab threshold`: for each speed, a dense sweep of the initial displacement y0; the
//! threshold between decay and hunting traces the unstable periodic branch, and speeds where
//! different y0 end on different attractors are reported.

use super::engine_args::EngineArgs;
use super::setup::{SetupArgs, TrackArgs};
use crate::analysis::critical::is_hunting;
use crate::classify::RunClass;
use crate::ensemble::{parse_range, Summary};
use crate::error::InputError;
use crate::report::{svg, Panel, Series, Style};
use crate::simulate::StepSize;
use crate::track::parse_radius;
use clap::Args;

/// Threshold y0 between decay and hunting for each speed (the unstable branch).
#[derive(Debug, Args)]
pub struct ThresholdArgs {
    #[command(flatten)]
    pub track: TrackArgs,
    /// Speeds [m/s].
    #[arg(long = "v", default_value = "40:60:1", allow_hyphen_values = true)]
    pub speeds: String,
    /// Initial displacements [m].
    #[arg(long, default_value = "0:0.01:0.0002", allow_hyphen_values = true)]
    pub y0: String,
    /// Distance of every run [m].
    #[arg(long, default_value_t = 2000.0, allow_hyphen_values = true)]
    pub distance: f64,
    /// Integration step [s], or `auto`: chosen per speed so that the fastest creep-damped
    /// mode is resolved (see the README, "time step").
    #[arg(long, default_value = "auto", allow_hyphen_values = true)]
    pub dt: StepSize,
    #[command(flatten)]
    pub setup: SetupArgs,
    #[command(flatten)]
    pub engine: EngineArgs,
}

/// The outcome of one run, coarse enough to compare attractors.
fn attractor(s: &Summary) -> String {
    if is_hunting(s.class(), s.ptp_m) {
        return format!("hunting p-t-p {:.1} mm", s.ptp_m.unwrap_or(0.0) * 1e3);
    }
    match s.class() {
        Some(RunClass::Periodic) | Some(RunClass::Stationary) => "decay".to_string(),
        Some(c) => c.as_str().to_string(),
        None => "failed".to_string(),
    }
}

pub fn run(args: &ThresholdArgs) -> anyhow::Result<()> {
    let radius = parse_radius(&args.track.radius)?;
    let speeds = parse_range(&args.speeds)?;
    let mut y0s = parse_range(&args.y0)?;
    y0s.sort_by(f64::total_cmp);
    let (cases, backend) = args.engine.prepare(&args.setup, args.dt, |dt| {
        args.track
            .case_grid(&[radius], speeds.clone(), y0s.clone(), args.distance, dt)
    })?;
    let (results, _) =
        args.engine
            .run_into(backend.as_ref(), &cases, "threshold_runs.csv", "threshold")?;
    if args.engine.shard.is_some() {
        return Ok(());
    }
    let mut text = String::from("v_mps,threshold_y0_m,hunting_ptp_m,attractors\n");
    let mut branch = Vec::new();
    for (k, &v) in speeds.iter().enumerate() {
        // Cases are speed-major, y0 inner, in ascending y0.
        let row: Vec<&Summary> = (0..y0s.len())
            .filter_map(|j| results.get(k * y0s.len() + j))
            .collect();
        let kinds: Vec<String> = row.iter().map(|s| attractor(s)).collect();
        let first_hunting = kinds.iter().position(|a| a.starts_with("hunting"));
        let threshold = first_hunting
            .filter(|&j| j > 0 && kinds[..j].iter().all(|a| a == "decay"))
            .map(|j| 0.5 * (y0s[j - 1] + y0s[j]));
        let ptp = first_hunting.and_then(|j| row[j].ptp_m);
        let mut distinct: Vec<&String> = kinds.iter().collect();
        distinct.sort();
        distinct.dedup();
        let attractors = distinct
            .iter()
            .map(|s| s.as_str())
            .collect::<Vec<_>>()
            .join("; ");
        if distinct.len() > 1 {
            eprintln!("v = {v} m/s: different y0 end on different attractors: {attractors}");
        }
        if let Some(t) = threshold {
            branch.push((v, t * 1e3));
        }
        let opt = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_default();
        text += &format!("{v},{},{},{attractors}\n", opt(threshold), opt(ptp));
    }
    let path = args.engine.output.join("threshold.csv");
    std::fs::write(&path, text).map_err(|e| InputError::io(&path, e))?;
    let svg_path = args.engine.output.join("threshold.svg");
    let panel = Panel::new(
        "Unstable periodic branch (threshold y0)",
        "v [m/s]",
        "threshold y0 [mm]",
    )
    .with(Series::new(
        "decay below, hunting above",
        branch,
        Style::Dashed,
    ));
    svg::write(&svg_path, &[panel], 1).map_err(|e| InputError::io(&svg_path, e))?;
    eprintln!("wrote {} and {}", path.display(), svg_path.display());
    Ok(())
}
