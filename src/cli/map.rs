//! `railstab map` (the main job) and `railstab bifurcation` (one radius): speed sweeps over
//! radii run as one batch, `map.csv` (one row per case), `critical.csv` (v_n, v_s and flags
//! per radius, also printed as a table at the end), and the pair of diagrams: max y_lw and
//! p-t-p y_lw against speed.

use super::engine_args::EngineArgs;
use super::setup::{SetupArgs, TrackArgs};
use crate::analysis::critical::{critical_speeds, CriticalSpeeds, SweepPoint};
use crate::classify::RunClass;
use crate::ensemble::{parse_range, BatchResults, Case, Summary};
use crate::error::InputError;
use crate::report::bifurcation::{sweep_panel, Branch, SweepValue};
use crate::report::critical::{critical_csv, critical_table};
use crate::report::{svg, Panel};
use crate::simulate::StepSize;
use crate::track::parse_radius;
use clap::Args;

/// Sweep options shared by `map` and `bifurcation`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// Speeds [m/s]: `start:end:step` or a comma list.
    #[arg(long = "v", default_value = "5:70:1", allow_hyphen_values = true)]
    pub speeds: String,
    /// Initial lateral displacements of both wheelsets [m]: one value, a list or a range.
    #[arg(long, default_value = "0.0045", allow_hyphen_values = true)]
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

/// The stability map: speed sweeps for every radius, straight track included.
#[derive(Debug, Args)]
pub struct MapArgs {
    /// Curve radii [m], `inf` for straight track.
    #[arg(
        long,
        default_value = "300,450,600,750,900,1200,2000,3000,4000,6000,10000,inf",
        allow_hyphen_values = true
    )]
    pub radii: String,
    #[command(flatten)]
    pub track: TrackArgs,
    #[command(flatten)]
    pub sweep: SweepArgs,
}

/// The bifurcation diagrams of one radius (`--radius`).
#[derive(Debug, Args)]
pub struct BifurcationArgs {
    #[command(flatten)]
    pub track: TrackArgs,
    #[command(flatten)]
    pub sweep: SweepArgs,
}

pub fn run_map(args: &MapArgs) -> anyhow::Result<()> {
    let radii: Vec<f64> = args
        .radii
        .split(',')
        .map(|r| parse_radius(r.trim()))
        .collect::<Result<_, _>>()?;
    sweep(&radii, &args.track, &args.sweep, "map")
}

pub fn run_bifurcation(args: &BifurcationArgs) -> anyhow::Result<()> {
    let radius = parse_radius(&args.track.radius)?;
    sweep(&[radius], &args.track, &args.sweep, "bifurcation")
}

fn sweep(radii: &[f64], track: &TrackArgs, args: &SweepArgs, name: &str) -> anyhow::Result<()> {
    let (speeds, y0s) = (parse_range(&args.speeds)?, parse_range(&args.y0)?);
    let (cases, backend) = args.engine.prepare(&args.setup, args.dt, |dt| {
        track.case_grid(radii, speeds, y0s, args.distance, dt)
    })?;
    eprintln!("{name}: {} cases on {}", cases.len(), backend.name());
    let (results, output) =
        args.engine
            .run_into(backend.as_ref(), &cases, &format!("{name}.csv"), name)?;
    eprintln!("wrote {}", output.display());
    if args.engine.shard.is_some() {
        eprintln!("sharded run: merge the shards with `railstab merge`, then evaluate");
        return Ok(());
    }
    let per_radius = evaluate(radii, &cases, &results);
    let critical_path = args.engine.output.join(if name == "map" {
        "critical.csv"
    } else {
        "bifurcation_critical.csv"
    });
    std::fs::write(&critical_path, critical_csv(&per_radius))
        .map_err(|e| InputError::io(&critical_path, e))?;
    eprintln!("wrote {}", critical_path.display());
    for (file, label, metric) in [
        ("max.svg", "max y_lw [mm]", Metric::Max),
        ("ptp.svg", "p-t-p y_lw [mm]", Metric::Ptp),
    ] {
        let path = args.engine.output.join(format!("{name}_{file}"));
        let panel = diagram(&cases, &results, label, metric, &per_radius);
        svg::write(&path, &[panel], 1).map_err(|e| InputError::io(&path, e))?;
        eprintln!("wrote {}", path.display());
    }
    print!("{}", critical_table(&per_radius));
    Ok(())
}

#[derive(Clone, Copy)]
enum Metric {
    Max,
    Ptp,
}

/// The grid cases of one radius that have a summary, with it (`inf == inf`, so straight
/// track needs no special case).
fn runs_of<'a>(
    radius: f64,
    cases: &'a [Case],
    results: &'a BatchResults,
) -> impl Iterator<Item = (&'a Case, &'a Summary)> + 'a {
    cases
        .iter()
        .enumerate()
        .filter(move |(_, c)| c.radius_m == radius)
        .filter_map(|(i, c)| Some((c, results.get(i)?)))
}

/// Critical speeds per radius (straight track first, so curves can be flagged against it).
fn evaluate(radii: &[f64], cases: &[Case], results: &BatchResults) -> Vec<(f64, CriticalSpeeds)> {
    let points = |radius: f64| -> Vec<SweepPoint> {
        runs_of(radius, cases, results)
            .map(|(c, s)| SweepPoint {
                v_mps: c.v_mps,
                class: s.class(),
                ptp_m: s.ptp_m,
            })
            .collect()
    };
    let straight = radii
        .iter()
        .any(|r| r.is_infinite())
        .then(|| critical_speeds(&points(f64::INFINITY), None).v_n_mps)
        .flatten();
    radii
        .iter()
        .map(|&r| {
            (
                r,
                critical_speeds(&points(r), if r.is_infinite() { None } else { straight }),
            )
        })
        .collect()
}

/// The diagram of `metric` (see [`crate::report::bifurcation`]): one branch per radius, and
/// for a single radius v_n and v_s as vertical lines too.
fn diagram(
    cases: &[Case],
    results: &BatchResults,
    label: &str,
    metric: Metric,
    per_radius: &[(f64, CriticalSpeeds)],
) -> Panel {
    let branches: Vec<Branch> = per_radius
        .iter()
        .map(|(r, critical)| Branch {
            label: if r.is_infinite() {
                "straight".to_string()
            } else {
                format!("R {r} m")
            },
            points: runs_of(*r, cases, results)
                .map(|(c, s)| SweepValue {
                    v_mps: c.v_mps,
                    value: match metric {
                        Metric::Max => s.y_max_m,
                        Metric::Ptp => s.ptp_m,
                    }
                    .map(|v| v * 1e3),
                    unbounded: s.class() == Some(RunClass::Unbounded),
                })
                .collect(),
            critical,
        })
        .collect();
    let mut panel = sweep_panel(&format!("{label} against speed"), label, &branches);
    if let [(_, c)] = per_radius {
        for (v, text) in [(c.v_n_mps, "v_n"), (c.v_s_mps, "v_s")] {
            if let Some(v) = v {
                panel.markers.push((v, text.to_string()));
            }
        }
    }
    panel
}
