//! `railstab orbits`: the branch of periodic orbits of one track, computed directly. A run
//! at `--from` from `--y0` settles on a cycle; single shooting turns it into an exact orbit;
//! pseudo-arclength continuation follows the branch towards `--to`, through the fold
//! (v_n, the saddle-node of cycles) onto the unstable branch and down to the Hopf point.
//! Writes `orbits.csv` (one row per orbit, written as it is found), `multipliers.csv`
//! (every Floquet multiplier), `orbits_summary.json` and `orbits.svg`.

use super::engine_args::{BackendArgs, BackendChoice};
use super::linear::jacobian_at;
use super::setup::{SetupArgs, TrackArgs};
use crate::analysis::critical::MIN_HUNTING_PTP_M;
use crate::analysis::linear::{critical_speed, CriticalSpeedOptions};
use crate::analysis::orbits::{
    cycle_guess, follow_branch, Branch, BranchOptions, BranchPoint, NewtonOptions, VehicleFlow,
    ORBIT_MAX_DT_S,
};
use crate::error::InputError;
use crate::report::orbits::{branch_series, DrawnOrbit};
use crate::report::{svg, Panel};
use crate::simulate::{Precision, RunCase, Simulation, StepSize, SPEED_RANGE_MPS};
use clap::Args;
use std::io::Write;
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
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub step: f64,
    /// Initial lateral displacement of the run that gives the first cycle [m].
    #[arg(long, default_value_t = 0.0045, allow_hyphen_values = true)]
    pub y0: f64,
    /// Longest distance of that run [m] (it stops once settled on its cycle).
    #[arg(long, default_value_t = 3000.0, allow_hyphen_values = true)]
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
    #[arg(long, default_value_t = 5e-5, allow_hyphen_values = true)]
    pub min_ptp: f64,
    /// Largest number of orbits.
    #[arg(long, default_value_t = 200, allow_hyphen_values = true, value_parser = super::parse_count)]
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
    /// Checks the numbers before any work starts.
    fn validate(&self) -> Result<(), InputError> {
        let speed = |name: &str, v: f64| {
            let (lo, hi) = SPEED_RANGE_MPS;
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(InputError::parameter(
                    name,
                    v,
                    format!("expected a speed in [{lo}, {hi}] m/s"),
                ))
            }
        };
        speed("--from", self.from)?;
        speed("--to", self.to)?;
        if self.from == self.to {
            return Err(InputError::parameter(
                "--to",
                self.to,
                "must differ from --from",
            ));
        }
        let positive = |name: &str, x: f64| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(InputError::parameter(name, x, "must be finite and > 0"))
            }
        };
        positive("--step", self.step)?;
        positive("--min-ptp", self.min_ptp)?;
        positive("--tolerance", self.newton().tolerance)?;
        positive("--fd-step", self.newton().fd_step)?;
        let (lo, hi) = crate::simulate::DT_RANGE_S;
        if !(lo..=hi).contains(&self.max_dt) {
            return Err(InputError::parameter(
                "--max-dt",
                self.max_dt,
                format!("expected a step in [{lo}, {hi}] s"),
            ));
        }
        if self.max_orbits < 2 {
            return Err(InputError::parameter(
                "--max-orbits",
                self.max_orbits,
                "need at least 2",
            ));
        }
        Ok(())
    }

    fn branch_options(&self) -> BranchOptions {
        BranchOptions {
            param_range: (self.from.min(self.to), self.from.max(self.to)),
            direction: (self.to - self.from).signum(),
            ds: self.step.min(1.0),
            ds_min: 1e-3,
            ds_max: 2.0,
            max_param_step: self.step,
            min_ptp: self.min_ptp,
            max_points: self.max_orbits,
            newton: self.newton(),
        }
    }

    /// True when the columns run in f32 (on the GPU, or on the CPU with --precision f32).
    fn f32_columns(&self) -> bool {
        self.compute.backend == BackendChoice::Gpu || self.compute.precision == Precision::F32
    }

    /// Newton settings: the given tolerance and perturbation, or those of the precision.
    fn newton(&self) -> NewtonOptions {
        let (tolerance, fd_step) = match self.f32_columns() {
            true => F32_NEWTON,
            false => F64_NEWTON,
        };
        NewtonOptions {
            tolerance: self.tolerance.unwrap_or(tolerance),
            fd_step: self.fd_step.unwrap_or(fd_step),
            ..NewtonOptions::default()
        }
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

/// Newton tolerance and finite-difference step with f64 columns.
const F64_NEWTON: (f64, f64) = (1e-8, 1e-6);

/// The same with f32 columns. f32 round-off over a period (~1e-7 of each state) drowns a
/// 1e-6 perturbation; with 1e-2 (10 um) the multipliers at 57 m/s agree with f64 within
/// 2e-3 and the trivial one is within 1.2e-3 of 1, and Newton stalls near a residual of 1e-5.
const F32_NEWTON: (f64, f64) = (1e-4, 1e-2);

pub fn run(args: &OrbitsArgs) -> anyhow::Result<()> {
    args.validate()?;
    let sim = args.setup.simulation()?;
    let track = args.track.track()?;
    let step = sim.step_rule(args.dt);
    std::fs::create_dir_all(&args.output).map_err(|e| InputError::io(&args.output, e))?;
    let start = settled_state(&sim, args, step.dt_at(args.from))?;
    let mut batch = sim.clone();
    batch.batch_early_stop = false;
    let backend = args.compute().backend(batch)?;
    let flow = VehicleFlow {
        simulation: &sim,
        backend: &*backend,
        track,
        step,
        max_dt: args.max_dt,
    };
    let guess = cycle_guess(&flow, args.from, &start, 10.0)?;
    eprintln!(
        "orbits: first cycle at {} m/s, period {:.4} s; Newton columns on {}",
        args.from,
        guess.period,
        backend.name()
    );
    let mut table = OrbitTable::create(&args.output)?;
    let mut write_error = None;
    let clock = std::time::Instant::now();
    let branch = follow_branch(&flow, &guess, &args.branch_options(), |p| {
        report(p);
        if let Err(e) = table.push(p) {
            write_error.get_or_insert(e);
        }
    })?;
    if let Some(e) = write_error {
        return Err(e.into());
    }
    eprintln!(
        "orbits: {} orbits in {:.1} s; the branch ended because {}",
        branch.points.len(),
        clock.elapsed().as_secs_f64(),
        branch.end
    );
    let (lo, hi) = (args.from.min(args.to), args.from.max(args.to));
    let v_c = critical_speed(
        |v| jacobian_at(&sim, &track, v),
        lo,
        hi,
        1.0,
        &CriticalSpeedOptions::default(),
    )?
    .map(|c| c.v_c_mps);
    let summary = Summary::of(&branch, v_c);
    summary.write(&args.output.join("orbits_summary.json"))?;
    summary.print();
    plot(&branch, &summary, &args.output.join("orbits.svg"))?;
    Ok(())
}

/// The state the run at `--from` from `--y0` settles in (early stop), or an error when it
/// comes to rest or leaves the tables.
fn settled_state(sim: &Simulation, args: &OrbitsArgs, dt: f64) -> anyhow::Result<Vec<f64>> {
    let case = RunCase {
        track: args.track.track()?,
        speed_mps: args.from,
        y0_m: args.y0,
        yaw0_rad: 0.0,
        distance_m: args.distance,
        dt_s: dt,
        precision: Precision::F64,
        early_stop: true,
    };
    let result = sim.run(&case, None)?;
    let c = &result.classification;
    if let Some(stop) = c.unbounded {
        anyhow::bail!(
            "the run at --from {} m/s from --y0 {} m stopped ({}) after {:.0} m: no cycle to start from",
            args.from,
            args.y0,
            stop.reason.as_str(),
            stop.distance_m
        );
    }
    if !crate::analysis::critical::is_hunting(Some(c.class), Some(c.ptp_m)) {
        anyhow::bail!(
            "the run at --from {} m/s from --y0 {} m settles {} (p-t-p {:.3} mm): no cycle to \
             start from; try a higher --from or a larger --y0",
            args.from,
            args.y0,
            c.class.as_str(),
            c.ptp_m * 1e3
        );
    }
    Ok(result.final_state)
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

/// `orbits.csv` and `multipliers.csv`, a row (or rows) per orbit as it is found.
struct OrbitTable {
    orbits: (std::fs::File, PathBuf),
    multipliers: (std::fs::File, PathBuf),
    count: usize,
}

/// The columns of `orbits.csv`.
pub const ORBIT_COLUMNS: &str = "orbit,v_mps,period_s,frequency_hz,ptp_m,y_max_m,y_min_m,stable,\
max_abs_multiplier,trivial_multiplier_error,newton_iterations,residual,arclength,dv_ds";

impl OrbitTable {
    fn create(dir: &Path) -> Result<OrbitTable, InputError> {
        let open = |name: &str, header: &str| -> Result<(std::fs::File, PathBuf), InputError> {
            let path = dir.join(name);
            let mut file = std::fs::File::create(&path).map_err(|e| InputError::io(&path, e))?;
            writeln!(file, "{header}").map_err(|e| InputError::io(&path, e))?;
            Ok((file, path))
        };
        Ok(OrbitTable {
            orbits: open("orbits.csv", ORBIT_COLUMNS)?,
            multipliers: open("multipliers.csv", "orbit,v_mps,re,im,abs")?,
            count: 0,
        })
    }

    fn push(&mut self, p: &BranchPoint) -> Result<(), InputError> {
        let o = &p.orbit;
        let k = self.count;
        let line = format!(
            "{k},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            o.param,
            o.period,
            1.0 / o.period,
            o.ptp(),
            o.observed_max,
            o.observed_min,
            o.floquet.stable,
            o.floquet.max_abs,
            o.floquet.trivial_error(),
            o.newton_iterations,
            o.residual,
            p.arclength,
            p.dparam_ds
        );
        let (file, path) = &mut self.orbits;
        file.write_all(line.as_bytes())
            .and_then(|_| file.flush())
            .map_err(|e| InputError::io(path, e))?;
        let mut rows = String::new();
        for m in &o.floquet.multipliers {
            rows += &format!("{k},{},{},{},{}\n", o.param, m.re, m.im, m.norm());
        }
        let (file, path) = &mut self.multipliers;
        file.write_all(rows.as_bytes())
            .and_then(|_| file.flush())
            .map_err(|e| InputError::io(path, e))?;
        self.count += 1;
        Ok(())
    }
}

/// What `orbits_summary.json` says.
#[derive(Debug, serde::Serialize)]
struct Summary {
    /// The lowest speed of a fold of the branch (v_n when the branch is the hunting one).
    fold_v_mps: Option<f64>,
    folds_v_mps: Vec<f64>,
    hopf_v_mps: Option<f64>,
    /// The lowest speed of a stable orbit that counts as hunting (p-t-p >= 0.1 mm, as in
    /// every other analysis): the branch's v_n.
    lowest_stable_hunting_v_mps: Option<f64>,
    /// v_c from the linearisation over the speed window, for comparison with `hopf_v_mps`.
    linear_v_c_mps: Option<f64>,
    branch_points: usize,
    stable_points: usize,
    end: String,
    v_range_mps: (f64, f64),
    max_ptp_m: f64,
    max_trivial_multiplier_error: f64,
}

impl Summary {
    fn of(branch: &Branch, linear_v_c_mps: Option<f64>) -> Summary {
        let orbits = || branch.points.iter().map(|p| &p.orbit);
        Summary {
            fold_v_mps: branch.folds.iter().copied().reduce(f64::min),
            folds_v_mps: branch.folds.clone(),
            hopf_v_mps: branch.hopf,
            lowest_stable_hunting_v_mps: orbits()
                .filter(|o| o.floquet.stable && o.ptp() >= MIN_HUNTING_PTP_M)
                .map(|o| o.param)
                .reduce(f64::min),
            linear_v_c_mps,
            branch_points: branch.points.len(),
            stable_points: orbits().filter(|o| o.floquet.stable).count(),
            end: branch.end.to_string(),
            v_range_mps: (
                orbits().map(|o| o.param).fold(f64::INFINITY, f64::min),
                orbits().map(|o| o.param).fold(f64::NEG_INFINITY, f64::max),
            ),
            max_ptp_m: orbits().map(|o| o.ptp()).fold(0.0, f64::max),
            max_trivial_multiplier_error: orbits()
                .map(|o| o.floquet.trivial_error())
                .fold(0.0, f64::max),
        }
    }

    fn write(&self, path: &Path) -> Result<(), InputError> {
        let text = serde_json::to_string_pretty(self).expect("plain data serialises");
        std::fs::write(path, text + "\n").map_err(|e| InputError::io(path, e))
    }

    fn print(&self) {
        let speed = |v: Option<f64>| v.map_or("none".to_string(), |v| format!("{v:.2} m/s"));
        println!(
            "orbits: {} orbits ({} stable) between {:.2} and {:.2} m/s",
            self.branch_points, self.stable_points, self.v_range_mps.0, self.v_range_mps.1
        );
        println!("lowest fold of cycles: {}", speed(self.fold_v_mps));
        println!(
            "lowest stable hunting orbit (p-t-p >= 0.1 mm): {}",
            speed(self.lowest_stable_hunting_v_mps)
        );
        println!("Hopf end of the branch: {}", speed(self.hopf_v_mps));
        println!("linear v_c: {}", speed(self.linear_v_c_mps));
    }
}

/// `orbits.svg`: max y_lw against speed, stable solid, unstable dashed, fold and Hopf marked.
fn plot(branch: &Branch, summary: &Summary, path: &Path) -> Result<(), InputError> {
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
