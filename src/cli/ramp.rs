//! `railstab ramp` (speed falling slowly within one run) and `railstab continuation` (runs
//! in decreasing speed, each from the previous run's final state): their arguments, checked
//! into [`crate::analysis::descent`]'s configurations, and their CSV and plot.

use super::setup::{SetupArgs, TrackArgs};
use crate::analysis::descent::{
    continuation, ramp as analysis_ramp, ContinuationConfig, Descent, RampConfig,
};
use crate::error::InputError;
use crate::report::analyses::{continuation_csv, ramp_csv};
use crate::report::writer::write_text;
use crate::report::{svg, Panel, Series, Style};
use crate::simulate::StepSize;
use crate::track::Track;
use clap::Args;
use std::path::PathBuf;

/// What both descending-speed methods take: track, speed range, first disturbance, vehicle.
#[derive(Debug, Args)]
pub struct DescentArgs {
    #[command(flatten)]
    pub track: TrackArgs,
    /// Start speed [m/s].
    #[arg(long, default_value_t = 70.0, allow_hyphen_values = true)]
    pub from: f64,
    /// End speed [m/s].
    #[arg(long, default_value_t = 20.0, allow_hyphen_values = true)]
    pub to: f64,
    /// Initial lateral displacement of both wheelsets [m].
    #[arg(long, default_value_t = 0.0045, allow_hyphen_values = true)]
    pub y0: f64,
    /// Integration step [s], or `auto`: chosen for the lowest speed of the run (ramp) or per
    /// speed (continuation) so that the fastest creep-damped mode is resolved.
    #[arg(long, default_value = "auto", allow_hyphen_values = true)]
    pub dt: StepSize,
    #[command(flatten)]
    pub setup: SetupArgs,
}

/// The ramping method: one run with the speed falling at `--rate`; v_n where the cycle dies.
#[derive(Debug, Args)]
pub struct RampArgs {
    #[command(flatten)]
    pub descent: DescentArgs,
    /// Speed decrease per kilometre run [(m/s)/km].
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub rate: f64,
    /// Output CSV (one row per 20 m window).
    #[arg(short, long, default_value = "ramp.csv")]
    pub output: PathBuf,
    /// SVG of the local p-t-p against speed.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

impl DescentArgs {
    /// The descent on `track`.
    fn descent(&self, track: Track) -> Descent {
        Descent {
            track,
            from_mps: self.from,
            to_mps: self.to,
            y0_m: self.y0,
            dt: self.dt,
        }
    }
}

pub fn run_ramp(ramp: &RampArgs) -> anyhow::Result<()> {
    let args = &ramp.descent;
    let sim = args.setup.simulation()?;
    let config = RampConfig {
        descent: args.descent(args.track.track()?),
        rate_per_km: ramp.rate,
    };
    let result = analysis_ramp(&sim, &config)?;
    write_text(&ramp.output, &ramp_csv(&result))?;
    if let Some(stop) = &result.stop {
        println!(
            "ramp: stopped unbounded ({}) at {:.1} m, v = {:.2} m/s",
            stop.reason.as_str(),
            stop.distance_m,
            stop.v_mps
        );
    }
    match result.v_n_mps {
        Some(v) => println!("ramp: the limit cycle dies at v_n = {v:.2} m/s"),
        None => println!(
            "ramp: no end of hunting between {} and {} m/s",
            args.from, args.to
        ),
    }
    if let Some(path) = &ramp.plot {
        let series = result
            .windows
            .iter()
            .map(|p| (p.v_mps, p.ptp_m * 1e3))
            .collect();
        let panel = Panel::new("Ramping method", "v [m/s]", "local p-t-p y_lw [mm]")
            .with(Series::new("ramp", series, Style::Line));
        svg::write(path, &[panel], 1).map_err(|e| InputError::io(path, e))?;
    }
    Ok(())
}

/// Continuation by series: decreasing speeds, each run from the previous final state.
#[derive(Debug, Args)]
pub struct ContinuationArgs {
    #[command(flatten)]
    pub descent: DescentArgs,
    /// Speed step [m/s].
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub step: f64,
    /// Distance of every run [m].
    #[arg(long, default_value_t = 1000.0, allow_hyphen_values = true)]
    pub distance: f64,
    /// Output CSV (one row per speed).
    #[arg(short, long, default_value = "continuation.csv")]
    pub output: PathBuf,
    /// Run every speed its full distance (by default a run stops once it has settled at
    /// rest or on a steady cycle, and the next speed starts from that state).
    #[arg(long)]
    pub no_early_stop: bool,
}

pub fn run_continuation(cont: &ContinuationArgs) -> anyhow::Result<()> {
    let args = &cont.descent;
    // The numbers first, then the setup, then the track (the order of the messages).
    let mut config = ContinuationConfig {
        descent: args.descent(Track::straight()),
        step_mps: cont.step,
        distance_m: cont.distance,
        early_stop: !cont.no_early_stop,
    };
    config.validate()?;
    let sim = args.setup.simulation()?;
    config.descent.track = args.track.track()?;
    let result = continuation(&sim, &config, |row| {
        eprintln!(
            "v {} m/s: {} p-t-p {:.3} mm",
            row.v_mps,
            row.status,
            row.ptp_m.unwrap_or(0.0) * 1e3
        )
    })?;
    write_text(&cont.output, &continuation_csv(&result))?;
    match result.v_n_mps {
        Some(v) => {
            println!("continuation: lowest speed with a sustained limit cycle v_n = {v} m/s")
        }
        None => println!("continuation: no limit cycle found"),
    }
    Ok(())
}
