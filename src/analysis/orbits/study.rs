//! The orbit branch of one track as one library call ([`orbit_study`]): a run at the start
//! speed settles on a cycle, single shooting turns it into an exact orbit, pseudo-arclength
//! continuation follows the branch through the fold (v_n) down to the Hopf point, and the
//! linear v_c over the same window is found for comparison; the checked configuration
//! ([`OrbitStudy`]) and the typed summary ([`BranchSummary`]).

use super::{cycle_guess, follow_branch, Branch, BranchOptions, BranchPoint, NewtonOptions};
use super::{VehicleFlow, ORBIT_MAX_DT_S};
use crate::analysis::critical::{is_hunting, MIN_HUNTING_PTP_M};
use crate::analysis::linear::{critical_speed, stationary_jacobian, CriticalSpeedOptions};
use crate::ensemble::Backend;
use crate::error::InputError;
use crate::simulate::{Precision, RunCase, Simulation, StepSize, SPEED_RANGE_MPS};
use crate::track::Track;
use serde::Serialize;

/// Newton tolerance and finite-difference step with f64 monodromy columns.
pub const F64_NEWTON: (f64, f64) = (1e-8, 1e-6);

/// The same with f32 columns. f32 round-off over a period (~1e-7 of each state) drowns a
/// 1e-6 perturbation; with 1e-2 (10 um) the multipliers at 57 m/s agree with f64 within
/// 2e-3 and the trivial one is within 1.2e-3 of 1, and Newton stalls near a residual of 1e-5.
pub const F32_NEWTON: (f64, f64) = (1e-4, 1e-2);

/// The defaults of an orbit study (and of `railstab orbits`' options).
pub const DEFAULT_STEP_MPS: f64 = 1.0;
pub const DEFAULT_Y0_M: f64 = 0.0045;
pub const DEFAULT_DISTANCE_M: f64 = 3000.0;
pub const DEFAULT_MIN_PTP_M: f64 = 5e-5;
pub const DEFAULT_MAX_ORBITS: usize = 200;

/// What an orbit study takes (field names as the command line's options, which the
/// messages of [`OrbitStudy::validate`] name).
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitStudy {
    pub track: Track,
    /// Speed of the first orbit, found from a simulated cycle [m/s].
    pub from_mps: f64,
    /// The other end of the speed window [m/s].
    pub to_mps: f64,
    /// Largest change of speed between two orbits [m/s].
    pub step_mps: f64,
    /// Initial lateral displacement of the run that gives the first cycle [m].
    pub y0_m: f64,
    /// Longest distance of that run [m].
    pub distance_m: f64,
    /// Step of the first run (and rule of the orbits' step).
    pub dt: StepSize,
    /// Cap on the orbits' step [s].
    pub max_dt_s: f64,
    /// The branch ends at an orbit with a smaller p-t-p [m].
    pub min_ptp_m: f64,
    pub max_orbits: usize,
    pub newton: NewtonOptions,
}

impl OrbitStudy {
    /// The study with the defaults of the command line from `from` towards `to`.
    pub fn new(track: Track, from_mps: f64, to_mps: f64) -> OrbitStudy {
        OrbitStudy {
            track,
            from_mps,
            to_mps,
            step_mps: DEFAULT_STEP_MPS,
            y0_m: DEFAULT_Y0_M,
            distance_m: DEFAULT_DISTANCE_M,
            dt: StepSize::Auto,
            max_dt_s: ORBIT_MAX_DT_S,
            min_ptp_m: DEFAULT_MIN_PTP_M,
            max_orbits: DEFAULT_MAX_ORBITS,
            newton: NewtonOptions {
                tolerance: F64_NEWTON.0,
                fd_step: F64_NEWTON.1,
                ..NewtonOptions::default()
            },
        }
    }

    /// Checks the numbers before any work starts.
    pub fn validate(&self) -> Result<(), InputError> {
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
        speed("--from", self.from_mps)?;
        speed("--to", self.to_mps)?;
        if self.from_mps == self.to_mps {
            return Err(InputError::parameter(
                "--to",
                self.to_mps,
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
        positive("--step", self.step_mps)?;
        positive("--min-ptp", self.min_ptp_m)?;
        positive("--tolerance", self.newton.tolerance)?;
        positive("--fd-step", self.newton.fd_step)?;
        let (lo, hi) = crate::simulate::DT_RANGE_S;
        if !(lo..=hi).contains(&self.max_dt_s) {
            return Err(InputError::parameter(
                "--max-dt",
                self.max_dt_s,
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

    /// The continuation's options.
    pub fn branch_options(&self) -> BranchOptions {
        BranchOptions {
            param_range: self.window(),
            direction: (self.to_mps - self.from_mps).signum(),
            ds: self.step_mps.min(1.0),
            ds_min: 1e-3,
            ds_max: 2.0,
            max_param_step: self.step_mps,
            min_ptp: self.min_ptp_m,
            max_points: self.max_orbits,
            newton: self.newton,
        }
    }

    /// The speed window (low, high) [m/s].
    pub fn window(&self) -> (f64, f64) {
        (
            self.from_mps.min(self.to_mps),
            self.from_mps.max(self.to_mps),
        )
    }
}

/// What the study found: the branch (not serialised: see the orbits tables of
/// [`crate::report::orbits`]) and its summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrbitStudyResult {
    #[serde(skip)]
    pub branch: Branch,
    /// Period of the first cycle, from the simulated run [s].
    pub first_period_s: f64,
    pub summary: BranchSummary,
}

/// The summary of a branch (`orbits_summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchSummary {
    /// The lowest speed of a fold of the branch (v_n when the branch is the hunting one).
    pub fold_v_mps: Option<f64>,
    pub folds_v_mps: Vec<f64>,
    pub hopf_v_mps: Option<f64>,
    /// The lowest speed of a stable orbit that counts as hunting (p-t-p >= 0.1 mm, as in
    /// every other analysis): the branch's v_n.
    pub lowest_stable_hunting_v_mps: Option<f64>,
    /// v_c from the linearisation over the speed window, for comparison with `hopf_v_mps`.
    pub linear_v_c_mps: Option<f64>,
    pub branch_points: usize,
    pub stable_points: usize,
    pub end: String,
    pub v_range_mps: (f64, f64),
    pub max_ptp_m: f64,
    pub max_trivial_multiplier_error: f64,
}

impl BranchSummary {
    /// The summary of `branch`, with the linear v_c of the window.
    pub fn of(branch: &Branch, linear_v_c_mps: Option<f64>) -> BranchSummary {
        let orbits = || branch.points.iter().map(|p| &p.orbit);
        BranchSummary {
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
}

/// Runs the study. `make_backend` is called once the start has settled on its cycle (so a
/// start without one fails before any device is opened); its simulator must be (a copy of)
/// `sim` without early stop. `on_first` gets the first cycle's period and the backend before
/// the continuation starts (an error from it ends the study there), `on_point` every orbit
/// as it is found.
pub fn orbit_study(
    sim: &Simulation,
    make_backend: impl FnOnce() -> anyhow::Result<Box<dyn Backend>>,
    study: &OrbitStudy,
    on_first: impl FnOnce(f64, &dyn Backend) -> anyhow::Result<()>,
    on_point: impl FnMut(&BranchPoint),
) -> anyhow::Result<OrbitStudyResult> {
    study.validate()?;
    let step = sim.step_rule(study.dt);
    let start = settled_state(sim, study, step.dt_at(study.from_mps))?;
    let backend = make_backend()?;
    let flow = VehicleFlow {
        simulation: sim,
        backend: &*backend,
        track: study.track,
        step,
        max_dt: study.max_dt_s,
    };
    let guess = cycle_guess(&flow, study.from_mps, &start, 10.0)?;
    on_first(guess.period, &*backend)?;
    let branch = follow_branch(&flow, &guess, &study.branch_options(), on_point)?;
    let (lo, hi) = study.window();
    let v_c = critical_speed(
        |v| stationary_jacobian(sim, &study.track, v),
        lo,
        hi,
        1.0,
        &CriticalSpeedOptions::default(),
    )?
    .map(|c| c.v_c_mps);
    Ok(OrbitStudyResult {
        summary: BranchSummary::of(&branch, v_c),
        first_period_s: guess.period,
        branch,
    })
}

/// The state the run at the start speed from `y0` settles in (early stop), or an error when
/// it comes to rest or leaves the tables.
fn settled_state(sim: &Simulation, study: &OrbitStudy, dt: f64) -> anyhow::Result<Vec<f64>> {
    let case = RunCase {
        track: study.track,
        speed_mps: study.from_mps,
        y0_m: study.y0_m,
        yaw0_rad: 0.0,
        distance_m: study.distance_m,
        dt_s: dt,
        precision: Precision::F64,
        early_stop: true,
    };
    let result = sim.run(&case, None)?;
    let c = &result.classification;
    if let Some(stop) = c.unbounded {
        anyhow::bail!(
            "the run at --from {} m/s from --y0 {} m stopped ({}) after {:.0} m: no cycle to start from",
            study.from_mps,
            study.y0_m,
            stop.reason.as_str(),
            stop.distance_m
        );
    }
    if !is_hunting(Some(c.class), Some(c.ptp_m)) {
        anyhow::bail!(
            "the run at --from {} m/s from --y0 {} m settles {} (p-t-p {:.3} mm): no cycle to \
             start from; try a higher --from or a larger --y0",
            study.from_mps,
            study.y0_m,
            c.class.as_str(),
            c.ptp_m * 1e3
        );
    }
    Ok(result.final_state)
}
