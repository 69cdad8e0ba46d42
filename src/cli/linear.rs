//! `railstab linear`: the model linearised about its stationary solution at each speed, the
//! growth rate and frequency of its least stable oscillatory mode against speed, the linear
//! critical speed v_c, and (with `--v-n`) the verdict sub- or supercritical.

use super::setup::{SetupArgs, TrackArgs};
use crate::analysis::linear::{
    critical_speed, stability_scan, stationary_jacobian, CriticalSpeedOptions,
};
use crate::ensemble::parse_range;
use crate::error::InputError;
use crate::report::analyses::linear_csv;
use crate::report::writer::write_text;
use crate::report::{svg, Panel, Series, Style};
use clap::Args;
use std::path::PathBuf;

/// Eigenvalues of the linearised model against speed and the linear critical speed v_c.
#[derive(Debug, Args)]
pub struct LinearArgs {
    #[command(flatten)]
    pub track: TrackArgs,
    /// Speeds [m/s].
    #[arg(long = "v", default_value = "5:70:1", allow_hyphen_values = true)]
    pub speeds: String,
    /// The non-linear critical speed from a sweep, for the sub/supercritical verdict [m/s].
    #[arg(long = "v-n", allow_hyphen_values = true)]
    pub v_n: Option<f64>,
    #[command(flatten)]
    pub setup: SetupArgs,
    /// Output CSV (growth rate, frequency and damping ratio per speed).
    #[arg(short, long, default_value = "linear.csv")]
    pub output: PathBuf,
    /// SVG of the growth rate against speed.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

pub fn run(args: &LinearArgs) -> anyhow::Result<()> {
    if let Some(v_n) = args.v_n.filter(|v| !(v.is_finite() && *v > 0.0)) {
        return Err(InputError::parameter("--v-n", v_n, "must be a positive speed [m/s]").into());
    }
    let sim = args.setup.simulation()?;
    let track = args.track.track()?;
    let speeds = parse_range(&args.speeds)?;
    let opts = CriticalSpeedOptions::default();
    let scan = stability_scan(|v| stationary_jacobian(&sim, &track, v), &speeds, &opts)?;
    write_text(&args.output, &linear_csv(&scan))?;
    let failed: Vec<String> = scan
        .iter()
        .filter(|p| p.failure.is_some())
        .map(|p| format!("{}", p.v_mps))
        .collect();
    if let Some(why) = scan.iter().find_map(|p| p.failure.as_deref()) {
        eprintln!(
            "warning: no linearisation at {} of {} speeds ({} m/s; the first: {why}); they are \
             skipped in the search for v_c",
            failed.len(),
            scan.len(),
            failed.join(", ")
        );
    }
    let (lo, hi) = (
        speeds.iter().cloned().fold(f64::INFINITY, f64::min),
        speeds.iter().cloned().fold(0.0, f64::max),
    );
    let step = if speeds.len() > 1 {
        (hi - lo) / (speeds.len() - 1) as f64
    } else {
        1.0
    };
    let vc = critical_speed(
        |v| stationary_jacobian(&sim, &track, v),
        lo,
        hi,
        step,
        &opts,
    )?;
    match &vc {
        Some(c) => println!(
            "linear critical speed v_c = {:.3} m/s ({:.3} Hz)",
            c.v_c_mps, c.mode.frequency_hz
        ),
        None => println!("no linear critical speed in {lo}..{hi} m/s"),
    }
    if let (Some(c), Some(v_n)) = (&vc, args.v_n) {
        let verdict = if v_n < c.v_c_mps {
            "subcritical (v_n < v_c: hard excitation)"
        } else {
            "supercritical (v_n >= v_c)"
        };
        println!("with v_n = {v_n} m/s the Hopf bifurcation is {verdict}");
    }
    if let Some(path) = &args.plot {
        let points = scan
            .iter()
            .map(|p| (p.v_mps, p.growth_rate.unwrap_or(f64::NAN)))
            .collect();
        let mut panel = Panel::new(
            "Least stable oscillatory mode",
            "v [m/s]",
            "growth rate [1/s]",
        )
        .with(Series::new("max Re λ", points, Style::Line));
        if let Some(c) = &vc {
            panel.markers.push((c.v_c_mps, "v_c".into()));
        }
        svg::write(path, &[panel], 1).map_err(|e| InputError::io(path, e))?;
    }
    Ok(())
}
