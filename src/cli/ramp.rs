//! `railstab ramp` (speed falling slowly within one run) and `railstab continuation` (runs
//! in decreasing speed, each from the previous run's final state): two more ways to find v_n.

use super::setup::{SetupArgs, TrackArgs};
use crate::analysis::critical::{is_hunting, MIN_HUNTING_PTP_M};
use crate::classify::RunClass;
use crate::ensemble::{parse_range, Case, Simulator};
use crate::error::InputError;
use crate::report::{svg, Panel, Series, Style};
use crate::simulate::{ramp_critical_speed, RampCase, StepSize};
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

pub fn run_ramp(ramp: &RampArgs) -> anyhow::Result<()> {
    let args = &ramp.descent;
    let sim = args.setup.simulation()?;
    let case = RampCase {
        track: args.track.track()?,
        v_from_mps: args.from,
        v_to_mps: args.to,
        rate_per_m: ramp.rate * 1e-3,
        y0_m: args.y0,
        dt_s: sim.step_rule(args.dt).dt_at(args.from.min(args.to)),
    };
    let points = sim.ramp(&case)?;
    let mut text = String::from("distance_m,v_mps,ptp_m\n");
    for p in &points {
        text += &format!("{},{},{}\n", p.distance_m, p.v_mps, p.ptp_m);
    }
    std::fs::write(&ramp.output, text).map_err(|e| InputError::io(&ramp.output, e))?;
    if let Some((p, reason)) = points.last().and_then(|p| Some((p, p.stop?))) {
        println!(
            "ramp: stopped unbounded ({reason}) at {:.1} m, v = {:.2} m/s",
            p.distance_m, p.v_mps
        );
    }
    match ramp_critical_speed(&points, MIN_HUNTING_PTP_M) {
        Some(v) => println!("ramp: the limit cycle dies at v_n = {v:.2} m/s"),
        None => println!(
            "ramp: no end of hunting between {} and {} m/s",
            args.from, args.to
        ),
    }
    if let Some(path) = &ramp.plot {
        let series = points.iter().map(|p| (p.v_mps, p.ptp_m * 1e3)).collect();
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
    if !(cont.step > 0.0 && args.to < args.from) {
        return Err(InputError::parameter(
            "--step",
            cont.step,
            "need a positive step and --to < --from",
        )
        .into());
    }
    let mut sim = args.setup.simulation()?;
    sim.batch_early_stop = !cont.no_early_stop;
    let track = args.track.track()?;
    let speeds = parse_range(&format!("{}:{}:{}", args.from, args.to, -cont.step))?;
    let mut state: Option<Vec<f64>> = None;
    let mut text = String::from("v_mps,status,y_max_m,y_min_m,ptp_m,frequency_hz\n");
    let mut v_n = None;
    let step = sim.step_rule(args.dt);
    for v in speeds {
        let case = Case {
            v_mps: v,
            radius_m: track.radius_m(),
            turn: track.turn(),
            cant: track.cant_rule(),
            y0_m: if state.is_none() { args.y0 } else { 0.0 },
            yaw0_rad: 0.0,
            distance_m: cont.distance,
            dt_s: step.dt_at(v),
            initial_state: state.clone(),
        };
        case.validate()?;
        let summary = sim.simulate(&case);
        let opt = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_default();
        text += &format!(
            "{v},{},{},{},{},{}\n",
            summary.status,
            opt(summary.y_max_m),
            opt(summary.y_min_m),
            opt(summary.ptp_m),
            opt(summary.frequency_hz)
        );
        eprintln!(
            "v {v} m/s: {} p-t-p {:.3} mm",
            summary.status,
            summary.ptp_m.unwrap_or(0.0) * 1e3
        );
        if is_hunting(summary.class(), summary.ptp_m) {
            v_n = Some(v);
        } else if v_n.is_some() && summary.class() == Some(RunClass::Stationary) {
            break;
        }
        state = summary.final_state.clone();
        if state.is_none() {
            break;
        }
    }
    std::fs::write(&cont.output, text).map_err(|e| InputError::io(&cont.output, e))?;
    match v_n {
        Some(v) => {
            println!("continuation: lowest speed with a sustained limit cycle v_n = {v} m/s")
        }
        None => println!("continuation: no limit cycle found"),
    }
    Ok(())
}
