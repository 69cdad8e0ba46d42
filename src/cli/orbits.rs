//! `railstab orbits`: the arguments of the orbit study of one track (see
//! [`crate::analysis::orbits::study`]: a cycle at `--from`, shooting, continuation towards
//! `--to` through the fold onto the unstable branch and down to the Hopf point). Writes `orbits.csv` (one row per orbit, written as it is found), `multipliers.csv`
//! (every Floquet multiplier), `orbits_summary.json` and `orbits.svg`.

use super::engine_args::{BackendArgs, BackendChoice};
use super::setup::{SetupArgs, TrackArgs};
use crate::analysis::orbits::study::{
    DEFAULT_DISTANCE_M, DEFAULT_MAX_ORBITS, DEFAULT_MIN_PTP_M, DEFAULT_STEP_MPS, DEFAULT_Y0_M,
    F32_NEWTON, F64_NEWTON,
};
use crate::analysis::orbits::{
    orbit_study, Branch, BranchPoint, BranchSummary, NewtonOptions, OrbitStudy, ORBIT_MAX_DT_S,
};
use crate::error::InputError;
use crate::report::orbits::{branch_series, DrawnOrbit, OrbitTables};
use crate::report::writer::write_json;
use crate::report::{svg, Panel};
use crate::simulate::{Precision, StepSize};
use crate::track::Track;
use clap::Args;
use std::cell::RefCell;
use std::path::{Path, PathBuf};

/// Periodic orbits by shooting and continuation in speed: fold (v_n), unstable branch, Hopf.
/// The monodromy columns run on the CPU in f64 unless `--backend gpu` or `--precision f32`
/// asks for f32 (coarser: see `--fd-step`, `--tolerance`).
#[derive(Debug, Args)]
pub struct OrbitsArgs {
    #[command(flatten)]
    pub track: TrackArgs,
    /// Speed of the first orbit, found from a simulated cycle [m/s].
    #[arg(long, default_value_t = 65.0, allow_hyphen_values = true)]
    pub from: f64,
    /// The other end of the speed window [m/s]: the branch starts towards it and is followed
    /// (through folds, in either direction) while its speed stays between --from and --to.
    #[arg(long, default_value_t = 30.0, allow_hyphen_values = true)]
    pub to: f64,
    /// Largest change of speed between two orbits [m/s].
    #[arg(long, default_value_t = DEFAULT_STEP_MPS, allow_hyphen_values = true)]
    pub step: f64,
    /// Initial lateral displacement of the run that gives the first cycle [m].
    #[arg(long, default_value_t = DEFAULT_Y0_M, allow_hyphen_values = true)]
    pub y0: f64,
    /// Longest distance of that run [m] (it stops once settled on its cycle).
    #[arg(long, default_value_t = DEFAULT_DISTANCE_M, allow_hyphen_values = true)]
    pub distance: f64,
    /// Integration step [s] or `auto` (per speed, as for every simulation) of the first
    /// run; the orbits take the whole number of steps per period that keeps the step at or
    /// below both this and --max-dt.
    #[arg(long, default_value = "auto", allow_hyphen_values = true)]
    pub dt: StepSize,
    /// Cap on the orbits' step [s]: the trivial Floquet multiplier's distance from 1 grows
    /// with the step (kinks of the bilinear contact tables): ~1e-4 at the default, ~1e-3
    /// at 1e-4 s.
    #[arg(long, default_value_t = ORBIT_MAX_DT_S, allow_hyphen_values = true)]
    pub max_dt: f64,
    /// The branch ends at an orbit with a smaller p-t-p of y_lw [m]: the Hopf end.
    #[arg(long, default_value_t = DEFAULT_MIN_PTP_M, allow_hyphen_values = true)]
    pub min_ptp: f64,
    /// Largest number of orbits.
    #[arg(long, default_value_t = DEFAULT_MAX_ORBITS, allow_hyphen_values = true, value_parser = super::parse_count)]
    pub max_orbits: usize,
    /// Newton tolerance: scaled residual (positions in mm, velocities in cm/s); default
    /// 1e-8 in f64, 1e-4 for f32 columns (GPU or --precision f32), whose round-off floor is
    /// near 1e-5.
    #[arg(long, allow_hyphen_values = true)]
    pub tolerance: Option<f64>,
    /// Finite-difference perturbation of the monodromy columns, as a fraction of each
    /// component's scale (positions 1 mm, velocities 1 cm/s, speed 1 m/s); default 1e-6 in
    /// f64, 1e-2 for f32 columns.
    #[arg(long, allow_hyphen_values = true)]
    pub fd_step: Option<f64>,
    #[command(flatten)]
    pub compute: BackendArgs,
    #[command(flatten)]
    pub setup: SetupArgs,
    /// Output folder (created if missing).
    #[arg(short = 'o', long = "output", value_name = "DIR", default_value = ".")]
    pub output: PathBuf,
}

impl OrbitsArgs {
    /// The study with its numbers checked, on straight track until the caller sets
    /// `--radius`'s (numbers, then setup, then track: the order of the messages).
    fn study(&self) -> Result<OrbitStudy, InputError> {
        let (tolerance, fd_step) = match self.f32_columns() {
            true => F32_NEWTON,
            false => F64_NEWTON,
        };
        let study = OrbitStudy {
            track: Track::straight(),
            from_mps: self.from,
            to_mps: self.to,
            step_mps: self.step,
            y0_m: self.y0,
            distance_m: self.distance,
            dt: self.dt,
            max_dt_s: self.max_dt,
            min_ptp_m: self.min_ptp,
            max_orbits: self.max_orbits,
            newton: NewtonOptions {
                tolerance: self.tolerance.unwrap_or(tolerance),
                fd_step: self.fd_step.unwrap_or(fd_step),
                ..NewtonOptions::default()
            },
        };
        study.validate()?;
        Ok(study)
    }

    /// True when the columns run in f32 (on the GPU, or on the CPU with --precision f32).
    fn f32_columns(&self) -> bool {
        self.compute.backend == BackendChoice::Gpu || self.compute.precision == Precision::F32
    }

    /// The backend options: `auto` means the CPU here (f32 columns are a choice, not a
    /// default: see [`F32_NEWTON`]).
    fn compute(&self) -> BackendArgs {
        let mut compute = self.compute.clone();
        if compute.backend == BackendChoice::Auto {
            compute.backend = BackendChoice::Cpu;
        }
        compute
    }
}

pub fn run(args: &OrbitsArgs) -> anyhow::Result<()> {
    let mut study = args.study()?;
    let sim = args.setup.simulation()?;
    study.track = args.track.track()?;
    std::fs::create_dir_all(&args.output).map_err(|e| InputError::io(&args.output, e))?;
    let mut batch = sim.clone();
    batch.batch_early_stop = false;
    // The tables are created once the first cycle is known (no files for a start without
    // one); the second callback writes every orbit as it is found.
    let tables: RefCell<Option<OrbitTables>> = RefCell::new(None);
    let write_error: RefCell<Option<InputError>> = RefCell::new(None);
    let clock = std::time::Instant::now();
    let result = orbit_study(
        &sim,
        || args.compute().backend(batch),
        &study,
        |period, backend| {
            eprintln!(
                "orbits: first cycle at {} m/s, period {:.4} s; Newton columns on {}",
                args.from,
                period,
                backend.name()
            );
            *tables.borrow_mut() = Some(OrbitTables::create(&args.output)?);
            Ok(())
        },
        |p| {
            report(p);
            if let Some(Err(e)) = tables.borrow_mut().as_mut().map(|t| t.push(p)) {
                write_error.borrow_mut().get_or_insert(e);
            }
        },
    )?;
    if let Some(e) = write_error.into_inner() {
        return Err(e.into());
    }
    let branch = &result.branch;
    eprintln!(
        "orbits: {} orbits in {:.1} s; the branch ended because {}",
        branch.points.len(),
        clock.elapsed().as_secs_f64(),
        branch.end
    );
    write_json(&args.output.join("orbits_summary.json"), &result.summary)?;
    print_summary(&result.summary);
    plot(branch, &result.summary, &args.output.join("orbits.svg"))?;
    Ok(())
}

/// One progress line per orbit.
fn report(p: &BranchPoint) {
    let o = &p.orbit;
    eprintln!(
        "orbit {:>5.2} m/s: p-t-p {:.3} mm, period {:.4} s, {} (max |mu| {:.4}), {} Newton steps",
        o.param,
        o.ptp() * 1e3,
        o.period,
        if o.floquet.stable {
            "stable"
        } else {
            "unstable"
        },
        o.floquet.max_abs,
        o.newton_iterations
    );
}

/// The summary on stdout.
fn print_summary(summary: &BranchSummary) {
    let speed = |v: Option<f64>| v.map_or("none".to_string(), |v| format!("{v:.2} m/s"));
    println!(
        "orbits: {} orbits ({} stable) between {:.2} and {:.2} m/s",
        summary.branch_points, summary.stable_points, summary.v_range_mps.0, summary.v_range_mps.1
    );
    println!("lowest fold of cycles: {}", speed(summary.fold_v_mps));
    println!(
        "lowest stable hunting orbit (p-t-p >= 0.1 mm): {}",
        speed(summary.lowest_stable_hunting_v_mps)
    );
    println!("Hopf end of the branch: {}", speed(summary.hopf_v_mps));
    println!("linear v_c: {}", speed(summary.linear_v_c_mps));
}

/// `orbits.svg`: max y_lw against speed, stable solid, unstable dashed, fold and Hopf marked.
fn plot(branch: &Branch, summary: &BranchSummary, path: &Path) -> Result<(), InputError> {
    let drawn: Vec<DrawnOrbit> = branch
        .points
        .iter()
        .map(|p| DrawnOrbit {
            v_mps: p.orbit.param,
            value: p.orbit.observed_max * 1e3,
            stable: p.orbit.floquet.stable,
        })
        .collect();
    let mut panel = Panel::new("Periodic orbits (shooting)", "v [m/s]", "max y_lw [mm]")
        .with_all(branch_series("orbits", &drawn).into());
    for v in &summary.folds_v_mps {
        panel.markers.push((*v, "fold".to_string()));
    }
    if let Some(v) = summary.hopf_v_mps {
        panel.markers.push((v, "Hopf".to_string()));
    }
    if let Some(v) = summary.linear_v_c_mps {
        panel.markers.push((v, "v_c".to_string()));
    }
    svg::write(path, &[panel], 1).map_err(|e| InputError::io(path, e))
}
